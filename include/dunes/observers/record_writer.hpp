#pragma once
// The output's records (io/output.hpp): every output.every, at every phase's end and at the end,
// the state's fields (h and the surface the flow sees, not below the floor, tau, q, the slope
// angles), the loop's series and the followed dune's (its sample at the record's time,
// diagnostics_sampler.hpp; on a sliced bed its horns and width). A record's t_c and t_over_tc are
// those of the dune it shows until its phase has ended; settle_phase then rewrites them with the
// phase's t_c.
#include <cstddef>
#include <vector>

#include "dunes/base/archive.hpp"
#include "dunes/base/params.hpp"
#include "dunes/io/output.hpp"

namespace dunes {

class DiagnosticsSampler;
class Simulation;
class SlicedModel;

class RecordWriter {
public:
  static constexpr const char* checkpoint_part = "records";

  RecordWriter(OutputWriter& output, DiagnosticsSampler& dune, const SceneParams& p,
               const SlicedModel& model);
  RecordWriter(const RecordWriter&) = delete; // the attached callback holds `this`
  RecordWriter& operator=(const RecordWriter&) = delete;

  // Registers with the simulation: a record every output.every.
  void attach(Simulation& sim);
  void write(Simulation& s); // one record of the state

  // The phase `phase` has ended, with its t_c (s) and start (s): its records take them.
  void settle_phase(std::size_t phase, double start, double t_c);
  std::size_t records() const { return output_.records(); }

  // Saves or loads the phase and time of every record and their count (for checkpoints).
  void serialize(Archive& a);
  // The records the run of a checkpoint had written: those its restart keeps.
  static std::size_t records_in(Archive& checkpoint);

private:
  OutputWriter& output_;
  DiagnosticsSampler& dune_;
  double every_;       // s
  double cell_area_;   // m^2 per unit width for one slice, m^2 for a slice of a sliced bed
  double drag_length_; // m, L_drag = (rho_p / rho_f) d
  std::vector<double> q_, slope_;
  std::vector<double> h_, surface_; // m, the bed and the flow's surface, not below the floor
  std::vector<double> phase_of_record_, time_of_record_; // phase index, s
};

} // namespace dunes
