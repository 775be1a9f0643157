#include <gtest/gtest.h>

#include <cmath>

#include "dunes/diagnostics/timescale.hpp"

using namespace dunes;

TEST(TimeScale, StudyValues) {
  // Issue check: u* = 0.077 m/s, L_eq = 0.499 m gives 46.8 s.
  EXPECT_NEAR(time_scale_tc(0.499, 2.5, 1.15e-3, 0.077, 0.007), 46.8, 0.05);
  // physics.md §8.1: 349, 102, 39 s per metre of L_eq at u* = 0.050, 0.075, 0.103 m/s.
  EXPECT_NEAR(time_scale_tc(1.0, 2.5, 1.15e-3, 0.050, 0.007), 349.0, 1.0);
  EXPECT_NEAR(time_scale_tc(1.0, 2.5, 1.15e-3, 0.075, 0.007), 102.0, 0.5);
  EXPECT_NEAR(time_scale_tc(1.0, 2.5, 1.15e-3, 0.103, 0.007), 39.0, 0.5);
  // The study's t_c imply its L_eq: 180 s at u* = 0.050 is about 0.515 m.
  EXPECT_NEAR(180.0 / time_scale_tc(1.0, 2.5, 1.15e-3, 0.050, 0.007), 0.515, 0.002);
  EXPECT_TRUE(std::isinf(time_scale_tc(0.5, 2.5, 1.15e-3, 0.007, 0.007)));
}
