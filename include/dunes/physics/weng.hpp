#pragma once
// The full 2D shear kernel of Weng et al. (1991) as used by the KSH/Duran codes, physics.md §2.2,
// with the coefficients evaluated mode by mode (L = 1/|kx|), flow in +x, e^{+ik.x} convention:
//   tau_hat_x = h (kx^2/|k|) (2/U^2) [-1 + (2 ln(l/z0) + |k|^2/kx^2) sigma K1(2 sigma)/K0(2 sigma)]
//   tau_hat_y = h (kx ky/|k|) (2/U^2) 2 sqrt(2) sigma K1(2 sqrt(2) sigma)
//   sigma = sqrt(i L kx z0 / l),  U = ln(l/z0) / ln(h_m/z0),
// with the inner layer (l/L) ln(l/z0) = 2 kappa^2 and the middle layer (h_m/L) sqrt(ln(h_m/z0)) = 1
// solved exactly. For a bed uniform in y it is a 1D kernel A(k)(|k| + i B(k) k) whose A and B
// are those of the table in §2.3.
#include <complex>

#include "dunes/physics/shear2d.hpp"

namespace dunes {

// K0(z) and K1(z), the modified Bessel functions of the second kind, for complex z with
// Re z > 0 and |z| below about 4 (ascending series, Abramowitz & Stegun 9.6.11/9.6.13).
struct BesselK01 {
  std::complex<double> k0, k1;
};
BesselK01 bessel_k0_k1(std::complex<double> z);

// The heights of §2.2's layers over a length L, both over z0: l/z0 and h_m/z0, and U(l).
struct WengLayers {
  double inner_over_z0;  // l / z0
  double middle_over_z0; // h_m / z0
  double velocity_ratio; // U(l) = ln(l/z0) / ln(h_m/z0)
};
// L/z0 below 10 is raised to 10, as in CDM, so that the layers stay above the roughness.
WengLayers weng_layers(double length_over_z0);

// Both components of the symbol at wavenumbers kx >= 0, ky (1/m) for the roughness length z0
// (m). Zero at kx = 0, where L = 1/|kx| has no value and a bed varying only across the flow
// leaves the streamwise flow unperturbed at this order.
ShearSymbol weng_symbol(double kx, double ky, double z0);

} // namespace dunes
