#include "dunes/physics/avalanche.hpp"

#include <algorithm>
#include <cmath>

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

} // namespace

Avalanches::Avalanches(const BedLayout& l, const AvalancheSettings& s) : layout_(l), settings_(s) {
  const std::size_t nx = l.nx, ny = l.ny;
  const std::size_t x_pairs = l.periodic_x ? nx : nx - 1;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < x_pairs; ++i)
      pairs_.push_back({j * nx + i, j * nx + (i + 1) % nx, s.tan_dynamic * l.dx});
  first_y_ = first_colour_1_ = pairs_.size();
  if (ny > 1) {
    const std::size_t y_rows = l.periodic_y ? ny : ny - 1;
    for (int colour : {0, 1}) {
      if (colour == 1)
        first_colour_1_ = pairs_.size();
      for (std::size_t j = 0; j < y_rows; ++j)
        if (colour_across_rows(j, ny) == colour)
          for (std::size_t i = 0; i < nx; ++i)
            pairs_.push_back({j * nx + i, ((j + 1) % ny) * nx + i, s.tan_dynamic * l.dy});
    }
  }
  touching_.resize(nx * ny);
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    touching_[pairs_[k].a].push_back(k);
    touching_[pairs_[k].b].push_back(k);
  }
  queued_.assign(pairs_.size(), 0);
  giving_.assign(nx * ny, 0.0);
}

double Avalanches::steepest(std::span<const double> h) const {
  double m = 0.0;
  for (const Pair& p : pairs_)
    m = std::max(m, std::abs(h[p.b] - h[p.a]) / (p.limit / settings_.tan_dynamic));
  return m;
}

void Avalanches::queue_neighbours(const Pair& p) {
  for (std::size_t cell : {p.a, p.b})
    for (std::size_t k : touching_[cell])
      if (!queued_[k]) {
        queued_[k] = 1;
        next_.push_back(k);
      }
}

// Gauss-Seidel along the rows: each exchange sees the ones before it.
double Avalanches::exchange_in_order(Range pairs, bool forward, std::span<double> h,
                                     std::span<const double> floor) {
  double moved = 0.0;
  for (std::size_t idx = 0; idx < pairs.size(); ++idx) {
    const Pair& p = pairs_[pairs[forward ? idx : pairs.size() - 1 - idx]];
    const double m = exchange(h[p.a], h[p.b], floor[p.a], floor[p.b], p.limit);
    moved += m;
    if (m > 1e-9 * p.limit)
      queue_neighbours(p);
  }
  return moved;
}

// Jacobi over one colour: every exchange is worked out from the same heights, and a cell that
// gives to two neighbours shares what it has above the floor between them. For pairs that share
// no cell this is exchange() pair by pair.
double Avalanches::exchange_at_once(Range pairs, std::span<double> h,
                                    std::span<const double> floor) {
  proposed_.resize(pairs.size());
  for (std::size_t idx = 0; idx < pairs.size(); ++idx) {
    const Pair& p = pairs_[pairs[idx]];
    const double drop = h[p.a] - h[p.b], excess = std::abs(drop) - p.limit;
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
    if (std::abs(proposed_[idx]) > 1e-9 * p.limit)
      queue_neighbours(p);
  }
  return moved;
}

AvalancheReport Avalanches::relax(std::span<double> h, std::span<const double> floor) {
  AvalancheReport report;
  report.max_slope = steepest(h);
  if (report.max_slope <= settings_.tan_static)
    return report;
  // Only pairs next to an exchange of the previous sweep can still be too steep, so each sweep
  // visits those (sorted, so sweeps alternate direction over the same order). Stop when every
  // slope is within a relative 1e-9 of the dynamic angle.
  active_.clear();
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    if (std::abs(h[pairs_[k].b] - h[pairs_[k].a]) > pairs_[k].limit)
      active_.push_back(k);
  for (report.sweeps = 1; report.sweeps <= settings_.max_sweeps && !active_.empty();
       ++report.sweeps) {
    const bool forward = report.sweeps % 2 == 1; // alternate so sand runs down either side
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
    for (std::size_t k : next_)
      queued_[k] = 0;
    std::sort(next_.begin(), next_.end());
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
