#include "dunes/integrators/adaptive.hpp"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dunes {

namespace {
N_Vector vec(void* v) {
  return static_cast<N_Vector>(v);
}

int rhs_callback(sunrealtype, N_Vector y, N_Vector ydot, void* self) {
  return static_cast<AdaptiveStepper*>(self)->right_hand_side(N_VGetArrayPointer(y),
                                                              N_VGetArrayPointer(ydot));
}

int stability_callback(N_Vector, sunrealtype, sunrealtype* limit, void* self) {
  *limit = static_cast<const AdaptiveStepper*>(self)->stability_limit();
  return 0;
}

void check(int flag, const char* what) {
  if (flag < 0)
    throw NumericalError(std::string("the adaptive integrator failed in ") + what +
                         " (ARKODE flag " + std::to_string(flag) + ")");
}
} // namespace

AdaptiveStepper::AdaptiveStepper(const SlicedModel& model, const AdaptiveSettings& settings)
    : settings_(settings), margin_(1e-6 * settings.absolute_tolerance), h_(model.cells()),
      q_(model.flux_size()), dhdt_(model.cells()) {
  if (!(settings.relative_tolerance > 0.0) || !(settings.absolute_tolerance > 0.0))
    throw std::invalid_argument("AdaptiveStepper: tolerances must be positive");
  SUNContext ctx = nullptr;
  check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  context_ = ctx;
}

AdaptiveStepper::~AdaptiveStepper() {
  if (memory_)
    ERKStepFree(&memory_);
  if (y_)
    N_VDestroy(vec(y_));
  if (constraints_)
    N_VDestroy(vec(constraints_));
  SUNContext ctx = static_cast<SUNContext>(context_);
  SUNContext_Free(&ctx);
}

int AdaptiveStepper::right_hand_side(const double* cover, double* rate) {
  const auto floor = model_->floor();
  for (std::size_t i = 0; i < h_.size(); ++i)
    h_[i] = cover[i] - margin_ + floor[i];
  // Each stage's fluxes may take at most what a forward-Euler step of the current length could
  // (before ARKODE has a step, of the step the explicit scheme would take).
  sunrealtype current = 0.0;
  ERKStepGetCurrentStep(memory_, &current);
  model_->face_fluxes(h_, current > 0.0 ? current : first_step_, q_);
  model_->tendency(q_, dhdt_);
  std::copy(dhdt_.begin(), dhdt_.end(), rate);
  const BoundaryExchange b = model_->boundary_exchange(q_);
  rate[h_.size()] = b.in;
  rate[h_.size() + 1] = b.out;
  ++evaluations_;
  return 0;
}

double AdaptiveStepper::stability_limit() const {
  return allowed_step(*model_, dhdt_, *control_);
}

void AdaptiveStepper::start(const State& s) {
  const std::size_t n = h_.size();
  SUNContext ctx = static_cast<SUNContext>(context_);
  y_ = N_VNew_Serial(static_cast<sunindextype>(n + 2), ctx);
  constraints_ = N_VClone(vec(y_));
  N_Vector tolerances = N_VClone(vec(y_));
  if (!y_ || !constraints_ || !tolerances)
    throw std::bad_alloc();
  double* c = N_VGetArrayPointer(vec(constraints_));
  double* a = N_VGetArrayPointer(tolerances);
  for (std::size_t i = 0; i < n; ++i) {
    c[i] = 1.0; // cover + margin >= 0 (§4.4)
    a[i] = settings_.absolute_tolerance;
  }
  for (std::size_t i = n; i < n + 2; ++i) { // the sand counters are not error-controlled
    c[i] = 0.0;
    a[i] = 1e100;
  }
  double* y = N_VGetArrayPointer(vec(y_));
  const auto floor = model_->floor();
  for (std::size_t i = 0; i < n; ++i)
    y[i] = s.h[i] - floor[i] + margin_;
  y[n] = s.sand_in;
  y[n + 1] = s.sand_out;
  // The first step: what the explicit scheme would take from here, a tenth of it to begin with.
  model_->face_fluxes(s.h, 0.0, q_);
  model_->tendency(q_, dhdt_);
  first_step_ = allowed_step(*model_, dhdt_, *control_);
  memory_ = ERKStepCreate(rhs_callback, s.time, vec(y_), ctx);
  if (!memory_)
    throw std::runtime_error("the adaptive integrator could not be created");
  check(ERKStepSetUserData(memory_, this), "ERKStepSetUserData");
  check(ERKStepSVtolerances(memory_, settings_.relative_tolerance, tolerances),
        "ERKStepSVtolerances");
  N_VDestroy(tolerances);
  check(ERKStepSetTableName(memory_, settings_.table.c_str()),
        ("ERKStepSetTableName(" + settings_.table + ")").c_str());
  check(ERKStepSetConstraints(memory_, vec(constraints_)), "ERKStepSetConstraints");
  check(ERKStepSetStabilityFn(memory_, stability_callback, this), "ERKStepSetStabilityFn");
  check(ERKStepSetMaxNumSteps(memory_, std::numeric_limits<long>::max()), "ERKStepSetMaxNumSteps");
  check(ERKStepSetInitStep(memory_, 0.1 * first_step_), "ERKStepSetInitStep");
  flow_ = model_->flow();
  started_ = true;
}

StepReport AdaptiveStepper::step(SlicedModel& model, State& s, const StepControl& c,
                                 double dt_limit) {
  model_ = &model;
  control_ = &c;
  const std::size_t n = h_.size();
  if (!started_)
    start(s);
  double* y = N_VGetArrayPointer(vec(y_));
  // Restart from the caller's state when it was changed from outside (a driver's edit), by the
  // projection after the last step, or when the flow or the recirculated inlet flux changed:
  // the integrator must not reuse a right-hand side of the old bed or flow.
  sunrealtype now = 0.0;
  ERKStepGetCurrentTime(memory_, &now);
  const auto floor = model.floor();
  const Flow flow = model.flow();
  bool changed = now != s.time || y[n] != s.sand_in || y[n + 1] != s.sand_out ||
                 flow.u_star != flow_.u_star || flow.direction != flow_.direction ||
                 model.inlet_flux() != inlet_flux_;
  flow_ = flow;
  inlet_flux_ = model.inlet_flux();
  for (std::size_t i = 0; i < n && !changed; ++i)
    changed = y[i] - margin_ + floor[i] != s.h[i];
  if (changed) {
    for (std::size_t i = 0; i < n; ++i)
      y[i] = s.h[i] - floor[i] + margin_;
    y[n] = s.sand_in;
    y[n + 1] = s.sand_out;
    check(ERKStepReset(memory_, s.time, vec(y_)), "ERKStepReset");
    if (restart_step_ > 0.0)
      check(ERKStepSetInitStep(memory_, restart_step_), "ERKStepSetInitStep");
  }
  const bool bounded = std::isfinite(dt_limit);
  const double target = bounded ? s.time + dt_limit : s.time + 1e300;
  if (bounded)
    check(ERKStepSetStopTime(memory_, target), "ERKStepSetStopTime");
  sunrealtype reached = s.time;
  const long evaluations_before = evaluations_;
  check(ERKStepEvolve(memory_, target, vec(y_), &reached, ARK_ONE_STEP), "ERKStepEvolve");

  StepReport r;
  r.dt = reached - s.time;
  r.dt_stability = model.stable_step(c.cfl);
  for (std::size_t i = 0; i < n; ++i)
    s.h[i] = y[i] - margin_ + floor[i];
  s.sand_in = y[n];
  s.sand_out = y[n + 1];
  s.time = reached;
  r.avalanche = model.relax(s.h); // the projection; a change restarts the next step
  ERKStepGetCurrentStep(memory_, &restart_step_);
  s.steps += 1;
  s.flux_evaluations += evaluations_ - evaluations_before;
  return r;
}

} // namespace dunes
