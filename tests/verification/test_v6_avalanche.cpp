// V6 of physics.md §11: avalanche relaxation of a pile steeper than the angle of repose.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

#include "dunes/physics/avalanche.hpp"

using namespace dunes;

namespace {
double total(const std::vector<double>& h) {
  return std::accumulate(h.begin(), h.end(), 0.0);
}
const AvalancheSettings glass{std::tan(26.0 * M_PI / 180), std::tan(24.0 * M_PI / 180), 100000};
} // namespace

TEST(V6, FortyFiveDegreePileRelaxesToTheDynamicAngle) {
  const std::size_t n = 400;
  const double dx = 1e-3;
  std::vector<double> h(n), floor(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) // a 45 degree pile, 0.1 m high
    h[i] = std::max(0.0, 0.1 - std::abs((static_cast<double>(i) + 0.5) * dx - 0.2));
  const double before = total(h);
  const auto r = relax_avalanches(h, floor, dx, true, glass);
  std::printf("V6: 45 degree pile -> steepest slope %.6f deg (dynamic angle 24), %d sweeps, "
              "relative mass change %.1e\n",
              std::atan(r.max_slope) * 180 / M_PI, r.sweeps, std::abs(total(h) - before) / before);
  EXPECT_GT(r.sweeps, 0);
  EXPECT_LE(r.max_slope, glass.tan_dynamic * (1.0 + 1e-6));
  EXPECT_NEAR(total(h), before, 1e-14 * before);
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_GE(h[i], floor[i]);
}

TEST(V6, ThinCoverNeverGivesMoreThanItHas) {
  // A step of the floor with a thin sand cover on top: the slope of the floor itself stays.
  const std::size_t n = 100;
  const double dx = 1e-3;
  std::vector<double> h(n), floor(n);
  for (std::size_t i = 0; i < n; ++i) {
    floor[i] = i < 50 ? 0.05 : 0.0;
    h[i] = floor[i] + 1e-4;
  }
  const double before = total(h);
  relax_avalanches(h, floor, dx, false, glass);
  EXPECT_NEAR(total(h), before, 1e-14 * before);
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_GE(h[i], floor[i]);
  EXPECT_EQ(h[10], floor[10] + 1e-4); // far from the step nothing moved
}

TEST(V6, SlopesBetweenTheAnglesAreLeftAlone) {
  const std::size_t n = 100;
  const double dx = 1e-3, slope = std::tan(25.0 * M_PI / 180);
  std::vector<double> h(n), floor(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    h[i] = 0.2 - slope * dx * static_cast<double>(i);
  const auto copy = h;
  const auto r = relax_avalanches(h, floor, dx, false, glass);
  EXPECT_EQ(r.sweeps, 0);
  EXPECT_EQ(h, copy);
}

TEST(V6, ConeOnSlicesRelaxesMirrorSymmetricallyInY) {
  // A 45 degree cone on a thin sand floor, centred on the domain's centre line, on an even and an
  // odd number of rows, walled and periodic: the relaxed pile is the same on either side of the
  // centre line to the last bit, conserves sand and keeps every slope at the dynamic angle.
  for (std::size_t ny : {16, 17})
    for (bool periodic_y : {false, true}) {
      const std::size_t nx = 64;
      const double dx = 2e-3, dy = 3e-3;
      std::vector<double> h(nx * ny), floor(nx * ny, 0.0);
      for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
          const double x = (static_cast<double>(i) + 0.5) * dx - 0.05;
          const double y = (static_cast<double>(j) + 0.5 - 0.5 * static_cast<double>(ny)) * dy;
          h[j * nx + i] = std::max(1e-4, 0.02 - std::hypot(x, y));
        }
      const double before = total(h);
      Avalanches avalanches({nx, ny, dx, dy, true, periodic_y}, glass);
      const auto r = avalanches.relax(h, floor);
      double asymmetry = 0.0, lowest = 1.0;
      for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
          asymmetry = std::max(asymmetry, std::abs(h[j * nx + i] - h[(ny - 1 - j) * nx + i]));
          lowest = std::min(lowest, h[j * nx + i]);
        }
      std::printf("V6 cone, %zu rows%s: %d sweeps, steepest %.4f deg, asymmetry %.1e m, "
                  "relative mass change %.1e\n",
                  ny, periodic_y ? " (periodic)" : "", r.sweeps,
                  std::atan(r.max_slope) * 180 / M_PI, asymmetry,
                  std::abs(total(h) - before) / before);
      EXPECT_EQ(asymmetry, 0.0);
      EXPECT_LE(r.max_slope, glass.tan_dynamic * (1.0 + 1e-6));
      EXPECT_NEAR(total(h), before, 1e-13 * before);
      EXPECT_GE(lowest, 0.0);
    }
}
