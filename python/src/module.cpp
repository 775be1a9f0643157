// The compiled part of the Python package `dunes`: the BMI 2.0 of the dune model (bmi.hpp) in the
// Python form of the specification (snake_case names, NumPy buffers), the field table
// (fields.hpp) and the scene's effective parameters. The pythonic layer is python/dunes/.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "dunes/app/bmi.hpp"
#include "dunes/app/fields.hpp"
#include "dunes/app/memory_budget.hpp"
#include "dunes/app/version.hpp"
#include "dunes/base/parallel.hpp"
#include "dunes/io/netcdf.hpp"
#include "dunes/io/scene.hpp"
#include "dunes/simulation/simulation.hpp"

namespace py = pybind11;

namespace {

using dunes::BmiDunes;

py::dict field_dict(const dunes::FieldInfo& f) {
  py::dict d;
  d["name"] = std::string(f.name);
  d["units"] = std::string(f.units);
  d["long_name"] = std::string(f.long_name);
  d["location"] = std::string(dunes::to_string(f.location));
  d["standard_name"] = std::string(f.standard_name);
  d["csdms_name"] = std::string(f.csdms_name);
  d["bmi"] = std::string(dunes::to_string(f.bmi));
  d["parameter"] = std::string(f.parameter);
  d["alias"] = std::string(f.alias);
  py::list other;
  for (std::string_view name : dunes::other_names_of(f))
    other.append(std::string(name));
  d["other_names"] = other;
  return d;
}

// How often (s of wall-clock time) a running update looks for signals (Ctrl-C) with the GIL.
constexpr double signal_check_every = 0.05;

// The BMI of one model for Python. Arrays from get_value_ptr share the ownership of the model
// whose storage they view, so a view never dangles: after finalize() or a new initialize() it
// keeps the last values of the model it came from.
class PyBmi {
public:
  void initialize(const std::string& config_file, const std::vector<std::string>& overrides,
                  const std::string& output, bool overwrite) {
    const dunes::Scene scene = dunes::load_scene(config_file, overrides);
    auto fresh = std::make_shared<BmiDunes>();
    fresh->InitializeScene(scene, {output, overwrite});
    model_ = std::move(fresh);
    parameters_ = scene.effective_values();
  }
  void finalize() {
    m(); // not while another thread updates it
    auto last = std::exchange(model_, std::make_shared<BmiDunes>());
    parameters_.clear();
    last->EndRun(); // an output's last record, the file closed; the views keep the storage
  }
  BmiDunes& m() {
    if (updating_)
      throw std::logic_error("dunes: the model is updating in another thread; wait for it");
    return *model_;
  }

  // Steps with the GIL released, so that other Python threads run; between steps it takes the
  // GIL back every signal_check_every s to look for signals, and a signal whose handler raises
  // (KeyboardInterrupt for Ctrl-C) ends the update at the last whole step and is raised.
  template <class Step> void stepping(Step step) {
    BmiDunes& model = m();
    model.SetInterruptCheck(
        [] {
          py::gil_scoped_acquire gil;
          return PyErr_CheckSignals() != 0;
        },
        signal_check_every);
    bool interrupted = false;
    updating_ = true;
    {
      py::gil_scoped_release nogil;
      try {
        step(model);
      } catch (const dunes::BmiInterrupted&) {
        interrupted = true;
      } catch (...) {
        updating_ = false;
        throw;
      }
    }
    updating_ = false;
    if (interrupted)
      throw py::error_already_set(); // the handler's exception, set by PyErr_CheckSignals
  }

  // "section.key" -> the value (bool, int, float or str) of the initialized scene.
  py::dict parameters() const {
    py::dict out;
    for (const auto& [name, value] : parameters_)
      std::visit([&out, &name](const auto& v) { out[py::str(name)] = py::cast(v); }, value);
    return out;
  }

  py::dict diagnostics() {
    const dunes::BmiDiagnostics d = m().Diagnostics();
    py::dict out;
    using Number = std::pair<const char*, double>;
    for (const auto& [name, value] :
         {Number{"time", d.time}, Number{"phase_start", d.phase_start},
          Number{"crest_height", d.crest_height}, Number{"dune_length", d.dune_length},
          Number{"stoss_length", d.stoss_length}, Number{"crest_position", d.crest_position},
          Number{"t_c", d.t_c}})
      out[name] = value;
    out["phase"] = d.phase;
    out["phases"] = d.phases;
    for (const auto& [name, flag] :
         {std::pair{"steady", d.steady}, {"finished", d.finished}, {"found", d.found}})
      out[name] = flag;
    return out;
  }

  // The non-erodible floor (m), read-only, shaped as the bed.
  py::array floor() {
    const std::span<const double> f = m().Floor();
    int shape[2] = {};
    m().GetGridShape(0, shape);
    return view_of(const_cast<double*>(f.data()), shape, false);
  }

  py::dtype dtype_of(const std::string& name) {
    return m().GetVarType(name) == "int" ? py::dtype::of<int>() : py::dtype::of<double>();
  }
  std::size_t size_of(const std::string& name) {
    return static_cast<std::size_t>(m().GetVarNbytes(name) / m().GetVarItemsize(name));
  }

  // The model's storage of an array variable as a NumPy array of the grid's shape [ny, nx(+1)];
  // read-only unless the variable is an input.
  py::array value_ptr(const std::string& name) {
    void* data = m().GetValuePtr(name);
    const int grid = m().GetVarGrid(name);
    int shape[2] = {};
    m().GetGridShape(grid, shape);
    const auto inputs = m().GetInputVarNames();
    const dunes::FieldInfo* f = dunes::find_field(name);
    const bool input = f && std::find(inputs.begin(), inputs.end(), f->csdms_name) != inputs.end();
    return view_of(static_cast<double*>(data), shape, input);
  }

private:
  // A view of the model's storage that shares the ownership of the model.
  py::array view_of(double* data, const int shape[2], bool writable) {
    auto* keep = new std::shared_ptr<BmiDunes>(model_);
    py::capsule owner(keep, [](void* p) { delete static_cast<std::shared_ptr<BmiDunes>*>(p); });
    py::array view(py::dtype::of<double>(), std::vector<py::ssize_t>{shape[0], shape[1]}, data,
                   owner);
    if (!writable)
      view.attr("setflags")(py::arg("write") = false);
    return view;
  }

  std::shared_ptr<BmiDunes> model_ = std::make_shared<BmiDunes>();
  std::vector<std::pair<std::string, std::variant<bool, long, double, std::string>>> parameters_;
  std::atomic<bool> updating_ = false;
};

constexpr int int_limit = std::numeric_limits<int>::max();

// Copies `values` into the first elements of `dest` (any numeric dtype, NumPy's casting rules)
// and returns dest, as the BMI's getters do.
py::array fill(py::array dest, const py::array& values) {
  if (dest.size() < values.size())
    throw py::value_error("dest holds " + std::to_string(dest.size()) + " elements; " +
                          std::to_string(values.size()) + " are needed");
  dest.attr("flat")[py::slice(0, values.size(), 1)] = values;
  return dest;
}

// A flat array of n elements of the variable's type, from `src`; an int variable takes only
// whole numbers.
template <class T> std::vector<T> elements(const py::handle& src, std::size_t n, const char* what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(src);
  if (!a)
    throw py::type_error(std::string(what) + " must be an array of numbers");
  if (static_cast<std::size_t>(a.size()) != n)
    throw py::value_error(std::string(what) + " has " + std::to_string(a.size()) +
                          " elements; the variable has " + std::to_string(n));
  std::vector<T> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = a.data()[i];
    if (std::is_same_v<T, int> && (v != std::floor(v) || std::abs(v) > int_limit))
      throw py::value_error(std::string(what) + "[" + std::to_string(i) +
                            "] = " + std::to_string(v) + " is not a whole number of the int range");
    out[i] = static_cast<T>(v);
  }
  return out;
}

std::vector<int> indices(const py::handle& inds) {
  auto a = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(inds);
  if (!a)
    throw py::type_error("inds must be an array of integers");
  std::vector<int> out(static_cast<std::size_t>(a.size()));
  for (std::size_t k = 0; k < out.size(); ++k) {
    const long long i = a.data()[k];
    if (std::abs(i) > static_cast<long long>(int_limit))
      throw py::index_error("index " + std::to_string(i) + " is outside the int range");
    out[k] = static_cast<int>(i); // the BMI checks it against the variable's size
  }
  return out;
}

// Calls a BMI setter with the elements of `src` in the variable's type.
template <class Set>
void with_elements(PyBmi& b, const std::string& name, const py::handle& src, std::size_t n,
                   Set set) {
  if (b.m().GetVarType(name) == "int") {
    std::vector<int> v = elements<int>(src, n, "src");
    set(static_cast<void*>(v.data()));
  } else {
    std::vector<double> v = elements<double>(src, n, "src");
    set(static_cast<void*>(v.data()));
  }
}

py::array grid_values(int n, const std::function<void(double*)>& get) {
  py::array_t<double> out(n);
  get(out.mutable_data());
  return out;
}

} // namespace

PYBIND11_MODULE(_dunes, mod) {
  mod.doc() = "dunes: the Basic Model Interface 2.0 of the dune model and its field table";
  py::register_exception<dunes::SceneError>(mod, "SceneError", PyExc_ValueError);
  py::register_exception<dunes::NumericalError>(mod, "NumericalError", PyExc_RuntimeError);
  py::register_exception<dunes::nc::Error>(mod, "FileError", PyExc_OSError);
  // A scene too large for the process's memory, refused before it is built (a MemoryError).
  py::register_exception<dunes::MemoryError>(mod, "NotEnoughMemory", PyExc_MemoryError);

  mod.def("version", [] { return std::string(dunes::version_string()); });
  mod.def(
      "set_threads",
      [](int n) {
        constexpr int most = 256; // as `dunes run --threads`
        if (n < 1 || n > most)
          throw py::value_error("set_threads: " + std::to_string(n) +
                                " threads; give a number in [1, 256]");
        dunes::set_worker_threads(n);
      },
      py::arg("n"),
      "threads within each model's steps from now on (the same results for any number; "
      "default 1)");
  mod.def(
      "threads", [] { return dunes::worker_threads(); }, "the threads within each model's steps");
  mod.def("fields", [] {
    py::list out;
    for (const auto& f : dunes::output_fields())
      out.append(field_dict(f));
    return out;
  });
  mod.def(
      "find_field",
      [](const std::string& name) -> py::object {
        const dunes::FieldInfo* f = dunes::find_field(name);
        return f ? py::object(field_dict(*f)) : py::object(py::none());
      },
      "the field named so by its netCDF name, CSDMS name or alias, or None");

  using S = const std::string&;
  py::class_<PyBmi>(mod, "Bmi", "BMI 2.0 of the dune model (names as in the Python BMI)")
      .def(py::init<>())
      // Control.
      .def("initialize", &PyBmi::initialize, py::arg("config_file"),
           py::arg("overrides") = std::vector<std::string>{}, py::arg("output") = std::string(),
           py::arg("overwrite") = false,
           "a scene file (TOML); overrides are 'section.key=value'; a scene with a "
           "[[flow.phase]] schedule follows it, and writes its run to `output` if given")
      .def("update", [](PyBmi& b) { b.stepping([](BmiDunes& m) { m.Update(); }); })
      .def("update_until",
           [](PyBmi& b, double t) { b.stepping([t](BmiDunes& m) { m.UpdateUntil(t); }); })
      .def("finalize", &PyBmi::finalize)
      .def("parameters", &PyBmi::parameters, "effective scene parameters: {section.key: value}")
      .def("diagnostics", &PyBmi::diagnostics, "the dune diagnostics (SI units)")
      .def("floor", &PyBmi::floor, "the non-erodible floor (m), a read-only view")
      // Model and variable information.
      .def("get_component_name", [](PyBmi& b) { return b.m().GetComponentName(); })
      .def("get_input_item_count", [](PyBmi& b) { return b.m().GetInputItemCount(); })
      .def("get_output_item_count", [](PyBmi& b) { return b.m().GetOutputItemCount(); })
      .def("get_input_var_names",
           [](PyBmi& b) { return py::tuple(py::cast(b.m().GetInputVarNames())); })
      .def("get_output_var_names",
           [](PyBmi& b) { return py::tuple(py::cast(b.m().GetOutputVarNames())); })
      .def("get_var_grid", [](PyBmi& b, S n) { return b.m().GetVarGrid(n); })
      .def("get_var_type", [](PyBmi& b, S n) { return b.m().GetVarType(n); })
      .def("get_var_units", [](PyBmi& b, S n) { return b.m().GetVarUnits(n); })
      .def("get_var_itemsize", [](PyBmi& b, S n) { return b.m().GetVarItemsize(n); })
      .def("get_var_nbytes", [](PyBmi& b, S n) { return b.m().GetVarNbytes(n); })
      .def("get_var_location", [](PyBmi& b, S n) { return b.m().GetVarLocation(n); })
      // Time.
      .def("get_current_time", [](PyBmi& b) { return b.m().GetCurrentTime(); })
      .def("get_start_time", [](PyBmi& b) { return b.m().GetStartTime(); })
      .def("get_end_time", [](PyBmi& b) { return b.m().GetEndTime(); })
      .def("get_time_units", [](PyBmi& b) { return b.m().GetTimeUnits(); })
      .def("get_time_step", [](PyBmi& b) { return b.m().GetTimeStep(); })
      // Getters and setters.
      .def(
          "get_value",
          [](PyBmi& b, S name, py::array dest) {
            py::array values(b.dtype_of(name), static_cast<py::ssize_t>(b.size_of(name)));
            b.m().GetValue(name, values.mutable_data());
            return fill(dest, values);
          },
          py::arg("name"), py::arg("dest"))
      .def("get_value_ptr", &PyBmi::value_ptr, py::arg("name"),
           "a view of the model's storage: writable for the bed, read-only for outputs")
      .def(
          "get_value_at_indices",
          [](PyBmi& b, S name, py::array dest, const py::handle& inds) {
            std::vector<int> k = indices(inds);
            py::array values(b.dtype_of(name), static_cast<py::ssize_t>(k.size()));
            b.m().GetValueAtIndices(name, values.mutable_data(), k.data(),
                                    static_cast<int>(k.size()));
            return fill(dest, values);
          },
          py::arg("name"), py::arg("dest"), py::arg("inds"))
      .def(
          "set_value",
          [](PyBmi& b, S name, const py::handle& src) {
            with_elements(b, name, src, b.size_of(name), [&](void* v) { b.m().SetValue(name, v); });
          },
          py::arg("name"), py::arg("src"))
      .def(
          "set_value_at_indices",
          [](PyBmi& b, S name, const py::handle& inds, const py::handle& src) {
            std::vector<int> k = indices(inds);
            with_elements(b, name, src, k.size(), [&](void* v) {
              b.m().SetValueAtIndices(name, k.data(), static_cast<int>(k.size()), v);
            });
          },
          py::arg("name"), py::arg("inds"), py::arg("src"))
      // Grids.
      .def("get_grid_rank", [](PyBmi& b, int g) { return b.m().GetGridRank(g); })
      .def("get_grid_size", [](PyBmi& b, int g) { return b.m().GetGridSize(g); })
      .def("get_grid_type", [](PyBmi& b, int g) { return b.m().GetGridType(g); })
      .def("get_grid_shape",
           [](PyBmi& b, int g, py::array shape) {
             int v[2] = {};
             b.m().GetGridShape(g, v);
             return fill(shape, py::array_t<int>(2, v));
           })
      .def("get_grid_spacing",
           [](PyBmi& b, int g, py::array spacing) {
             return fill(spacing, grid_values(2, [&](double* v) { b.m().GetGridSpacing(g, v); }));
           })
      .def("get_grid_origin",
           [](PyBmi& b, int g, py::array origin) {
             return fill(origin, grid_values(2, [&](double* v) { b.m().GetGridOrigin(g, v); }));
           })
      // Not used by these grids: the model says so (RuntimeError).
      .def("get_grid_x", [](PyBmi& b, int g, py::array) { b.m().GetGridX(g, nullptr); })
      .def("get_grid_y", [](PyBmi& b, int g, py::array) { b.m().GetGridY(g, nullptr); })
      .def("get_grid_z", [](PyBmi& b, int g, py::array) { b.m().GetGridZ(g, nullptr); })
      .def("get_grid_node_count", [](PyBmi& b, int g) { return b.m().GetGridNodeCount(g); })
      .def("get_grid_edge_count", [](PyBmi& b, int g) { return b.m().GetGridEdgeCount(g); })
      .def("get_grid_face_count", [](PyBmi& b, int g) { return b.m().GetGridFaceCount(g); })
      .def("get_grid_edge_nodes",
           [](PyBmi& b, int g, py::array) { b.m().GetGridEdgeNodes(g, nullptr); })
      .def("get_grid_face_edges",
           [](PyBmi& b, int g, py::array) { b.m().GetGridFaceEdges(g, nullptr); })
      .def("get_grid_face_nodes",
           [](PyBmi& b, int g, py::array) { b.m().GetGridFaceNodes(g, nullptr); })
      .def("get_grid_nodes_per_face",
           [](PyBmi& b, int g, py::array) { b.m().GetGridNodesPerFace(g, nullptr); });
}
