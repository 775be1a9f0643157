#include "dunes/integrators/rosenbrock.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "dunes/base/largest.hpp"
#include "dunes/base/parallel.hpp"

namespace dunes {

namespace {
// What to multiply the step by for an error estimate `norm` (1: at the tolerance). The estimate
// is the local error of the first-order (linearly implicit Euler) solution, of order dt^2, so the
// step scales as norm^(-1/2); 0.9 keeps the next one a little inside, and the bounds keep one
// odd estimate from moving the step far.
double step_factor(double norm) {
  if (norm == 0.0)
    return 2.0;
  return std::clamp(0.9 / std::sqrt(norm), 0.2, 2.0);
}

// to = from + dt rate, cell by cell over the workers (to may be from).
void add_step(std::span<const double> from, double dt, std::span<const double> rate,
              std::span<double> to) {
  parallel_ranges(to.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      to[i] = from[i] + dt * rate[i];
  });
}
} // namespace

RosenbrockStepper::RosenbrockStepper(const SlicedModel& model, const AdaptiveSettings& settings)
    : Stepper(model), settings_(settings),
      solve_(model.grid().nx, model.slices(), model.grid().dx, model.grid().periodic()),
      direction_(model.flow().direction), p1_(model.flux_size()), p2_(model.flux_size()),
      err_faces_(model.flux_size()), stage_(model.cells()), k_(model.cells()) {}

double RosenbrockStepper::step_cap(const SlicedModel& model, const StepControl& c) const {
  return std::min(model.explicit_remainder_step(c.cfl), c.max_dt);
}

double RosenbrockStepper::next_step(SlicedModel& model, const State& s, const StepControl& c) {
  model.face_fluxes(s.h, 0.0, q_);
  const double cap = step_cap(model, c);
  return planned_ > 0.0 ? std::min(planned_, cap) : std::min(model.stable_step(c.cfl), cap);
}

double RosenbrockStepper::error_norm(const SlicedModel& model, const State& s, double dt) {
  model.tendency(err_faces_, k_);
  const auto floor = model.floor();
  const double rtol = settings_.relative_tolerance, atol = settings_.absolute_tolerance;
  // The weighted root-mean-square norm of ARKODE, on the cover as the adaptive schemes have it,
  // so that the tolerances mean the same for every scheme. Summed on one thread in the flow's
  // order along each slice, so that the bits depend neither on the thread count nor on the
  // flow's direction (a reversed run stays the mirror of the forward one).
  const std::size_t nx = model.grid().nx;
  const bool reversed = model.flow().direction < 0;
  double sum = 0.0;
  for (std::size_t j = 0; j < model.slices(); ++j)
    for (std::size_t n = 0; n < nx; ++n) {
      const std::size_t i = j * nx + (reversed ? nx - 1 - n : n);
      const double cover = std::max(s.h[i] - floor[i], 0.0);
      const double e = dt * k_[i] / (atol + rtol * cover);
      sum += e * e;
    }
  return std::sqrt(sum / static_cast<double>(k_.size()));
}

bool RosenbrockStepper::try_step(SlicedModel& model, const State& s, double dt, double Q_tau,
                                 double& factor) {
  const double g_dt = gamma * dt;
  const std::size_t nf = q_.size();
  const auto& h = s.h;
  // W k1 = f(h), as the flux p1 = (I + g dt G D)^{-1} q(h), limited so that h + dt k1 keeps
  // above the floor.
  std::copy(q_.begin(), q_.end(), p1_.begin());
  model.solve_stiff_fluxes(solve_, p1_, Q_tau, g_dt);
  model.keep_along_flow(p1_);
  model.limit_fluxes(h, dt, p1_);
  model.tendency(p1_, k_);
  add_step(h, dt, k_, stage_);
  // W k2 = f(h + dt k1) - 2 k1.
  model.face_fluxes(stage_, 0.0, p2_);
  for (std::size_t f = 0; f < nf; ++f)
    p2_[f] -= 2.0 * p1_[f];
  model.solve_stiff_fluxes(solve_, p2_, Q_tau, g_dt);
  for (std::size_t f = 0; f < nf; ++f)
    err_faces_[f] = 0.5 * (p1_[f] + p2_[f]);
  const double norm = error_norm(model, s, dt);
  factor = step_factor(norm);
  // h^{n+1} - h = dt (3/2 k1 + 1/2 k2), from the flux 3/2 p1 + 1/2 p2 limited to the sand, into
  // p2_ and k_; its largest change of a cell must keep within the bed-change bound.
  for (std::size_t f = 0; f < nf; ++f)
    p2_[f] = 1.5 * p1_[f] + 0.5 * p2_[f];
  model.keep_along_flow(p2_);
  model.limit_fluxes(h, dt, p2_);
  model.tendency(p2_, k_);
  const double change = dt * largest_magnitude(k_);
  if (!std::isfinite(norm) || !std::isfinite(change))
    throw NumericalError("ROS2: the step of " + std::to_string(dt) +
                         " s from t = " + std::to_string(s.time) + " s gave a non-finite bed");
  // The change grows about as the step: the next step, or the retry, aims a little below the
  // bound rather than at twice the step, which would be rejected.
  if (change > 0.0)
    factor = std::min(factor, 0.9 * control_max_dh_ / change);
  return norm <= 1.0 && change <= control_max_dh_;
}

StepReport RosenbrockStepper::step(SlicedModel& model, State& s, const StepControl& c,
                                   double dt_limit) {
  StepReport r;
  if (model.flow().direction != direction_) { // a new flow starts again from the explicit limit
    direction_ = model.flow().direction;
    planned_ = 0.0;
  }
  planned_before_ = planned_;
  control_max_dh_ = c.max_dh;
  double dt = std::min(next_step(model, s, c), dt_limit); // evaluates f(h) into q_
  // Of f(h), the step's start: the same W for both stages and every retry.
  const double cap = step_cap(model, c), Q_tau = model.stiffest_Q_tau();
  r.dt_stability = model.stable_step(c.cfl);
  s.flux_evaluations += 1;
  const double shortest = 1e-12 * std::max(1.0, s.time);
  double factor = 1.0;
  while (!try_step(model, s, dt, Q_tau, factor)) {
    s.flux_evaluations += 1;
    dt *= factor;
    if (dt < shortest)
      throw NumericalError("ROS2: the step collapsed below " + std::to_string(shortest) +
                           " s at t = " + std::to_string(s.time) + " s");
  }
  s.flux_evaluations += 1;
  // After a step the caller's event cut short, the plan it had stands unless this step asked
  // for a shorter one.
  const double proposed = std::min(dt * factor, 2.0 * cap);
  const bool cut_by_event = dt == dt_limit && planned_before_ > 0.0 && factor >= 1.0;
  planned_ = cut_by_event ? std::max(proposed, planned_before_) : proposed;
  account_boundaries(model, p2_, dt, s);
  add_step(s.h, dt, k_, s.h);
  r.dt = dt;
  r.avalanche = model.relax(s.h);
  s.time += dt;
  s.steps += 1;
  return r;
}

void RosenbrockStepper::serialize(Archive& a) {
  a("rosenbrock_planned_step", planned_);
  a("rosenbrock_flow_direction", direction_);
}

} // namespace dunes
