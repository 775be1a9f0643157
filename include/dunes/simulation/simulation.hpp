#pragma once
// A Simulation owns the time loop. It runs a schedule of flow phases (each with its flow and its
// end: a duration fixed when the phase starts, or earlier when a plugged-in criterion says so),
// shortens steps to land exactly on phase ends and scheduled times, calls plugged-in callbacks
// (output, diagnostics, progress, checkpoints) on their schedules, and stops a run whose state
// stops being finite (the guard). It saves and loads what it carries between steps, so that a
// run restarted from a checkpoint continues exactly. The model knows only the physics.
#include <chrono>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "dunes/integrators/adaptive.hpp"
#include "dunes/integrators/explicit.hpp"
#include "dunes/integrators/rosenbrock.hpp"
#include "dunes/model/model.hpp"

namespace dunes {

class Simulation;

struct Phase {
  Flow flow;
  // Longest duration (s), evaluated when the phase starts (so it may depend on the state).
  std::function<double(const Simulation&)> duration;
  // Ends the phase early when it returns true; checked after every step. May be empty.
  std::function<bool(const Simulation&)> finished;
};

// The guard stopped the run: the state stopped being finite, the step collapsed, the integrator
// gave up or time.max_steps was reached. The state is back at the last good one (where the
// failing step began); the message says when, where and which term went wrong first.
class GuardError : public NumericalError {
public:
  using NumericalError::NumericalError;
};

// Why a checkpoint callback is called.
enum class CheckpointReason { scheduled, stop, guard };

struct SimulationSettings {
  StepControl control;
  long max_steps = 100000000;
  Integrator integrator = Integrator::ssp_rk3;
  AdaptiveSettings adaptive; // its table follows `integrator`
  // Finite: the frame follows the dune on an open bed (frame.hpp), keeping the centroid of the
  // sand within a cell of this position (m from the frame's origin).
  double follow_centre = std::numeric_limits<double>::quiet_NaN();
  // The flow's history (physics.md §2.5): the friction length l = R_h / sqrt(C_f) (m) of the
  // channel whose flow follows the phases' drives; 0: each phase's flow is on at once. With a
  // history the schedule starts from still water.
  double friction_length = 0.0;
};

// The stepper the settings choose.
std::unique_ptr<Stepper> make_stepper(const SlicedModel& model, const SimulationSettings& settings);

class Simulation {
public:
  using Callback = std::function<void(Simulation&)>;

  Simulation(SlicedModel& model, State initial, SimulationSettings settings);

  // The schedule; without one, run() needs run_for() semantics: see run(duration).
  void set_phases(std::vector<Phase> phases);

  // Calls `f` at the start, at every multiple of `interval` (s of simulated time, landed on
  // exactly), at the end of every phase and at the end.
  void every(double interval, Callback f);
  // The same with an interval that `interval_of` sets when each phase starts (after its flow
  // and its end are set, before the phase-start callbacks), counted from the phase's start.
  using Interval = std::function<double(const Simulation&)>;
  void every_phase(Interval interval_of, Callback f);
  // Calls `f` every `seconds` of wall-clock time.
  void every_wall(double seconds, Callback f);
  // Calls `f` after every step (cheap observers only).
  void every_step(Callback f);
  // Calls `f` when a phase has started (its flow set) and when it has ended.
  void on_phase_start(Callback f);
  void on_phase_end(Callback f);
  // Calls `f` between steps (after every callback of the last step), once `interval` s of
  // simulated time or `wall_seconds` of wall-clock time have passed since the last call (0:
  // never); when a stop was requested, before the phase's closing callbacks; and when the guard
  // stopped the run, with the last good state, before its final callbacks. These moments are not
  // landed on, so checkpoints leave the trajectory as it is.
  using CheckpointCallback = std::function<void(Simulation&, CheckpointReason)>;
  void on_checkpoint(double interval, double wall_seconds, CheckpointCallback f);
  // Saves, or loads, what the loop carries between steps beyond the state: the phase with its
  // start and end, every schedule's counters, the last step, the model's flow (with the
  // direction of its last moving one) and the stepper's memory. After loading (with the same
  // schedules registered), run() continues where the saving run was.
  void serialize(Archive& a);

  void run();                // the schedule
  void run(double duration); // one phase with the model's current flow
  void request_stop() { stop_requested_ = true; }
  // For a coupler that steps the schedule (bmi.hpp): run() pauses before the first step at or
  // after `time` (s; the step before lands on it) or as soon as `pause` returns true between
  // steps (after a number of steps, on an interrupt), without ending the phase; the next run()
  // continues where it paused. paused() says whether the last run() paused.
  void pause_at(double time, std::function<bool(const Simulation&)> pause = {});
  bool paused() const { return paused_; }
  // One step with the model's current flow towards the time `target` (s): at most target - t
  // long and landed exactly on `target` when it gets there, with the guards of run() (step
  // collapse, finite state, time.max_steps) and the every_step callbacks. run() takes its steps
  // through this; a coupler driving the time loop itself (bmi.hpp) calls it directly.
  void step(double target = std::numeric_limits<double>::infinity());
  // The length (s) of the next step() with no target: the stepper's (Stepper::next_step), which
  // leaves the model's fields at the current bed's.
  double next_step() { return stepper_->next_step(model_, state_, settings_.control); }

  SlicedModel& model() { return model_; }
  const SlicedModel& model() const { return model_; }
  const State& state() const { return state_; }
  // For a coupler that changes the bed between steps (bmi.hpp); the time loop owns it otherwise.
  State& state() { return state_; }
  const StepReport& last_step() const { return last_; }
  std::size_t phase() const { return phase_; } // index of the current phase
  std::size_t phase_count() const { return phases_.size(); }
  double phase_start() const { return phase_start_; } // s
  double phase_end() const { return phase_end_; }     // s, the longest end of this phase
  // The current phase's drive: the flow it sets, which the model's flow follows at once or,
  // with a flow history, over the channel's response time.
  const Flow& drive() const { return phases_[phase_].flow; }
  bool phase_ended_early() const { return ended_early_; }
  double wall_seconds() const;

private:
  struct Scheduled {
    double interval;
    double next;
    Callback f;
    double origin = 0.0; // next = origin + count * interval, free of accumulated round-off
    long count = 0;
    double last = -std::numeric_limits<double>::infinity(); // time of the last call
    Interval interval_of = {}; // set: the interval is set anew when each phase starts
  };
  void follow_dune();         // moves the frame after a step (settings_.follow_centre)
  bool run_phase(bool first); // true: ended by a stop request
  void fire_due(bool phase_over, double slack);
  void checkpoint_if_due();
  // With a flow history: sets the model's flow to the history's at the current time, and
  // returns the longest step that resolves its change (infinite once it has reached the drive).
  double follow_drive();
  bool follows_drive() const { return settings_.friction_length > 0.0; } // a flow history
  // Stops the run: says what went wrong (diagnosed from the bed `before` the step, if given),
  // puts the state back to the last good one (and the stepper, if it `stepped`), throws
  // GuardError.
  [[noreturn]] void guard(const std::string& what, std::span<const double> before, bool stepped);

  SlicedModel& model_;
  State state_;
  SimulationSettings settings_;
  std::unique_ptr<Stepper> stepper_;
  StepReport last_;
  std::vector<Phase> phases_;
  std::vector<Scheduled> on_time_, on_wall_;
  std::vector<Callback> on_step_, on_start_, on_end_;
  std::size_t phase_ = 0;
  double phase_start_ = 0.0, phase_end_ = 0.0;
  double phase_start_u_star_ = 0.0; // signed (m/s): the flow a phase's history starts from
  bool ended_early_ = false;
  std::chrono::steady_clock::time_point start_;
  bool stop_requested_ = false;
  bool resume_ = false; // loaded or paused: run() continues the phase
  double pause_time_ = std::numeric_limits<double>::infinity();
  std::function<bool(const Simulation&)> pause_;
  bool paused_ = false;
  State good_; // the state the current step began from (the last good one)
  StepReport good_step_;
  struct Checkpoints {
    double interval = 0.0, wall_seconds = 0.0;
    double next = 0.0, next_wall = 0.0; // s of simulated and of wall-clock time
    CheckpointCallback f;
  };
  std::vector<Checkpoints> checkpoints_;
};

} // namespace dunes
