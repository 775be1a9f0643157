#pragma once
// The linearly implicit two-stage Rosenbrock-W scheme ROS2 of Verwer, Spee, Blom & Hundsdorfer
// (1999), physics.md §10.8:
//   W k1 = f(h),   W k2 = f(h + dt k1) - 2 k1,   h^{n+1} = h + dt (3/2 k1 + 1/2 k2),
//   W = I - g dt J~,   g = 1 + 1/sqrt(2),
// second order for any matrix J~ (a W-method) and L-stable for J~ = J. J~ here is the flat bed's
// streamwise operator of §6.3 at the stiffest response of the bed (its fast waves), whose solve is
// exact in Fourier space (physics/stiff_flux.hpp); it is applied to the face fluxes, so each stage
// stays conservative and the floor limiter of §4.4 acts as in SSP-RK3. The step is set by the
// local error estimate dt (k1 + k2) / 2, the difference from the linearly implicit Euler step,
// against time.relative_tolerance and time.absolute_tolerance, within time.max_dt and the
// stability limit of what stays explicit (transverse transport); a step whose estimate is too
// large, or whose largest change of a cell exceeds the bed-change bound, is retried shorter.
// Avalanches are a projection after the step.
#include <vector>

#include "dunes/integrators/adaptive.hpp"
#include "dunes/physics/stiff_flux.hpp"

namespace dunes {

class RosenbrockStepper final : public Stepper {
public:
  RosenbrockStepper(const SlicedModel& model, const AdaptiveSettings& settings);

  StepReport step(SlicedModel& model, State& state, const StepControl& control,
                  double dt_limit) override;
  double next_step(SlicedModel& model, const State& state, const StepControl& control) override;
  void serialize(Archive& a) override;
  void discard_last_step() override { planned_ = planned_before_; }
  // The step (s) the next step() tries first, within its caps. Without one, the first step is
  // the explicit stability limit and the error control lengthens it from there.
  void plan_step(double dt) { planned_ = dt; }

  static constexpr double gamma = 1.7071067811865475; // 1 + 1/sqrt(2)

private:
  // The caps on the step: the explicit remainder's limit and time.max_dt, after the evaluation
  // of the step's start.
  double step_cap(const SlicedModel& model, const StepControl& control) const;
  // One attempt of length dt from s with f(s.h) in q_: the step's flux in p2_ and its tendency
  // in k_, and whether it passes; `factor` is what to multiply the step by (next or on retry).
  bool try_step(SlicedModel& model, const State& s, double dt, double Q_tau, double& factor);
  // The error estimate of the step against the tolerances (<= 1 passes), from the faces
  // (p1 + p2) / 2 in err_faces_.
  double error_norm(const SlicedModel& model, const State& s, double dt);
  AdaptiveSettings settings_;
  StiffFluxSolve solve_;
  double control_max_dh_ = 0.0; // the bed-change bound of the step in hand (m)
  int direction_ = 0;           // of the flow the plan is for (a new one starts anew)
  double planned_ = 0.0;        // the step the error control proposes next (s); 0: none yet
  double planned_before_ = 0.0; // before the last step
  std::vector<double> p1_, p2_, err_faces_, stage_, k_;
};

} // namespace dunes
