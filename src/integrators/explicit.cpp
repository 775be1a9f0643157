#include "dunes/integrators/explicit.hpp"

#include <algorithm>
#include <cmath>

namespace dunes {

namespace {
// Net inflow through the boundary faces (a ring has none): q[0] enters, q[n] leaves.
void account_boundaries(const std::vector<double>& q, bool periodic, double weight_dt, State& s) {
  if (periodic)
    return;
  const double left = q.front(), right = q.back();
  s.sand_in += weight_dt * (std::max(left, 0.0) + std::max(-right, 0.0));
  s.sand_out += weight_dt * (std::max(-left, 0.0) + std::max(right, 0.0));
}
} // namespace

ExplicitStepper::ExplicitStepper(std::size_t nx) : q_(nx + 1), dhdt_(nx), h1_(nx), h2_(nx) {}

void ExplicitStepper::euler(const ProfileModel& model, const std::vector<double>& h_from, double dt,
                            std::vector<double>& h_to) {
  model.tendency(q_, dhdt_);
  for (std::size_t i = 0; i < h_to.size(); ++i)
    h_to[i] = h_from[i] + dt * dhdt_[i];
}

StepReport ExplicitStepper::step(ProfileModel& model, State& s, const StepControl& c,
                                 double dt_limit) {
  StepReport r;
  const bool periodic = model.grid().periodic();
  auto& h = s.h;

  // Stage 1 fluxes without the floor limit first: they set the step.
  model.face_fluxes(h, 0.0, q_);
  model.tendency(q_, dhdt_);
  double rate = 0.0;
  for (double v : dhdt_)
    rate = std::max(rate, std::abs(v));
  r.dt_stability = model.stable_step(c.cfl);
  double dt = std::min({r.dt_stability, c.max_dt, dt_limit});
  if (rate > 0.0)
    dt = std::min(dt, c.max_dh / rate);
  r.dt = dt;

  // SSP-RK3 (Shu & Osher 1988): h1 = h + dt f(h); h2 = 3/4 h + 1/4 (h1 + dt f(h1));
  // h^{n+1} = 1/3 h + 2/3 (h2 + dt f(h2)). Effective weights of the stage fluxes: 1/6, 1/6, 2/3.
  model.limit_fluxes(h, dt, q_);
  account_boundaries(q_, periodic, dt / 6.0, s);
  euler(model, h, dt, h1_);

  model.face_fluxes(h1_, dt, q_);
  account_boundaries(q_, periodic, dt / 6.0, s);
  euler(model, h1_, dt, h2_);
  for (std::size_t i = 0; i < h.size(); ++i)
    h2_[i] = 0.75 * h[i] + 0.25 * h2_[i];

  model.face_fluxes(h2_, dt, q_);
  account_boundaries(q_, periodic, 2.0 * dt / 3.0, s);
  euler(model, h2_, dt, h1_);
  for (std::size_t i = 0; i < h.size(); ++i)
    h[i] = h[i] / 3.0 + 2.0 * h1_[i] / 3.0;

  r.avalanche = model.relax(h);
  s.time += dt;
  s.steps += 1;
  s.flux_evaluations += 3;
  return r;
}

} // namespace dunes
