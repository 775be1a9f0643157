#pragma once
// The interface of the time-stepping schemes (integrators/explicit.hpp, integrators/adaptive.hpp),
// which the time loop (simulation.hpp) calls; its shared parts are in src/integrators/explicit.cpp.
#include <span>
#include <vector>

#include "dunes/base/archive.hpp"
#include "dunes/model/model.hpp"
#include "dunes/simulation/state.hpp"

namespace dunes {

struct StepControl {
  double cfl = 0.8;       // fraction of the linear stability limit (physics/stability.hpp)
  double max_dh = 0.5e-3; // largest height change allowed in one step (m)
  double max_dt = 10.0;   // s
};

struct StepReport {
  double dt = 0.0;
  double dt_stability = 0.0; // the stability limit that step had
  AvalancheReport avalanche;
};

// The step (s) `control` allows after the model's last flux evaluation, unlimited by the floor,
// whose tendency is `dhdt`: the stability limit at control.cfl, the longest step and the cap on
// the bed change (physics.md §10.4).
double allowed_step(const SlicedModel& model, std::span<const double> dhdt,
                    const StepControl& control);

// Counts the sand through the boundary faces of fluxes q over weight_dt (s) of a step into the
// state's sand_in and sand_out (a ring has none).
void account_boundaries(const SlicedModel& model, std::span<const double> q, double weight_dt,
                        State& s);

// A time-stepping scheme: advances `state` by one step of at most `dt_limit` seconds (the
// caller's next event), keeping h above the floor and counting the sand through the boundaries.
class Stepper {
public:
  explicit Stepper(const SlicedModel& model);
  virtual ~Stepper() = default;
  virtual StepReport step(SlicedModel& model, State& state, const StepControl& control,
                          double dt_limit) = 0;
  // The length (s) of the next step() from `state` unless the caller's limit comes first, from
  // an evaluation of the bed's fluxes (so the model's fields are then the bed's): the
  // allowed_step, which SSP-RK3 takes exactly and the adaptive schemes' error control keeps
  // below; ROS2 overrides it with the step its control plans, within its caps (a retry can
  // still shorten it).
  virtual double next_step(SlicedModel& model, const State& state, const StepControl& control);
  // Saves or loads what the scheme carries from one step to the next beyond the State, so that a
  // restart continues exactly (nothing for a scheme without memory).
  virtual void serialize(Archive&) {}
  // Forgets the last step: the caller has put the state back to where that step began.
  virtual void discard_last_step() {}

protected:
  std::vector<double> q_, dhdt_; // face fluxes and tendency of the last evaluation
};

} // namespace dunes
