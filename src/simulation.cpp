#include "dunes/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace dunes {

Simulation::Simulation(ProfileModel& model, State initial, SimulationSettings settings)
    : model_(model), state_(std::move(initial)), settings_(settings), stepper_(model.grid().nx),
      start_(std::chrono::steady_clock::now()) {}

void Simulation::every(double interval, Callback f) {
  on_time_.push_back({interval, state_.time, std::move(f)});
}

void Simulation::every_wall(double seconds, Callback f) {
  on_wall_.push_back({seconds, seconds, std::move(f)});
}

double Simulation::wall_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Simulation::check_finite() const {
  const auto& h = state_.h;
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (!std::isfinite(h[i])) {
      std::ostringstream msg;
      msg << "the bed elevation became " << h[i] << " at x = " << model_.grid().x_centre(i)
          << " m (cell " << i << ") at t = " << state_.time << " s after step " << state_.steps
          << " (dt = " << last_.dt << " s)";
      throw NumericalError(msg.str());
    }
  }
}

void Simulation::run() {
  const double end = settings_.end_time;
  // Events closer than this to the current time count as reached (round-off in t + dt).
  const double slack = 1e-12 * std::max(1.0, end);
  auto fire_due = [&] {
    for (auto& s : on_time_) {
      if (state_.time + slack >= s.next) {
        s.f(*this);
        s.next = std::min(end, s.next + s.interval);
        if (s.next <= state_.time + slack)
          s.next = end + 1.0; // nothing left but the end itself
      }
    }
  };
  fire_due();
  while (state_.time + slack < end && !stop_requested_) {
    if (state_.steps >= settings_.max_steps)
      throw NumericalError(
          "the run reached time.max_steps = " + std::to_string(settings_.max_steps) +
          " at t = " + std::to_string(state_.time) + " s");
    double target = end;
    for (const auto& s : on_time_)
      target = std::min(target, s.next);
    last_ = stepper_.step(model_, state_, settings_.control, target - state_.time);
    if (std::abs(state_.time - target) <= slack)
      state_.time = target; // land exactly on the event
    if (!(last_.dt > 0.0) || last_.dt < 1e-14 * std::max(1.0, state_.time))
      throw NumericalError("the time step collapsed to " + std::to_string(last_.dt) +
                           " s at t = " + std::to_string(state_.time) + " s");
    check_finite();
    fire_due();
    const double wall = wall_seconds();
    for (auto& s : on_wall_)
      if (wall >= s.next) {
        s.f(*this);
        s.next = wall + s.interval;
      }
  }
}

} // namespace dunes
