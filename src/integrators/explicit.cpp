#include "dunes/integrators/explicit.hpp"

#include <algorithm>
#include <cmath>

#include "dunes/base/largest.hpp"
#include "dunes/base/parallel.hpp"

namespace dunes {

void account_boundaries(const SlicedModel& model, std::span<const double> q, double weight_dt,
                        State& s) {
  const BoundaryExchange b = model.boundary_exchange(q);
  s.sand_in += weight_dt * b.in;
  s.sand_out += weight_dt * b.out;
}

double allowed_step(const SlicedModel& model, std::span<const double> dhdt,
                    const StepControl& control) {
  const double rate = largest_magnitude(dhdt);
  double dt = std::min(model.stable_step(control.cfl), control.max_dt);
  if (rate > 0.0)
    dt = std::min(dt, control.max_dh / rate);
  return dt;
}

Stepper::Stepper(const SlicedModel& model) : q_(model.flux_size()), dhdt_(model.cells()) {}

double Stepper::next_step(SlicedModel& model, const State& state, const StepControl& control) {
  model.face_fluxes(state.h, 0.0, q_);
  model.tendency(q_, dhdt_);
  return allowed_step(model, dhdt_, control);
}

ExplicitStepper::ExplicitStepper(const SlicedModel& model)
    : Stepper(model), stage_(model.cells()) {}

template <class Combine>
void ExplicitStepper::euler(const SlicedModel& model, const std::vector<double>& h_from, double dt,
                            std::vector<double>& h_to, Combine combine) {
  model.tendency(q_, dhdt_);
  parallel_ranges(h_to.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      h_to[i] = combine(h_from[i] + dt * dhdt_[i], i);
  });
}

StepReport ExplicitStepper::step(SlicedModel& model, State& s, const StepControl& c,
                                 double dt_limit) {
  StepReport r;
  auto& h = s.h;

  // Stage 1 fluxes without the floor limit first: they set the step.
  const double dt = std::min(next_step(model, s, c), dt_limit);
  r.dt_stability = model.stable_step(c.cfl);
  r.dt = dt;

  // SSP-RK3 (Shu & Osher 1988): h1 = h + dt f(h); h2 = 3/4 h + 1/4 (h1 + dt f(h1));
  // h^{n+1} = 1/3 h + 2/3 (h2 + dt f(h2)). Effective weights of the stage fluxes: 1/6, 1/6, 2/3.
  // h2 overwrites h1 in stage_, and h^{n+1} is written into h: one stage buffer.
  model.limit_fluxes(h, dt, q_);
  account_boundaries(model, q_, dt / 6.0, s);
  euler(model, h, dt, stage_, [](double h1, std::size_t) { return h1; });

  model.face_fluxes(stage_, dt, q_);
  account_boundaries(model, q_, dt / 6.0, s);
  euler(model, stage_, dt, stage_,
        [&h](double euler_h1, std::size_t i) { return 0.75 * h[i] + 0.25 * euler_h1; });

  model.face_fluxes(stage_, dt, q_);
  account_boundaries(model, q_, 2.0 * dt / 3.0, s);
  euler(model, stage_, dt, h,
        [&h](double euler_h2, std::size_t i) { return h[i] / 3.0 + 2.0 * euler_h2 / 3.0; });

  r.avalanche = model.relax(h);
  s.time += dt;
  s.steps += 1;
  s.flux_evaluations += 3;
  return r;
}

} // namespace dunes
