#include "dunes/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dunes/frame.hpp"

namespace dunes {

std::unique_ptr<Stepper> make_stepper(const SlicedModel& model, const SimulationSettings& s) {
  if (s.integrator == Integrator::ssp_rk3)
    return std::make_unique<ExplicitStepper>(model);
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
  if (state_.steps >= settings_.max_steps)
    throw NumericalError("the run reached time.max_steps = " + std::to_string(settings_.max_steps) +
                         " at t = " + std::to_string(state_.time) + " s");
  const double in_before = state_.sand_in, out_before = state_.sand_out;
  model_.set_inlet_flux(state_.inlet_flux);
  last_ = stepper_->step(model_, state_, settings_.control, target - state_.time);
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
  if (!(last_.dt > 0.0) || last_.dt < 1e-14 * std::max(1.0, state_.time))
    throw NumericalError("the time step collapsed to " + std::to_string(last_.dt) +
                         " s at t = " + std::to_string(state_.time) + " s");
  check_finite();
  for (auto& f : on_step_)
    f(*this);
}

void Simulation::run(double duration) {
  const Flow flow = model_.flow();
  phases_ = {Phase{flow, [duration](const Simulation&) { return duration; }, {}}};
  run();
}

void Simulation::run() {
  for (auto& s : on_time_) {
    s.origin = s.next = state_.time;
    s.count = 0;
  }
  for (phase_ = 0; phase_ < phases_.size() && !stop_requested_; ++phase_) {
    const Phase& p = phases_[phase_];
    model_.set_flow(p.flow);
    phase_start_ = state_.time;
    ended_early_ = false;
    phase_end_ = phase_start_ + p.duration(*this);
    for (auto& f : on_start_)
      f(*this);
    run_phase();
    for (auto& f : on_end_)
      f(*this);
  }
  phase_ = std::min(phase_, phases_.empty() ? 0 : phases_.size() - 1);
}

void Simulation::run_phase() {
  const Phase& p = phases_[phase_];
  const double end = phase_end_;
  // Times closer than this count as reached (round-off in t + dt).
  const double slack = 1e-12 * std::max(1.0, std::abs(end));
  auto fire_due = [&](bool phase_over) {
    for (auto& s : on_time_) {
      if ((phase_over || state_.time + slack >= s.next) && s.last != state_.time) {
        s.f(*this);
        s.last = state_.time;
        while (s.next <= state_.time + slack)
          s.next = s.origin + static_cast<double>(++s.count) * s.interval;
      }
    }
  };
  if (phase_ == 0)
    fire_due(false);
  while (state_.time + slack < end && !stop_requested_) {
    double target = end;
    for (const auto& s : on_time_)
      target = std::min(target, s.next);
    step(target);
    const bool over = state_.time + slack >= end;
    if (!over)
      fire_due(false);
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
  fire_due(true); // every schedule records the end of the phase
}

} // namespace dunes
