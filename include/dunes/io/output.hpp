#pragma once
// The run's output: one CF-1.8 netCDF-4 file with dimensions (time, x) and (time, x_face), whose
// variables and attributes come from the field table (fields.hpp). Each record is flushed as it
// is written, so a run stopped midway leaves a readable file.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "dunes/grid.hpp"
#include "dunes/io/netcdf.hpp"

namespace dunes {

struct Scene;

// One record's values, looked up by field name.
struct Snapshot {
  double time = 0.0;
  std::span<const double> h, h_flow, tau, q;
  double flow_direction = 0, u_star = 0, sand_volume = 0, sand_in = 0, sand_out = 0, dt = 0,
         steps = 0;
  std::span<const double> field(std::string_view name) const;
  double series(std::string_view name) const;
};

struct RunInfo {
  std::string command_line;
  bool overwrite = false;
};

class OutputWriter {
public:
  OutputWriter(const std::string& path, const Grid1D& grid, std::span<const double> floor,
               const Scene& scene, const RunInfo& info);
  void write(const Snapshot& s);
  std::size_t records() const { return records_; }
  const std::string& path() const { return file_.path(); }

private:
  nc::File file_;
  int time_var_ = -1;
  std::vector<std::pair<std::string, int>> vars_;
  std::size_t nx_ = 0;
  std::size_t records_ = 0;
};

} // namespace dunes
