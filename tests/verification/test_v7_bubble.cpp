// V7 of physics.md §11: the separation bubble's cubic and its reattachment.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dunes/physics/bubble.hpp"

using namespace dunes;

TEST(V7, FlatBrinkReattachesAtSixHeightsForCQuarter) {
  const double h0 = 0.05;
  const BubbleCubic b = bubble_cubic(h0, 0.0, 0.25);
  EXPECT_NEAR(b.length / h0, 6.0, 1e-12);
  EXPECT_NEAR(b(b.length), 0.0, 1e-15);
  EXPECT_NEAR(b(0.5 * b.length), 0.5 * h0, 1e-15);
  // Steepest slope -c at mid-length: the derivative's extremum.
  double steepest = 0.0, where = 0.0;
  for (int i = 0; i <= 10000; ++i) {
    const double xi = b.length * i / 10000.0, e = 1e-7;
    const double s = (b(xi + e) - b(xi - e)) / (2 * e);
    if (s < steepest) {
      steepest = s;
      where = xi;
    }
  }
  EXPECT_NEAR(steepest, -0.25, 1e-7);
  EXPECT_NEAR(where / b.length, 0.5, 1e-3);
}

TEST(V7, ReattachmentForOtherSlopes) {
  EXPECT_NEAR(bubble_cubic(1.0, 0.0, 0.2).length, 7.5, 1e-12);
  EXPECT_NEAR(bubble_cubic(1.0, 0.1, 0.25).length, 6.72, 1e-12);
  EXPECT_NEAR(bubble_cubic(1.0, 0.2, 0.25).length, 7.68, 1e-12);
  const BubbleCubic b = bubble_cubic(1.0, 0.1, 0.25);
  const double e = 1e-7;
  EXPECT_NEAR((b(e) - b(-e)) / (2 * e), 0.1, 1e-7);                      // brink slope
  EXPECT_NEAR((b(b.length + e) - b(b.length - e)) / (2 * e), 0.0, 1e-7); // smooth landing
}

TEST(V7, EnvelopeOverAStepCoversSixHeights) {
  // A plateau of height h0 ending in a vertical drop to the floor, flow in +x.
  const std::size_t n = 2000;
  const double dx = 1e-3, h0 = 0.05;
  std::vector<double> h(n, 0.0), surface(n);
  std::vector<unsigned char> in(n);
  for (std::size_t i = 200; i < 800; ++i)
    h[i] = h0;
  const auto count = separation_envelope(h, dx, false, {std::tan(M_PI / 6), 0.25}, surface, in);
  ASSERT_EQ(count, 1u);
  std::size_t last = 0, first = n;
  for (std::size_t i = 0; i < n; ++i)
    if (in[i]) {
      first = std::min(first, i);
      last = i;
    }
  EXPECT_EQ(first, 800u);
  // Reattachment 6 h0 = 0.3 m downstream of the brink cell 799.
  EXPECT_NEAR(static_cast<double>(last - 799) * dx, 6.0 * h0, 1.5 * dx);
  EXPECT_NEAR(surface[799 + 150], 0.5 * h0, 1e-3 * h0);
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_GE(surface[i], h[i]);
}

TEST(V7, BubbleEndsWhereTheCubicCutsTheNextDune) {
  const std::size_t n = 1000;
  const double dx = 1e-3, h0 = 0.05;
  std::vector<double> h(n, 0.0), surface(n);
  std::vector<unsigned char> in(n);
  for (std::size_t i = 100; i < 300; ++i)
    h[i] = h0;
  for (std::size_t i = 350; i < 600; ++i) // the next dune starts 50 mm downstream
    h[i] = h0;
  separation_envelope(h, dx, false, {std::tan(M_PI / 6), 0.25}, surface, in);
  for (std::size_t i = 350; i < 600; ++i)
    EXPECT_FALSE(in[i]);
  EXPECT_TRUE(in[320]);
}
