#include "dunes/app/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "dunes/simulation/simulation.hpp"

namespace dunes {

Progress::Progress(std::vector<FlowPhaseParams> schedule, std::function<double()> steady_fill,
                   std::FILE* out, std::string label)
    : schedule_(std::move(schedule)), steady_fill_(std::move(steady_fill)), out_(out),
      label_(std::move(label)), terminal_(isatty(fileno(out)) != 0) {}

namespace {

std::string formatted(const char* format, double a, double b = 0.0) {
  char text[160];
  std::snprintf(text, sizeof text, format, a, b);
  return text;
}

// The simulated time (s) the phases after `k` take: known (duration, end_time), or at most
// (a steady phase's guard); infinite where not even a bound is known (duration_tc).
std::pair<double, double> later_phases(const std::vector<FlowPhaseParams>& schedule, std::size_t k,
                                       double end_of_k) {
  const double inf = std::numeric_limits<double>::infinity();
  double known = 0.0, bound = 0.0, at = end_of_k;
  for (std::size_t j = k + 1; j < schedule.size(); ++j) {
    const FlowPhaseParams& p = schedule[j];
    const double d = p.end == PhaseEnd::duration   ? p.duration
                     : p.end == PhaseEnd::end_time ? std::max(0.0, p.end_time - at)
                     : p.end == PhaseEnd::steady   ? p.max_duration
                                                   : inf;
    if (p.end != PhaseEnd::duration && p.end != PhaseEnd::end_time)
      known = inf;
    known += d;
    bound += d;
    at += d;
  }
  return {known, bound};
}

} // namespace

std::string Progress::describe(const Simulation& sim) {
  const auto& s = sim.state();
  const double wall = sim.wall_seconds();
  if (finished_)
    return formatted("finished at t = %.6g s, wall %.1f s", s.time, wall);
  const std::size_t k = std::min(sim.phase(), schedule_.empty() ? 0 : schedule_.size() - 1);
  if (k != phase_) {
    phase_ = k;
    phase_time_ = s.time;
    phase_wall_ = wall;
  }
  const double start = sim.phase_start(), end = sim.phase_end();
  const bool steady = !schedule_.empty() && schedule_[k].end == PhaseEnd::steady;
  // Wall time per simulated second: of this phase so far, else of the run.
  const double rate = s.time > phase_time_ ? (wall - phase_wall_) / (s.time - phase_time_)
                      : s.time > 0.0       ? wall / s.time
                                           : 0.0;
  std::string line = "phase " + std::to_string(k + 1) + " of " +
                     std::to_string(std::max<std::size_t>(1, schedule_.size()));
  if (steady) {
    fraction_ = steady_fill_ ? std::clamp(steady_fill_(), 0.0, 1.0) : 0.0;
    line += formatted(" (until steady: window %.0f %% in band; guard at t = %.6g s)",
                      100.0 * fraction_, end);
  } else {
    fraction_ = end > start ? std::clamp((s.time - start) / (end - start), 0.0, 1.0) : 1.0;
    line += formatted(" (ends at t = %.6g s: %.0f %%)", end, 100.0 * fraction_);
  }
  line += formatted(", t = %.6g s, steps %.0f", s.time, static_cast<double>(s.steps));
  line += formatted(", dt %.3g s, wall %.1f s", sim.last_step().dt, wall);
  const auto [known, bound] = later_phases(schedule_, k, end);
  const double left = std::max(0.0, end - s.time);
  if (rate <= 0.0)
    return line;
  if (!steady && std::isfinite(known))
    return line + formatted(", estimated finish in %.0f s", rate * (left + known));
  if (!steady)
    line += formatted(", phase ends in %.0f s", rate * left);
  line += ", finish not known before the steady phases end";
  if (std::isfinite(bound))
    line += formatted(" (at most %.0f s if each runs to its guard)", rate * (left + bound));
  return line;
}

void Progress::update(const Simulation& sim) {
  const std::string line = describe(sim);
  const std::string prefix = label_.empty() ? "" : label_ + ": ";
  if (terminal_) {
    constexpr int width = 20;
    const int filled = static_cast<int>(fraction_ * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    std::fprintf(out_, "\r\033[K%s[%s] %s", prefix.c_str(), bar.c_str(), line.c_str());
  } else {
    std::fprintf(out_, "%sprogress: %s\n", prefix.c_str(), line.c_str());
  }
  std::fflush(out_);
}

void Progress::finish(const Simulation& sim) {
  finished_ = true;
  fraction_ = 1.0;
  update(sim);
  if (terminal_)
    std::fputc('\n', out_);
}

} // namespace dunes
