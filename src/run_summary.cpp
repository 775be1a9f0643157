#include "dunes/app/run.hpp"

#include <cmath>
#include <limits>

// What a run's summary derives: which phase is the reversal, the development and reversal times.
namespace dunes {

std::optional<std::size_t> reversal_phase(const std::vector<PhaseSummary>& phases) {
  for (std::size_t k = 1; k < phases.size(); ++k)
    if (phases[k].direction == -phases[0].direction && phases[k].direction != 0)
      return k;
  return std::nullopt;
}

CycleTimes cycle_times(const RunSummary& s) {
  CycleTimes c;
  const auto& ph = s.phases;
  if (ph.empty())
    return c;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto T = [&](std::size_t k) { return ph[k].steady ? ph[k].development_time / ph[k].t_c : nan; };
  auto resolution = [&](std::size_t k) {
    return ph[k].steady ? ph[k].development_resolution : nan;
  };
  auto horns = [&](std::size_t k) {
    return k < s.horn_development_times.size() ? s.horn_development_times[k] / ph[k].t_c : nan;
  };
  c.dev = T(0);
  c.dev_resolution = resolution(0);
  c.dev_horns = horns(0);
  const auto k = reversal_phase(ph);
  if (!k)
    return c;
  c.rev = T(*k);
  c.rev_resolution = resolution(*k);
  c.rev_horns = horns(*k);
  if (ph[0].steady && ph[*k].steady)
    c.rev_over_dev = ph[*k].development_time / ph[0].development_time;
  if (*k < s.horn_development_times.size())
    c.rev_over_dev_horns = s.horn_development_times[*k] / s.horn_development_times[0];
  return c;
}

} // namespace dunes
