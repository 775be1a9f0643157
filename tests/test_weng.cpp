// Weng's 2D shear kernel, physics.md §2.2: the Bessel functions against independent values, the
// 1D coefficients A and B it implies against the table of §2.3, the small-sigma limit, and the
// kernel on a bed uniform in y (tau_y = 0, tau_x the mode-by-mode 1D kernel).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <vector>

#include "dunes/physics/shear2d.hpp"
#include "dunes/physics/weng.hpp"

using namespace dunes;
using cplx = std::complex<double>;

TEST(Weng, BesselK0K1MatchIndependentValues) {
  // K0, K1 at real and complex points (values of an independent library, 16 digits).
  struct Case {
    cplx z, k0, k1;
  };
  const Case cases[] = {
      {1.0, 0.42102443824070834, 0.6019072301972346},
      {{0.3, 0.3},
       {1.0074195571070779, -0.696207782658556},
       {1.332796855869099, -1.7799637147610856}},
      {{0.05, 0.05},
       {2.7660702805432282, -0.7806914941021089},
       {9.898788271861397, -10.062067296647507}},
      {{2.0, 0.5},
       {0.0920281427316167, -0.0645956595466088},
       {0.10868737197044999, -0.08318044353147594}},
  };
  for (const Case& c : cases) {
    const BesselK01 b = bessel_k0_k1(c.z);
    EXPECT_LE(std::abs(b.k0 - c.k0), 1e-13 * std::abs(c.k0)) << c.z;
    EXPECT_LE(std::abs(b.k1 - c.k1), 1e-13 * std::abs(c.k1)) << c.z;
  }
}

TEST(Weng, LayersSolveTheirDefiningEquations) {
  for (double big_l : {10.0, 1e3, 1e6}) {
    const WengLayers w = weng_layers(big_l);
    const double l = w.inner_over_z0, m = w.middle_over_z0;
    EXPECT_NEAR(l / big_l * std::log(l), 2 * 0.4 * 0.4, 1e-12);
    EXPECT_NEAR(m / big_l * std::sqrt(std::log(m)), 1.0, 1e-12);
    EXPECT_NEAR(w.velocity_ratio, std::log(l) / std::log(m), 1e-15);
  }
}

TEST(Weng, OneDimensionalCoefficientsReproduceTheTableOfSection2_3) {
  // "Weng exact" column of §2.3: A = Re(tau_hat/(|k| h)), B = Im/Re at ky = 0, L = 1/k.
  struct Row {
    double z0, wavelength, log_l, A, B;
  };
  const Row rows[] = {{3.8e-5, 0.1, 3.61, 6.23, 0.76}, {3.8e-5, 0.2, 4.16, 5.89, 0.69},
                      {3.8e-5, 0.5, 4.91, 5.47, 0.61}, {3.8e-5, 1.0, 5.49, 5.19, 0.56},
                      {2.2e-6, 0.2, 6.56, 4.75, 0.48}, {1e-3, 20.0, 5.27, 5.29, 0.58},
                      {1e-3, 100.0, 6.64, 4.72, 0.47}};
  for (const Row& r : rows) {
    const double k = 2 * std::numbers::pi / r.wavelength;
    const cplx s = weng_symbol(k, 0.0, r.z0).x / k;
    const double log_l = std::log(weng_layers(1.0 / (k * r.z0)).inner_over_z0);
    std::printf("Weng z0 = %.1e m, lambda = %5.1f m: ln(l/z0) %.3f (table %.2f), A %.4f (%.2f), "
                "B %.4f (%.2f)\n",
                r.z0, r.wavelength, log_l, r.log_l, s.real(), r.A, s.imag() / s.real(), r.B);
    // The table gives two decimals (some truncated: 5.497 is listed as 5.49): one unit of its
    // last place.
    EXPECT_NEAR(log_l, r.log_l, 0.01);
    EXPECT_NEAR(s.real(), r.A, 0.01);
    EXPECT_NEAR(s.imag() / s.real(), r.B, 0.01);
  }
}

TEST(Weng, LargeLogarithmApproachesTheOnceExpandedForm) {
  // §2.2: B -> pi / (ln(l/z0) + 4 gamma + 1) as ln(l/z0) grows; the expansion drops terms of
  // relative order 1/ln(l/z0), so the gap times ln(l/z0) stays bounded while the gap shrinks.
  double previous_gap = 1.0;
  for (double z0 : {1e-8, 1e-16, 1e-32}) {
    const double k = 1.0;
    const cplx s = weng_symbol(k, 0.0, z0).x;
    const double log_l = std::log(weng_layers(1.0 / (k * z0)).inner_over_z0);
    const double expanded = std::numbers::pi / (log_l + 4 * std::numbers::egamma + 1);
    const double gap = std::abs(s.imag() / s.real() - expanded) / expanded;
    std::printf("Weng ln(l/z0) = %.1f: B %.5f, once-expanded %.5f (relative gap %.2e)\n", log_l,
                s.imag() / s.real(), expanded, gap);
    EXPECT_LT(gap, previous_gap);
    EXPECT_LT(gap * log_l, 3.5);
    previous_gap = gap;
  }
}

TEST(Weng, UniformInYIsTheModeByModeOneDimensionalKernel) {
  const std::size_t nx = 64, ny = 8;
  const double dx = 2e-3, dy = 4e-3, z0 = 3.8e-5;
  ShearKernel2D kernel(
      nx, ny, dx, dy, true, [z0](double kx, double ky) { return weng_symbol(kx, ky, z0); }, false);
  for (int mode : {1, 5, 20}) {
    const double k = 2 * std::numbers::pi * mode / (nx * dx);
    const cplx s = weng_symbol(k, 0.0, z0).x; // tau_hat of h = cos(kx) is Re(s e^{ikx})
    std::vector<double> h(nx * ny), tx(nx * ny), ty(nx * ny);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i)
        h[j * nx + i] = 1e-3 * std::cos(k * static_cast<double>(i) * dx);
    kernel.perturbation(h, tx, ty);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const double x = static_cast<double>(i) * dx;
        const double expected = 1e-3 * (s * std::exp(cplx(0.0, k * x))).real();
        ASSERT_NEAR(tx[j * nx + i], expected, 1e-12 * std::abs(s) * 1e-3);
        ASSERT_NEAR(ty[j * nx + i], 0.0, 1e-14);
      }
  }
}

TEST(Weng, RoundHillDeflectsTheStressOutwardsSymmetrically) {
  const std::size_t n = 64;
  const double d = 4e-3, z0 = 3.8e-5;
  ShearKernel2D kernel(
      n, n, d, d, true, [z0](double kx, double ky) { return weng_symbol(kx, ky, z0); }, false);
  std::vector<double> h(n * n), tx(n * n), ty(n * n);
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i)
      h[j * n + i] = 0.01 * std::exp(-(std::pow((static_cast<double>(i) - 32.0) / 5.0, 2) +
                                       std::pow((static_cast<double>(j) - 32.0) / 5.0, 2)));
  kernel.perturbation(h, tx, ty);
  const std::size_t front = 28, up = 36, down = 28;
  EXPECT_GT(ty[up * n + front], 0.0); // diverging around the hill's front
  EXPECT_NEAR(ty[up * n + front], -ty[down * n + front], 1e-12);
  EXPECT_NEAR(ty[32 * n + front], 0.0, 1e-12);
  EXPECT_NEAR(tx[up * n + front], tx[down * n + front], 1e-12);
  EXPECT_GT(tx[32 * n + 31], 0.0); // speed-up at the crest, stress maximum upwind of it
  EXPECT_GT(tx[32 * n + 31], tx[32 * n + 33]);
}
