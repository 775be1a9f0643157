#include <gtest/gtest.h>

#include <vector>

#include "dunes/diagnostics/static_fraction.hpp"

using namespace dunes;

TEST(StaticFraction, NeverErodedKeepsTheLowestSurface) {
  const std::vector<double> floor(4, 0.0), h0{1.0, 2.0, 2.0, 1.0};
  NeverEroded f(h0, floor);
  EXPECT_DOUBLE_EQ(f.fraction(), 1.0);
  f.update(std::vector<double>{0.5, 2.5, 2.0, 1.0}); // cell 0 eroded to half, cell 1 grew
  f.update(std::vector<double>{1.0, 1.0, 2.0, 1.0}); // cell 0 refilled, cell 1 eroded
  EXPECT_DOUBLE_EQ(f.fraction(), (0.5 + 1.0 + 2.0 + 1.0) / 6.0);
}

TEST(StaticFraction, OverlapOfAProfileWithItselfIsOneWhereverItMoved) {
  const std::size_t n = 100;
  std::vector<double> h0(n, 0.0), h(n, 0.0), floor(n, 0.0);
  for (std::size_t i = 10; i < 20; ++i)
    h0[i] = 1.0;
  for (std::size_t i = 95; i < 105; ++i) // the same block moved by 85 cells across the wrap
    h[i % n] = 1.0;
  EXPECT_NEAR(overlap_fraction(h0, h, floor, 0.1, 8.5, true), 1.0, 1e-12);
  EXPECT_NEAR(overlap_fraction(h0, h, floor, 0.1, -1.5, true), 1.0, 1e-12); // the same shift
  EXPECT_NEAR(overlap_fraction(h0, h, floor, 0.1, 0.0, true), 0.0, 1e-12);
  // Half a cell off: the shifted block is interpolated, overlapping 9.5 of 10 cells.
  EXPECT_NEAR(overlap_fraction(h0, h, floor, 0.1, 8.45, true), 0.95, 1e-9);
}
