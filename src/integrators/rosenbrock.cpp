#include "dunes/integrators/rosenbrock.hpp"

#include <algorithm>
#include <cmath>

#include "dunes/base/largest.hpp"
#include "dunes/base/parallel.hpp"

namespace dunes {

namespace {
// The step's change of the proposed step: the error estimate is of second order in dt, so the
// step scales as its inverse square root, with a safety factor and bounds against jumps.
double step_factor(double norm) {
  if (!(norm > 0.0))
    return 2.0;
  return std::clamp(0.9 / std::sqrt(norm), 0.2, 2.0);
}

// Sand moves with the flow: the solve, whose kernel is not positive, can leave a flux against it
// at the foot of a steep change (over bare floor upwind of a heap). The floor limiter caps the
// outflow through the downstream face only, so such a flux is set to zero before it.
void keep_along_flow(const SlicedModel& model, std::span<double> q) {
  const int direction = model.flow().direction;
  const std::size_t n = model.slices() * (model.grid().nx + 1);
  for (std::size_t f = 0; f < n; ++f)
    q[f] = direction > 0 ? std::max(q[f], 0.0) : std::min(q[f], 0.0);
}
} // namespace

RosenbrockStepper::RosenbrockStepper(const SlicedModel& model, const AdaptiveSettings& settings)
    : Stepper(model), settings_(settings),
      solve_(model.grid().nx, model.slices(), model.grid().dx, model.grid().periodic()),
      p1_(model.flux_size()), p2_(model.flux_size()), err_faces_(model.flux_size()),
      stage_(model.cells()), k_(model.cells()) {}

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
  // so that the tolerances mean the same for every scheme (summed in order: the same bits on
  // any thread count).
  double sum = 0.0;
  for (std::size_t i = 0; i < k_.size(); ++i) {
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
  keep_along_flow(model, p1_);
  model.limit_fluxes(h, dt, p1_);
  model.tendency(p1_, k_);
  parallel_ranges(h.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
      stage_[i] = h[i] + dt * k_[i];
  });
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
  keep_along_flow(model, p2_);
  model.limit_fluxes(h, dt, p2_);
  model.tendency(p2_, k_);
  // The change grows about as the step: the next step, or the retry, aims a little below the
  // bound rather than at twice the step, which would be rejected.
  const double change = dt * largest_magnitude(k_);
  if (change > 0.0)
    factor = std::min(factor, 0.9 * control_max_dh_ / change);
  return norm <= 1.0 && change <= control_max_dh_;
}

StepReport RosenbrockStepper::step(SlicedModel& model, State& s, const StepControl& c,
                                   double dt_limit) {
  StepReport r;
  planned_before_ = planned_;
  control_max_dh_ = c.max_dh;
  double dt = std::min(next_step(model, s, c), dt_limit); // evaluates f(h) into q_
  r.dt_stability = model.stable_step(c.cfl);
  const double Q_tau = model.stiffest_Q_tau(); // of f(h): the same W for both stages
  const double shortest = 1e-12 * std::max(1.0, s.time);
  double factor = 1.0;
  for (;;) {
    const bool accepted = try_step(model, s, dt, Q_tau, factor);
    s.flux_evaluations += 2;
    if (accepted || dt * factor < shortest)
      break;
    dt *= factor;
  }
  const double proposed = std::min(dt * factor, 2.0 * step_cap(model, c));
  planned_ =
      dt < dt_limit || planned_before_ <= 0.0 ? proposed : std::max(proposed, planned_before_);
  const BoundaryExchange b = model.boundary_exchange(p2_);
  s.sand_in += dt * b.in;
  s.sand_out += dt * b.out;
  auto& h = s.h;
  parallel_ranges(h.size(), [&](std::size_t b0, std::size_t e) {
    for (std::size_t i = b0; i < e; ++i)
      h[i] += dt * k_[i];
  });
  r.dt = dt;
  r.avalanche = model.relax(h);
  s.time += dt;
  s.steps += 1;
  return r;
}

void RosenbrockStepper::serialize(Archive& a) {
  a("rosenbrock_planned_step", planned_);
}

} // namespace dunes
