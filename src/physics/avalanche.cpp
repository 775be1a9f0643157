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

} // namespace

Avalanches::Avalanches(const BedLayout& l, const AvalancheSettings& s) : layout_(l), settings_(s) {
  const std::size_t nx = l.nx, ny = l.ny;
  const std::size_t x_pairs = l.periodic_x ? nx : nx - 1;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < x_pairs; ++i)
      pairs_.push_back({j * nx + i, j * nx + (i + 1) % nx, s.tan_dynamic * l.dx});
  if (ny > 1) {
    const std::size_t y_rows = l.periodic_y ? ny : ny - 1;
    for (std::size_t j = 0; j < y_rows; ++j)
      for (std::size_t i = 0; i < nx; ++i)
        pairs_.push_back({j * nx + i, ((j + 1) % ny) * nx + i, s.tan_dynamic * l.dy});
  }
  touching_.resize(nx * ny);
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    touching_[pairs_[k].a].push_back(k);
    touching_[pairs_[k].b].push_back(k);
  }
  queued_.assign(pairs_.size(), 0);
}

double Avalanches::steepest(std::span<const double> h) const {
  double m = 0.0;
  for (const Pair& p : pairs_)
    m = std::max(m, std::abs(h[p.b] - h[p.a]) / (p.limit / settings_.tan_dynamic));
  return m;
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
    for (std::size_t idx = 0; idx < active_.size(); ++idx) {
      const Pair& p = pairs_[forward ? active_[idx] : active_[active_.size() - 1 - idx]];
      const double m = exchange(h[p.a], h[p.b], floor[p.a], floor[p.b], p.limit);
      report.moved += m;
      if (m <= 1e-9 * p.limit)
        continue;
      for (std::size_t cell : {p.a, p.b})
        for (std::size_t k : touching_[cell])
          if (!queued_[k]) {
            queued_[k] = 1;
            next_.push_back(k);
          }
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
