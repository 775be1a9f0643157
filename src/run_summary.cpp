#include "dunes/run.hpp"

#include <cmath>
#include <limits>

// What a run's summary derives: the sand volume and the development and reversal times.
namespace dunes {

double sand_volume(std::span<const double> h, std::span<const double> floor, double dx) {
  double sum = 0.0, carry = 0.0; // Kahan summation
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double y = (h[i] - floor[i]) - carry;
    const double t = sum + y;
    carry = (t - sum) - y;
    sum = t;
  }
  return sum * dx;
}

CycleTimes cycle_times(const RunSummary& s) {
  CycleTimes c;
  const auto& ph = s.phases;
  if (ph.empty())
    return c;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto T = [&](std::size_t k) { return ph[k].steady ? ph[k].development_time / ph[k].t_c : nan; };
  auto horns = [&](std::size_t k) {
    return k < s.horn_development_times.size() ? s.horn_development_times[k] / ph[k].t_c : nan;
  };
  c.dev = T(0);
  c.dev_horns = horns(0);
  for (std::size_t k = 1; k < ph.size(); ++k)
    if (ph[k].direction == -ph[0].direction && ph[k].direction != 0) {
      c.rev = T(k);
      c.rev_horns = horns(k);
      if (ph[0].steady && ph[k].steady)
        c.rev_over_dev = ph[k].development_time / ph[0].development_time;
      break;
    }
  return c;
}

} // namespace dunes
