#include "dunes/diagnostics/steady.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

namespace dunes {

namespace {

// Whether f lies within tol (relative) of `reference` (never when f is not a number).
bool within(double f, double reference, double tol) {
  return std::abs(f - reference) <= tol * std::abs(reference);
}

// Whether samples [first, last] of f all lie within tol (relative) of `reference`.
bool in_band(const std::vector<double>& f, std::size_t first, std::size_t last, double tol,
             double reference) {
  for (std::size_t i = first; i <= last; ++i)
    if (!within(f[i], reference, tol))
      return false;
  return true;
}

// When f, straight between (t0, f0) and (t1, f1) with f1 in the band, enters the band around
// `reference`: t0 when f0 is inside already, t1 when f0 is not a number.
double band_entry(double f0, double f1, double t0, double t1, double reference, double tol) {
  if (within(f0, reference, tol))
    return t0;
  if (!std::isfinite(f0))
    return t1;
  const double edge = reference + std::copysign(tol * std::abs(reference), f0 - reference);
  const double theta = std::clamp((edge - f0) / (f1 - f0), 0.0, 1.0);
  return t0 + theta * (t1 - t0);
}

// The settled value of every series at sample `last`: its mean over the newest quarter of the
// window (not before `first`), the best estimate of where it settles (a mean over the whole
// window would lag a relaxation).
std::vector<double> settled_values(std::span<const double> times,
                                   std::span<const std::vector<double>> series,
                                   const SteadyCriterion& c, std::size_t first, std::size_t last) {
  std::size_t recent = last;
  while (recent > first && times[last] - times[recent - 1] <= 0.25 * c.window)
    --recent;
  std::vector<double> means;
  for (const auto& f : series) {
    double mean = 0.0;
    for (std::size_t i = recent; i <= last; ++i)
      mean += f[i];
    means.push_back(mean / static_cast<double>(last - recent + 1));
  }
  return means;
}

// The first sample from which every series stays in its band up to sample `from` (reaching back
// no further than `begin`).
std::size_t band_start(std::span<const std::vector<double>> series,
                       const std::vector<double>& means, double tol, std::size_t begin,
                       std::size_t from) {
  std::size_t start = from;
  while (start > begin) {
    bool inside = true;
    for (std::size_t k = 0; k < series.size(); ++k)
      inside = inside && within(series[k][start - 1], means[k], tol);
    if (!inside)
      break;
    --start;
  }
  return start;
}

// A quick and safe rejection of windows: for each series, prefix sums (for the settled means),
// prefix counts of non-numbers, and the window's largest and smallest values kept by monotone
// queues as the window slides forward. A window it rejects fails the exact check by more than
// the rounding of the sums; every other window goes to the exact check, so the plateau found is
// the one the exact scan alone would find, at a cost per window independent of its length.
class WindowFilter {
public:
  explicit WindowFilter(std::span<const std::vector<double>> series)
      : series_(series), prefix_(series.size()), highs_(series.size()), lows_(series.size()) {
    for (std::size_t k = 0; k < series.size(); ++k) {
      const auto& f = series[k];
      Prefix& p = prefix_[k];
      p.sum.assign(f.size() + 1, 0.0);
      p.nans.assign(f.size() + 1, 0);
      for (std::size_t i = 0; i < f.size(); ++i) {
        const bool number = std::isfinite(f[i]);
        p.sum[i + 1] = p.sum[i] + (number ? f[i] : 0.0);
        p.nans[i + 1] = p.nans[i] + (number ? 0 : 1);
      }
    }
  }

  // Whether the window [first, last], its newest quarter from `recent`, may be steady. `last`
  // grows by one from call to call and `first` never decreases.
  bool may_be_steady(std::size_t first, std::size_t last, std::size_t recent, double tol) {
    bool may = true;
    for (std::size_t k = 0; k < series_.size(); ++k) {
      const auto& f = series_[k];
      slide(highs_[k], f, first, last, [](double kept, double x) { return kept > x; });
      slide(lows_[k], f, first, last, [](double kept, double x) { return kept < x; });
      const Prefix& p = prefix_[k];
      if (!may || p.nans[last + 1] != p.nans[first]) { // a non-number is never in a band
        may = false;
        continue; // the queues still follow the window
      }
      const double mean =
          (p.sum[last + 1] - p.sum[recent]) / static_cast<double>(last - recent + 1);
      const double high = f[highs_[k].front()], low = f[lows_[k].front()];
      // The exact mean differs from this one by the rounding of the sums, far below this.
      const double slack = 1e-9 * (std::abs(p.sum[last + 1]) + std::abs(p.sum[recent])) /
                               static_cast<double>(last - recent + 1) +
                           1e-12 * (std::abs(high) + std::abs(low));
      const double band = tol * (std::abs(mean) + slack) + slack;
      may = high - mean <= band && mean - low <= band;
    }
    return may;
  }

private:
  struct Prefix {
    std::vector<double> sum;       // of the numbers before each sample
    std::vector<std::size_t> nans; // non-numbers before each sample
  };
  // The monotone queue of the window's extreme: sample `last` joins (a non-number never decides
  // it: windows with one are rejected by the counts), samples before `first` leave.
  template <class Above>
  static void slide(std::deque<std::size_t>& queue, const std::vector<double>& f, std::size_t first,
                    std::size_t last, Above above) {
    if (std::isfinite(f[last])) {
      while (!queue.empty() && !above(f[queue.back()], f[last]))
        queue.pop_back();
      queue.push_back(last);
    }
    while (!queue.empty() && queue.front() < first)
      queue.pop_front();
  }

  std::span<const std::vector<double>> series_;
  std::vector<Prefix> prefix_;
  std::vector<std::deque<std::size_t>> highs_, lows_;
};

std::size_t first_at_or_after(std::span<const double> times, double from) {
  std::size_t begin = 0;
  while (begin < times.size() && times[begin] < from)
    ++begin;
  return begin;
}

} // namespace

double band_fill(std::span<const double> times, std::span<const std::vector<double>> series,
                 const SteadyCriterion& c, double from) {
  const std::size_t begin = first_at_or_after(times, from);
  if (begin >= times.size() || !(c.window > 0.0))
    return 0.0;
  const std::size_t last = times.size() - 1;
  const auto means = settled_values(times, series, c, begin, last);
  const std::size_t start = band_start(series, means, c.tolerance, begin, last + 1);
  if (start > last)
    return 0.0; // the newest sample is outside its band
  return std::clamp((times[last] - times[start]) / c.window, 0.0, 1.0);
}

std::optional<Plateau> find_plateau(std::span<const double> times,
                                    std::span<const std::vector<double>> series,
                                    const SteadyCriterion& c, double from) {
  const std::size_t n = times.size();
  const std::size_t begin = first_at_or_after(times, from);
  std::size_t first = begin;  // the oldest sample inside the trailing window
  std::size_t recent = begin; // the oldest of its newest quarter (settled_values)
  WindowFilter filter(series);
  for (std::size_t last = begin; last < n; ++last) {
    while (times[last] - times[first] > c.window)
      ++first;
    while (recent < last && times[last] - times[recent] > 0.25 * c.window)
      ++recent;
    const bool may = filter.may_be_steady(first, last, std::max(recent, first), c.tolerance);
    if (times[last] - from < c.window || last - first < 2 || !may)
      continue; // the window must be covered by samples of this phase, and may be steady
    const std::vector<double> means = settled_values(times, series, c, first, last);
    bool steady = true;
    for (std::size_t k = 0; k < series.size(); ++k)
      steady = steady && in_band(series[k], first, last, c.tolerance, means[k]);
    if (!steady)
      continue;
    const std::size_t start = band_start(series, means, c.tolerance, begin, first);
    if (start == begin)
      return Plateau{times[last], times[start], times[start], 0.0};
    // The entry lies between the samples start - 1 (some series outside) and start (all inside).
    const double t0 = times[start - 1], t1 = times[start];
    double entry = t0;
    for (std::size_t k = 0; k < series.size(); ++k)
      entry = std::max(
          entry, band_entry(series[k][start - 1], series[k][start], t0, t1, means[k], c.tolerance));
    return Plateau{times[last], entry, t1, t1 - t0};
  }
  return std::nullopt;
}

} // namespace dunes
