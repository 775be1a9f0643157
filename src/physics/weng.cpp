#include "dunes/physics/weng.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dunes {

namespace {
constexpr double kappa = 0.4; // von Karman constant (§2.2)

// Newton's method for f(r) = 0 from r0 on r > 1, where the layer equations are increasing.
template <class F, class DF> double solve_increasing(F f, DF df, double r0) {
  double r = r0;
  for (int it = 0; it < 100; ++it) {
    const double step = f(r) / df(r);
    r = std::max(r - step, 0.5 * (r + 1.0)); // stay above 1, where ln r > 0
    if (std::abs(step) <= 1e-14 * r)
      break;
  }
  return r;
}
} // namespace

BesselK01 bessel_k0_k1(std::complex<double> z) {
  // K0 = -(ln(z/2) + gamma) I0 + sum_k H_k t^k/(k!)^2,
  // K1 = 1/z + ln(z/2) I1 - (z/4) sum_k (psi(k+1) + psi(k+2)) t^k/(k!(k+1)!),  t = z^2/4.
  const std::complex<double> t = 0.25 * z * z, log_half = std::log(0.5 * z);
  std::complex<double> i0 = 0.0, i1 = 0.0, s0 = 0.0, s1 = 0.0, term = 1.0; // term: t^k/(k!)^2
  double harmonic = 0.0, psi1 = -std::numbers::egamma, psi2 = 1.0 - std::numbers::egamma;
  for (int k = 0; k < 200; ++k) {
    const std::complex<double> term1 = term / double(k + 1); // t^k/(k!(k+1)!)
    i0 += term;
    i1 += term1;
    s0 += harmonic * term;
    s1 += (psi1 + psi2) * term1;
    if (std::abs(term) <= 1e-17 * std::abs(i0))
      break;
    harmonic += 1.0 / (k + 1);
    psi1 += 1.0 / (k + 1);
    psi2 += 1.0 / (k + 2);
    term *= t / double((k + 1) * (k + 1));
  }
  return {-(log_half + std::numbers::egamma) * i0 + s0,
          1.0 / z + log_half * 0.5 * z * i1 - 0.25 * z * s1};
}

WengLayers weng_layers(double length_over_z0) {
  const double big_l = std::max(length_over_z0, 10.0);
  const double c = 2.0 * kappa * kappa * big_l; // r ln r = 2 kappa^2 L/z0
  const double inner = solve_increasing([c](double r) { return r * std::log(r) - c; },
                                        [](double r) { return std::log(r) + 1.0; }, big_l);
  const double middle = solve_increasing( // m sqrt(ln m) = L/z0
      [big_l](double m) { return m * std::sqrt(std::log(m)) - big_l; },
      [](double m) { return std::sqrt(std::log(m)) + 0.5 / std::sqrt(std::log(m)); }, big_l);
  return {inner, middle, std::log(inner) / std::log(middle)};
}

ShearSymbol weng_symbol(double kx, double ky, double z0) {
  if (kx <= 0.0)
    return {0.0, 0.0};
  const double k2 = kx * kx + ky * ky, k = std::sqrt(k2);
  const WengLayers layers = weng_layers(1.0 / (kx * z0)); // L = 1/|kx|
  const double log_l = std::log(layers.inner_over_z0);
  const double gain = 2.0 / (layers.velocity_ratio * layers.velocity_ratio);
  // sigma = sqrt(i L kx z0 / l) = sqrt(i z0 / l) with the clamp on L/z0 kept: L kx = max(1, ...).
  const double l_kx = std::max(1.0, 10.0 * kx * z0);
  const std::complex<double> sigma =
      std::sqrt(std::complex<double>(0.0, l_kx / layers.inner_over_z0));
  const BesselK01 b = bessel_k0_k1(2.0 * sigma);
  const BesselK01 b_y = bessel_k0_k1(2.0 * std::numbers::sqrt2 * sigma);
  const std::complex<double> x =
      (kx * kx / k) * gain * (-1.0 + (2.0 * log_l + k2 / (kx * kx)) * sigma * b.k1 / b.k0);
  const std::complex<double> y = (kx * ky / k) * gain * 2.0 * std::numbers::sqrt2 * sigma * b_y.k1;
  return {x, y};
}

} // namespace dunes
