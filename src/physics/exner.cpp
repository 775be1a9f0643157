#include "dunes/physics/exner.hpp"

#include <algorithm>

namespace dunes {

void exner_tendency(std::span<const double> q, double dx, std::span<double> dhdt) {
  const double inv_dx = 1.0 / dx;
  for (std::size_t i = 0; i < dhdt.size(); ++i)
    dhdt[i] = -(q[i + 1] - q[i]) * inv_dx;
}

std::size_t limit_to_sand_cover(std::span<double> q, std::span<const double> cover, double dx,
                                double dt, bool periodic) {
  const std::size_t n = cover.size();
  // A hair below the exact bound so that rounding in h + dt dh/dt cannot cross the floor.
  const double budget = (1.0 - 1e-12) * dx / dt;
  std::size_t limited = 0;
  for (std::size_t pass = 0; pass <= n; ++pass) {
    for (std::size_t i = 0; i < n; ++i) {
      const double cap = q[i] + std::max(0.0, cover[i]) * budget;
      if (q[i + 1] > cap) {
        q[i + 1] = std::max(0.0, cap);
        ++limited;
      }
    }
    if (!periodic || q[0] == q[n])
      break;
    q[0] = q[n];
  }
  return limited;
}

} // namespace dunes
