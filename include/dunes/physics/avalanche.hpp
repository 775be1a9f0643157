#pragma once
// Avalanches, physics.md §5.2 (the pairwise-exchange form): when a slope exceeds the static
// angle, sand slides from the higher to the lower neighbour until no slope exceeds the dynamic
// angle. Every exchange moves mass between two cells, so the total is conserved exactly, and a
// cell only gives sand it has above its non-erodible floor. On a sliced bed (ny rows of nx cells)
// neighbours along x and across the rows (y) exchange alike. The order of the exchanges is
// mirror-symmetric in y, so a bed symmetric about the domain's centre line stays symmetric: rows
// relax along x one by one (rows do not interact there), then the pairs across rows in two
// colours, each colour a set of pairs mapped onto itself by the mirror and applied at once.
#include <cstddef>
#include <span>
#include <vector>

namespace dunes {

struct AvalancheSettings {
  double tan_static;
  double tan_dynamic;
  int max_sweeps;
};

struct BedLayout {
  std::size_t nx = 0, ny = 1;
  double dx = 0.0, dy = 0.0; // m (dy unused with one row)
  bool periodic_x = true, periodic_y = false;
};

struct AvalancheReport {
  int sweeps = 0;         // Gauss-Seidel sweeps done (0: nothing exceeded the static angle)
  double moved = 0.0;     // sum of exchanged heights (m)
  double max_slope = 0.0; // steepest remaining slope
};

// Relaxes h (m) over the floor h_ne; `work` holds scratch space between calls.
class Avalanches {
public:
  Avalanches(const BedLayout& layout, const AvalancheSettings& settings);
  AvalancheReport relax(std::span<double> h, std::span<const double> floor);

private:
  struct Pair {
    std::size_t a, b; // the two cells; b is downstream (+x) or the next row (+y) of a
    double limit;     // largest height difference at the dynamic angle (m)
  };
  using Range = std::span<const std::size_t>;
  double steepest(std::span<const double> h) const;
  double exchange_in_order(Range pairs, bool forward, std::span<double> h,
                           std::span<const double> floor);
  double exchange_at_once(Range pairs, std::span<double> h, std::span<const double> floor);
  void queue_neighbours(const Pair& p);
  BedLayout layout_;
  AvalancheSettings settings_;
  std::vector<Pair> pairs_; // x pairs (by cell), then y pairs of colour 0, then of colour 1
  std::size_t first_y_ = 0, first_colour_1_ = 0;   // where the y pairs and their colour 1 begin
  std::vector<double> proposed_, giving_;          // scratch of exchange_at_once
  std::vector<std::vector<std::size_t>> touching_; // pairs that share a cell, by cell
  std::vector<std::size_t> active_, next_;
  std::vector<unsigned char> queued_;
};

// One row, for tests and callers without a model: relaxes a profile of spacing dx.
AvalancheReport relax_avalanches(std::span<double> h, std::span<const double> floor, double dx,
                                 bool periodic, const AvalancheSettings& s);

} // namespace dunes
