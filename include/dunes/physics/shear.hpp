#pragma once
// Bed shear stress perturbation of the minimal model, physics.md §2.1:
//   tau_hat1(k) = A (|k| + i B k) h_s(k),   flow in +x,
// for one profile or for a batch of slices (rows along x, stored one after another). The
// transforms are FFTW real transforms whose plans and buffers are made once here and reused by
// every call; a batch of rows goes chunk by chunk through one plan (physics/transforms.hpp), the
// chunks split over the run's threads. A ring uses its period as is; an open domain is
// zero-padded (§10.2).
#include <complex>
#include <cstddef>
#include <span>
#include <vector>

#include "dunes/physics/transforms.hpp"

namespace dunes {

// z w for finite factors: the product std::complex gives, without its recovery of infinite
// parts from NaN (a call per mode that keeps the symbol loops from vectorising).
inline std::complex<double> finite_product(std::complex<double> z, std::complex<double> w) {
  return {z.real() * w.real() - z.imag() * w.imag(), z.real() * w.imag() + z.imag() * w.real()};
}

// Length of the transform along x: the ring itself, or an open domain zero-padded to the next
// power of two of at least 2 nx (§10.2).
std::size_t padded_transform_size(std::size_t nx, bool periodic);

class ShearKernel {
public:
  // `rows` slices of nx cells of size dx (m); `periodic` false pads each row to at least 2 nx
  // (a power of two). `measure_plans` lets FFTW time candidate algorithms (slower to plan,
  // maybe faster to run), but the algorithm it picks, and so the round-off, can differ from one
  // process to the next; the default estimated plans make every run bitwise reproducible.
  ShearKernel(std::size_t nx, double dx, bool periodic, double A, double B, std::size_t rows = 1,
              bool measure_plans = false);

  // Dimensionless perturbation tau_hat1 of the surface seen by the flow h_s (m), flow in +x,
  // for every row. Each row's reference level (its mean on a ring, the mean of its two ends on
  // an open domain) is removed first, since a uniform level exerts no stress perturbation.
  void perturbation(std::span<const double> surface, std::span<double> tau_hat1);

  std::size_t transform_size() const { return n_fft_; }

private:
  // The rows' chunk: its reference levels removed into the transform's buffer, transformed,
  // multiplied by the symbol and transformed back into tau_hat1.
  void perturbation_of_chunk(std::size_t chunk, std::span<const double> surface,
                             std::span<double> tau_hat1);
  std::size_t nx_, rows_;
  std::size_t n_fft_;
  bool periodic_;
  std::vector<std::complex<double>> symbol_; // A(|k| + iBk) / n_fft for k >= 0
  RowTransforms transforms_;
};

// Total stress from the perturbation, physics.md §2.1: tau = tau0 (1 + tau_hat1), clipped at 0,
// and 0 inside a separation bubble (§3). `tau` holds tau_hat1 on entry (in place: no buffer).
void total_shear_stress(double tau0, std::span<const unsigned char> in_bubble,
                        std::span<double> tau);

} // namespace dunes
