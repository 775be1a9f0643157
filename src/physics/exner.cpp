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
  auto cap = [&](std::size_t i) { return q[i] + std::max(0.0, cover[i]) * budget; };
  // The first face from i on above its cap. Faces are rarely limited, so the caps are compared
  // four at a time without a branch per face; nothing before that face changes, so each is
  // compared with the values the face-by-face sweep would see.
  auto next_over_cap = [&](std::size_t i) {
    for (; i + 4 <= n; i += 4) {
      const bool within = !(q[i + 1] > cap(i)) & !(q[i + 2] > cap(i + 1)) &
                          !(q[i + 3] > cap(i + 2)) & !(q[i + 4] > cap(i + 3));
      if (!within)
        break;
    }
    while (i < n && !(q[i + 1] > cap(i)))
      ++i;
    return i;
  };
  std::size_t limited = 0;
  for (std::size_t pass = 0; pass <= n; ++pass) {
    for (std::size_t i = next_over_cap(0); i < n; i = next_over_cap(i + 1)) {
      q[i + 1] = std::max(0.0, cap(i));
      ++limited;
    }
    if (!periodic || q[0] == q[n])
      break;
    q[0] = q[n];
  }
  return limited;
}

} // namespace dunes
