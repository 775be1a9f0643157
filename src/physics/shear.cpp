#include "dunes/physics/shear.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dunes/base/parallel.hpp"
#include "dunes/base/vectorised.hpp"

namespace dunes {

std::size_t padded_transform_size(std::size_t nx, bool periodic) {
  if (periodic)
    return nx;
  std::size_t n = 1;
  while (n < 2 * nx)
    n <<= 1;
  return n;
}

// Rows are transformed four at a time (or all of them, if fewer): the chunks of the threads.
constexpr std::size_t rows_per_chunk = 4;

ShearKernel::ShearKernel(std::size_t nx, double dx, bool periodic, double A, double B,
                         std::size_t rows, bool measure_plans)
    : nx_(nx), rows_(rows), n_fft_(padded_transform_size(nx, periodic)), periodic_(periodic),
      transforms_(n_fft_, rows, rows_per_chunk, measure_plans) {
  // FFTW's forward transform has the e^{-ikx} sign, so the spectrum is n_fft times the
  // coefficient of e^{+ikx} of physics.md's convention; the 1/n_fft goes into the symbol.
  const std::size_t n_modes = n_fft_ / 2 + 1;
  symbol_.resize(n_modes);
  const double dk = 2.0 * std::numbers::pi / (static_cast<double>(n_fft_) * dx);
  for (std::size_t m = 0; m < n_modes; ++m) {
    const double k = dk * static_cast<double>(m);
    symbol_[m] = A * std::complex<double>(k, B * k) / static_cast<double>(n_fft_);
  }
}

void ShearKernel::perturbation(std::span<const double> surface, std::span<double> tau_hat1) {
  if (surface.size() != nx_ * rows_ || tau_hat1.size() != nx_ * rows_)
    throw std::invalid_argument("ShearKernel: field size differs from the grid");
  parallel_for(transforms_.chunks(),
               [&](std::size_t chunk) { perturbation_of_chunk(chunk, surface, tau_hat1); });
}

void ShearKernel::perturbation_of_chunk(std::size_t chunk, std::span<const double> surface,
                                        std::span<double> tau_hat1) {
  const std::size_t per_chunk = transforms_.rows_per_chunk();
  const std::size_t first = chunk * per_chunk, count = std::min(per_chunk, rows_ - first);
  // Each row's reference level. On a ring it is the row's mean, summed in order; four rows are
  // summed side by side, so that their chains of additions overlap.
  constexpr std::size_t side_by_side = 4;
  static_assert(rows_per_chunk == side_by_side, "a chunk's rows are summed side by side");
  std::array<double, side_by_side> level{};
  const double* rows = surface.data() + first * nx_;
  if (!periodic_) // the mean of the row's two ends
    for (std::size_t k = 0; k < count; ++k)
      level[k] = 0.5 * (rows[k * nx_] + rows[k * nx_ + nx_ - 1]);
  else if (count == side_by_side)
    for (std::size_t i = 0; i < nx_; ++i)
      for (std::size_t k = 0; k < side_by_side; ++k)
        level[k] += rows[k * nx_ + i];
  else
    for (std::size_t k = 0; k < count; ++k)
      for (std::size_t i = 0; i < nx_; ++i)
        level[k] += rows[k * nx_ + i];
  double* const real = transforms_.real();
  for (std::size_t k = 0; k < count; ++k) {
    if (periodic_)
      level[k] /= static_cast<double>(nx_);
    const double* row = rows + k * nx_;
    double* out = real + (first + k) * n_fft_;
    for (std::size_t i = 0; i < nx_; ++i)
      out[i] = row[i] - level[k];
    std::fill(out + nx_, out + n_fft_, 0.0);
  }

  transforms_.forward(chunk);
  const std::size_t n_modes = symbol_.size();
  std::complex<double>* const spectrum = transforms_.spectrum() + first * n_modes;
  const std::complex<double>* const symbol = symbol_.data();
  vectorised([=]() DUNES_INLINED {
    for (std::size_t r = 0; r < count; ++r) {
      std::complex<double>* spec = spectrum + r * n_modes;
      for (std::size_t m = 0; m < n_modes; ++m)
        spec[m] = finite_product(spec[m], symbol[m]);
    }
  });
  transforms_.backward(chunk);
  for (std::size_t r = 0; r < count; ++r)
    std::copy(real + (first + r) * n_fft_, real + (first + r) * n_fft_ + nx_,
              tau_hat1.begin() + (first + r) * nx_);
}

void total_shear_stress(double tau0, std::span<const unsigned char> in_bubble,
                        std::span<double> tau) {
  vectorised([=]() DUNES_INLINED {
    for (std::size_t i = 0; i < tau.size(); ++i) {
      const double t = tau0 * (1.0 + tau[i]);
      const double positive = t > 0.0 ? t : 0.0; // std::max(0, t) as a select that vectorises
      tau[i] = in_bubble[i] ? 0.0 : positive;
    }
  });
}

} // namespace dunes
