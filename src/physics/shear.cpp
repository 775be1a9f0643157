#include "dunes/physics/shear.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dunes {

namespace {
std::size_t padded_size(std::size_t nx, bool periodic) {
  if (periodic)
    return nx;
  std::size_t n = 1;
  while (n < 2 * nx)
    n <<= 1;
  return n;
}
} // namespace

ShearKernel1D::ShearKernel1D(std::size_t nx, double dx, bool periodic, double A, double B,
                             bool measure_plans)
    : nx_(nx), n_fft_(padded_size(nx, periodic)), periodic_(periodic) {
  const std::size_t n_modes = n_fft_ / 2 + 1;
  real_ = static_cast<double*>(fftw_malloc(sizeof(double) * n_fft_));
  spectrum_ = reinterpret_cast<std::complex<double>*>(fftw_malloc(sizeof(fftw_complex) * n_modes));
  if (!real_ || !spectrum_)
    throw std::bad_alloc();
  const int n = static_cast<int>(n_fft_);
  auto* spec = reinterpret_cast<fftw_complex*>(spectrum_);
  const unsigned flags = measure_plans ? FFTW_MEASURE : FFTW_ESTIMATE;
  forward_ = fftw_plan_dft_r2c_1d(n, real_, spec, flags);
  backward_ = fftw_plan_dft_c2r_1d(n, spec, real_, flags);
  if (!forward_ || !backward_)
    throw std::runtime_error("FFTW could not plan the shear transform");

  // FFTW's forward transform has the e^{-ikx} sign, so the spectrum is n_fft times the
  // coefficient of e^{+ikx} of physics.md's convention; the 1/n_fft goes into the symbol.
  symbol_.resize(n_modes);
  const double dk = 2.0 * std::numbers::pi / (static_cast<double>(n_fft_) * dx);
  for (std::size_t m = 0; m < n_modes; ++m) {
    const double k = dk * static_cast<double>(m);
    symbol_[m] = A * std::complex<double>(k, B * k) / static_cast<double>(n_fft_);
  }
}

ShearKernel1D::~ShearKernel1D() {
  fftw_destroy_plan(static_cast<fftw_plan>(forward_));
  fftw_destroy_plan(static_cast<fftw_plan>(backward_));
  fftw_free(real_);
  fftw_free(spectrum_);
}

void ShearKernel1D::perturbation(std::span<const double> surface, std::span<double> tau_hat1) {
  if (surface.size() != nx_ || tau_hat1.size() != nx_)
    throw std::invalid_argument("ShearKernel1D: field size differs from the grid");
  double level = 0.0;
  if (periodic_) {
    for (double h : surface)
      level += h;
    level /= static_cast<double>(nx_);
  } else {
    level = 0.5 * (surface.front() + surface.back());
  }
  for (std::size_t i = 0; i < nx_; ++i)
    real_[i] = surface[i] - level;
  std::fill(real_ + nx_, real_ + n_fft_, 0.0);

  fftw_execute(static_cast<fftw_plan>(forward_));
  const std::size_t n_modes = symbol_.size();
  for (std::size_t m = 0; m < n_modes; ++m)
    spectrum_[m] *= symbol_[m];
  fftw_execute(static_cast<fftw_plan>(backward_));
  std::copy(real_, real_ + nx_, tau_hat1.begin());
}

void total_shear_stress(double tau0, std::span<const double> tau_hat1,
                        std::span<const unsigned char> in_bubble, std::span<double> tau) {
  for (std::size_t i = 0; i < tau.size(); ++i)
    tau[i] = in_bubble[i] ? 0.0 : std::max(0.0, tau0 * (1.0 + tau_hat1[i]));
}

} // namespace dunes
