#include "dunes/physics/avalanche.hpp"

#include <algorithm>
#include <cmath>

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
  // Stop when every slope is within a relative 1e-6 of the dynamic angle.
  const double tolerance = 1e-6 * limit;
  const std::size_t pairs = periodic ? n : n - 1;
  for (report.sweeps = 1; report.sweeps <= s.max_sweeps; ++report.sweeps) {
    double largest = 0.0;
    const bool forward = report.sweeps % 2 == 1; // alternate so sand runs down either side
    for (std::size_t k = 0; k < pairs; ++k) {
      const std::size_t i = forward ? k : pairs - 1 - k;
      const std::size_t j = (i + 1) % n;
      const double m = exchange(h[i], h[j], floor[i], floor[j], limit);
      report.moved += m;
      largest = std::max(largest, m);
    }
    if (largest <= tolerance)
      break;
  }
  report.max_slope = steepest(h, dx, periodic);
  return report;
}

} // namespace dunes
