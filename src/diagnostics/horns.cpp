#include "dunes/diagnostics/horns.hpp"

#include "dunes/diagnostics/subcell.hpp"

#include <algorithm>
#include <limits>
#include <vector>

namespace dunes {

// Positions are interpolated between cell centres (subcell.hpp): the crest by a parabola along
// x, each row's downstream edge where its thickness crosses the edge height, and the lateral
// edges where the thickest cover of a row does. A horn tip that creeps forward by a fraction of
// a cell then lengthens the horn by that fraction, so a plateau of the horn length is not
// blurred by whole-cell jumps.
Planform measure_planform(std::span<const double> h, std::span<const double> floor, std::size_t nx,
                          double dx, double dy, int direction, double edge_height) {
  const std::size_t ny = h.size() / nx;
  Planform p;
  double base = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < h.size(); ++k)
    base = std::min(base, h[k] - floor[k]);
  base = std::max(0.0, base);
  auto thickness = [&](std::size_t i, std::size_t j) {
    const std::size_t k = j * nx + i;
    return h[k] - floor[k] - base;
  };
  std::size_t top = 0;
  for (std::size_t k = 1; k < h.size(); ++k)
    if (h[k] - floor[k] > h[top] - floor[top])
      top = k;
  const std::size_t ci = top % nx, cj = top / nx;
  if (!(thickness(ci, cj) > edge_height))
    return p;
  p.found = true;
  double crest_offset = 0.0;
  if (ci > 0 && ci + 1 < nx)
    crest_offset =
        parabolic_peak(thickness(ci - 1, cj), thickness(ci, cj), thickness(ci + 1, cj)).offset;
  p.crest_x = (static_cast<double>(ci) + 0.5 + crest_offset) * dx;
  p.crest_y = (static_cast<double>(cj) + 0.5) * dy;

  const long step = direction < 0 ? -1 : 1;
  const double sign = static_cast<double>(step);
  // How far downstream of the crest row j's footprint reaches, or -infinity without one.
  auto reach = [&](std::size_t j) {
    double furthest = -std::numeric_limits<double>::infinity();
    for (std::size_t n = 0; n < nx; ++n) {
      const std::size_t i = step > 0 ? nx - 1 - n : n; // from the downstream end
      const double e0 = thickness(i, j);
      if (!(e0 > edge_height))
        continue;
      const long next = static_cast<long>(i) + step;
      double frac = 0.0;
      if (next >= 0 && next < static_cast<long>(nx))
        frac = edge_crossing(e0, thickness(static_cast<std::size_t>(next), j), edge_height);
      const double x = (static_cast<double>(i) + 0.5 + frac * sign) * dx;
      furthest = sign * (x - p.crest_x);
      break;
    }
    return furthest;
  };
  double reach_left = 0.0, reach_right = 0.0;
  std::vector<double> thickest(ny, 0.0); // the row's thickest cover
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i)
      thickest[j] = std::max(thickest[j], thickness(i, j));
    if (j == cj || !(thickest[j] > edge_height))
      continue;
    double& side = j < cj ? reach_left : reach_right;
    side = std::max(side, reach(j));
  }
  p.horn_left = reach_left;
  p.horn_right = reach_right;
  p.horn_mean = 0.5 * (reach_left + reach_right);

  // The footprint's lateral edges: the outermost rows above the edge height, extended to where
  // the thickest cover crosses it towards the next row.
  std::size_t lowest = cj, highest = cj;
  for (std::size_t j = 0; j < ny; ++j)
    if (thickest[j] > edge_height) {
      lowest = std::min(lowest, j);
      highest = std::max(highest, j);
    }
  double width = static_cast<double>(highest - lowest);
  if (lowest > 0)
    width += edge_crossing(thickest[lowest], thickest[lowest - 1], edge_height);
  else
    width += 0.5;
  if (highest + 1 < ny)
    width += edge_crossing(thickest[highest], thickest[highest + 1], edge_height);
  else
    width += 0.5;
  p.width = width * dy;
  return p;
}

} // namespace dunes
