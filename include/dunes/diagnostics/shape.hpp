#pragma once
// The shape of a dune on a profile (physics.md §8.3): crest height Z, length L, stoss length
// L_stoss, crest position. Diagnostics read the state; they never change it.
//
// The dune is the stretch around the highest point where the sand stands more than
// `edge_height` above the base level (the thinnest sand cover of the profile, so a dune on a sand
// bed is measured from the bed). Edges are interpolated between cells, and on a ring the dune may
// wrap around x = 0.
#include <span>

namespace dunes {

struct DuneShape {
  bool found = false;                          // false: nothing stands above the edge height
  double crest_x = 0.0;                        // m, in [0, domain length)
  double height = 0.0;                         // Z (m), crest above the base level
  double length = 0.0;                         // L (m), upstream toe to downstream toe
  double stoss = 0.0;                          // L_stoss (m), upstream toe to crest, along the flow
  double upstream_x = 0.0, downstream_x = 0.0; // toes (m), upstream_x may be < 0 when wrapped
  double base = 0.0;                           // base level above the floor (m)
};

// `direction` is the flow direction (+1 or -1; pass the last non-zero one when the flow stops).
DuneShape measure_shape(std::span<const double> h, std::span<const double> floor, double dx,
                        bool periodic, int direction, double edge_height);

// Sum of (h - h_ne) dx, compensated so that its own round-off stays far below 1e-12 (m^2; m^3
// when dx is a cell's area).
double sand_volume(std::span<const double> h, std::span<const double> floor, double dx);

// Bed slope angle (degree) at each cell, central differences (one-sided at open ends).
void slope_angles(std::span<const double> h, double dx, bool periodic, std::span<double> out);

} // namespace dunes
