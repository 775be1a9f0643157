#pragma once
// A Simulation owns the time loop: it steps a model until the end time, shortens steps to land
// exactly on scheduled events, calls plugged-in callbacks (output, progress) on their schedules,
// and stops a run whose state stops being finite.
#include <chrono>
#include <functional>
#include <stdexcept>
#include <vector>

#include "dunes/integrators/explicit.hpp"
#include "dunes/model.hpp"

namespace dunes {

// The state stopped being finite, or a step collapsed. The message says where and when.
class NumericalError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

struct SimulationSettings {
  double end_time = 0.0; // s
  StepControl control;
  long max_steps = 100000000;
};

class Simulation {
public:
  using Callback = std::function<void(Simulation&)>;

  Simulation(ProfileModel& model, State initial, SimulationSettings settings);

  // Calls `f` at the start, at every multiple of `interval` (s of simulated time, landed on
  // exactly) and at the end.
  void every(double interval, Callback f);
  // Calls `f` every `seconds` of wall-clock time (not at exact simulated times).
  void every_wall(double seconds, Callback f);

  void run();
  void request_stop() { stop_requested_ = true; }

  ProfileModel& model() { return model_; }
  const State& state() const { return state_; }
  const StepReport& last_step() const { return last_; }
  const SimulationSettings& settings() const { return settings_; }
  double wall_seconds() const;

private:
  struct Scheduled {
    double interval;
    double next;
    Callback f;
  };
  void check_finite() const;

  ProfileModel& model_;
  State state_;
  SimulationSettings settings_;
  ExplicitStepper stepper_;
  StepReport last_;
  std::vector<Scheduled> on_time_;
  std::vector<Scheduled> on_wall_;
  std::chrono::steady_clock::time_point start_;
  bool stop_requested_ = false;
};

} // namespace dunes
