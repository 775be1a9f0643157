#pragma once
// Compares two netCDF files variable by variable, bit for bit, for the restart tests; reads
// their variables and attributes.
#include <netcdf.h>

#include <array>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "dunes/io/netcdf.hpp"

namespace dunes::test {

// Every value of a variable, as doubles.
inline std::vector<double> read_all(const nc::File& f, int var) {
  const auto shape = f.variable_shape(var);
  std::size_t n = 1;
  for (std::size_t e : shape)
    n *= e;
  std::vector<double> v(n);
  const std::vector<std::size_t> start(shape.size(), 0);
  if (n > 0)
    f.read(var, start, shape, v.data());
  return v;
}

inline std::vector<double> read_all(const std::string& path, const std::string& name) {
  const nc::File f(path, nc::Mode::read);
  return read_all(f, f.variable(name));
}

// A global attribute of the file at `path` as a number; NaN when it has none of that name.
inline double global_attribute(const std::string& path, const std::string& name) {
  const nc::File f(path, nc::Mode::read);
  double value = std::numeric_limits<double>::quiet_NaN();
  nc_get_att_double(f.id(), NC_GLOBAL, name.c_str(), &value);
  return value;
}

// "" when both files hold the same variables with the same shapes and bits, else the first
// difference.
inline std::string bitwise_difference(const std::string& a_path, const std::string& b_path) {
  const nc::File a(a_path, nc::Mode::read), b(b_path, nc::Mode::read);
  int count_a = 0, count_b = 0;
  nc_inq_nvars(a.id(), &count_a);
  nc_inq_nvars(b.id(), &count_b);
  if (count_a != count_b)
    return std::to_string(count_a) + " against " + std::to_string(count_b) + " variables";
  for (int var = 0; var < count_a; ++var) {
    std::array<char, NC_MAX_NAME + 1> name{};
    nc_inq_varname(a.id(), var, name.data());
    if (!b.has_variable(name.data()))
      return std::string("no variable ") + name.data() + " in " + b_path;
    const int other = b.variable(name.data());
    if (a.variable_shape(var) != b.variable_shape(other))
      return std::string("the shapes of ") + name.data() + " differ";
    const auto x = read_all(a, var), y = read_all(b, other);
    if (!x.empty() && std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) != 0)
      return std::string("the values of ") + name.data() + " differ";
  }
  // The phases' summaries are variables too (along flow_phase); the global attributes are what
  // the runs were told (their checkpoints' keys may differ), not what they found.
  return "";
}

} // namespace dunes::test
