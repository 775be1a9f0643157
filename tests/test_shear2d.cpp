// The full 3D shear kernel (physics.md §2.4): it reduces to the 1D kernel for a bed uniform in
// y, and over a round hill tau_y pushes outwards, symmetric about the hill's axis.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dunes/physics/shear.hpp"
#include "dunes/physics/shear2d.hpp"

using namespace dunes;

namespace {
ShearKernel2D geometrical(std::size_t nx, std::size_t ny, double dx, double dy, bool periodic) {
  return ShearKernel2D(
      nx, ny, dx, dy, periodic,
      [](double kx, double ky) { return geometrical_symbol(kx, ky, 5.0, 0.6); }, false);
}
} // namespace

TEST(ShearKernel2D, UniformInYIsTheOneDimensionalKernel) {
  const std::size_t nx = 128, ny = 8;
  const double dx = 0.01, dy = 0.02;
  for (bool periodic : {true, false}) {
    ShearKernel2D full = geometrical(nx, ny, dx, dy, periodic);
    ShearKernel one(nx, dx, periodic, 5.0, 0.6, 1, false);
    std::vector<double> row(nx), h(nx * ny), tx(nx * ny), ty(nx * ny), t1(nx);
    for (std::size_t i = 0; i < nx; ++i)
      row[i] = 0.05 * std::exp(-std::pow((static_cast<double>(i) - 60.0) / 9.0, 2));
    for (std::size_t j = 0; j < ny; ++j)
      std::copy(row.begin(), row.end(), h.begin() + j * nx);
    full.perturbation(h, tx, ty);
    one.perturbation(row, t1);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        EXPECT_NEAR(tx[j * nx + i], t1[i], 1e-13);
        EXPECT_NEAR(ty[j * nx + i], 0.0, 1e-13);
      }
  }
}

TEST(ShearKernel2D, RoundHillDeflectsTheStressOutwards) {
  const std::size_t nx = 128, ny = 128;
  const double d = 0.01;
  ShearKernel2D full = geometrical(nx, ny, d, d, true);
  std::vector<double> h(nx * ny), tx(nx * ny), ty(nx * ny);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i)
      h[j * nx + i] = 0.05 * std::exp(-(std::pow((static_cast<double>(i) - 64.0) / 8.0, 2) +
                                        std::pow((static_cast<double>(j) - 64.0) / 8.0, 2)));
  full.perturbation(h, tx, ty);
  // Upwind of the crest, on the flank at y > centre, tau_y points away from the axis (+y), and
  // the mirror cell at y < centre has the opposite value.
  const std::size_t i = 58, up = 70, down = 58;
  EXPECT_GT(ty[up * nx + i], 0.1);   // diverging around the hill's front
  EXPECT_LT(ty[up * nx + 70], -0.1); // converging in its lee
  EXPECT_NEAR(ty[up * nx + i], -ty[down * nx + i], 1e-12);
  EXPECT_NEAR(ty[64 * nx + i], 0.0, 1e-12); // on the axis
  EXPECT_NEAR(tx[up * nx + i], tx[down * nx + i], 1e-12);
}
