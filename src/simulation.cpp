#include "dunes/simulation/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dunes/base/frame.hpp"
#include "dunes/physics/flow_history.hpp"
#include "dunes/simulation/breakdown.hpp"

namespace dunes {

std::unique_ptr<Stepper> make_stepper(const SlicedModel& model, const SimulationSettings& s) {
  if (s.integrator == Integrator::ssp_rk3)
    return std::make_unique<ExplicitStepper>(model);
  if (s.integrator == Integrator::ros2)
    return std::make_unique<RosenbrockStepper>(model, s.adaptive);
  AdaptiveSettings adaptive = s.adaptive;
  adaptive.table = s.integrator == Integrator::heun_euler         ? "ARKODE_HEUN_EULER_2_1_2"
                   : s.integrator == Integrator::bogacki_shampine ? "ARKODE_BOGACKI_SHAMPINE_4_2_3"
                                                                  : "ARKODE_DORMAND_PRINCE_7_4_5";
  return std::make_unique<AdaptiveStepper>(model, adaptive);
}

Simulation::Simulation(SlicedModel& model, State initial, SimulationSettings settings)
    : model_(model), state_(std::move(initial)), settings_(settings),
      stepper_(make_stepper(model, settings)), start_(std::chrono::steady_clock::now()) {}

void Simulation::set_phases(std::vector<Phase> phases) {
  phases_ = std::move(phases);
}

void Simulation::every(double interval, Callback f) {
  on_time_.push_back({interval, state_.time, std::move(f)});
}
void Simulation::every_phase(Interval interval_of, Callback f) {
  on_time_.push_back({0.0, state_.time, std::move(f)});
  on_time_.back().interval_of = std::move(interval_of);
}
void Simulation::every_wall(double seconds, Callback f) {
  on_wall_.push_back({seconds, seconds, std::move(f)});
}
void Simulation::every_step(Callback f) {
  on_step_.push_back(std::move(f));
}
void Simulation::on_phase_start(Callback f) {
  on_start_.push_back(std::move(f));
}
void Simulation::on_phase_end(Callback f) {
  on_end_.push_back(std::move(f));
}

void Simulation::on_checkpoint(double interval, double wall_seconds, CheckpointCallback f) {
  checkpoints_.push_back({interval, wall_seconds, 0.0, 0.0, std::move(f)});
}

double Simulation::wall_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

namespace {
// A schedule's counters, as a checkpoint holds them.
struct Counters {
  double interval = 0.0, next = 0.0, origin = 0.0, last = 0.0;
  long count = 0;
};
void serialize_counters(Archive& a, Counters& c) {
  a("interval", c.interval);
  a("next", c.next);
  a("origin", c.origin);
  a("last", c.last);
  a("calls", c.count);
}
} // namespace

void Simulation::serialize(Archive& a) {
  a("phase", phase_);
  a("phase_start", phase_start_);
  a("phase_end", phase_end_);
  a("phase_start_u_star", phase_start_u_star_);
  std::vector<Counters> counters;
  for (const auto& s : on_time_)
    counters.push_back({s.interval, s.next, s.origin, s.last, s.count});
  a.sequence("schedules", counters, serialize_counters);
  std::vector<double> checkpoint_times;
  for (const auto& c : checkpoints_)
    checkpoint_times.push_back(c.next);
  a("next_checkpoints", checkpoint_times);
  a("last_step.dt", last_.dt);
  a("last_step.dt_stability", last_.dt_stability);
  a("last_step.avalanche_sweeps", last_.avalanche.sweeps);
  a("last_step.avalanche_moved", last_.avalanche.moved);
  a("last_step.avalanche_max_slope", last_.avalanche.max_slope);
  a.part("model", model_, [](Archive& part, SlicedModel& m) { m.serialize(part); });
  a.part("stepper", *stepper_, [](Archive& part, Stepper& s) { s.serialize(part); });
  if (!a.is_loading())
    return;
  if (counters.size() != on_time_.size() || checkpoint_times.size() != checkpoints_.size())
    throw ArchiveError("the checkpoint's schedules (" + std::to_string(counters.size()) +
                       ") are not this run's (" + std::to_string(on_time_.size()) + ")");
  for (std::size_t k = 0; k < counters.size(); ++k) {
    if (!on_time_[k].interval_of && counters[k].interval != on_time_[k].interval)
      throw ArchiveError("the checkpoint's schedule " + std::to_string(k + 1) +
                         " has another interval than this run's");
    on_time_[k].interval = counters[k].interval; // a phase's own interval as it was set
    on_time_[k].next = counters[k].next;
    on_time_[k].origin = counters[k].origin;
    on_time_[k].last = counters[k].last;
    on_time_[k].count = counters[k].count;
  }
  for (std::size_t k = 0; k < checkpoints_.size(); ++k)
    checkpoints_[k].next = checkpoint_times[k];
  good_ = state_;
  good_step_ = last_;
  resume_ = true;
}

void Simulation::guard(const std::string& what, std::span<const double> before, bool stepped) {
  std::ostringstream msg;
  msg << what << " in step " << good_.steps + 1 << " from t = " << good_.time << " s";
  if (stepped)
    msg << " (dt = " << last_.dt << " s)";
  if (!before.empty()) {
    const Breakdown b = find_breakdown(model_, before, state_.h);
    if (b.found)
      msg << "; the first non-finite term: " << b.term << " = " << b.value << " at "
          << describe_place(model_, b.at_face, b.index);
  }
  msg << ". The last good state is kept: t = " << good_.time << " s after step " << good_.steps;
  state_ = good_;
  last_ = good_step_;
  if (stepped)
    stepper_->discard_last_step();
  throw GuardError(msg.str());
}

void Simulation::follow_dune() {
  const Grid1D& grid = model_.grid();
  const long cells = frame_lag_cells(sand_centroid_x(state_.h, model_.floor(), grid.nx, grid.dx),
                                     settings_.follow_centre, grid.dx);
  if (cells == 0)
    return;
  const double left = move_frame(state_.h, model_.floor(), grid.nx, cells);
  state_.sand_out += left * grid.dx * model_.slice_width(); // it left the frame
  state_.frame_offset += static_cast<double>(cells) * grid.dx;
}

void Simulation::step(double target) {
  // A coupler may change the state between steps (bmi.hpp): that is where the step begins.
  if (state_.time != good_.time || state_.h != good_.h) {
    if (first_non_finite(state_.h) < state_.h.size())
      guard("the bed was given non-finite values between steps", state_.h, false);
    good_ = state_;
  }
  if (state_.steps >= settings_.max_steps)
    guard("the run reached time.max_steps = " + std::to_string(settings_.max_steps), {}, false);
  const double in_before = state_.sand_in, out_before = state_.sand_out;
  model_.set_inlet_flux(state_.inlet_flux);
  try {
    last_ = stepper_->step(model_, state_, settings_.control, target - state_.time);
  } catch (const NumericalError& e) {
    guard(std::string("the integrator failed: ") + e.what(), good_.h, true);
  }
  if (std::isfinite(settings_.follow_centre))
    follow_dune();
  if (model_.recirculates() && last_.dt > 0.0) {
    // What left comes back at the rate that would return it over a step as long as this one;
    // counting it in transit keeps the domain's sand plus the sand in transit exact.
    state_.sand_in_transit += (state_.sand_out - out_before) - (state_.sand_in - in_before);
    state_.inlet_flux = std::max(0.0, state_.sand_in_transit) / (last_.dt * model_.width());
  }
  // Times closer than this count as reached (round-off in t + dt).
  if (std::isfinite(target) &&
      std::abs(state_.time - target) <= 1e-12 * std::max(1.0, std::abs(target)))
    state_.time = target; // land exactly on the event
  if (!(last_.dt > 0.0) || last_.dt < 1e-14 * std::max(1.0, state_.time)) {
    std::ostringstream what;
    what << "the time step collapsed to " << last_.dt << " s (stability limit "
         << last_.dt_stability << " s)";
    guard(what.str(), good_.h, true);
  }
  if (first_non_finite(state_.h) < state_.h.size())
    guard("the bed became non-finite", good_.h, true);
  good_ = state_;
  good_step_ = last_;
  for (auto& f : on_step_)
    f(*this);
}

void Simulation::run(double duration) {
  const Flow flow = model_.flow();
  phases_ = {Phase{flow, [duration](const Simulation&) { return duration; }, {}}};
  run();
}

void Simulation::pause_at(double time, std::function<bool(const Simulation&)> pause) {
  pause_time_ = time;
  pause_ = std::move(pause);
}

void Simulation::run() {
  paused_ = false;
  if (!resume_) {
    for (auto& s : on_time_) {
      s.origin = s.next = state_.time;
      s.count = 0;
    }
    for (auto& c : checkpoints_)
      c.next = state_.time + c.interval;
    phase_ = 0;
    good_ = state_;
    good_step_ = last_;
  }
  for (auto& c : checkpoints_)
    c.next_wall = wall_seconds() + c.wall_seconds;
  for (; phase_ < phases_.size(); ++phase_) {
    const Phase& p = phases_[phase_];
    const bool resumed = resume_;
    resume_ = false;
    // With a flow history the model's flow follows the phase's drive from where the last phase
    // left it (a loaded model knows its flow and its last moving one); otherwise it is the drive.
    if (!resumed) {
      phase_start_u_star_ = phase_ == 0 ? 0.0 : signed_u_star(model_.flow());
      phase_start_ = state_.time;
    }
    if (follows_drive())
      follow_drive();
    else
      model_.set_flow(p.flow);
    if (!resumed) {
      ended_early_ = false;
      phase_end_ = phase_start_ + p.duration(*this);
      for (auto& s : on_time_)
        if (s.interval_of) {
          s.interval = s.interval_of(*this);
          if (!(s.interval > 0.0)) // none: only the phase's ends
            s.interval = std::numeric_limits<double>::infinity();
          // The phase's start is called at once, unless the last phase's end was called there.
          s.origin = phase_start_;
          s.count = s.last == phase_start_ ? 1 : 0;
          s.next = s.count == 0 ? s.origin : s.origin + s.interval;
        }
      for (auto& f : on_start_)
        f(*this);
    }
    const bool stopped = run_phase(phase_ == 0 && !resumed);
    if (paused_) { // the phase goes on at the next run()
      resume_ = true;
      return;
    }
    for (auto& f : on_end_)
      f(*this);
    if (stopped)
      break;
  }
  phase_ = std::min(phase_, phases_.empty() ? 0 : phases_.size() - 1);
}

void Simulation::fire_due(bool phase_over, double slack) {
  for (auto& s : on_time_) {
    if ((phase_over || state_.time + slack >= s.next) && s.last != state_.time) {
      s.f(*this);
      s.last = state_.time;
      // The next time after now: a jump to the count of now, then the last few by one (a step
      // over many intervals takes no loop of one turn each).
      const double reached = std::floor((state_.time + slack - s.origin) / s.interval) - 1.0;
      if (reached > static_cast<double>(s.count))
        s.count = static_cast<long>(reached);
      while (s.next <= state_.time + slack)
        s.next = s.origin + static_cast<double>(++s.count) * s.interval;
    }
  }
}

void Simulation::checkpoint_if_due() {
  for (auto& c : checkpoints_) {
    const bool by_time = c.interval > 0.0 && state_.time >= c.next;
    const bool by_wall = c.wall_seconds > 0.0 && wall_seconds() >= c.next_wall;
    if (!by_time && !by_wall)
      continue;
    if (by_time) // counted from the checkpoint: deterministic, as the trajectory is
      c.next = state_.time + c.interval;
    if (by_wall)
      c.next_wall = wall_seconds() + c.wall_seconds;
    c.f(*this, CheckpointReason::scheduled);
  }
}

double Simulation::follow_drive() {
  const double l = settings_.friction_length;
  const double drive = signed_u_star(phases_[phase_].flow);
  double u = flow_history_u_star(phase_start_u_star_, drive, l, state_.time - phase_start_);
  // Within round-off of where it tends (the drive, or rest in a free spin-down), the flow is there.
  const double scale = std::max(std::abs(drive), std::abs(phase_start_u_star_));
  const bool settled = std::abs(u - drive) <= 1e-9 * scale;
  if (settled)
    u = drive;
  const Flow now = drive == u ? phases_[phase_].flow : flow_of_signed_u_star(u);
  if (!(now == model_.flow()))
    model_.set_flow(now);
  // A step resolves the flow's change: 2 % of its time constant l / u* at the larger speed.
  return settled || scale <= 0.0 ? std::numeric_limits<double>::infinity() : 0.02 * l / scale;
}

bool Simulation::run_phase(bool first) {
  const Phase& p = phases_[phase_];
  const double end = phase_end_;
  // Times closer than this count as reached (round-off in t + dt).
  const double slack = 1e-12 * std::max(1.0, std::abs(end));
  if (first)
    fire_due(false, slack);
  bool stopped = false;
  try {
    while (state_.time + slack < end) {
      // Between steps: the state, the schedules and the stepper are where a restart resumes.
      checkpoint_if_due();
      if (stop_requested_) {
        for (auto& c : checkpoints_)
          c.f(*this, CheckpointReason::stop);
        stopped = true;
        break;
      }
      if (state_.time + slack >= pause_time_ || (pause_ && pause_(*this))) {
        paused_ = true;
        return false;
      }
      double target = std::min(end, pause_time_);
      for (const auto& s : on_time_)
        target = std::min(target, s.next);
      if (follows_drive())
        target = std::min(target, state_.time + follow_drive());
      step(target);
      const bool over = state_.time + slack >= end;
      if (!over)
        fire_due(false, slack);
      if (!over && p.finished && p.finished(*this)) {
        ended_early_ = true;
        break;
      }
      const double wall = wall_seconds();
      for (auto& s : on_wall_)
        if (wall >= s.next) {
          s.f(*this);
          s.next = wall + s.interval;
        }
    }
  } catch (const GuardError&) {
    for (auto& c : checkpoints_)
      c.f(*this, CheckpointReason::guard);
    fire_due(true, slack); // a final record of the last good state
    throw;
  }
  fire_due(true, slack); // every schedule records the end of the phase
  return stopped;
}

} // namespace dunes
