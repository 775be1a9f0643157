#include "dunes/observers/diagnostics_sampler.hpp"

#include <algorithm>
#include <cmath>

#include "dunes/diagnostics/timescale.hpp"
#include "dunes/simulation/simulation.hpp"

namespace dunes {

TrackerSettings tracker_settings(const SceneParams& p) {
  const auto& m = p.model;
  return {p.diagnostics.edge_diameters * m.grains.diameter,
          p.diagnostics.steady_window_tc,
          p.diagnostics.steady_tolerance,
          m.grains.density / m.flow.density,
          m.grains.diameter,
          m.flow.u_threshold_tc,
          p.diagnostics.steady_sand};
}

namespace {
CentralSlice central_slice(const SceneParams& p, const SlicedModel& model) {
  const double centre_y =
      p.initial.centre_y > 0.0 ? p.initial.centre_y : 0.5 * p.model.slices.width;
  return {model.grid().nx, model.slices(), model.slice_width(), centre_y,
          p.diagnostics.central_slice_diameters * p.model.grains.diameter};
}

// The profile of `field` in `central`, copied: the slice's own buffer serves the next call.
std::vector<double> copied_profile(CentralSlice& central, std::span<const double> field) {
  const auto profile = central.profile(field);
  return {profile.begin(), profile.end()};
}
} // namespace

DiagnosticsSampler::DiagnosticsSampler(const SceneParams& p, const SlicedModel& model)
    : settings_(tracker_settings(p)), every_(p.diagnostics.every), record_every_(p.output.every),
      sliced_(model.slices() > 1), central_(central_slice(p, model)),
      central_floor_(copied_profile(central_, model.floor())),
      tracker_(model.grid(), central_floor_, settings_) {}

void DiagnosticsSampler::attach(Simulation& sim) {
  sim.on_phase_start([this](Simulation& s) {
    tracker_.begin_phase(s.state().time, central_.profile(s.state().h), s.drive(),
                         s.model().last_moving_direction(), s.phase());
  });
  sim.every_step([this](Simulation& s) {
    tracker_.after_step(central_.profile(s.state().h), s.state().frame_offset);
  });
  auto sample = [this](Simulation& s) { take_sample(s); };
  if (every_ > 0.0) // a given interval, counted from the run's start
    sim.every(every_, sample);
  else
    sim.every_phase([this](const Simulation& s) { return sample_interval(s); }, sample);
}

double DiagnosticsSampler::phase_time_scale(const Simulation& s) {
  return time_scale_tc(shape_now(s).length, settings_.density_ratio, settings_.diameter,
                       s.drive().u_star, settings_.u_threshold_tc);
}

double DiagnosticsSampler::sample_interval(const Simulation& s) {
  if (every_ > 0.0)
    return every_;
  const double t_c = phase_time_scale(s);
  if (std::isfinite(t_c) && t_c > 0.0)
    return t_c / samples_per_tc;
  // Without a positive finite t_c (no dune, as on a flat bed, or a flow below threshold) there is
  // no development to time: the samples are as far apart as the records (landing steps on 1000
  // samples a phase would hold a flat bed's steps below its stability limit; counted from the
  // phase's start, they fall between the records after a phase that ends off their grid), or,
  // without records, a thousandth of the phase.
  const double phase = s.phase_end() - s.phase_start();
  return record_every_ > 0.0 ? std::min(record_every_, phase) : phase / samples_per_tc;
}

const DuneSample& DiagnosticsSampler::sample_now(const Simulation& s) {
  const double time = s.state().time;
  if (!tracker_.samples().empty() && tracker_.samples().back().time == time)
    return tracker_.samples().back();
  return tracker_.sample(time, central_.profile(s.state().h), s.model().last_moving_direction());
}

void DiagnosticsSampler::take_sample(const Simulation& s) {
  sample_now(s);
  if (sliced_) {
    horn_times_.push_back(s.state().time);
    horn_lengths_.push_back(planform(s).horn_mean);
  }
}

DuneShape DiagnosticsSampler::shape_now(const Simulation& s) {
  const Grid1D& grid = s.model().grid();
  return measure_shape(central_.profile(s.state().h), central_floor_, grid.dx, grid.periodic(),
                       s.model().last_moving_direction(), settings_.edge_height);
}

Planform DiagnosticsSampler::planform(const Simulation& s) const {
  const SlicedModel& model = s.model();
  const Grid1D& grid = model.grid();
  return measure_planform(s.state().h, model.floor(), grid.nx, grid.dx, model.slice_width(),
                          model.last_moving_direction(), settings_.edge_height, grid.periodic());
}

void DiagnosticsSampler::serialize(Archive& a) {
  a.part("tracker", tracker_, [](Archive& part, DuneTracker& t) { t.serialize(part); });
  a("horn_times", horn_times_);
  a("horn_lengths", horn_lengths_);
}

} // namespace dunes
