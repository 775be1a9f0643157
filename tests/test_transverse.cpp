// Transverse transport between slices: conservation, its exact discrete symbol (the y part of
// V10, physics.md §6.4), walls, and the flux-proportional law.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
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

namespace {
// The limit as its formulas read, face by face: each cell's factor from divisions, then every
// face scaled by its donor's.
std::vector<double> limited_as_written(const std::vector<double>& h,
                                       const std::vector<double>& floor,
                                       const std::vector<double>& qx, double dx, double dt,
                                       std::size_t n, std::size_t rows, double spacing,
                                       std::vector<double> qy) {
  std::vector<double> factor(n * rows);
  for (std::size_t j = 0; j < rows; ++j)
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t c = j * n + i, f = j * (n + 1) + i;
      const double budget = std::max(0.0, h[c] - floor[c] + (qx[f] - qx[f + 1]) * (dt / dx));
      const double out = std::max(0.0, -qy[c]) + std::max(0.0, qy[c + n]);
      const double wanted = out * (dt / spacing);
      factor[c] = wanted > budget ? (1.0 - 1e-12) * budget / wanted : 1.0;
    }
  for (std::size_t j = 0; j <= rows; ++j)
    for (std::size_t i = 0; i < n; ++i) {
      double& v = qy[j * n + i];
      if (v == 0.0)
        continue;
      long donor = v > 0.0 ? long(j) - 1 : long(j);
      if (donor < 0)
        donor = long(rows) - 1;
      if (donor >= long(rows))
        donor = 0;
      v *= factor[static_cast<std::size_t>(donor) * n + i];
    }
  return qy;
}
} // namespace

TEST(Transverse, OutflowLimitEqualsItsFormulasBitForBitAndKeepsCellsAboveTheFloor) {
  const std::size_t n = 37, rows = 12;
  const double dx = 2e-3, dt = 0.7;
  for (bool periodic : {true, false}) {
    const TransverseSettings s{TransverseLaw::linear, 0.0, 0.0, dy, periodic};
    std::vector<double> h(n * rows), floor(n * rows), qx(rows * (n + 1)), qy((rows + 1) * n);
    for (std::size_t k = 0; k < h.size(); ++k) {
      const double phase = static_cast<double>(k);
      floor[k] = k % 5 == 0 ? 0.0 : 1e-3 * std::sin(0.3 * phase);
      // Bare cells, cells with a hair of sand and cells with plenty, in no order.
      const int kind = static_cast<int>(k % 7);
      h[k] = floor[k] + (kind == 0 ? 0.0 : kind < 3 ? 1e-9 * phase : 1e-4 * (1.0 + phase));
    }
    for (std::size_t k = 0; k < qx.size(); ++k)
      qx[k] = 1e-6 * std::sin(1.7 * static_cast<double>(k));
    for (std::size_t k = 0; k < qy.size(); ++k)
      qy[k] = k % 11 == 0 ? 0.0 : 2e-6 * std::cos(0.9 * static_cast<double>(k));
    if (!periodic)
      for (std::size_t i = 0; i < n; ++i)
        qy[i] = qy[rows * n + i] = 0.0;
    else
      for (std::size_t i = 0; i < n; ++i)
        qy[rows * n + i] = qy[i];
    const auto expected = limited_as_written(h, floor, qx, dx, dt, n, rows, dy, qy);
    std::vector<double> limited = qy, share(n * rows);
    limit_transverse_outflow(h, floor, qx, dx, dt, n, s, limited, share);
    std::size_t scaled = 0;
    for (std::size_t k = 0; k < qy.size(); ++k) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(limited[k]), std::bit_cast<std::uint64_t>(expected[k]))
          << k;
      scaled += limited[k] != qy[k];
    }
    EXPECT_GT(scaled, 20u); // the case exercises the limit
    // No cell gives more than its cover and streamwise inflow.
    for (std::size_t j = 0; j < rows; ++j)
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t c = j * n + i, f = j * (n + 1) + i;
        const double budget = std::max(0.0, h[c] - floor[c] + dt * (qx[f] - qx[f + 1]) / dx);
        const double out = std::max(0.0, -limited[c]) + std::max(0.0, limited[c + n]);
        EXPECT_LE(out * dt / dy, budget * (1.0 + 1e-15) + 1e-300) << c;
      }
  }
}
