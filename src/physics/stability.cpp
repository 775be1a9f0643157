#include "dunes/physics/stability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace dunes {

namespace {
using cplx = std::complex<double>;
constexpr cplx I{0.0, 1.0};
} // namespace

cplx omega_continuous(const LinearBed& bed, double k) {
  const double a = bed.A;
  const double b = bed.A * bed.B - bed.slope_term;
  const double ak = std::abs(k);
  // §6.1 for k > 0; omega(-k) = -conj(omega(k)).
  const cplx w = bed.Q_tau * ak * ak * (a + I * b) / (1.0 + I * ak * bed.L_sat);
  return k >= 0.0 ? w : -std::conj(w);
}

double neutral_wavelength(const LinearBed& bed) {
  const double a = bed.A;
  const double b = bed.A * bed.B - bed.slope_term;
  if (!(a > 0.0 && b > 0.0))
    return std::numeric_limits<double>::infinity();
  return 2.0 * std::numbers::pi * bed.L_sat * a / b;
}

cplx omega_discrete(const LinearBed& bed, double k, double dx, double beta) {
  return omega_discrete(bed, bed.A * std::abs(k) + I * bed.A * bed.B * k, k, dx, beta);
}

cplx omega_discrete(const LinearBed& bed, cplx shear_symbol, double k, double dx, double beta) {
  const cplx z = std::exp(-I * k * dx);
  const cplx slope_symbol = I * std::sin(k * dx) / dx; // central difference
  const cplx S = bed.Q_tau * (shear_symbol - slope_symbol * bed.slope_term);
  // Face flux q_{i+1/2} = (1 - beta) q_{i-1/2} + beta q_s,i; Exner -(1 - z) q / dx.
  return -I * (1.0 - z) * beta * S / (dx * (1.0 - (1.0 - beta) * z));
}

cplx omega_continuous(const LinearBed3D& bed, cplx tau_x, cplx tau_y, double kx, double ky) {
  const LinearBed& b = bed.streamwise;
  // Both parts of the saturated flux relax along x; the lateral slope flux -D dh/dy does not.
  const cplx saturated = kx * b.Q_tau * (tau_x - I * kx * b.slope_term) + ky * bed.q_s0 * tau_y;
  return saturated / (1.0 + I * kx * b.L_sat) - I * bed.diffusivity * ky * ky;
}

cplx omega_discrete(const LinearBed3D& bed, cplx tau_x, cplx tau_y, double kx, double ky, double dx,
                    double dy, double beta) {
  const cplx z = std::exp(-I * kx * dx);
  const cplx relaxed = beta / (1.0 - (1.0 - beta) * z); // face i + 1/2 over q_s of cell i
  const cplx lateral_at_cells = 0.5 * (1.0 + z) * relaxed * bed.q_s0 * tau_y;
  const double central = std::sin(ky * dy) / dy;
  const double second = (2.0 - 2.0 * std::cos(ky * dy)) / (dy * dy);
  return omega_discrete(bed.streamwise, tau_x, kx, dx, beta) + central * lateral_at_cells -
         I * bed.diffusivity * second;
}

double spectral_radius(const LinearBed& bed, std::size_t n, double dx, double beta) {
  double r = 0.0;
  const double dk = 2.0 * std::numbers::pi / (static_cast<double>(n) * dx);
  for (std::size_t m = 1; m <= n / 2; ++m)
    r = std::max(r, std::abs(omega_discrete(bed, dk * static_cast<double>(m), dx, beta)));
  return r;
}

cplx ssprk3_amplification(cplx z) {
  return 1.0 + z + z * z / 2.0 + z * z * z / 6.0;
}

} // namespace dunes
