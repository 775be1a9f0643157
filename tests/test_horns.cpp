// Barchan planform: horns of a crescent, measured from the crest along the flow.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "dunes/diagnostics/horns.hpp"

using namespace dunes;

TEST(Horns, CrescentHornsAndWidth) {
  // A crescent: a round body at x = 0.3 m whose arms reach 0.1 m (left) and 0.06 m (right)
  // downstream, 1 mm grid.
  const std::size_t nx = 600, ny = 300;
  const double d = 1e-3;
  std::vector<double> h(nx * ny, 0.0), floor(nx * ny, 0.0);
  auto put = [&](double x, double y, double z) {
    const auto i = static_cast<std::size_t>(x / d), j = static_cast<std::size_t>(y / d);
    h[j * nx + i] = std::max(h[j * nx + i], z);
  };
  for (double x = 0.25; x <= 0.31; x += d)
    for (double y = 0.12; y <= 0.18; y += d)
      put(x, y, 0.02 - 0.1 * std::hypot(x - 0.3, y - 0.15) + 0.01);
  put(0.3005, 0.1505, 0.05); // the crest
  for (double x = 0.3; x <= 0.4; x += d)
    put(x, 0.1, 0.005); // left horn (y < crest)
  for (double x = 0.3; x <= 0.36; x += d)
    put(x, 0.2, 0.005); // right horn
  const Planform p = measure_planform(h, floor, nx, d, d, +1, 1e-3, false);
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.crest_x, 0.3005, d);
  EXPECT_NEAR(p.horn_left, 0.1, 2 * d);
  EXPECT_NEAR(p.horn_right, 0.06, 2 * d);
  EXPECT_NEAR(p.horn_mean, 0.08, 2 * d);
  EXPECT_NEAR(p.width, 0.101, 2 * d);
  // With the flow reversed, the same horns point upstream: nothing reaches ahead of the crest
  // but the body's edge.
  const Planform r = measure_planform(h, floor, nx, d, d, -1, 1e-3, false);
  EXPECT_LT(r.horn_mean, 0.06);
}

// A crescent whose horns are ramps: thickness falls linearly to zero at known tips, and the crest
// is a parabola along x with its vertex between cells.
struct RampCrescent {
  std::size_t nx = 400, ny = 100;
  double dx = 1e-3, dy = 1e-3, edge = 1e-3;
  std::vector<double> h = std::vector<double>(nx * ny, 0.0), floor = std::vector<double>(nx * ny);
  // Crest vertex at x = crest (m) on row 50; horn tips (thickness = edge) at tip_left, tip_right
  // on rows 20 and 80.
  RampCrescent(double crest, double tip_left, double tip_right) {
    for (std::size_t i = 0; i < nx; ++i) {
      const double x = (static_cast<double>(i) + 0.5) * dx;
      for (std::size_t j = 40; j <= 60; ++j) // the body, highest on row 50
        h[j * nx + i] = std::max(0.0, 0.02 - 40.0 * (x - crest) * (x - crest) -
                                          1e-4 * std::abs(static_cast<double>(j) - 50.0));
      // Horns: 2 mm thick upstream, thinning by 0.05 m per m to the edge height at the tip.
      auto ramp = [&](double tip) { return std::max(0.0, edge + 0.05 * (tip - x)); };
      h[20 * nx + i] = std::min(ramp(tip_left), 0.002);
      h[80 * nx + i] = std::min(ramp(tip_right), 0.002);
    }
  }
  Planform measure() const { return measure_planform(h, floor, nx, dx, dy, +1, edge, false); }
};

TEST(Horns, HornTipsAndCrestAreFoundBetweenCells) {
  const RampCrescent bed(0.1503, 0.2527, 0.2261);
  const Planform p = bed.measure();
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.crest_x, 0.1503, 1e-9); // a parabola's vertex is found exactly
  EXPECT_NEAR(p.horn_left, 0.2527 - 0.1503, 1e-9);
  EXPECT_NEAR(p.horn_right, 0.2261 - 0.1503, 1e-9);
}

TEST(Horns, AHornThatCreepsByAQuarterCellLengthensByAQuarterCell) {
  for (double shift : {0.25e-3, 0.5e-3, 0.75e-3}) {
    const Planform before = RampCrescent(0.1503, 0.2527, 0.2261).measure();
    const Planform after = RampCrescent(0.1503, 0.2527 + shift, 0.2261 + shift).measure();
    EXPECT_NEAR(after.horn_mean - before.horn_mean, shift, 1e-9) << shift;
  }
}

TEST(Horns, TheWidthIsMeasuredToWhereTheCoverCrossesTheEdgeHeight) {
  // Rows 20 and 80 hold the horns, 2 mm thick; row 19 is bare and row 81 half an edge height
  // (0.5 mm) thick, so the edge height (1 mm) is crossed 1/2 and 2/3 of the way to them: 60 rows
  // between the outer ones, 1/2 + 2/3 beyond.
  RampCrescent bed(0.1503, 0.2527, 0.2261);
  for (std::size_t i = 0; i < bed.nx; ++i)
    bed.h[81 * bed.nx + i] = 0.5e-3;
  EXPECT_NEAR(bed.measure().width, (60.0 + 0.5 + 2.0 / 3.0) * bed.dy, 1e-9);
}

TEST(Horns, ACrescentAcrossTheSeamOfARingIsMeasuredWhole) {
  // The crescent of CrescentHornsAndWidth moved round a ring along x so that its left horn
  // crosses the seam, and a streak beside its body upstream (as one shed by a horn that came
  // round the ring): on the ring it has the horns, width and crest it has in the middle of the
  // bed; measured as an open bed it does not.
  const std::size_t nx = 600, ny = 300, shift = 230;
  const double d = 1e-3;
  std::vector<double> h(nx * ny, 0.0), floor(nx * ny, 0.0);
  auto put = [&](std::vector<double>& bed, double x, double y, double z) {
    const auto i = static_cast<std::size_t>(x / d) % nx, j = static_cast<std::size_t>(y / d);
    bed[j * nx + i] = std::max(bed[j * nx + i], z);
  };
  auto crescent = [&](std::vector<double>& bed, double at) {
    for (double x = 0.25; x <= 0.31; x += d)
      for (double y = 0.12; y <= 0.18; y += d)
        put(bed, x + at, y, 0.02 - 0.1 * std::hypot(x - 0.3, y - 0.15) + 0.01);
    put(bed, 0.3005 + at, 0.1505, 0.05);
    for (double x = 0.3; x <= 0.4; x += d)
      put(bed, x + at, 0.1, 0.005);
    for (double x = 0.3; x <= 0.36; x += d)
      put(bed, x + at, 0.2, 0.005);
  };
  crescent(h, 0.0);
  std::vector<double> moved(nx * ny, 0.0);
  crescent(moved, shift * d); // the left horn runs from x = 0.53 to 0.63 m: across the seam
  for (double x = 0.40; x <= 0.44; x += d)
    put(moved, x, 0.16, 0.004); // a streak come round the ring, just upstream of the crescent
  const Planform middle = measure_planform(h, floor, nx, d, d, +1, 1e-3, true);
  const Planform across = measure_planform(moved, floor, nx, d, d, +1, 1e-3, true);
  ASSERT_TRUE(across.found);
  EXPECT_NEAR(across.horn_left, middle.horn_left, 1e-12);
  EXPECT_NEAR(across.horn_right, middle.horn_right, 1e-12);
  EXPECT_NEAR(across.width, middle.width, 1e-12);
  EXPECT_NEAR(across.crest_x, middle.crest_x + shift * d, 1e-12);
  EXPECT_NEAR(middle.horn_left, 0.1, 2 * d);
  // The same crescent in the middle of a ring is measured as on an open bed (to the rounding of
  // the frame's shift).
  const Planform open = measure_planform(h, floor, nx, d, d, +1, 1e-3, false);
  EXPECT_NEAR(open.horn_left, middle.horn_left, 1e-12);
  EXPECT_NEAR(open.horn_right, middle.horn_right, 1e-12);
  EXPECT_EQ(open.width, middle.width);
  // As an open bed, the crescent across the seam loses its left horn's tip.
  const Planform as_open = measure_planform(moved, floor, nx, d, d, +1, 1e-3, false);
  EXPECT_GT(std::abs(as_open.horn_left - middle.horn_left), 0.01);
}
