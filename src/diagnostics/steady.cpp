#include "dunes/diagnostics/steady.hpp"

#include <algorithm>
#include <cmath>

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
  std::size_t first = begin; // the oldest sample inside the trailing window
  for (std::size_t last = begin; last < n; ++last) {
    while (times[last] - times[first] > c.window)
      ++first;
    if (times[last] - from < c.window || last - first < 2)
      continue; // the window must be covered by samples of this phase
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
