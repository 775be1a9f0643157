#include "dunes/physics/avalanche.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace dunes {

namespace {

double steepest(std::span<const double> h, double dx, bool periodic) {
  const std::size_t n = h.size();
  double m = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i)
    m = std::max(m, std::abs(h[i + 1] - h[i]));
  if (periodic)
    m = std::max(m, std::abs(h[0] - h[n - 1]));
  return m / dx;
}

// Brings the pair (a, b) down to the dynamic slope if it is steeper; returns the height moved.
double exchange(double& ha, double& hb, double floor_a, double floor_b, double limit) {
  const double drop = ha - hb;
  const double excess = std::abs(drop) - limit;
  if (excess <= 0.0)
    return 0.0;
  double m = 0.5 * excess;
  if (drop > 0.0) {
    m = std::min(m, std::max(0.0, ha - floor_a));
    ha -= m;
    hb += m;
  } else {
    m = std::min(m, std::max(0.0, hb - floor_b));
    hb -= m;
    ha += m;
  }
  return m;
}

} // namespace

AvalancheReport relax_avalanches(std::span<double> h, std::span<const double> floor, double dx,
                                 bool periodic, const AvalancheSettings& s) {
  AvalancheReport report;
  const std::size_t n = h.size();
  report.max_slope = steepest(h, dx, periodic);
  if (report.max_slope <= s.tan_static)
    return report;
  const double limit = s.tan_dynamic * dx;
  // Stop when every slope is within a relative 1e-9 of the dynamic angle.
  const double tolerance = 1e-9 * limit;
  const std::size_t pairs = periodic ? n : n - 1; // pair k joins cells k and k+1 (mod n)

  // Only pairs next to an exchange of the previous sweep can still be too steep, so each sweep
  // visits those (sorted, so sweeps alternate direction over the same order).
  std::vector<std::size_t> active, next;
  std::vector<unsigned char> queued(pairs, 0);
  for (std::size_t k = 0; k < pairs; ++k)
    if (std::abs(h[(k + 1) % n] - h[k]) > limit)
      active.push_back(k);
  for (report.sweeps = 1; report.sweeps <= s.max_sweeps && !active.empty(); ++report.sweeps) {
    const bool forward = report.sweeps % 2 == 1; // alternate so sand runs down either side
    next.clear();
    for (std::size_t idx = 0; idx < active.size(); ++idx) {
      const std::size_t k = forward ? active[idx] : active[active.size() - 1 - idx];
      const std::size_t j = (k + 1) % n;
      const double m = exchange(h[k], h[j], floor[k], floor[j], limit);
      report.moved += m;
      if (m <= tolerance)
        continue;
      for (std::size_t d = 0; d < 3; ++d) { // pairs k-1, k, k+1
        if (!periodic && ((k == 0 && d == 0) || (k + d - 1 >= pairs)))
          continue;
        const std::size_t p = (k + pairs + d - 1) % pairs;
        if (!queued[p]) {
          queued[p] = 1;
          next.push_back(p);
        }
      }
    }
    for (std::size_t p : next)
      queued[p] = 0;
    std::sort(next.begin(), next.end());
    active.swap(next);
  }
  report.max_slope = steepest(h, dx, periodic);
  return report;
}

} // namespace dunes
