#include "dunes/observers/phase_book.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "dunes/diagnostics/steady.hpp"
#include "dunes/observers/diagnostics_sampler.hpp"
#include "dunes/observers/record_writer.hpp"
#include "dunes/simulation/simulation.hpp"

namespace dunes {

PhaseBook::PhaseBook(OutputWriter& output, DiagnosticsSampler& dune, RecordWriter& records,
                     const SceneParams& p)
    : output_(output), dune_(dune), records_(records),
      steady_window_tc_(p.diagnostics.steady_window_tc),
      steady_tolerance_(p.diagnostics.steady_tolerance) {}

void PhaseBook::attach(Simulation& sim) {
  sim.on_phase_end([this](Simulation& s) { end_phase(s); });
}

void PhaseBook::end_phase(const Simulation& s) {
  const PhaseSummary ps = dune_.tracker().end_phase(s.state().time);
  phases_.push_back(ps);
  records_.settle_phase(s.phase(), ps.start, ps.t_c);
  const auto& lengths = dune_.horn_lengths();
  horn_development_times_.push_back(NAN);
  horn_length_at_end_.push_back(lengths.empty() ? NAN : lengths.back());
  if (dune_.sliced()) {
    const std::vector<std::vector<double>> series{lengths};
    const auto horns = find_plateau(dune_.horn_times(), series,
                                    {steady_window_tc_ * ps.t_c, steady_tolerance_}, ps.start);
    horn_development_times_.back() = horns ? horns->start - ps.start : NAN;
  }
  put_attributes(phases_.size() - 1);
}

// The global attributes of an ended phase: its summary, and on a sliced bed the horns'.
void PhaseBook::put_attributes(std::size_t k) {
  const PhaseSummary& ps = phases_[k];
  const std::string key = "phase" + std::to_string(ps.index + 1) + "_";
  for (const auto& [name, value] :
       {std::pair<const char*, double>{"direction", ps.direction},
        {"u_star", ps.u_star},
        {"start", ps.start},
        {"end", ps.end},
        {"steady", ps.steady ? 1.0 : 0.0},
        {"development_time", ps.steady ? ps.development_time : NAN},
        {"development_time_resolution", ps.steady ? ps.development_resolution : NAN},
        {"L_eq", ps.L_eq},
        {"t_c", ps.t_c},
        {"Z", ps.last.shape.height},
        {"Z_over_L", ps.last.Z_over_L},
        {"Lstoss_over_L", ps.last.Lstoss_over_L},
        {"static_fraction_never_eroded", ps.developed.never_eroded},
        {"static_fraction_overlap", ps.developed.overlap}})
    output_.put_global(key + name, value);
  if (dune_.sliced()) {
    output_.put_global(key + "development_time_horns", horn_development_times_[k]);
    output_.put_global(key + "horn_length", horn_length_at_end_[k]);
  }
}

void PhaseBook::serialize(Archive& a) {
  a.sequence("ended", phases_, [](Archive& part, PhaseSummary& p) { dunes::serialize(part, p); });
  a("horn_development_times", horn_development_times_);
  a("horn_length_at_end", horn_length_at_end_);
  if (a.is_loading())
    for (std::size_t k = 0; k < phases_.size(); ++k)
      put_attributes(k);
}

} // namespace dunes
