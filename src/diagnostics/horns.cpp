#include "dunes/diagnostics/horns.hpp"

#include "dunes/diagnostics/subcell.hpp"

#include <algorithm>
#include <limits>
#include <vector>

namespace dunes {

namespace {

// On a ring along x, the column the measurement starts from: the middle of the longest run of
// columns (round the ring) with the fewest footprint cells, none for a dune that does not wrap.
// Measured from there, a dune across the ring's seam is one dune, and what lies beyond that gap
// (the streaks its horns shed, which may wrap round to its upstream side) is not ahead of it.
// `cells` holds each column's number of footprint cells.
std::size_t seam_in_widest_gap(const std::vector<std::size_t>& cells) {
  const std::size_t nx = cells.size();
  const std::size_t fewest = *std::min_element(cells.begin(), cells.end());
  if (std::all_of(cells.begin(), cells.end(), [&](std::size_t c) { return c == fewest; }))
    return 0;
  // Runs round the ring, from the first column after one that is not among the fewest.
  std::size_t start = 0;
  while (cells[start] == fewest)
    ++start;
  std::size_t best_from = 0, best_length = 0, from = 0, length = 0;
  for (std::size_t n = 1; n <= nx; ++n) {
    const std::size_t i = (start + n) % nx;
    if (cells[i] == fewest) {
      if (length++ == 0)
        from = i;
      if (length > best_length) {
        best_length = length;
        best_from = from;
      }
    } else {
      length = 0;
    }
  }
  return (best_from + best_length / 2) % nx;
}

} // namespace

// Positions are interpolated between cell centres (subcell.hpp): the crest by a parabola along
// x, each row's downstream edge where its thickness crosses the edge height, and the lateral
// edges where the thickest cover of a row does. A horn tip that creeps forward by a fraction of
// a cell then lengthens the horn by that fraction, so a plateau of the horn length is not
// blurred by whole-cell jumps.
Planform measure_planform(std::span<const double> h, std::span<const double> floor, std::size_t nx,
                          double dx, double dy, int direction, double edge_height,
                          bool periodic_x) {
  const std::size_t ny = h.size() / nx;
  Planform p;
  double base = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < h.size(); ++k)
    base = std::min(base, h[k] - floor[k]);
  base = std::max(0.0, base);
  // Columns are counted from `origin` (0 on an open bed): column i is the bed's (origin + i) mod
  // nx.
  std::size_t origin = 0;
  auto thickness = [&](std::size_t i, std::size_t j) {
    const std::size_t k = j * nx + (origin + i) % nx;
    return h[k] - floor[k] - base;
  };
  if (periodic_x) {
    std::vector<std::size_t> footprint(nx, 0);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i)
        footprint[i] += thickness(i, j) > edge_height ? 1 : 0;
    origin = seam_in_widest_gap(footprint);
  }
  std::size_t top = 0;
  for (std::size_t k = 1; k < h.size(); ++k)
    if (h[k] - floor[k] > h[top] - floor[top])
      top = k;
  const std::size_t ci = (top % nx + nx - origin) % nx, cj = top / nx;
  if (!(thickness(ci, cj) > edge_height))
    return p;
  p.found = true;
  double crest_offset = 0.0;
  if (ci > 0 && ci + 1 < nx)
    crest_offset =
        parabolic_peak(thickness(ci - 1, cj), thickness(ci, cj), thickness(ci + 1, cj)).offset;
  // Where the crest is, along the bed's own x (the reaches below are differences, frame-free).
  p.crest_x = (static_cast<double>(top % nx) + 0.5 + crest_offset) * dx;
  const double crest_in_frame = (static_cast<double>(ci) + 0.5 + crest_offset) * dx;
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
      furthest = sign * (x - crest_in_frame);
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
