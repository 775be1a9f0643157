// Dune shape: Z, L, L_stoss and the crest, on exact triangles, on a ring across x = 0, and the
// robustness of the edges to the height threshold.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dunes/diagnostics/shape.hpp"

using namespace dunes;

namespace {
// A triangle of height Z from x0 to x1 with its crest at xc, sampled at cell centres.
std::vector<double> triangle(std::size_t n, double dx, double x0, double xc, double x1, double Z,
                             double period = 0.0) {
  std::vector<double> h(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (double shift : {0.0, period, -period}) {
      const double x = (static_cast<double>(i) + 0.5) * dx + shift;
      double v = 0.0;
      if (x >= x0 && x <= xc)
        v = Z * (x - x0) / (xc - x0);
      else if (x > xc && x <= x1)
        v = Z * (x1 - x) / (x1 - xc);
      h[i] = std::max(h[i], v);
    }
  }
  return h;
}
} // namespace

TEST(Shape, TriangleGivesItsHeightLengthAndStoss) {
  const std::size_t n = 6000;
  const double dx = 1e-3;
  // A dune from 1.0 to 1.5 m, crest at 1.4 m (stoss 0.4 m, lee 0.1 m), 60 mm high.
  const auto h = triangle(n, dx, 1.0, 1.4, 1.5, 0.06);
  const std::vector<double> floor(n, 0.0);
  const double edge = 1.15e-3;
  const DuneShape s = measure_shape(h, floor, dx, true, +1, edge);
  ASSERT_TRUE(s.found);
  EXPECT_NEAR(s.height, 0.06, 2e-4);
  EXPECT_NEAR(s.crest_x, 1.4, dx);
  // The toes sit where the triangle crosses the edge height.
  const double toe_up = 1.0 + 0.4 * edge / 0.06, toe_down = 1.5 - 0.1 * edge / 0.06;
  EXPECT_NEAR(s.length, toe_down - toe_up, 1e-6);
  EXPECT_NEAR(s.stoss, 1.4 - toe_up, dx);
  // Reversed flow: the stoss is the other side.
  const DuneShape r = measure_shape(h, floor, dx, true, -1, edge);
  EXPECT_NEAR(r.stoss, toe_down - 1.4, dx);
  EXPECT_NEAR(r.length, s.length, 1e-12);
}

TEST(Shape, DuneAcrossTheRingBoundaryIsOneDune) {
  const std::size_t n = 6000;
  const double dx = 1e-3, P = 6.0;
  const auto h = triangle(n, dx, 5.8, 6.1, 6.2, 0.05, P); // crest at 0.1 m, after the wrap
  const std::vector<double> floor(n, 0.0);
  const DuneShape s = measure_shape(h, floor, dx, true, +1, 1e-3);
  ASSERT_TRUE(s.found);
  EXPECT_NEAR(s.crest_x, 0.1, dx);
  EXPECT_NEAR(s.length, 0.4, 0.01);
  EXPECT_NEAR(s.stoss, 0.3, 0.01);
}

TEST(Shape, EdgesBarelyMoveWhenTheThresholdDoubles) {
  // A developed-dune-like profile: a concave stoss foot (slope fading to zero) and a slip face.
  const std::size_t n = 4096;
  const double dx = 6.0 / n;
  std::vector<double> h(n, 0.0), floor(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = (static_cast<double>(i) + 0.5) * dx - 2.0;
    if (x > 0.0 && x < 0.35)
      h[i] = 0.055 * std::pow(std::sin(M_PI * x / 0.7), 2);
    if (x >= 0.35 && x < 0.35 + 0.055 / std::tan(24 * M_PI / 180))
      h[i] = 0.055 - (x - 0.35) * std::tan(24 * M_PI / 180);
  }
  const double d = 1.15e-3;
  const DuneShape a = measure_shape(h, floor, dx, true, +1, 1 * d);
  const DuneShape b = measure_shape(h, floor, dx, true, +1, 2 * d);
  EXPECT_LT(std::abs(a.length - b.length) / a.length, 0.05);
  EXPECT_LT(std::abs(a.height / a.length - b.height / b.length) / (a.height / a.length), 0.05);
  EXPECT_LT(std::abs(a.stoss / a.length - b.stoss / b.length), 0.02);
}

TEST(Shape, DuneOnASandBedIsMeasuredFromTheBed) {
  const std::size_t n = 1000;
  const double dx = 1e-3;
  auto h = triangle(n, dx, 0.2, 0.5, 0.6, 0.04);
  for (double& v : h)
    v += 0.01; // a 10 mm sand layer everywhere
  const std::vector<double> floor(n, 0.0);
  const DuneShape s = measure_shape(h, floor, dx, false, +1, 1e-3);
  EXPECT_NEAR(s.base, 0.01, 1e-12);
  EXPECT_NEAR(s.height, 0.04, 2e-4);
}

TEST(Shape, FlatBedHasNoDune) {
  const std::vector<double> h(100, 0.02), floor(100, 0.0);
  EXPECT_FALSE(measure_shape(h, floor, 1e-3, true, 1, 1e-3).found);
}

TEST(Shape, SlopeAnglesInDegrees) {
  std::vector<double> h{0.0, 1.0, 2.0, 3.0}, out(4);
  slope_angles(h, 1.0, false, out);
  EXPECT_NEAR(out[1], 45.0, 1e-12);
  EXPECT_NEAR(out[0], 45.0, 1e-12);
}
