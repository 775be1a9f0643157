#pragma once
// The run's output: one CF-1.8 netCDF-4 file with dimensions (time, x) and (time, x_face), whose
// variables and attributes come from the field table (fields.hpp), and the phases' summaries and
// parameters along a dimension flow_phase (docs/outputs.md; layout `output_layout_version`).
// Each record is flushed as it is written, so a run stopped midway leaves a readable file. The file
// is created beside its place (io/files.hpp) and put there once it holds its coordinates (and a
// restart's kept records): an earlier file it replaces stays whole until then.
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dunes/base/grid.hpp"
#include "dunes/io/files.hpp"
#include "dunes/io/netcdf.hpp"

namespace dunes {

struct Scene;

// One record's values by field name; a series left out is written as NaN.
struct Snapshot {
  double time = 0.0;
  std::vector<std::pair<std::string_view, std::span<const double>>> fields;
  std::vector<std::pair<std::string_view, double>> series;
};

struct RunInfo {
  std::string command_line;
  bool overwrite = false;
  // A restarted run continues the file at the path: its first `continued_records` records are
  // kept, the rest dropped. (The continued file is written beside it and renamed over it.)
  bool continuing = false;
  std::size_t continued_records = 0;
  // The run's identifier, in the output and in each of its checkpoints: a restart continues only
  // the output of the run its checkpoint is of.
  std::string run_id = {};
};

class OutputWriter {
public:
  // ny > 1 slices of a bed `width` wide add a dimension y: fields become (time, y, x).
  OutputWriter(const std::string& path, const Grid1D& grid, std::span<const double> floor,
               const Scene& scene, const RunInfo& info, std::size_t ny = 1, double width = 0.0);
  void write(const Snapshot& s);
  // Replaces the values of a series from record `first` on (e.g. t_over_tc once t_c is known).
  void rewrite_series(std::string_view name, std::size_t first, std::span<const double> values);
  // The summary of phase k (from 0) by the names of fields.hpp's phase_fields(); a summary on a
  // profile of a field only a sliced bed has is dropped.
  void write_phase(std::size_t k, std::span<const std::pair<std::string_view, double>> summary);
  // Closes the file; throws nc::WriteError if what was written did not all reach it.
  void close() { file_.close(); }
  std::size_t records() const { return records_; }
  const std::string& path() const { return path_; }

  // The version of the file's layout (the global attribute output_layout_version): 2 since the
  // phases' summaries and parameters are variables along flow_phase and the parameters
  // attributes named param_section_key (1: attributes phaseK_name and param:section.key).
  static constexpr int layout_version = 2;

private:
  int variable(std::string_view name) const;
  void define_fields(const std::vector<int>& record_dims, std::size_t nx, int x_dim, int face_dim,
                     int level);
  void define_phases(const Scene& scene, int phase_dim);
  void write_phase_parameters(const Scene& scene);
  void copy_records(const std::string& from, std::size_t count, const std::string& run_id);
  std::string path_;
  FileBeside beside_; // before file_: the file is closed before an unplaced one is removed
  nc::File file_;
  int time_var_ = -1;
  std::vector<std::pair<std::string, int>> vars_;       // the records' fields
  std::vector<std::pair<std::string, int>> phase_vars_; // the phases' summaries
  std::vector<int> phase_parameter_vars_;               // per phase key of the table, or -1
  std::size_t records_ = 0;
  std::size_t ny_ = 1;
};

} // namespace dunes
