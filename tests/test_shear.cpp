// The shear kernel's batch of slices: each row gets exactly what a single-row kernel gives it;
// the product by the symbol.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <complex>
#include <cstdint>
#include <vector>

#include "dunes/physics/shear.hpp"

using namespace dunes;

TEST(ShearKernel, BatchOfRowsEqualsRowByRow) {
  const std::size_t nx = 96, rows = 5;
  const double dx = 0.01;
  for (bool periodic : {true, false}) {
    ShearKernel batch(nx, dx, periodic, 5.0, 0.6, rows);
    ShearKernel single(nx, dx, periodic, 5.0, 0.6, 1);
    std::vector<double> h(nx * rows), t(nx * rows), one(nx);
    for (std::size_t r = 0; r < rows; ++r) {
      const double shift = 40.0 + 3.0 * static_cast<double>(r);
      for (std::size_t i = 0; i < nx; ++i)
        h[r * nx + i] = 0.02 * (1.0 + 0.1 * static_cast<double>(r)) *
                        std::exp(-std::pow((static_cast<double>(i) - shift) / 8.0, 2));
    }
    batch.perturbation(h, t);
    for (std::size_t r = 0; r < rows; ++r) {
      single.perturbation(std::span<const double>(h).subspan(r * nx, nx), one);
      for (std::size_t i = 0; i < nx; ++i)
        EXPECT_NEAR(t[r * nx + i], one[i], 1e-15) << "row " << r << " cell " << i;
    }
  }
}

TEST(ShearKernel, UniformLevelExertsNoPerturbation) {
  ShearKernel k(64, 0.01, true, 5.0, 0.6, 2);
  std::vector<double> h(128, 0.3), t(128);
  k.perturbation(h, t);
  for (double v : t)
    EXPECT_NEAR(v, 0.0, 1e-15);
  EXPECT_EQ(ShearKernel(100, 0.01, false, 1, 0, 1, false).transform_size(), 256u);
}

TEST(Shear, FiniteProductIsTheComplexProductBitForBit) {
  const std::complex<double> factors[] = {{1.5, -2.25}, {1e-300, 3e300},  {-0.0, 7.0},
                                          {0.1, 0.2},   {-3.3e-5, 1.9e4}, {0.0, 0.0}};
  for (auto z : factors)
    for (auto w : factors) {
      const std::complex<double> expected = z * w, product = finite_product(z, w);
      EXPECT_EQ(std::bit_cast<std::uint64_t>(product.real()),
                std::bit_cast<std::uint64_t>(expected.real()));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(product.imag()),
                std::bit_cast<std::uint64_t>(expected.imag()));
    }
}
