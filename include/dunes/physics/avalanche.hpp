#pragma once
// Avalanches, physics.md §5.2 (the pairwise-exchange form): when a slope exceeds the static
// angle, sand slides from the higher to the lower neighbour until no slope exceeds the dynamic
// angle. Every exchange moves mass between two cells, so the total is conserved exactly, and a
// cell only gives sand it has above its non-erodible floor. On a sliced bed (ny rows of nx cells)
// neighbours along x and across the rows (y) exchange alike. The order of the exchanges is
// mirror-symmetric in y, so a bed symmetric about the domain's centre line stays symmetric: rows
// relax along x one by one (rows do not interact there), then the pairs across rows in two
// colours, each colour a set of pairs mapped onto itself by the mirror and applied at once.
// Before the exchanges, each row's faces go straight to the lines the exchanges along x converge
// to (avalanche_lines.hpp), which the exchanges need hundreds of sweeps to approach.
#include <cstddef>
#include <cstdint>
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
  int sweeps = 0; // the line pass (1) and the exchanges' sweeps after it (0: nothing exceeded the
                  // static angle)
  double moved = 0.0;     // sum of exchanged heights (m)
  double max_slope = 0.0; // steepest remaining slope
};

// Relaxes h (m) over the floor h_ne. Everything a relaxation needs is allocated here, once, so
// relax() allocates nothing.
class Avalanches {
public:
  Avalanches(const BedLayout& layout, const AvalancheSettings& settings);
  AvalancheReport relax(std::span<double> h, std::span<const double> floor);

private:
  using Index = std::uint32_t; // of cells and pairs: compact lists, cache-friendly scans
  struct Pair {
    Index a, b; // the two cells; b is downstream (+x) or the next row (+y) of a
  };
  // A run of consecutive pairs (first .. first + count) between cells a0 + i and b0 + i: a row's
  // pairs along x, its wrap pair, or the pairs between two rows. Scans go run by run over
  // contiguous cells rather than pair by pair.
  struct Run {
    Index first, a0, b0, count;
    double limit;        // largest height difference at the dynamic angle (m)
    double spacing;      // limit / tan_dynamic: the cell distance of the slope (m)
    double largest_drop; // of the last scan (m)
  };
  using Range = std::span<const Index>;
  double steepest(std::span<const double> h);
  double exchange_in_order(Range pairs, bool forward, std::span<double> h,
                           std::span<const double> floor);
  double exchange_at_once(Range pairs, std::span<double> h, std::span<const double> floor);
  void queue_neighbours(const Pair& p);
  BedLayout layout_;
  AvalancheSettings settings_;
  double limit_x_, limit_y_; // the dynamic-angle drop between neighbours along x and y (m)
  std::vector<Pair> pairs_;  // x pairs (by cell), then y pairs of colour 0, then of colour 1
  std::vector<Run> runs_;    // every pair once, in the order of pairs_
  Index first_y_ = 0, first_colour_1_ = 0; // where the y pairs and their colour 1 begin
  std::vector<double> proposed_, giving_;  // scratch of exchange_at_once
  // Pairs that share a cell, by cell: those of cell c are touching_[touching_start_[c] ..
  // touching_start_[c + 1]).
  std::vector<Index> touching_start_, touching_;
  std::vector<Index> active_, next_;
  unsigned pair_bits_ = 0; // pair indices are below 2^pair_bits_
  std::vector<unsigned char> queued_;
  std::vector<double>
      line_moved_; // by row, of the lines (summed in row order: same bits on any thread count)
};

// One row, for tests and callers without a model: relaxes a profile of spacing dx.
AvalancheReport relax_avalanches(std::span<double> h, std::span<const double> floor, double dx,
                                 bool periodic, const AvalancheSettings& s);

} // namespace dunes
