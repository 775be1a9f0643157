#include "dunes/observers/record_writer.hpp"

#include <algorithm>

#include "dunes/observers/diagnostics_sampler.hpp"
#include "dunes/simulation/simulation.hpp"

namespace dunes {

RecordWriter::RecordWriter(OutputWriter& output, DiagnosticsSampler& dune, const SceneParams& p,
                           const SlicedModel& model)
    : output_(output), dune_(dune), every_(p.output.every),
      cell_area_(model.grid().dx * model.slice_width()),
      drag_length_(p.model.grains.density / p.model.flow.density * p.model.grains.diameter),
      q_(model.flux_size()), slope_(model.cells()), h_(model.cells()), surface_(model.cells()) {}

void RecordWriter::attach(Simulation& sim) {
  sim.every(every_, [this](Simulation& s) { write(s); });
}

void RecordWriter::write(Simulation& s) {
  const auto& st = s.state();
  const Grid1D& grid = s.model().grid();
  s.model().face_fluxes(st.h, 0.0, q_); // the fields of the state being written
  for (std::size_t j = 0; j < s.model().slices(); ++j)
    slope_angles(std::span(st.h).subspan(j * grid.nx, grid.nx), grid.dx, grid.periodic(),
                 std::span(slope_).subspan(j * grid.nx, grid.nx));
  const auto& f = s.model().fields();
  // The bed never lies below the floor; a cover of -1e-30 left by the rounding of a step would
  // read as sand below it (and make a plot's colour scale diverge).
  const auto floor = s.model().floor();
  for (std::size_t i = 0; i < h_.size(); ++i) {
    h_[i] = std::max(st.h[i], floor[i]);
    surface_[i] = std::max(f.surface[i], floor[i]);
  }
  const DuneSample& d = dune_.sample_now(s);
  const double since = st.time - s.phase_start();
  Snapshot snap;
  snap.time = st.time;
  snap.fields = {
      {"h", h_}, {"h_flow", surface_}, {"tau", f.tau}, {"q", f.q}, {"slope_angle", slope_}};
  snap.series = {{"flow_direction", s.model().flow().direction},
                 {"u_star", s.model().flow().u_star},
                 {"sand_volume", sand_volume(st.h, s.model().floor(), cell_area_)},
                 {"sand_in", st.sand_in},
                 {"sand_out", st.sand_out},
                 {"frame_offset", st.frame_offset},
                 {"dt", s.last_step().dt},
                 {"steps", static_cast<double>(st.steps)},
                 {"flux_evaluations", static_cast<double>(st.flux_evaluations)},
                 {"phase", static_cast<double>(s.phase() + 1)},
                 {"t_c", d.t_c},
                 {"t_over_tc", since / d.t_c},
                 {"crest_height", d.shape.height},
                 {"dune_length", d.shape.length},
                 {"stoss_length", d.shape.stoss},
                 {"Z_over_L", d.Z_over_L},
                 {"Lstoss_over_L", d.Lstoss_over_L},
                 {"crest_position", d.crest_position},
                 {"displacement", d.displacement},
                 {"migration_speed", d.speed},
                 {"turnover_time", d.turnover},
                 {"static_fraction_never_eroded", d.never_eroded},
                 {"static_fraction_overlap", d.overlap}};
  if (dune_.sliced()) {
    const Planform pf = dune_.planform(s);
    snap.series.insert(snap.series.end(), {{"horn_length", pf.horn_mean},
                                           {"horn_length_over_Ldrag", pf.horn_mean / drag_length_},
                                           {"dune_width", pf.width}});
  }
  output_.write(snap);
  phase_of_record_.push_back(static_cast<double>(s.phase()));
  time_of_record_.push_back(st.time);
}

void RecordWriter::settle_phase(std::size_t phase, double start, double t_c) {
  std::size_t first = phase_of_record_.size();
  while (first > 0 && phase_of_record_[first - 1] == static_cast<double>(phase))
    --first;
  std::vector<double> tc(phase_of_record_.size() - first, t_c), ratio;
  for (std::size_t r = first; r < phase_of_record_.size(); ++r)
    ratio.push_back((time_of_record_[r] - start) / t_c);
  output_.rewrite_series("t_c", first, tc);
  output_.rewrite_series("t_over_tc", first, ratio);
}

void RecordWriter::serialize(Archive& a) {
  a("phase", phase_of_record_);
  a("time", time_of_record_);
  std::size_t count = output_.records();
  a("count", count);
  if (a.is_loading() && count != output_.records())
    throw ArchiveError("the checkpoint's output had " + std::to_string(count) +
                       " records, the continued output keeps " + std::to_string(output_.records()));
}

std::size_t RecordWriter::records_in(Archive& checkpoint) {
  std::size_t count = 0;
  checkpoint.part(checkpoint_part, count, [](Archive& part, std::size_t& n) { part("count", n); });
  return count;
}

} // namespace dunes
