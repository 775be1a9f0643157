#pragma once
// The full 3D shear kernel with constant coefficients, physics.md §2.4 (the "geometrical" form
// of the Weng-type kernel of §2.2), flow in +x:
//   tau_hat_x(k) = A (1 + i B sgn kx) (kx^2 / |k|) h_s(k),
//   tau_hat_y(k) = (A / 2) (1 + i B sgn kx) (kx ky / |k|) h_s(k),
// on a bed of ny x nx cells, periodic in y (a walled domain is treated as periodic here) and
// periodic or zero-padded in x. For a bed uniform in y, tau_hat_x is the 1D kernel of §2.1 and
// tau_hat_y vanishes. Plans and buffers are made once.
#include <complex>
#include <cstddef>
#include <span>
#include <vector>

namespace dunes {

class ShearKernel2D {
public:
  ShearKernel2D(std::size_t nx, std::size_t ny, double dx, double dy, bool periodic_x, double A,
                double B, bool measure_plans = true);
  ~ShearKernel2D();
  ShearKernel2D(const ShearKernel2D&) = delete;
  ShearKernel2D& operator=(const ShearKernel2D&) = delete;

  // Both components of the perturbation for the surface h_s (m); its mean level is removed.
  void perturbation(std::span<const double> surface, std::span<double> tau_hat_x,
                    std::span<double> tau_hat_y);

private:
  std::size_t nx_, ny_, n_fft_x_;
  bool periodic_;
  std::vector<std::complex<double>> symbol_x_, symbol_y_; // (ny, n_fft_x/2+1), over n_fft
  double* real_ = nullptr;
  std::complex<double>* spectrum_ = nullptr;
  std::complex<double>* spectrum_y_ = nullptr;
  void* forward_ = nullptr;
  void* backward_ = nullptr;
  void* backward_y_ = nullptr;
};

} // namespace dunes
