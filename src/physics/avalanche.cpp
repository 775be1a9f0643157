#include "dunes/physics/avalanche.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "dunes/base/largest.hpp"
#include "dunes/base/parallel.hpp"
#include "dunes/physics/avalanche_lines.hpp"

namespace dunes {

namespace {

// Brings the pair (a, b) down to the dynamic slope if it is steeper; returns the height moved.
double exchange(double& ha, double& hb, double floor_a, double floor_b, double limit) {
  const double drop = ha - hb;
  const double excess = std::abs(drop) - limit;
  if (excess <= 0.0)
    return 0.0;
  double m = 0.5 * excess;
  if (drop > 0.0) {
    m = std::min(m, std::max(0.0, ha - floor_a));
    ha -= m;
    hb += m;
  } else {
    m = std::min(m, std::max(0.0, hb - floor_b));
    hb -= m;
    ha += m;
  }
  return m;
}

// The colour of the pair between rows j and j + 1 (mod ny). The mirror maps that pair onto the
// one between rows ny - 2 - j and ny - 1 - j; both get one colour, and pairs of one colour share
// no cell except the two that meet on the centre row when ny is odd (those are applied at once).
int colour_across_rows(std::size_t j, std::size_t ny) {
  const std::size_t centre = (ny - 1) / 2;
  return ny % 2 == 0 || j < centre ? int(j % 2) : int((j + 1) % 2);
}

// Sorts distinct keys below 2^key_bits, least significant digit first, through `scratch` (whose
// contents are lost; the two vectors may trade their storage): the queue of a sweep holds tens of
// thousands of pair indices, where this is a few times faster than a comparison sort, and it gives
// the same order.
void radix_sort(std::vector<std::uint32_t>& keys, std::vector<std::uint32_t>& scratch,
                unsigned key_bits) {
  constexpr unsigned digit_bits = 11;
  constexpr std::size_t digits = std::size_t(1) << digit_bits;
  if (keys.size() < 512) { // counting costs more than it saves
    std::sort(keys.begin(), keys.end());
    return;
  }
  scratch.resize(keys.size()); // within the capacity reserved for every pair
  std::array<std::uint32_t, digits> start;
  for (unsigned shift = 0; shift < key_bits; shift += digit_bits) {
    start.fill(0);
    for (std::uint32_t k : keys)
      ++start[(k >> shift) & (digits - 1)];
    std::uint32_t sum = 0;
    for (auto& c : start)
      sum += std::exchange(c, sum);
    for (std::uint32_t k : keys)
      scratch[start[(k >> shift) & (digits - 1)]++] = k;
    keys.swap(scratch);
  }
}

} // namespace

Avalanches::Avalanches(const BedLayout& l, const AvalancheSettings& s)
    : layout_(l), settings_(s), limit_x_(s.tan_dynamic * l.dx), limit_y_(s.tan_dynamic * l.dy) {
  const std::size_t nx = l.nx, ny = l.ny, cells = nx * ny;
  if (4 * cells >= std::numeric_limits<Index>::max()) // touching_ holds 4 entries a cell
    throw std::length_error("Avalanches: the bed has too many cells");
  auto add_run = [&](std::size_t a0, std::size_t b0, std::size_t count, double limit) {
    runs_.push_back({Index(pairs_.size()), Index(a0), Index(b0), Index(count), limit,
                     limit / s.tan_dynamic, 0.0});
    for (std::size_t i = 0; i < count; ++i)
      pairs_.push_back({Index(a0 + i), Index(b0 + i)});
  };
  for (std::size_t j = 0; j < ny; ++j) {
    add_run(j * nx, j * nx + 1, nx - 1, limit_x_);
    if (l.periodic_x) // the pair across the ring's seam
      add_run(j * nx + nx - 1, j * nx, 1, limit_x_);
  }
  first_y_ = first_colour_1_ = Index(pairs_.size());
  if (ny > 1) {
    const std::size_t y_rows = l.periodic_y ? ny : ny - 1;
    for (int colour : {0, 1}) {
      if (colour == 1)
        first_colour_1_ = Index(pairs_.size());
      for (std::size_t j = 0; j < y_rows; ++j)
        if (colour_across_rows(j, ny) == colour)
          add_run(j * nx, ((j + 1) % ny) * nx, nx, limit_y_);
    }
    giving_.assign(cells, 0.0);
    proposed_.reserve(pairs_.size() - first_y_);
  }
  touching_start_.assign(cells + 1, 0);
  for (const Pair& p : pairs_) {
    ++touching_start_[p.a + 1];
    ++touching_start_[p.b + 1];
  }
  for (std::size_t c = 0; c < cells; ++c)
    touching_start_[c + 1] += touching_start_[c];
  touching_.resize(touching_start_[cells]);
  std::vector<Index> filled(touching_start_.begin(), touching_start_.end() - 1);
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    touching_[filled[pairs_[k].a]++] = Index(k);
    touching_[filled[pairs_[k].b]++] = Index(k);
  }
  queued_.assign(pairs_.size(), 0);
  line_moved_.assign(ny, 0.0);
  active_.reserve(pairs_.size());
  next_.reserve(pairs_.size());
  while ((std::size_t(1) << pair_bits_) < pairs_.size())
    ++pair_bits_;
}

double Avalanches::steepest(std::span<const double> h) {
  // The largest drop of each run, then one division: dividing by a positive spacing keeps the
  // order, so this is exactly the largest of the pairs' slopes.
  // Runs are independent: they go over the run's threads.
  parallel_for(runs_.size(), [&](std::size_t k) {
    Run& r = runs_[k];
    const double *a = h.data() + r.a0, *b = h.data() + r.b0;
    r.largest_drop = largest_of(r.count, [a, b](std::size_t i) { return std::abs(b[i] - a[i]); });
  });
  double slope = 0.0;
  for (const Run& r : runs_)
    slope = std::max(slope, r.largest_drop / r.spacing);
  return slope;
}

void Avalanches::queue_neighbours(const Pair& p) {
  for (Index cell : {p.a, p.b})
    for (Index t = touching_start_[cell]; t < touching_start_[cell + 1]; ++t) {
      const Index k = touching_[t];
      if (!queued_[k]) {
        queued_[k] = 1;
        next_.push_back(k);
      }
    }
}

// Gauss-Seidel along the rows: each exchange sees the ones before it.
double Avalanches::exchange_in_order(Range pairs, bool forward, std::span<double> h,
                                     std::span<const double> floor) {
  double moved = 0.0;
  for (std::size_t idx = 0; idx < pairs.size(); ++idx) {
    const Pair& p = pairs_[pairs[forward ? idx : pairs.size() - 1 - idx]];
    const double m = exchange(h[p.a], h[p.b], floor[p.a], floor[p.b], limit_x_);
    moved += m;
    if (m > 1e-9 * limit_x_)
      queue_neighbours(p);
  }
  return moved;
}

// Jacobi over one colour: every exchange is worked out from the same heights, and a cell that
// gives to two neighbours shares what it has above the floor between them. For pairs that share
// no cell this is exchange() pair by pair.
double Avalanches::exchange_at_once(Range pairs, std::span<double> h,
                                    std::span<const double> floor) {
  proposed_.resize(pairs.size()); // within the capacity reserved for every y pair
  for (std::size_t idx = 0; idx < pairs.size(); ++idx) {
    const Pair& p = pairs_[pairs[idx]];
    const double drop = h[p.a] - h[p.b], excess = std::abs(drop) - limit_y_;
    proposed_[idx] = excess > 0.0 ? std::copysign(0.5 * excess, drop) : 0.0; // > 0: a gives
    giving_[drop > 0.0 ? p.a : p.b] += std::abs(proposed_[idx]);
  }
  double moved = 0.0;
  for (std::size_t idx = 0; idx < pairs.size(); ++idx) {
    const Pair& p = pairs_[pairs[idx]];
    const std::size_t giver = proposed_[idx] > 0.0 ? p.a : p.b;
    const double available = std::max(0.0, h[giver] - floor[giver]);
    const double share = giving_[giver] > available ? available / giving_[giver] : 1.0;
    proposed_[idx] *= share;
  }
  for (std::size_t idx = 0; idx < pairs.size(); ++idx) {
    const Pair& p = pairs_[pairs[idx]];
    giving_[p.a] = giving_[p.b] = 0.0;
    h[p.a] -= proposed_[idx];
    h[p.b] += proposed_[idx];
    moved += std::abs(proposed_[idx]);
    if (std::abs(proposed_[idx]) > 1e-9 * limit_y_)
      queue_neighbours(p);
  }
  return moved;
}

AvalancheReport Avalanches::relax(std::span<double> h, std::span<const double> floor) {
  AvalancheReport report;
  report.max_slope = steepest(h);
  if (report.max_slope <= settings_.tan_static)
    return report;
  // Each row's faces first go straight to the lines the exchanges along x converge to (rows do
  // not interact there, so they go over the threads); what is left (pairs across rows, faces
  // held by the floor) goes to the exchanges.
  const std::size_t nx = layout_.nx;
  // A row's pairs along x are its first runs (the row, then its seam on a ring); a row none of
  // whose pairs steepest() found beyond the drop has no face to relax.
  const std::size_t runs_per_row = layout_.periodic_x ? 2 : 1;
  parallel_for(layout_.ny, [&](std::size_t j) {
    line_moved_[j] = 0.0;
    bool steep = false;
    for (std::size_t k = j * runs_per_row; k < (j + 1) * runs_per_row; ++k)
      steep = steep || runs_[k].largest_drop > runs_[k].limit;
    if (steep)
      line_moved_[j] = relax_row_to_lines(h.subspan(j * nx, nx), floor.subspan(j * nx, nx),
                                          limit_x_, layout_.periodic_x)
                           .moved;
  });
  for (double m : line_moved_)
    report.moved += m;
  report.sweeps = 1;
  if (report.moved > 0.0) // the lines changed the bed: the runs' largest drops anew
    steepest(h);
  // Only pairs next to an exchange of the previous sweep can still be too steep, so each sweep
  // visits those (sorted, so sweeps alternate direction over the same order). Stop when every
  // slope is within a relative 1e-9 of the dynamic angle. The first sweep's pairs come from the
  // runs that have a pair steeper than the dynamic angle (steepest() found their largest drop).
  active_.clear();
  for (const Run& r : runs_) {
    if (!(r.largest_drop > r.limit))
      continue;
    for (Index i = 0; i < r.count; ++i)
      if (std::abs(h[r.b0 + i] - h[r.a0 + i]) > r.limit)
        active_.push_back(r.first + i);
  }
  for (int sweep = 1; sweep <= settings_.max_sweeps && !active_.empty(); ++sweep) {
    ++report.sweeps;
    const bool forward = sweep % 2 == 1; // alternate so sand runs down either side
    next_.clear();
    const Range all(active_);
    const auto y0 = std::lower_bound(all.begin(), all.end(), first_y_) - all.begin();
    const auto y1 = std::lower_bound(all.begin(), all.end(), first_colour_1_) - all.begin();
    const Range along_x = all.subspan(0, std::size_t(y0));
    const Range colour_0 = all.subspan(std::size_t(y0), std::size_t(y1 - y0));
    const Range colour_1 = all.subspan(std::size_t(y1));
    if (forward) {
      report.moved += exchange_in_order(along_x, true, h, floor);
      report.moved += exchange_at_once(colour_0, h, floor);
      report.moved += exchange_at_once(colour_1, h, floor);
    } else {
      report.moved += exchange_at_once(colour_1, h, floor);
      report.moved += exchange_at_once(colour_0, h, floor);
      report.moved += exchange_in_order(along_x, false, h, floor);
    }
    for (Index k : next_)
      queued_[k] = 0;
    radix_sort(next_, active_, pair_bits_); // this sweep's list is spent: the sort's scratch
    active_.swap(next_);
  }
  report.max_slope = steepest(h);
  return report;
}

AvalancheReport relax_avalanches(std::span<double> h, std::span<const double> floor, double dx,
                                 bool periodic, const AvalancheSettings& s) {
  Avalanches a({h.size(), 1, dx, 0.0, periodic, false}, s);
  return a.relax(h, floor);
}

} // namespace dunes
