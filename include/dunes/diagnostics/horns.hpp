#pragma once
// The planform of a barchan on a sliced bed (physics.md §8.3): its horns, width and crest. The
// footprint is where the sand stands more than `edge_height` above the thinnest cover; the horn
// on each side of the crest line reaches as far downstream as the footprint does on that side,
// and its length is measured from the crest along the flow. Crest, tips and lateral edges are
// interpolated between cells (subcell.hpp), so the lengths move continuously with the bed. On a
// bed periodic in x the columns are counted from the middle of the widest gap of the footprint,
// so that a dune across the seam is measured whole and what lies beyond the gap is not ahead of
// it; an open bed is measured from its first column.
#include <cstddef>
#include <span>

namespace dunes {

struct Planform {
  bool found = false;
  double crest_x = 0.0, crest_y = 0.0; // m, the highest point
  double horn_left = 0.0;  // m along the flow from the crest to the tip of the horn at y < crest
  double horn_right = 0.0; // m, the same at y > crest
  double horn_mean = 0.0;  // m, mean of both horns (the study's L_h)
  double width = 0.0;      // m across the flow, of the footprint
};

Planform measure_planform(std::span<const double> h, std::span<const double> floor, std::size_t nx,
                          double dx, double dy, int direction, double edge_height, bool periodic_x);

} // namespace dunes
