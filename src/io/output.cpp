#include "dunes/io/output.hpp"

#include <netcdf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "dunes/app/fields.hpp"
#include "dunes/app/version.hpp"
#include "dunes/io/param_table.hpp"
#include "dunes/io/scene.hpp"

namespace dunes {

namespace {

constexpr const char* references =
    "Kroy, Sauermann and Herrmann (2002), Minimal model for sand dunes, Phys. Rev. Lett. 88, "
    "054301, doi:10.1103/PhysRevLett.88.054301; the model as implemented: docs/physics.md of the "
    "dunes source (CITATION.cff names how to cite the code)";

int type_of(FieldType t) {
  return t == FieldType::real ? NC_DOUBLE : t == FieldType::integer ? NC_INT : NC_INT64;
}

// "2024-05-01T12:00:00Z: " for a line of the history attribute (CF: a time stamp per command).
std::string history_stamp() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::array<char, 32> text{};
  std::strftime(text.data(), text.size(), "%Y-%m-%dT%H:%M:%SZ: ", &utc);
  return text.data();
}

void describe(nc::File& file, int var, std::string_view units, std::string_view long_name,
              std::string_view comment) {
  file.put_attribute(var, "units", std::string(units));
  file.put_attribute(var, "long_name", std::string(long_name));
  if (!comment.empty())
    file.put_attribute(var, "comment", std::string(comment));
}

// The phase a record belongs to, named by its flow: flag_values 1..n, flag_meanings
// "phase_1_along_x phase_2_stopped ..." (a run without a schedule has one phase).
void name_phases(nc::File& file, int var, const SceneParams& p) {
  std::vector<int> values;
  std::string meanings;
  const std::size_t n = std::max<std::size_t>(1, p.schedule.size());
  for (std::size_t k = 0; k < n; ++k) {
    const int d = p.schedule.empty() ? p.model.flow.direction : p.schedule[k].direction;
    values.push_back(static_cast<int>(k + 1));
    meanings += (k ? " phase_" : "phase_") + std::to_string(k + 1) +
                (d > 0   ? "_along_x"
                 : d < 0 ? "_against_x"
                         : "_stopped");
  }
  file.put_integer_attribute(var, "flag_values", values);
  file.put_attribute(var, "flag_meanings", meanings);
}

// Every effective parameter but the phases' as a global attribute of its own type (booleans as
// 0 or 1), named by output_name.
void put_parameters(nc::File& file, const SceneParams& p) {
  for (const auto& spec : parameter_table()) {
    if (is_phase_key(spec))
      continue;
    const std::string name = output_name(spec);
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::string>)
            file.put_attribute(nc::global, name, v);
          else if constexpr (std::is_same_v<T, double>)
            file.put_attribute(nc::global, name, v);
          else
            file.put_integer_attribute(nc::global, name, static_cast<long>(v));
        },
        spec.get(p));
  }
}

FieldType phase_field_type(std::string_view name) {
  for (const auto& f : phase_fields())
    if (f.name == name)
      return f.type;
  throw std::out_of_range("no phase summary named " + std::string(name));
}

} // namespace

OutputWriter::OutputWriter(const std::string& path, const Grid1D& grid,
                           std::span<const double> floor, const Scene& scene, const RunInfo& info,
                           std::size_t ny, double width)
    : path_(path), beside_(path), file_(beside_.temporary(), nc::Mode::overwrite), ny_(ny) {
  const int time_dim = file_.define_dimension("time", 0);
  const int x_dim = file_.define_dimension("x", grid.nx);
  const int face_dim = file_.define_dimension("x_face", grid.nx + 1);
  const int bounds_dim = file_.define_dimension("nv", 2);
  const int phase_dim = file_.define_dimension("flow_phase", 0);
  const bool sliced = ny > 1;
  const int y_dim = sliced ? file_.define_dimension("y", ny) : -1;
  const int level = scene.params.output.deflate_level;

  auto coordinate = [&](const char* name, int dim, const char* long_name) {
    const int v = file_.define_variable(name, NC_DOUBLE, {dim});
    describe(file_, v, "m", long_name, "");
    file_.put_attribute(v, "axis", "X");
    return v;
  };
  const int x_var = coordinate("x", x_dim, "x");
  file_.put_attribute(x_var, "comment", "streamwise position of the cell centres");
  file_.put_attribute(x_var, "bounds", "x_bounds");
  const int bounds_var = file_.define_variable("x_bounds", NC_DOUBLE, {x_dim, bounds_dim});
  const int face_var = coordinate("x_face", face_dim, "x of the cell faces");
  file_.put_attribute(face_var, "comment",
                      "the cells' faces: cell i of x lies between x_face[i] and x_face[i + 1] "
                      "(x_bounds); the fluxes are there");
  file_.put_attribute(face_var, "c_grid_axis_shift", -0.5); // COMODO: x_face is x's outer grid
  time_var_ = file_.define_variable("time", NC_DOUBLE, {time_dim});
  describe(file_, time_var_, "s", "time", "simulated time since the run began");
  file_.put_attribute(time_var_, "standard_name", "time");
  file_.put_attribute(time_var_, "axis", "T");
  int y_var = -1;
  if (sliced) {
    y_var = file_.define_variable("y", NC_DOUBLE, {y_dim});
    describe(file_, y_var, "m", "y", "spanwise position of the slices");
    file_.put_attribute(y_var, "axis", "Y");
  }
  const int floor_var = file_.define_variable(
      "h_floor", NC_DOUBLE, sliced ? std::vector<int>{y_dim, x_dim} : std::vector<int>{x_dim});
  describe(file_, floor_var, "m", "floor elevation", "of the non-erodible floor");
  if (level > 0)
    file_.deflate(floor_var, level,
                  sliced ? std::vector<std::size_t>{ny, grid.nx}
                         : std::vector<std::size_t>{grid.nx});

  define_fields(sliced ? std::vector<int>{time_dim, y_dim} : std::vector<int>{time_dim}, grid.nx,
                x_dim, face_dim, level);
  name_phases(file_, variable("phase"), scene.params);
  define_phases(scene, phase_dim);

  std::string history = history_stamp() + info.command_line;
  if (info.continuing) // the runs before this restart's
    if (const std::string before =
            nc::File(path, nc::Mode::read).text_attribute(nc::global, "history");
        !before.empty())
      history = before + "\n" + history;
  file_.put_attribute(nc::global, "Conventions", "CF-1.8");
  file_.put_attribute(nc::global, "title",
                      "dunes run of " + std::filesystem::path(scene.source).filename().string());
  file_.put_attribute(nc::global, "source", version_string());
  file_.put_attribute(nc::global, "history", history);
  file_.put_attribute(nc::global, "references", references);
  file_.put_integer_attribute(nc::global, "output_layout_version", layout_version);
  file_.put_attribute(nc::global, "command_line", info.command_line);
  file_.put_attribute(nc::global, "run_id", info.run_id);
  file_.put_attribute(nc::global, "scene_file", scene.source);
  file_.put_attribute(nc::global, "scene_text", scene.text);
  std::string overrides;
  for (const auto& o : scene.overrides)
    overrides += (overrides.empty() ? "" : " ") + o;
  file_.put_attribute(nc::global, "scene_overrides", overrides);
  put_parameters(file_, scene.params);
  file_.end_definitions();

  std::vector<double> x(grid.nx), xf(grid.nx + 1), bounds;
  for (std::size_t i = 0; i < grid.nx; ++i)
    x[i] = grid.x_centre(i);
  for (std::size_t j = 0; j <= grid.nx; ++j)
    xf[j] = grid.x_face(j);
  for (std::size_t i = 0; i < grid.nx; ++i)
    bounds.insert(bounds.end(), {xf[i], xf[i + 1]});
  const std::array<std::size_t, 1> start{0}, n_cells{grid.nx}, n_faces{grid.nx + 1};
  file_.write(x_var, start, n_cells, x.data());
  file_.write(face_var, start, n_faces, xf.data());
  const std::array<std::size_t, 2> s2{0, 0}, c_bounds{grid.nx, 2};
  file_.write(bounds_var, s2, c_bounds, bounds.data());
  if (sliced) {
    std::vector<double> y(ny);
    for (std::size_t j = 0; j < ny; ++j)
      y[j] = (static_cast<double>(j) + 0.5) * width / static_cast<double>(ny);
    const std::array<std::size_t, 1> n_y{ny};
    file_.write(y_var, start, n_y, y.data());
    const std::array<std::size_t, 2> c2{ny, grid.nx};
    file_.write(floor_var, s2, c2, floor.data());
  } else {
    file_.write(floor_var, start, n_cells, floor.data());
  }
  write_phase_parameters(scene);
  file_.sync();
  if (info.continuing)
    copy_records(path, info.continued_records, info.run_id);
  // The open file stays open under its new name.
  beside_.put_in_place(info.overwrite || info.continuing ? FileBeside::Replace::unless_open
                                                         : FileBeside::Replace::never);
  file_.moved_to(path);
}

// The records' variables of the field table; a field's chunk is one record of it, compressed
// when `level` > 0 (a series is not: a chunk of records would be rewritten at every record).
void OutputWriter::define_fields(const std::vector<int>& record_dims, std::size_t nx, int x_dim,
                                 int face_dim, int level) {
  const bool sliced = ny_ > 1;
  for (const auto& f : output_fields()) {
    if (f.sliced_only && !sliced)
      continue;
    std::vector<int> dims{record_dims.front()};
    if (f.location != FieldLocation::series) {
      dims = record_dims;
      dims.push_back(f.location == FieldLocation::cell ? x_dim : face_dim);
    }
    const int v = file_.define_variable(std::string(f.name), type_of(f.type), dims);
    // Sand volumes of a sliced bed are volumes, of a profile volumes per unit width.
    const bool volume = f.units == "m2" && f.name.starts_with("sand_");
    describe(file_, v, sliced && volume ? std::string_view("m3") : f.units, f.long_name, f.comment);
    if (!f.standard_name.empty())
      file_.put_attribute(v, "standard_name", std::string(f.standard_name));
    if (!f.flag_values.empty()) {
      std::vector<int> values;
      for (std::size_t at = 0; at < f.flag_values.size();) {
        std::size_t used = 0;
        values.push_back(std::stoi(std::string(f.flag_values.substr(at)), &used));
        at += used;
      }
      file_.put_integer_attribute(v, "flag_values", values);
      file_.put_attribute(v, "flag_meanings", std::string(f.flag_meanings));
    }
    if (level > 0 && f.location != FieldLocation::series) {
      std::vector<std::size_t> chunk{1};
      if (sliced)
        chunk.push_back(ny_);
      chunk.push_back(f.location == FieldLocation::cell ? nx : nx + 1);
      file_.deflate(v, level, chunk);
    }
    vars_.emplace_back(std::string(f.name), v);
  }
}

// The phases' summaries (NaN until a phase ends) and the schedule's parameters, along
// flow_phase: the phase's number (from 1) as its coordinate.
void OutputWriter::define_phases(const Scene& scene, int phase_dim) {
  const bool sliced = ny_ > 1;
  const int number = file_.define_variable("flow_phase", NC_INT, {phase_dim});
  describe(file_, number, "1", "flow phase", "number of the flow phase, from 1");
  for (const auto& f : phase_fields()) {
    if (f.sliced_only && !sliced)
      continue;
    const int v = file_.define_variable(std::string(f.name), type_of(f.type), {phase_dim});
    describe(file_, v, f.units, f.long_name, f.comment);
    if (f.type == FieldType::real)
      file_.fill_with(v, std::numeric_limits<double>::quiet_NaN());
    else
      file_.fill_with(v, NC_FILL_INT);
    phase_vars_.emplace_back(std::string(f.name), v);
  }
  for (const auto& spec : parameter_table()) {
    if (!is_phase_key(spec) || scene.params.schedule.empty()) {
      phase_parameter_vars_.push_back(-1);
      continue;
    }
    if (spec.kind == Kind::text || spec.kind == Kind::choice)
      throw std::logic_error("a phase key of text: " + spec.name());
    const bool real = spec.kind == Kind::real;
    const int v = file_.define_variable(output_name(spec), real ? NC_DOUBLE : NC_INT, {phase_dim});
    describe(file_, v, spec.units.empty() ? std::string_view("1") : spec.units, spec.name(),
             spec.meaning);
    if (real)
      file_.fill_with(v, std::numeric_limits<double>::quiet_NaN());
    else
      file_.fill_with(v, NC_FILL_INT);
    phase_parameter_vars_.push_back(v);
  }
}

void OutputWriter::write_phase_parameters(const Scene& scene) {
  const auto& p = scene.params;
  const auto table = parameter_table();
  for (std::size_t k = 0; k < p.schedule.size(); ++k) {
    const std::array<std::size_t, 1> at{k}, one{1};
    const int number = static_cast<int>(k + 1);
    file_.write(file_.variable("flow_phase"), at, one, &number);
    for (std::size_t s = 0; s < table.size(); ++s) {
      if (phase_parameter_vars_[s] < 0)
        continue;
      const Value v = phase_value(table[s], p, k);
      const double value = std::visit(
          [](const auto& x) -> double {
            if constexpr (std::is_same_v<std::decay_t<decltype(x)>, std::string>)
              return 0.0; // no phase key is text (define_phases)
            else
              return static_cast<double>(x);
          },
          v);
      file_.write(phase_parameter_vars_[s], at, one, &value);
    }
  }
}

void OutputWriter::copy_records(const std::string& from, std::size_t count,
                                const std::string& run_id) {
  const nc::File old(from, nc::Mode::read);
  const std::string old_id = old.text_attribute(nc::global, "run_id");
  if (old_id != run_id)
    throw nc::Error(shown(from) + ": is the output of another run (" +
                    (old_id.empty() ? std::string("without an identifier") : "run " + old_id) +
                    ") than the checkpoint's (run " + run_id +
                    "); a restart continues only its own run's output: give it with -o, or start "
                    "the run afresh");
  const std::size_t held = old.dimension_length("time");
  if (held < count)
    throw nc::Error(from + ": holds " + std::to_string(held) + " records, but the checkpoint " +
                    "continues after " + std::to_string(count) + " (is it this run's output?)");
  std::vector<std::pair<int, int>> pairs{{old.variable("time"), time_var_}}; // (old, new)
  for (const auto& [name, var] : vars_)
    pairs.emplace_back(old.variable(name), var);
  std::vector<double> values;
  for (std::size_t r = 0; r < count; ++r) {
    for (const auto& [from_var, to_var] : pairs) {
      std::vector<std::size_t> start(old.variable_shape(from_var).size(), 0), extent;
      extent = old.variable_shape(from_var);
      start[0] = r;
      extent[0] = 1;
      std::size_t n = 1;
      for (std::size_t e : extent)
        n *= e;
      values.resize(n);
      old.read(from_var, start, extent, values.data());
      file_.write(to_var, start, extent, values.data());
    }
  }
  records_ = count;
  file_.sync();
}

int OutputWriter::variable(std::string_view name) const {
  for (const auto& [n, v] : vars_)
    if (n == name)
      return v;
  throw std::out_of_range("no output variable " + std::string(name));
}

void OutputWriter::write(const Snapshot& s) {
  const std::array<std::size_t, 2> start{records_, 0};
  const std::array<std::size_t, 2> one{1, 1};
  file_.write(time_var_, std::span(start).first(1), std::span(one).first(1), &s.time);
  for (const auto& [name, var] : vars_) {
    const FieldInfo& f = field_info(name);
    if (f.location == FieldLocation::series) {
      double v = std::numeric_limits<double>::quiet_NaN();
      for (const auto& [n, value] : s.series)
        if (n == name)
          v = value;
      if (std::isfinite(v) || f.type == FieldType::real) // an integer left out keeps the fill
        file_.write(var, std::span(start).first(1), std::span(one).first(1), &v);
    } else {
      const auto it = std::find_if(s.fields.begin(), s.fields.end(),
                                   [&name = name](const auto& p) { return p.first == name; });
      if (it == s.fields.end())
        throw std::logic_error("snapshot lacks the field " + name);
      if (ny_ > 1) {
        const std::array<std::size_t, 3> s3{records_, 0, 0}, c3{1, ny_, it->second.size() / ny_};
        file_.write(var, s3, c3, it->second.data());
      } else {
        const std::array<std::size_t, 2> count{1, it->second.size()};
        file_.write(var, start, count, it->second.data());
      }
    }
  }
  ++records_;
  file_.sync();
}

void OutputWriter::write_phase(std::size_t k,
                               std::span<const std::pair<std::string_view, double>> summary) {
  const std::array<std::size_t, 1> at{k}, one{1};
  const int number = static_cast<int>(k + 1);
  file_.write(file_.variable("flow_phase"), at, one, &number);
  for (const auto& [name, value] : summary) {
    const auto it = std::find_if(phase_vars_.begin(), phase_vars_.end(),
                                 [&name = name](const auto& p) { return p.first == name; });
    if (it == phase_vars_.end())
      continue; // a sliced bed's summary on a profile
    if (std::isfinite(value) || phase_field_type(name) == FieldType::real) // else: the fill
      file_.write(it->second, at, one, &value);
  }
  file_.sync();
}

void OutputWriter::rewrite_series(std::string_view name, std::size_t first,
                                  std::span<const double> values) {
  if (values.empty())
    return;
  const std::array<std::size_t, 1> start{first}, count{values.size()};
  file_.write(variable(name), start, count, values.data());
  file_.sync();
}

} // namespace dunes
