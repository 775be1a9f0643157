#pragma once
// The largest of many values, as a step bound or a convergence scale needs it: exactly what a
// running std::max from 0 gives (NaNs are passed over alike, and -0 never replaces 0), but in
// four independent chains, so that a long loop is not bound by the latency of each comparison.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>

#include "dunes/base/parallel.hpp"

namespace dunes {

namespace detail {
// max(0, value(begin), ..., value(end-1)), in four chains.
template <class Value> double largest_in(std::size_t begin, std::size_t end, Value value) {
  double m0 = 0.0, m1 = 0.0, m2 = 0.0, m3 = 0.0;
  std::size_t i = begin;
  for (; i + 4 <= end; i += 4) {
    m0 = std::max(m0, value(i));
    m1 = std::max(m1, value(i + 1));
    m2 = std::max(m2, value(i + 2));
    m3 = std::max(m3, value(i + 3));
  }
  for (; i < end; ++i)
    m0 = std::max(m0, value(i));
  return std::max(std::max(m0, m1), std::max(m2, m3));
}
} // namespace detail

// max(0, value(0), ..., value(n-1)). A long one is split over the run's threads: the largest of
// the ranges' largest is the same value in any order (every chain starts from +0, so -0 never
// wins, and a NaN is passed over in every chain).
template <class Value> double largest_of(std::size_t n, Value value) {
  constexpr std::size_t worth_threads = std::size_t(1) << 15;
  if (n < worth_threads || worker_threads() <= 1 || in_parallel_loop())
    return detail::largest_in(0, n, value);
  std::array<double, 64> of_range{};
  const std::size_t ranges = std::min<std::size_t>(of_range.size(), worker_threads());
  parallel_for(ranges, [&](std::size_t r) {
    of_range[r] =
        detail::largest_in(range_start(n, ranges, r), range_start(n, ranges, r + 1), value);
  });
  double m = 0.0;
  for (std::size_t r = 0; r < ranges; ++r)
    m = std::max(m, of_range[r]);
  return m;
}

// max(0, v...).
inline double largest(std::span<const double> v) {
  return largest_of(v.size(), [v](std::size_t i) { return v[i]; });
}

// max(0, |v|...).
inline double largest_magnitude(std::span<const double> v) {
  return largest_of(v.size(), [v](std::size_t i) { return std::abs(v[i]); });
}

} // namespace dunes
