#pragma once
// Sub-cell positions on a sampled field (physics.md §8.3): where a sampled thickness crosses an
// edge height, and where a sampled maximum lies. Diagnostics that locate edges and crests
// between cell centres use these, so that a measured length moves continuously as the bed does
// instead of by whole cells.
#include <algorithm>

namespace dunes {

// Fraction in [0, 1] of the way from a sample above `edge` (e0) to its neighbour below (e1)
// at which the straight line between them crosses `edge`.
inline double edge_crossing(double e0, double e1, double edge) {
  return e0 > e1 ? std::clamp((e0 - edge) / (e0 - e1), 0.0, 1.0) : 0.0;
}

struct SubcellPeak {
  double offset = 0.0; // cells from the highest sample, in [-0.5, 0.5]
  double value;        // height of the parabola's vertex
};

// The vertex of the parabola through a highest sample b and its neighbours a (before) and c
// (after); a flat or upward-curved triple keeps the sample itself.
inline SubcellPeak parabolic_peak(double a, double b, double c) {
  const double curvature = a - 2 * b + c;
  if (!(curvature < 0.0))
    return {0.0, b};
  const double offset = std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5);
  return {offset, b - 0.25 * (a - c) * offset};
}

} // namespace dunes
