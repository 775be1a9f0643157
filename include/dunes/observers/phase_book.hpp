#pragma once
// The book of a run's ended phases. When a phase ends it closes the tracker's phase
// (diagnostics_sampler.hpp) and keeps its summary, gives its records their final t_c
// (record_writer.hpp), finds on a sliced bed the plateau of the horn length (the development
// time from the horns, with the steady window and band of the tracker) and puts the phase's
// summary in the output (its variables along flow_phase, docs/outputs.md).
#include <cstddef>
#include <vector>

#include "dunes/base/archive.hpp"
#include "dunes/base/params.hpp"
#include "dunes/diagnostics/tracker.hpp"
#include "dunes/io/output.hpp"

namespace dunes {

class DiagnosticsSampler;
class RecordWriter;
class Simulation;

class PhaseBook {
public:
  static constexpr const char* checkpoint_part = "phases";

  PhaseBook(OutputWriter& output, DiagnosticsSampler& dune, RecordWriter& records,
            const SceneParams& p);
  PhaseBook(const PhaseBook&) = delete; // the attached callback holds `this`
  PhaseBook& operator=(const PhaseBook&) = delete;

  // Registers with the simulation: every phase's end.
  void attach(Simulation& sim);
  void end_phase(const Simulation& s);

  const std::vector<PhaseSummary>& phases() const { return phases_; }
  // s per ended phase, from the phase's start (NaN: no plateau, or not a sliced bed)
  const std::vector<double>& horn_development_times() const { return horn_development_times_; }

  // Saves or loads the ended phases (for checkpoints); loaded, their summaries are put in the
  // output again (a continued output starts from the records alone).
  void serialize(Archive& a);

private:
  void put_summary(std::size_t k);

  OutputWriter& output_;
  DiagnosticsSampler& dune_;
  RecordWriter& records_;
  double steady_window_tc_, steady_tolerance_;
  std::vector<PhaseSummary> phases_;
  std::vector<double> horn_development_times_;
  std::vector<double> horn_length_at_end_; // m per ended phase (NaN: no horn sample)
};

} // namespace dunes
