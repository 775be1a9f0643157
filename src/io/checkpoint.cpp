#include "dunes/io/checkpoint.hpp"

#include <netcdf.h>

#include <array>
#include <filesystem>
#include <sstream>

#include "dunes/app/version.hpp"
#include "dunes/io/files.hpp"
#include "dunes/io/netcdf.hpp"

namespace dunes {

namespace {
// The layout of the parts; a checkpoint of another one cannot be continued (2: each observer of
// a run keeps its own part, and the model the direction of its last moving flow).
constexpr const char* format_prefix = "dunes checkpoint ";
constexpr const char* format_name = "dunes checkpoint 2";

bool leaves_trajectory(const std::string& key) {
  for (const char* k : {"output.file", "output.progress_every", "output.checkpoint_every",
                        "output.checkpoint_wall_every", "output.checkpoint_file", "time.max_steps"})
    if (key == k)
      return true;
  return false;
}
} // namespace

std::string checkpoint_path(const SceneParams& p, const std::string& output_path) {
  return p.output.checkpoint_file.empty() ? output_path + ".ckpt" : p.output.checkpoint_file;
}

std::string trajectory_fingerprint(const Scene& scene) {
  std::string out;
  for (const auto& [key, value] : scene.effective())
    if (!leaves_trajectory(key))
      out += key + " = " + value + "\n";
  return out;
}

void write_checkpoint(const std::string& path, const Archive& archive, const Scene& scene) {
  const std::string temporary = path + ".tmp";
  {
    nc::File file(temporary, nc::Mode::overwrite);
    file.put_attribute(nc::global, "format", format_name);
    file.put_attribute(nc::global, "source", version_string());
    file.put_attribute(nc::global, "scene_file", scene.source);
    file.put_attribute(nc::global, "trajectory_parameters", trajectory_fingerprint(scene));
    std::vector<std::pair<int, const std::vector<double>*>> vars;
    for (const auto& [name, values] : archive.table()) {
      const int dim = file.define_dimension(name + ".length", values.size());
      vars.emplace_back(file.define_variable(name, NC_DOUBLE, {dim}), &values);
    }
    file.end_definitions();
    for (const auto& [var, values] : vars) {
      const std::array<std::size_t, 1> start{0}, count{values->size()};
      if (!values->empty())
        file.write(var, start, count, values->data());
    }
  }
  flush_to_disk(temporary); // the data reach the disk before the rename makes them the checkpoint
  std::filesystem::rename(temporary, path);
}

namespace {
// The first line where two fingerprints differ, as "key (checkpoint: a, scene: b)".
std::string first_difference(const std::string& saved, const std::string& now) {
  std::istringstream a(saved), b(now);
  std::string la, lb;
  while (true) {
    const bool more_a = static_cast<bool>(std::getline(a, la));
    const bool more_b = static_cast<bool>(std::getline(b, lb));
    if (!more_a && !more_b)
      return "";
    if (more_a && more_b && la == lb)
      continue;
    if (!more_a)
      return lb + " (not in the checkpoint)";
    if (!more_b)
      return la + " (only in the checkpoint)";
    const std::string key = la.substr(0, la.find(" = "));
    if (key == lb.substr(0, lb.find(" = ")))
      return key + " (checkpoint: " + la.substr(key.size() + 3) +
             ", scene: " + lb.substr(key.size() + 3) + ")";
    return la + " (checkpoint) against " + lb + " (scene)";
  }
}
} // namespace

Archive read_checkpoint(const std::string& path, const Scene& scene) {
  const nc::File file(path, nc::Mode::read);
  const std::string format = file.text_attribute(nc::global, "format");
  if (format.rfind(format_prefix, 0) == 0 && format != format_name)
    throw SceneError(path + ": a checkpoint of another layout (\"" + format + "\", written by " +
                     file.text_attribute(nc::global, "source") + ") than this dunes reads (\"" +
                     format_name +
                     "\"); it cannot be continued here: continue it with the dunes that wrote "
                     "it, or start the run afresh");
  if (format != format_name)
    throw SceneError(path + ": not a dunes checkpoint (no format \"" + format_name + "\")");
  const std::string difference = first_difference(
      file.text_attribute(nc::global, "trajectory_parameters"), trajectory_fingerprint(scene));
  if (!difference.empty())
    throw SceneError(path + ": the checkpoint is of another scene than " + scene.source + ": " +
                     difference +
                     "; a restart may change only output.file, output.checkpoint_file, the "
                     "progress and checkpoint intervals and time.max_steps");
  int count = 0;
  file.check(nc_inq_nvars(file.id(), &count), "counting variables");
  Archive::Table table;
  for (int var = 0; var < count; ++var) {
    std::array<char, NC_MAX_NAME + 1> name{};
    file.check(nc_inq_varname(file.id(), var, name.data()), "variable name");
    const auto shape = file.variable_shape(var);
    std::vector<double> values(shape.empty() ? 1 : shape[0]);
    const std::array<std::size_t, 1> start{0}, n{values.size()};
    if (!values.empty())
      file.read(var, start, n, values.data());
    table.emplace(name.data(), std::move(values));
  }
  return Archive::loading(std::move(table), path);
}

} // namespace dunes
