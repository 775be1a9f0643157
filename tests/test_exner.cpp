#include <gtest/gtest.h>

#include <numeric>
#include <vector>

#include "dunes/physics/exner.hpp"

using namespace dunes;

TEST(Exner, DivergenceTelescopes) {
  std::vector<double> q{1.0, 2.0, 0.5, 3.0, 1.0}, rate(4);
  exner_tendency(q, 0.5, rate);
  EXPECT_DOUBLE_EQ(rate[0], -2.0);
  EXPECT_DOUBLE_EQ(std::accumulate(rate.begin(), rate.end(), 0.0) * 0.5, q.front() - q.back());
}

TEST(Exner, FloorLimitKeepsEveryCellAboveTheFloor) {
  // A strong flux leaving a thinly covered stretch of a ring.
  const std::size_t n = 10;
  const double dx = 0.01, dt = 1.0;
  std::vector<double> q(n + 1, 1e-4), cover(n, 1e-3);
  for (std::size_t j = 3; j <= 6; ++j)
    q[j] = 1e-2; // would strip cells 2..5
  cover[2] = 1e-5;
  const std::size_t limited = limit_to_sand_cover(q, cover, dx, dt, true);
  EXPECT_GT(limited, 0u);
  EXPECT_EQ(q[0], q[n]);
  std::vector<double> rate(n);
  exner_tendency(q, dx, rate);
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_GE(cover[i] + dt * rate[i], 0.0) << i;
}
