#include "dunes/diagnostics/central_slice.hpp"

#include <algorithm>
#include <cmath>

namespace dunes {

CentralSlice::CentralSlice(std::size_t nx, std::size_t ny, double dy, double centre,
                           double band_width)
    : nx_(nx), first_(0), count_(ny), mean_(nx) {
  if (ny <= 1) {
    count_ = 1;
    return;
  }
  const auto middle = static_cast<std::size_t>(
      std::clamp(std::floor(centre / dy), 0.0, static_cast<double>(ny - 1)));
  std::size_t lo = middle, hi = middle;
  auto centre_of = [&](std::size_t j) { return (static_cast<double>(j) + 0.5) * dy; };
  while (lo > 0 && std::abs(centre_of(lo - 1) - centre) <= 0.5 * band_width)
    --lo;
  while (hi + 1 < ny && std::abs(centre_of(hi + 1) - centre) <= 0.5 * band_width)
    ++hi;
  first_ = lo;
  count_ = hi - lo + 1;
}

std::span<const double> CentralSlice::profile(std::span<const double> field) {
  if (count_ == 1)
    return field.subspan(first_ * nx_, nx_);
  std::fill(mean_.begin(), mean_.end(), 0.0);
  for (std::size_t j = first_; j < first_ + count_; ++j)
    for (std::size_t i = 0; i < nx_; ++i)
      mean_[i] += field[j * nx_ + i];
  for (double& v : mean_)
    v /= static_cast<double>(count_);
  return mean_;
}

} // namespace dunes
