#include "dunes/io/output.hpp"

#include <netcdf.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "dunes/app/fields.hpp"
#include "dunes/app/version.hpp"
#include "dunes/io/scene.hpp"

namespace dunes {

OutputWriter::OutputWriter(const std::string& path, const Grid1D& grid,
                           std::span<const double> floor, const Scene& scene, const RunInfo& info,
                           std::size_t ny, double width)
    : path_(path), beside_(path), file_(beside_.temporary(), nc::Mode::overwrite), ny_(ny) {
  const int time_dim = file_.define_dimension("time", 0);
  const int x_dim = file_.define_dimension("x", grid.nx);
  const int face_dim = file_.define_dimension("x_face", grid.nx + 1);
  const bool sliced = ny > 1;
  const int y_dim = sliced ? file_.define_dimension("y", ny) : -1;

  auto coordinate = [&](const char* name, int dim, const char* long_name) {
    const int v = file_.define_variable(name, NC_DOUBLE, {dim});
    file_.put_attribute(v, "units", "m");
    file_.put_attribute(v, "axis", "X");
    file_.put_attribute(v, "long_name", long_name);
    return v;
  };
  const int x_var = coordinate("x", x_dim, "streamwise position of cell centres");
  const int face_var = coordinate("x_face", face_dim, "streamwise position of cell faces");
  file_.put_attribute(face_var, "axis", "X");
  time_var_ = file_.define_variable("time", NC_DOUBLE, {time_dim});
  file_.put_attribute(time_var_, "units", "seconds since 2000-01-01 00:00:00");
  file_.put_attribute(time_var_, "calendar", "proleptic_gregorian");
  file_.put_attribute(time_var_, "axis", "T");
  file_.put_attribute(time_var_, "long_name",
                      "simulated time since the start of the run "
                      "(the reference date is a stand-in for t = 0)");
  int y_var = -1;
  if (sliced) {
    y_var = file_.define_variable("y", NC_DOUBLE, {y_dim});
    file_.put_attribute(y_var, "units", "m");
    file_.put_attribute(y_var, "axis", "Y");
    file_.put_attribute(y_var, "long_name", "spanwise position of the slices");
  }
  const int floor_var = file_.define_variable(
      "h_floor", NC_DOUBLE, sliced ? std::vector<int>{y_dim, x_dim} : std::vector<int>{x_dim});
  file_.put_attribute(floor_var, "units", "m");
  file_.put_attribute(floor_var, "long_name", "non-erodible floor elevation");

  for (const auto& f : output_fields()) {
    std::vector<int> dims{time_dim};
    if (sliced && f.location != FieldLocation::series)
      dims.push_back(y_dim);
    if (f.location == FieldLocation::cell)
      dims.push_back(x_dim);
    if (f.location == FieldLocation::face)
      dims.push_back(face_dim);
    const int v = file_.define_variable(std::string(f.name), NC_DOUBLE, dims);
    // Sand volumes of a sliced bed are volumes, of a profile volumes per unit width.
    const bool volume = f.units == "m2" && f.name.starts_with("sand_");
    file_.put_attribute(v, "units", sliced && volume ? std::string("m3") : std::string(f.units));
    file_.put_attribute(v, "long_name", std::string(f.long_name));
    if (!f.standard_name.empty())
      file_.put_attribute(v, "standard_name", std::string(f.standard_name));
    vars_.emplace_back(std::string(f.name), v);
  }

  file_.put_attribute(nc::global, "Conventions", "CF-1.8");
  file_.put_attribute(nc::global, "title", "dunes run of " + scene.source);
  file_.put_attribute(nc::global, "source", version_string());
  file_.put_attribute(nc::global, "command_line", info.command_line);
  file_.put_attribute(nc::global, "run_id", info.run_id);
  file_.put_attribute(nc::global, "scene_file", scene.source);
  file_.put_attribute(nc::global, "scene_text", scene.text);
  std::string overrides;
  for (const auto& o : scene.overrides)
    overrides += (overrides.empty() ? "" : " ") + o;
  file_.put_attribute(nc::global, "scene_overrides", overrides);
  for (const auto& [name, value] : scene.effective())
    file_.put_attribute(nc::global, "param:" + name, value);
  file_.end_definitions();

  std::vector<double> x(grid.nx), xf(grid.nx + 1);
  for (std::size_t i = 0; i < grid.nx; ++i)
    x[i] = grid.x_centre(i);
  for (std::size_t j = 0; j <= grid.nx; ++j)
    xf[j] = grid.x_face(j);
  const std::array<std::size_t, 1> start{0}, n_cells{grid.nx}, n_faces{grid.nx + 1};
  file_.write(x_var, start, n_cells, x.data());
  file_.write(face_var, start, n_faces, xf.data());
  if (sliced) {
    std::vector<double> y(ny);
    for (std::size_t j = 0; j < ny; ++j)
      y[j] = (static_cast<double>(j) + 0.5) * width / static_cast<double>(ny);
    const std::array<std::size_t, 1> n_y{ny};
    file_.write(y_var, start, n_y, y.data());
    const std::array<std::size_t, 2> s2{0, 0}, c2{ny, grid.nx};
    file_.write(floor_var, s2, c2, floor.data());
  } else {
    file_.write(floor_var, start, n_cells, floor.data());
  }
  file_.sync();
  if (info.continuing)
    copy_records(path, info.continued_records, info.run_id);
  // The open file stays open under its new name.
  beside_.put_in_place(info.overwrite || info.continuing ? FileBeside::Replace::unless_open
                                                         : FileBeside::Replace::never);
  file_.moved_to(path);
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

void OutputWriter::put_global(const std::string& name, double value) {
  file_.check(nc_redef(file_.id()), "reopening definitions");
  file_.put_attribute(nc::global, name, value);
  file_.end_definitions();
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
