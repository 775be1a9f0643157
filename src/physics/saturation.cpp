#include "dunes/physics/saturation.hpp"

#include <algorithm>
#include <cmath>

namespace dunes {

double relaxation_weight(const SaturationSettings& s) {
  const double eps = s.cells_per_length;
  return s.scheme == SaturationScheme::exponential ? -std::expm1(-eps) : eps / (1.0 + eps);
}

namespace {

// One upwind sweep from q[0]; returns d q[n] / d q[0] (the sweep is affine in q[0] as long as
// no cell switches between its erosion and deposition branches).
double sweep(std::span<const double> q_sat, std::span<const double> cover, double beta, double ramp,
             std::span<double> q) {
  double slope = 1.0;
  const std::size_t n = q_sat.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double q_in = q[i];
    double w = beta;
    if (q_sat[i] > q_in && cover[i] < ramp) // erosion on a thin cover fades out (§4.4)
      w *= std::max(0.0, cover[i]) / ramp;
    q[i + 1] = q_in + w * (q_sat[i] - q_in);
    slope *= 1.0 - w;
  }
  return slope;
}

} // namespace

void relax_flux(std::span<const double> q_sat, std::span<const double> cover,
                const SaturationSettings& s, bool periodic, double influx, std::span<double> q) {
  const std::size_t n = q_sat.size();
  const double beta = relaxation_weight(s);
  const double ramp = std::max(s.erosion_ramp, 1e-300);
  if (!periodic) {
    q[0] = influx;
    sweep(q_sat, cover, beta, ramp, q);
    return;
  }
  // A ring without sand carries no flux. (Over bare floor every constant flux up to q_s is a
  // fixed point of the sweep, since erosion is off there; the one the loop below would pick is
  // the saturated flux, sand moving round a ring that holds none.)
  if (std::none_of(cover.begin(), cover.end(), [](double c) { return c > 0.0; })) {
    std::fill(q.begin(), q.end(), 0.0);
    return;
  }
  double scale = 0.0;
  for (double v : q_sat)
    scale = std::max(scale, std::abs(v));
  q[0] = q_sat[n - 1]; // the flux leaving the last cell is close to its saturated value
  for (int pass = 0; pass < 6; ++pass) {
    const double gain = sweep(q_sat, cover, beta, ramp, q);
    const double mismatch = q[n] - q[0];
    if (std::abs(mismatch) <= 1e-15 * scale || gain >= 1.0 - 1e-14)
      break;
    q[0] += mismatch / (1.0 - gain);
  }
  q[0] = q[n]; // one face: the ring's sand budget closes to round-off
}

} // namespace dunes
