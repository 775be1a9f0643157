// V3 of physics.md §11: relaxation of the flux towards a step in q_s.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "dunes/physics/saturation.hpp"

using namespace dunes;

namespace {
// Largest error of the face fluxes against q = Q (1 - exp(-x/L)) for q(0) = 0.
double step_error(SaturationScheme scheme, std::size_t n, double dx, double L) {
  const double Q = 2.0e-4;
  std::vector<double> q_sat(n, Q), cover(n, 1.0), q(n + 1);
  relax_flux(q_sat, cover, {dx / L, scheme, 1e-3}, false, 0.0, q);
  double worst = 0.0;
  for (std::size_t j = 0; j <= n; ++j) {
    const double x = static_cast<double>(j) * dx;
    worst = std::max(worst, std::abs(q[j] - Q * (1.0 - std::exp(-x / L))) / Q);
  }
  return worst;
}
} // namespace

TEST(V3, ExponentialIntegratorIsExactForPiecewiseConstantSaturation) {
  std::printf(
      "V3: exponential integrator, max relative error %.2e (dx = L/25), %.2e (dx = L/2.5)\n",
      step_error(SaturationScheme::exponential, 400, 0.5e-3, 12.65e-3),
      step_error(SaturationScheme::exponential, 40, 5e-3, 12.65e-3));
  EXPECT_LT(step_error(SaturationScheme::exponential, 400, 0.5e-3, 12.65e-3), 1e-14);
  EXPECT_LT(step_error(SaturationScheme::exponential, 40, 5e-3, 12.65e-3), 1e-14);
}

TEST(V3, ImplicitUpwindConvergesAtFirstOrder) {
  const double L = 12.65e-3, domain = 0.2;
  double previous = 0.0;
  for (std::size_t n : {100, 200, 400, 800}) {
    const double e =
        step_error(SaturationScheme::implicit_upwind, n, domain / static_cast<double>(n), L);
    std::printf("V3: implicit upwind, dx = L_sat/%.2f: max relative error %.3e\n",
                L * static_cast<double>(n) / domain, e);
    if (previous > 0.0) {
      const double order = std::log2(previous / e);
      EXPECT_NEAR(order, 1.0, 0.08) << "n = " << n;
    }
    previous = e;
  }
  EXPECT_LT(previous, 0.01);
}

TEST(Saturation, RingIsClosedExactlyWithoutSpinUp) {
  // On a ring the inflow at face 0 is whatever the ring sends round: q[0] = q[n], and the
  // flux field solves the relaxation everywhere, including the first cells.
  const std::size_t n = 64;
  const double eps = 0.3;
  std::vector<double> q_sat(n), cover(n, 1.0), q(n + 1);
  for (std::size_t i = 0; i < n; ++i)
    q_sat[i] = 1.0 + 0.5 * std::sin(2.0 * M_PI * static_cast<double>(i) / n);
  for (auto scheme : {SaturationScheme::exponential, SaturationScheme::implicit_upwind}) {
    const SaturationSettings s{eps, scheme, 1e-3};
    relax_flux(q_sat, cover, s, true, 0.0, q);
    EXPECT_EQ(q[0], q[n]);
    const double beta = relaxation_weight(s);
    for (std::size_t i = 0; i < n; ++i)
      EXPECT_NEAR(q[i + 1], q[i] + beta * (q_sat[i] - q[i]), 1e-14);
  }
}

TEST(Saturation, NoErosionOnBareFloor) {
  // Sand enters a bare stretch: the flux may deposit but never erodes the floor (§4.4).
  const std::size_t n = 50;
  std::vector<double> q_sat(n, 1.0), cover(n, 0.0), q(n + 1);
  for (std::size_t i = 0; i < 10; ++i)
    cover[i] = 1.0;
  relax_flux(q_sat, cover, {0.5, SaturationScheme::exponential, 1e-3}, false, 0.0, q);
  EXPECT_GT(q[10], 0.9);
  for (std::size_t j = 11; j <= n; ++j)
    EXPECT_EQ(q[j], q[10]);
  // And deposition does go on there when the saturated flux drops.
  std::fill(q_sat.begin() + 20, q_sat.end(), 0.0);
  relax_flux(q_sat, cover, {0.5, SaturationScheme::exponential, 1e-3}, false, 0.0, q);
  EXPECT_LT(q[30], 0.1 * q[20]);
}
