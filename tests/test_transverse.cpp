// Transverse transport between slices: conservation, its exact discrete symbol (the y part of
// V10, physics.md §6.4), walls, and the flux-proportional law.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "dunes/physics/stability.hpp"
#include "dunes/physics/transverse.hpp"

using namespace dunes;

namespace {
constexpr std::size_t nx = 3, ny = 32;
constexpr double dy = 0.01;
} // namespace

TEST(Transverse, CosineDecaysAtTheDiscreteRate) {
  // h = cos(ky y): dh/dt = -D (2 - 2 cos(ky dy)) / dy^2 h, which tends to -D ky^2.
  const TransverseSettings s{TransverseLaw::linear, 2e-4, 0.0, dy, true};
  const double ky = 2 * M_PI * 3 / (ny * dy);
  std::vector<double> h(nx * ny), flux(nx * ny, 0.0), qy((ny + 1) * nx), rate(nx * ny, 0.0);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i)
      h[j * nx + i] = std::cos(ky * (static_cast<double>(j) + 0.5) * dy);
  transverse_fluxes(h, flux, nx, s, qy);
  add_transverse_tendency(qy, nx, dy, rate);
  const double symbol = -s.diffusivity * (2 - 2 * std::cos(ky * dy)) / (dy * dy);
  for (std::size_t k = 0; k < h.size(); ++k)
    EXPECT_NEAR(rate[k], symbol * h[k], 1e-12);
  // Second order: the relative gap to -D ky^2 is at most (ky dy)^2 / 12.
  EXPECT_LE(std::abs(symbol / (-s.diffusivity * ky * ky) - 1.0), std::pow(ky * dy, 2) / 12.0);
}

TEST(Transverse, ConservesSandWithWallsAndOnARing) {
  for (bool periodic : {true, false}) {
    const TransverseSettings s{TransverseLaw::flux_proportional, 0.0, 0.1, dy, periodic};
    std::vector<double> h(nx * ny), flux(nx * ny), qy((ny + 1) * nx), rate(nx * ny, 0.0);
    for (std::size_t k = 0; k < h.size(); ++k) {
      h[k] = 0.01 * std::sin(0.37 * static_cast<double>(k)) + 0.02;
      flux[k] = 1e-4 * (1.0 + std::cos(0.11 * static_cast<double>(k)));
    }
    transverse_fluxes(h, flux, nx, s, qy);
    add_transverse_tendency(qy, nx, dy, rate);
    EXPECT_NEAR(std::accumulate(rate.begin(), rate.end(), 0.0), 0.0, 1e-15);
    if (!periodic)
      for (std::size_t i = 0; i < nx; ++i) {
        EXPECT_EQ(qy[i], 0.0);
        EXPECT_EQ(qy[ny * nx + i], 0.0);
      }
  }
}

TEST(Transverse, FluxProportionalDiffusivityFollowsTheFlux) {
  const TransverseSettings s{TransverseLaw::flux_proportional, 0.0, 0.5, dy, false};
  const std::vector<double> flux{1e-4, -3e-4, 2e-4};
  EXPECT_DOUBLE_EQ(largest_diffusivity(flux, s), 1.5e-4);
  // The step limit keeps the fastest transverse mode, -4 D/dy^2, inside SSP-RK3's region.
  const double dt = transverse_stable_step(1.5e-4, dy);
  EXPECT_LE(std::abs(ssprk3_amplification(-4.0 * 1.5e-4 / (dy * dy) * dt)), 1.0);
  EXPECT_GT(std::abs(ssprk3_amplification(-4.0 * 1.5e-4 / (dy * dy) * dt * 1.05)), 1.0);
}
