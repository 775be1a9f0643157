#pragma once
// Bed shear stress perturbation of the minimal model, physics.md §2.1:
//   tau_hat1(k) = A (|k| + i B k) h_s(k),   flow in +x.
// The transform is a pair of FFTW real transforms whose plans and buffers are made once here and
// reused by every call. A ring uses its period as is; an open domain is zero-padded (§10.2).
#include <complex>
#include <cstddef>
#include <span>
#include <vector>

namespace dunes {

class ShearKernel1D {
public:
  // nx cells of size dx (m); `periodic` false pads to at least 2 nx (a power of two).
  // `measure_plans` lets FFTW time candidate algorithms (slower to plan, faster to run).
  ShearKernel1D(std::size_t nx, double dx, bool periodic, double A, double B,
                bool measure_plans = true);
  ~ShearKernel1D();
  ShearKernel1D(const ShearKernel1D&) = delete;
  ShearKernel1D& operator=(const ShearKernel1D&) = delete;

  // Dimensionless perturbation tau_hat1(x) of the surface seen by the flow h_s (m), flow in +x.
  // The surface's reference level (mean on a ring, mean of its two ends on an open domain) is
  // removed first, since a uniform level exerts no stress perturbation.
  void perturbation(std::span<const double> surface, std::span<double> tau_hat1);

  std::size_t transform_size() const { return n_fft_; }

private:
  std::size_t nx_;
  std::size_t n_fft_;
  bool periodic_;
  std::vector<std::complex<double>> symbol_; // A(|k| + iBk) / n_fft for k >= 0
  double* real_ = nullptr;                   // fftw_malloc'd, n_fft
  std::complex<double>* spectrum_ = nullptr; // fftw_malloc'd, n_fft/2+1
  void* forward_ = nullptr;                  // fftw_plan
  void* backward_ = nullptr;                 // fftw_plan
};

// Total stress from the perturbation, physics.md §2.1: tau = tau0 (1 + tau_hat1), clipped at 0,
// and 0 inside a separation bubble (§3).
void total_shear_stress(double tau0, std::span<const double> tau_hat1,
                        std::span<const unsigned char> in_bubble, std::span<double> tau);

} // namespace dunes
