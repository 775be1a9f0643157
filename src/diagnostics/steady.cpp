#include "dunes/diagnostics/steady.hpp"

#include <algorithm>
#include <cmath>

namespace dunes {

namespace {

// Whether samples [first, last] of f all lie within tol (relative) of `reference`.
bool in_band(const std::vector<double>& f, std::size_t first, std::size_t last, double tol,
             double reference) {
  for (std::size_t i = first; i <= last; ++i)
    if (!(std::abs(f[i] - reference) <= tol * std::abs(reference)))
      return false;
  return true;
}

} // namespace

std::optional<Plateau> find_plateau(std::span<const double> times,
                                    std::span<const std::vector<double>> series,
                                    const SteadyCriterion& c, double from) {
  const std::size_t n = times.size();
  std::size_t begin = 0;
  while (begin < n && times[begin] < from)
    ++begin;
  std::size_t first = begin; // the oldest sample inside the trailing window
  for (std::size_t last = begin; last < n; ++last) {
    while (times[last] - times[first] > c.window)
      ++first;
    if (times[last] - from < c.window || last - first < 2)
      continue; // the window must be covered by samples of this phase
    // The reference value: the mean over the newest quarter of the window, the best estimate
    // of where the series settles (a mean over the whole window would lag a relaxation).
    std::size_t recent = last;
    while (recent > first && times[last] - times[recent - 1] <= 0.25 * c.window)
      --recent;
    bool steady = true;
    std::vector<double> means;
    for (const auto& f : series) {
      double mean = 0.0;
      for (std::size_t i = recent; i <= last; ++i)
        mean += f[i];
      mean /= static_cast<double>(last - recent + 1);
      steady = steady && in_band(f, first, last, c.tolerance, mean);
      means.push_back(mean);
    }
    if (!steady)
      continue;
    // Reach back while every series stays in its band.
    std::size_t start = first;
    while (start > begin) {
      bool inside = true;
      for (std::size_t k = 0; k < series.size(); ++k)
        inside =
            inside && std::abs(series[k][start - 1] - means[k]) <= c.tolerance * std::abs(means[k]);
      if (!inside)
        break;
      --start;
    }
    return Plateau{times[last], times[start]};
  }
  return std::nullopt;
}

} // namespace dunes
