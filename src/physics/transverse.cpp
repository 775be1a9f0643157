#include "dunes/physics/transverse.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dunes {

namespace {
// Diffusivity at a y-face from the cells on either side (m^2/s).
double face_diffusivity(const TransverseSettings& s, double flux_a, double flux_b) {
  if (s.law == TransverseLaw::linear)
    return s.diffusivity;
  return s.deflection * 0.5 * (std::abs(flux_a) + std::abs(flux_b));
}
} // namespace

void transverse_fluxes(std::span<const double> h, std::span<const double> flux, std::size_t nx,
                       const TransverseSettings& s, std::span<double> qy) {
  const std::size_t ny = h.size() / nx;
  const double inv_dy = 1.0 / s.dy;
  for (std::size_t j = 1; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t a = (j - 1) * nx + i, b = j * nx + i;
      qy[j * nx + i] = -face_diffusivity(s, flux[a], flux[b]) * (h[b] - h[a]) * inv_dy;
    }
  for (std::size_t i = 0; i < nx; ++i) {
    double wrap = 0.0;
    if (s.periodic && ny > 1) {
      const std::size_t a = (ny - 1) * nx + i, b = i;
      wrap = -face_diffusivity(s, flux[a], flux[b]) * (h[b] - h[a]) * inv_dy;
    }
    qy[i] = wrap;
    qy[ny * nx + i] = wrap;
  }
}

void add_transverse_tendency(std::span<const double> qy, std::size_t nx, double dy,
                             std::span<double> dhdt) {
  const std::size_t ny = dhdt.size() / nx;
  const double inv_dy = 1.0 / dy;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i)
      dhdt[j * nx + i] -= (qy[(j + 1) * nx + i] - qy[j * nx + i]) * inv_dy;
}

double largest_diffusivity(std::span<const double> flux, const TransverseSettings& s) {
  if (s.law == TransverseLaw::linear)
    return s.diffusivity;
  double q = 0.0;
  for (double v : flux)
    q = std::max(q, std::abs(v));
  return s.deflection * q;
}

double transverse_stable_step(double diffusivity, double dy) {
  if (!(diffusivity > 0.0))
    return std::numeric_limits<double>::infinity();
  return 2.51 * dy * dy / (4.0 * diffusivity);
}

} // namespace dunes
