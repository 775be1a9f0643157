#include "dunes/io/checkpoint.hpp"

#include <netcdf.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <sstream>

#include "dunes/app/version.hpp"
#include "dunes/io/files.hpp"
#include "dunes/io/netcdf.hpp"

namespace dunes {

namespace {
// The layout of the parts; a checkpoint of another one cannot be continued (2: each observer of
// a run keeps its own part, and the model the direction of its last moving flow; 3: a checksum
// of the data, and the identifier of the run's output).
constexpr const char* format_prefix = "dunes checkpoint ";
constexpr const char* format_name = "dunes checkpoint 3";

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

namespace {
// A checksum of a table's names and values (FNV-1a, 64 bits), as 16 hexadecimal digits: a
// checkpoint whose data changed after it was written does not match it.
std::string checksum(const Archive::Table& table) {
  std::uint64_t hash = 1469598103934665603ull;
  auto mix = [&hash](const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i)
      hash = (hash ^ bytes[i]) * 1099511628211ull;
  };
  for (const auto& [name, values] : table) {
    mix(name.data(), name.size() + 1); // with its terminating NUL, so names cannot run together
    mix(values.data(), values.size() * sizeof(double));
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

// Every variable of a checkpoint file, by name.
Archive::Table read_table(const nc::File& file) {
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
  return table;
}

// Whether two tables hold the same values, bit for bit (NaNs too).
bool same_bits(const Archive::Table& a, const Archive::Table& b) {
  if (a.size() != b.size())
    return false;
  for (auto i = a.begin(), j = b.begin(); i != a.end(); ++i, ++j)
    if (i->first != j->first || i->second.size() != j->second.size() ||
        (!i->second.empty() && // memcmp may not be given the null data of an empty vector
         std::memcmp(i->second.data(), j->second.data(), i->second.size() * sizeof(double)) != 0))
      return false;
  return true;
}
} // namespace

std::string new_run_id() {
  std::random_device random;
  std::string id;
  for (int k = 0; k < 4; ++k) {
    char hex[9];
    std::snprintf(hex, sizeof hex, "%08x", static_cast<unsigned>(random()));
    id += hex;
  }
  return id;
}

void write_checkpoint(const std::string& path, const Archive& archive, const Scene& scene,
                      const std::string& run_id) {
  FileBeside beside(path);
  {
    nc::File file(beside.temporary(), nc::Mode::overwrite);
    file.put_attribute(nc::global, "format", format_name);
    file.put_attribute(nc::global, "source", version_string());
    file.put_attribute(nc::global, "scene_file", scene.source);
    file.put_attribute(nc::global, "trajectory_parameters", trajectory_fingerprint(scene));
    file.put_attribute(nc::global, "checksum", checksum(archive.table()));
    file.put_attribute(nc::global, "run_id", run_id);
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
    file.close(); // a failure to write it all is an error here, not a file of zeros
  }
  flush_to_disk(beside.temporary()); // the data reach the disk before the rename
  // Read back: only a checkpoint that holds what was written replaces the previous one.
  if (!same_bits(read_table(nc::File(beside.temporary(), nc::Mode::read)), archive.table()))
    throw nc::WriteError(shown(path) + ": the checkpoint read back differs from the one " +
                         "written; the previous checkpoint is kept");
  beside.put_in_place(FileBeside::Replace::always);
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

Archive read_checkpoint(const std::string& path, const Scene& scene, std::string* run_id) {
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
  Archive::Table table = read_table(file);
  if (checksum(table) != file.text_attribute(nc::global, "checksum"))
    throw SceneError(shown(path) + ": the checkpoint is damaged (its data do not match the " +
                     "checksum written with them); it cannot be continued: restart from an " +
                     "earlier copy, or start the run afresh");
  if (run_id)
    *run_id = file.text_attribute(nc::global, "run_id");
  return Archive::loading(std::move(table), path);
}

} // namespace dunes
