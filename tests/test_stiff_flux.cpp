// The linearly implicit flux solve of a Rosenbrock-W stage (physics/stiff_flux.hpp): a Fourier
// mode of the face fluxes is divided by 1 + i g dt omega_d(k), a uniform flux stays uniform, an
// open bed keeps its influx, and every row is solved as it would be alone.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstring>
#include <numbers>
#include <vector>

#include "dunes/physics/stiff_flux.hpp"

using namespace dunes;
using cplx = std::complex<double>;

namespace {
const LinearBed unit_bed{6.0, 0.4, 1.0, 0.01, 0.4};
constexpr double beta = 0.2, Q_tau = 3e-5, g_dt = 40.0;

std::vector<double> mode_faces(std::size_t nx, double dx, int mode, double phase) {
  std::vector<double> q(nx + 1);
  const double k = 2.0 * std::numbers::pi * mode / (static_cast<double>(nx) * dx);
  for (std::size_t j = 0; j <= nx; ++j)
    q[j] = std::cos(k * static_cast<double>(j) * dx + phase);
  return q;
}
} // namespace

TEST(StiffFlux, AFaceModeOfARingIsDividedByOnePlusIGammaDtOmega) {
  const std::size_t nx = 64;
  const double dx = 0.0025;
  StiffFluxSolve solve(nx, 1, dx, true);
  solve.set_bed(unit_bed, beta);
  for (int mode : {1, 5, 20, 32}) {
    std::vector<double> q = mode_faces(nx, dx, mode, 0.3);
    solve.solve(q, Q_tau, g_dt);
    const double k = 2.0 * std::numbers::pi * mode / (static_cast<double>(nx) * dx);
    LinearBed bed = unit_bed;
    bed.Q_tau = Q_tau;
    const cplx factor = 1.0 / (1.0 + g_dt * cplx(0.0, 1.0) * omega_discrete(bed, k, dx, beta));
    // A mode at the Nyquist frequency is real: only the real part of its factor acts.
    const cplx used = mode == 32 ? cplx(factor.real(), 0.0) : factor;
    double worst = 0.0;
    for (std::size_t j = 0; j <= nx; ++j) {
      const double expected =
          (used * std::exp(cplx(0.0, k * static_cast<double>(j) * dx + 0.3))).real();
      worst = std::max(worst, std::abs(q[j] - expected));
    }
    EXPECT_LT(worst, 1e-13) << "mode " << mode;
    EXPECT_LT(std::abs(factor), 1.0) << "mode " << mode; // a decaying mode is damped
    EXPECT_EQ(q[nx], q[0]);                              // the ring's one face
  }
}

TEST(StiffFlux, AUniformFluxStaysUniformOnARingAndOnAnOpenBed) {
  for (bool periodic : {true, false}) {
    StiffFluxSolve solve(48, 1, 0.002, periodic);
    solve.set_bed(unit_bed, beta);
    std::vector<double> q(49, 2.5e-5);
    solve.solve(q, Q_tau, g_dt);
    for (double f : q)
      EXPECT_NEAR(f, 2.5e-5, 1e-18) << (periodic ? "ring" : "open");
  }
}

TEST(StiffFlux, AnOpenBedKeepsTheInfluxOfItsUpwindFace) {
  StiffFluxSolve solve(40, 1, 0.002, false);
  solve.set_bed(unit_bed, beta);
  std::vector<double> q = mode_faces(40, 0.002, 3, 0.2), before = q;
  q[0] = before[0] = 0.5;
  solve.solve(q, Q_tau, g_dt);
  EXPECT_EQ(q[0], 0.5);
  EXPECT_GT(std::abs(q[20] - before[20]), 1e-3); // the rest is solved
}

TEST(StiffFlux, AZeroStepLeavesTheFluxesAsTheyAre) {
  StiffFluxSolve solve(32, 1, 0.002, false);
  solve.set_bed(unit_bed, beta);
  std::vector<double> q = mode_faces(32, 0.002, 3, 0.0), before = q;
  solve.solve(q, Q_tau, 0.0);
  EXPECT_EQ(q, before);
}

TEST(StiffFlux, EveryRowIsSolvedAsItWouldBeAlone) {
  // Five rows: a chunk of four and a chunk of one, on an open bed (the even extension).
  const std::size_t nx = 40, rows = 5;
  const double dx = 0.002;
  StiffFluxSolve together(nx, rows, dx, false), alone(nx, 1, dx, false);
  together.set_bed(unit_bed, beta);
  alone.set_bed(unit_bed, beta);
  std::vector<double> all;
  std::vector<std::vector<double>> single;
  for (std::size_t r = 0; r < rows; ++r) {
    std::vector<double> row =
        mode_faces(nx, dx, static_cast<int>(r + 1), 0.1 * static_cast<double>(r));
    row[0] += 0.5; // an inflow at the boundary face
    all.insert(all.end(), row.begin(), row.end());
    alone.solve(row, Q_tau, g_dt);
    single.push_back(row);
  }
  together.solve(all, Q_tau, g_dt);
  for (std::size_t r = 0; r < rows; ++r)
    EXPECT_EQ(0,
              std::memcmp(all.data() + r * (nx + 1), single[r].data(), (nx + 1) * sizeof(double)))
        << "row " << r;
}
