#include "dunes/diagnostics/horns.hpp"

#include <algorithm>
#include <limits>

namespace dunes {

Planform measure_planform(std::span<const double> h, std::span<const double> floor, std::size_t nx,
                          double dx, double dy, int direction, double edge_height) {
  const std::size_t ny = h.size() / nx;
  Planform p;
  double base = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < h.size(); ++k)
    base = std::min(base, h[k] - floor[k]);
  base = std::max(0.0, base);
  std::size_t top = 0;
  for (std::size_t k = 1; k < h.size(); ++k)
    if (h[k] - floor[k] > h[top] - floor[top])
      top = k;
  if (!(h[top] - floor[top] - base > edge_height))
    return p;
  p.found = true;
  const std::size_t ci = top % nx, cj = top / nx;
  p.crest_x = (static_cast<double>(ci) + 0.5) * dx;
  p.crest_y = (static_cast<double>(cj) + 0.5) * dy;
  const double sign = direction < 0 ? -1.0 : 1.0;
  double reach_left = 0.0, reach_right = 0.0; // furthest downstream distance on each side
  std::size_t lowest = ny, highest = 0;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t k = j * nx + i;
      if (!(h[k] - floor[k] - base > edge_height))
        continue;
      lowest = std::min(lowest, j);
      highest = std::max(highest, j);
      const double ahead = sign * (static_cast<double>(i) - static_cast<double>(ci)) * dx;
      if (j < cj)
        reach_left = std::max(reach_left, ahead);
      else if (j > cj)
        reach_right = std::max(reach_right, ahead);
    }
  p.horn_left = reach_left;
  p.horn_right = reach_right;
  p.horn_mean = 0.5 * (reach_left + reach_right);
  p.width = static_cast<double>(highest - lowest + 1) * dy;
  return p;
}

} // namespace dunes
