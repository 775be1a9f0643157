// Barchan planform: horns of a crescent, measured from the crest along the flow.
#include <gtest/gtest.h>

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
  const Planform p = measure_planform(h, floor, nx, d, d, +1, 1e-3);
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.crest_x, 0.3005, d);
  EXPECT_NEAR(p.horn_left, 0.1, 2 * d);
  EXPECT_NEAR(p.horn_right, 0.06, 2 * d);
  EXPECT_NEAR(p.horn_mean, 0.08, 2 * d);
  EXPECT_NEAR(p.width, 0.101, 2 * d);
  // With the flow reversed, the same horns point upstream: nothing reaches ahead of the crest
  // but the body's edge.
  const Planform r = measure_planform(h, floor, nx, d, d, -1, 1e-3);
  EXPECT_LT(r.horn_mean, 0.06);
}
