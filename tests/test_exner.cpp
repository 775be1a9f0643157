#include <gtest/gtest.h>

#include <cmath>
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

namespace {
// The rows limited together (side by side where four fit) against each row limited alone, on a
// ring and on an open bed: the same faces bit for bit and the same count, which must show faces
// limited in every row.
void expect_rows_limited_as_each_alone(const std::vector<double>& q,
                                       const std::vector<double>& cover, std::size_t nx, double dx,
                                       double dt) {
  const std::size_t rows = cover.size() / nx;
  for (const bool periodic : {true, false}) {
    std::vector<double> together = q, alone = q;
    std::size_t limited = 0;
    for (std::size_t j = 0; j < rows; ++j)
      limited += limit_to_sand_cover(std::span(alone).subspan(j * (nx + 1), nx + 1),
                                     std::span(cover).subspan(j * nx, nx), dx, dt, periodic);
    EXPECT_GT(limited, rows) << "the case must limit faces in every row";
    EXPECT_EQ(limit_rows_to_sand_cover(together, cover, nx, dx, dt, periodic), limited);
    for (std::size_t k = 0; k < q.size(); ++k)
      ASSERT_EQ(together[k], alone[k]) << "face " << k << (periodic ? " (ring)" : " (open)");
  }
}
} // namespace

TEST(Exner, RowsAreLimitedExactlyAsEachRowAlone) {
  // Seven rows (four side by side, then three alone) of thin, patchy cover under a rising flux,
  // on a ring and on an open bed: every face equals the one-row limit's, bit for bit.
  const std::size_t nx = 37, rows = 7;
  const double dx = 0.01, dt = 0.5;
  std::vector<double> q(rows * (nx + 1)), cover(rows * nx);
  for (std::size_t k = 0; k < q.size(); ++k)
    q[k] =
        1e-5 * (1.0 + std::sin(0.37 * static_cast<double>(k)) + 0.01 * static_cast<double>(k % 11));
  for (std::size_t k = 0; k < cover.size(); ++k)
    cover[k] = k % 5 == 0 ? 0.0 : 1e-4 * std::abs(std::cos(0.61 * static_cast<double>(k)));
  expect_rows_limited_as_each_alone(q, cover, nx, dx, dt);
}

TEST(Exner, ABareStretchIsLimitedExactlyAsSideBySideRows) {
  // Rows of four (swept side by side) and one (which passes bare cells under a flux that does
  // not grow without the recurrence): long stretches of bare floor under a flux that falls, is
  // constant and rises there; every face the same, bit for bit, with faces limited on both.
  const std::size_t nx = 120, rows = 5;
  const double dx = 0.01, dt = 0.5;
  std::vector<double> q(rows * (nx + 1)), cover(rows * nx);
  for (std::size_t j = 0; j < rows; ++j)
    for (std::size_t i = 0; i <= nx; ++i) {
      const double x = static_cast<double>(i) / static_cast<double>(nx);
      q[j * (nx + 1) + i] =
          i > 40 && i < 70 ? 2e-5 : 1e-5 * (1.5 + std::sin(6.0 * x + 0.3 * static_cast<double>(j)));
    }
  for (std::size_t j = 0; j < rows; ++j)
    for (std::size_t i = 0; i < nx; ++i)
      cover[j * nx + i] = (i > 20 + j && i < 90) ? 0.0 : 2e-5;
  expect_rows_limited_as_each_alone(q, cover, nx, dx, dt);
}
