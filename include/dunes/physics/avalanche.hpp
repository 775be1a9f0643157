#pragma once
// Avalanches, physics.md §5.2 (the pairwise-exchange form): when a slope exceeds the static
// angle, sand slides from the higher to the lower neighbour until no slope exceeds the dynamic
// angle. Every exchange moves mass between two cells, so the total is conserved exactly, and a
// cell only gives sand it has above its non-erodible floor.
#include <cstddef>
#include <span>

namespace dunes {

struct AvalancheSettings {
  double tan_static;
  double tan_dynamic;
  int max_sweeps;
};

struct AvalancheReport {
  int sweeps = 0;         // Gauss-Seidel sweeps done (0: nothing exceeded the static angle)
  double moved = 0.0;     // sum of exchanged heights (m)
  double max_slope = 0.0; // steepest remaining slope
};

// Relaxes h (m) over the floor h_ne along one row of spacing dx (m).
AvalancheReport relax_avalanches(std::span<double> h, std::span<const double> floor, double dx,
                                 bool periodic, const AvalancheSettings& s);

} // namespace dunes
