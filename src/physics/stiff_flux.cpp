#include "dunes/physics/stiff_flux.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>

#include "dunes/base/parallel.hpp"
#include "dunes/physics/shear.hpp"

namespace dunes {

namespace {
// Rows per chunk of the transforms, as the shear kernels have them (the threads' pieces).
constexpr std::size_t rows_per_chunk = 4;

std::size_t transform_size(std::size_t nx, bool periodic) {
  return periodic ? nx : 2 * nx;
}
} // namespace

StiffFluxSolve::StiffFluxSolve(std::size_t nx, std::size_t rows, double dx, bool periodic)
    : nx_(nx), rows_(rows), n_fft_(transform_size(nx, periodic)), periodic_(periodic), dx_(dx),
      transforms_(n_fft_, rows, rows_per_chunk, false), i_omega_(n_fft_ / 2 + 1, 0.0) {}

void StiffFluxSolve::set_bed(const LinearBed& unit_bed, double beta) {
  LinearBed bed = unit_bed;
  bed.Q_tau = 1.0;
  if (beta == beta_ && bed == bed_)
    return;
  bed_ = bed;
  beta_ = beta;
  const double dk = 2.0 * std::numbers::pi / (static_cast<double>(n_fft_) * dx_);
  // FFTW's forward transform has the e^{-ikx} sign: mode m of the spectrum is n_fft times the
  // coefficient of e^{+i k_m x}, whose tendency is -i omega_d(k_m) (§6.3).
  for (std::size_t m = 0; m < i_omega_.size(); ++m)
    i_omega_[m] = std::complex<double>(0.0, 1.0) *
                  omega_discrete(bed, dk * static_cast<double>(m), dx_, beta);
}

void StiffFluxSolve::solve(std::span<double> faces, double Q_tau, double g_dt) {
  if (faces.size() < rows_ * (nx_ + 1))
    throw std::invalid_argument("StiffFluxSolve: fewer faces than the rows have");
  const double scale = g_dt * Q_tau;
  if (scale == 0.0)
    return;
  parallel_for(transforms_.chunks(), [&](std::size_t c) { solve_chunk(c, faces, scale); });
}

void StiffFluxSolve::solve_chunk(std::size_t chunk, std::span<double> faces, double scale) {
  const std::size_t per_chunk = transforms_.rows_per_chunk();
  const std::size_t first = chunk * per_chunk, count = std::min(per_chunk, rows_ - first);
  double* const real = transforms_.real();
  for (std::size_t r = 0; r < count; ++r) {
    const double* row = faces.data() + (first + r) * (nx_ + 1);
    double* out = real + (first + r) * n_fft_;
    std::copy(row, row + nx_, out);
    if (!periodic_) // faces nx, nx - 1, ..., 1: the even extension about both ends
      std::reverse_copy(row + 1, row + nx_ + 1, out + nx_);
  }
  transforms_.forward(chunk);
  const std::size_t n_modes = i_omega_.size();
  const double norm = 1.0 / static_cast<double>(n_fft_);
  for (std::size_t r = 0; r < count; ++r) {
    std::complex<double>* spec = transforms_.spectrum() + (first + r) * n_modes;
    for (std::size_t m = 0; m < n_modes; ++m) {
      // norm / d with d = 1 + scale i omega, as norm conj(d) / |d|^2 (no library division)
      const double re = 1.0 + scale * i_omega_[m].real(), im = scale * i_omega_[m].imag();
      const double f = norm / (re * re + im * im);
      spec[m] = finite_product(spec[m], {f * re, -f * im});
    }
  }
  transforms_.backward(chunk);
  for (std::size_t r = 0; r < count; ++r) {
    double* row = faces.data() + (first + r) * (nx_ + 1);
    const double* in = real + (first + r) * n_fft_;
    // An open bed's upwind face carries the flux that enters (the scene's influx): it stays.
    std::copy(in + (periodic_ ? 0 : 1), in + nx_, row + (periodic_ ? 0 : 1));
    row[nx_] = periodic_ ? row[0] : in[nx_];
  }
}

} // namespace dunes
