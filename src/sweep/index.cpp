// The index of a sweep: one row per member, as CSV and as netCDF with a `member` dimension.
#include <netcdf.h>

#include <array>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "dunes/app/sweep.hpp"
#include "dunes/app/version.hpp"
#include "dunes/io/netcdf.hpp"
#include "dunes/io/param_table.hpp"

namespace dunes::sweep {

namespace fs = std::filesystem;

namespace {

// A swept value as text without the TOML quotes of a string.
std::string bare(const std::string& value) {
  return value.size() >= 2 && value.front() == '"' ? value.substr(1, value.size() - 2) : value;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos)
    return s;
  std::string out = "\"";
  for (char c : s)
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The shortest text that reads back to the same double: equal text means equal bits.
std::string exact(double v) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  return {buffer, end};
}

// The swept keys of the sweep, each with whether it is numeric.
std::vector<std::pair<std::string, bool>> swept_keys(const Spec& spec) {
  std::vector<std::pair<std::string, bool>> keys;
  for (const auto& axis : spec.axes)
    for (std::size_t k = 0; k < axis.keys.size(); ++k)
      keys.emplace_back(axis.keys[k], axis.numeric[k]);
  return keys;
}

const ParamSpec& parameter(const std::string& name) {
  return *find_named_parameter(name); // checked when parsed
}

void write_csv(const std::string& path, const Spec& spec, const std::vector<Member>& members,
               const std::vector<Result>& results) {
  std::ofstream out(path);
  if (!out)
    throw nc::Error(path + ": cannot write the index");
  out << "member";
  for (const auto& [key, numeric] : swept_keys(spec))
    out << ',' << key;
  out << ",status";
  for (const auto& c : result_columns())
    out << ',' << c.name;
  out << ",output,error\n";
  for (std::size_t m = 0; m < members.size(); ++m) {
    out << m;
    for (const auto& [key, value] : members[m].values)
      out << ',' << csv_field(bare(value));
    out << ',' << status_name(results[m].status);
    for (const auto& c : result_columns())
      out << ',' << exact(results[m].*c.value);
    out << ',' << fs::path(member_path(spec, m, members.size(), ".nc")).filename().string() << ','
        << csv_field(results[m].error) << '\n';
  }
  out.close();
  if (!out)
    throw nc::WriteError(path + ": writing the index failed");
}

void write_netcdf(const std::string& path, const Spec& spec, const std::vector<Member>& members,
                  const std::vector<Result>& results) {
  nc::File file(path, nc::Mode::overwrite);
  const std::size_t n = members.size();
  const int dim = file.define_dimension("member", n);
  const int member_var = file.define_variable("member", NC_INT, {dim});
  file.put_attribute(member_var, "long_name", "index of the sweep member");
  std::string coordinates;
  std::vector<int> key_vars;
  const auto keys = swept_keys(spec);
  for (const auto& [key, numeric] : keys) {
    const ParamSpec& p = parameter(key);
    const int v = file.define_variable(key, numeric ? NC_DOUBLE : NC_STRING, {dim});
    if (numeric)
      file.put_attribute(v, "units", p.units.empty() ? std::string("1") : std::string(p.units));
    file.put_attribute(v, "long_name", std::string(p.meaning));
    file.put_attribute(v, "parameter", key);
    key_vars.push_back(v);
    coordinates += (coordinates.empty() ? "" : " ") + key;
  }
  auto data_variable = [&](const std::string& name, int type, const std::string& long_name) {
    const int v = file.define_variable(name, type, {dim});
    file.put_attribute(v, "long_name", long_name);
    if (!coordinates.empty())
      file.put_attribute(v, "coordinates", coordinates);
    return v;
  };
  const int status_var = data_variable("status", NC_STRING, "done, failed or pending");
  const int error_var = data_variable("error", NC_STRING, "the error of a failed member");
  const int output_var = data_variable("output", NC_STRING, "the member's output file");
  std::vector<int> column_vars;
  for (const auto& c : result_columns()) {
    column_vars.push_back(data_variable(c.name, NC_DOUBLE, c.name));
    file.put_attribute(column_vars.back(), "units", c.units);
  }
  file.put_attribute(nc::global, "Conventions", "CF-1.8");
  file.put_attribute(nc::global, "title", "index of the dunes sweep " + spec.path);
  file.put_attribute(nc::global, "source", version_string());
  file.put_attribute(nc::global, "sweep_file", spec.path);
  file.put_attribute(nc::global, "scene_file", spec.scene_path);
  file.put_attribute(nc::global, "combine", spec.combine == Combine::zip ? "zip" : "product");
  std::string fixed;
  for (const auto& list : {spec.fixed, spec.command_sets})
    for (const auto& f : list)
      fixed += (fixed.empty() ? "" : " ") + f;
  file.put_attribute(nc::global, "fixed_overrides", fixed);
  file.end_definitions();

  const std::array<std::size_t, 1> start{0}, count{n};
  std::vector<int> index(n);
  for (std::size_t m = 0; m < n; ++m)
    index[m] = static_cast<int>(m);
  if (n == 0)
    return;
  file.write(member_var, start, count, index.data());
  auto strings = [&](int var, auto text_of) {
    std::vector<std::string> text(n);
    std::vector<const char*> pointers(n);
    for (std::size_t m = 0; m < n; ++m) {
      text[m] = text_of(m);
      pointers[m] = text[m].c_str();
    }
    file.check(nc_put_vara_string(file.id(), var, start.data(), count.data(), pointers.data()),
               "writing strings");
  };
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (keys[k].second) {
      std::vector<double> values(n);
      for (std::size_t m = 0; m < n; ++m)
        values[m] = std::stod(members[m].values[k].second);
      file.write(key_vars[k], start, count, values.data());
    } else {
      strings(key_vars[k], [&](std::size_t m) { return bare(members[m].values[k].second); });
    }
  }
  strings(status_var, [&](std::size_t m) { return std::string(status_name(results[m].status)); });
  strings(error_var, [&](std::size_t m) { return results[m].error; });
  strings(output_var, [&](std::size_t m) {
    return fs::path(member_path(spec, m, n, ".nc")).filename().string();
  });
  for (std::size_t c = 0; c < column_vars.size(); ++c) {
    std::vector<double> values(n);
    for (std::size_t m = 0; m < n; ++m)
      values[m] = results[m].*result_columns()[c].value;
    file.write(column_vars[c], start, count, values.data());
  }
}

} // namespace

void write_index(const Spec& spec, const std::vector<Member>& members,
                 const std::vector<Result>& results) {
  fs::create_directories(spec.output_dir);
  const fs::path dir(spec.output_dir);
  // Written aside, then renamed: a reader never sees half an index.
  const fs::path csv = dir / "index.csv.part", netcdf = dir / "index.nc.part";
  try {
    write_csv(csv.string(), spec, members, results);
    write_netcdf(netcdf.string(), spec, members, results);
  } catch (const nc::Error& e) {
    std::error_code ignored;
    fs::remove(csv, ignored);
    fs::remove(netcdf, ignored);
    if (!no_space_left(spec.output_dir))
      throw;
    // The members' outputs are whole: only the index is missing, and --gather writes it.
    throw nc::WriteError(spec.output_dir + "/index: no space left on device (the file system of " +
                         spec.output_dir +
                         " is full); the members' outputs are kept, and "
                         "`dunes sweep ... --gather` writes the index once there is room");
  }
  fs::rename(dir / "index.csv.part", dir / "index.csv");
  fs::rename(dir / "index.nc.part", dir / "index.nc");
}

} // namespace dunes::sweep
