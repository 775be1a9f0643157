// The direct solution of a row's avalanches (physics.md §5.2, src/physics/avalanche_lines.cpp)
// against the pairwise exchanges of §5.2 iterated to convergence, written out here on their own.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

#include "dunes/physics/avalanche.hpp"
#include "dunes/physics/avalanche_lines.hpp"

using namespace dunes;

namespace {
constexpr double dx = 1e-3;
const double drop = std::tan(24.0 * M_PI / 180) * dx; // the dynamic drop between neighbours (m)

double total(const std::vector<double>& h) {
  return std::accumulate(h.begin(), h.end(), 0.0);
}

double steepest_drop(const std::vector<double>& h, bool periodic) {
  double s = 0.0;
  const std::size_t n = h.size();
  for (std::size_t i = 0; i + 1 < n + (periodic ? 1 : 0); ++i)
    s = std::max(s, std::abs(h[(i + 1) % n] - h[i]));
  return s;
}

// §5.2's rule: move half the excess of every pair steeper than the drop, from the higher cell,
// no more than its cover; Gauss-Seidel sweeps alternating in direction until nothing moves by
// more than 1e-15 m.
void exchange_until_converged(std::vector<double>& h, const std::vector<double>& floor,
                              bool periodic) {
  const std::size_t n = h.size(), pairs = periodic ? n : n - 1;
  for (int sweep = 0; sweep < 20000000; ++sweep) {
    double largest = 0.0;
    for (std::size_t k = 0; k < pairs; ++k) {
      const std::size_t p = sweep % 2 == 0 ? k : pairs - 1 - k;
      const std::size_t a = p, b = (p + 1) % n;
      const double fall = h[a] - h[b], excess = std::abs(fall) - drop;
      if (excess <= 0.0)
        continue;
      const std::size_t hi = fall > 0.0 ? a : b, lo = fall > 0.0 ? b : a;
      const double m = std::min(0.5 * excess, std::max(0.0, h[hi] - floor[hi]));
      h[hi] -= m;
      h[lo] += m;
      largest = std::max(largest, m);
    }
    if (largest < 1e-15)
      return;
  }
  FAIL() << "the exchanges did not converge";
}

double largest_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// A dune's slip face: sand rising from a layer at a third of the drop to a plateau of height H,
// which falls at 40 degrees from cell `brink` back to the layer; on a ring the rise crosses the
// seam, so that the slip face is the only steep face.
std::vector<double> slip_face(std::size_t n, std::size_t brink, double H, double layer) {
  std::vector<double> h(n);
  const double steep = std::tan(40.0 * M_PI / 180) * dx, rise = drop / 3.0;
  for (std::size_t i = 0; i < n; ++i)
    h[i] = i <= brink ? std::min(H, layer + rise * double(i))
                      : std::max(layer, H - steep * double(i - brink));
  return h;
}
} // namespace

TEST(AvalancheLines, ASlipFaceEndsWhereTheExchangesConvergeTo) {
  const std::size_t n = 400;
  const auto start = slip_face(n, 200, 0.02, 0.002);
  const std::vector<double> floor(n, 0.0);
  for (bool periodic : {false, true}) {
    auto lines = start, exchanges = start;
    const auto r = relax_row_to_lines(lines, floor, drop, periodic);
    exchange_until_converged(exchanges, floor, periodic);
    const double apart = largest_difference(lines, exchanges);
    std::printf("slip face%s: lines and converged exchanges %.2e m apart (%.2e of the drop), "
                "moved %.3e m\n",
                periodic ? " on a ring" : "", apart, apart / drop, r.moved);
    EXPECT_FALSE(r.left_steep);
    EXPECT_LT(apart, 1e-9 * 0.02);
    EXPECT_LE(steepest_drop(lines, periodic), drop * (1.0 + 1e-9));
    EXPECT_NEAR(total(lines), total(start), 1e-15 * total(start));
    EXPECT_GT(r.moved, 0.0);
  }
}

TEST(AvalancheLines, BothFacesOfAPileRelaxAndConserveSand) {
  // A 45 degree pile on an open row and on a ring: its two faces share the summit. Where they
  // do, the relaxed state is not unique (a tent of either slope can stand a little to either
  // side holding the same sand): the lines take the faces one after the other along +x, the
  // exchanges both at once, so the two may put the summit a few cells apart.
  const std::size_t n = 400;
  std::vector<double> start(n);
  for (std::size_t i = 0; i < n; ++i)
    start[i] = std::max(0.0, 0.1 - std::abs((double(i) + 0.5) * dx - 0.2));
  const std::vector<double> floor(n, 0.0);
  for (bool periodic : {false, true}) {
    auto lines = start, exchanges = start;
    relax_row_to_lines(lines, floor, drop, periodic);
    exchange_until_converged(exchanges, floor, periodic);
    const auto summit = [](const std::vector<double>& h) {
      return std::max_element(h.begin(), h.end()) - h.begin();
    };
    std::printf("45 degree pile%s: summit at cell %td (exchanges: %td), %.4f m high (%.4f m)\n",
                periodic ? " on a ring" : "", summit(lines), summit(exchanges),
                *std::max_element(lines.begin(), lines.end()),
                *std::max_element(exchanges.begin(), exchanges.end()));
    EXPECT_LE(steepest_drop(lines, periodic), drop * (1.0 + 1e-9));
    EXPECT_NEAR(total(lines), total(start), 1e-14 * total(start));
    EXPECT_LE(std::abs(summit(lines) - summit(exchanges)), 10);
    for (double v : lines)
      EXPECT_GE(v, 0.0);
  }
}

TEST(AvalancheLines, AFaceAcrossTheSeamOfARingIsTheFaceMovedRound) {
  const std::size_t n = 400, shift = 190; // the face from cell 390 on
  const auto start = slip_face(n, 200, 0.02, 0.002);
  std::vector<double> moved_round(n);
  for (std::size_t i = 0; i < n; ++i)
    moved_round[(i + shift) % n] = start[i]; // its face now crosses the seam
  const std::vector<double> floor(n, 0.0);
  auto a = start, b = moved_round;
  relax_row_to_lines(a, floor, drop, true);
  relax_row_to_lines(b, floor, drop, true);
  double apart = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    apart = std::max(apart, std::abs(b[(i + shift) % n] - a[i]));
  EXPECT_LT(apart, 1e-15);
}

TEST(AvalancheLines, AFaceThatWouldCutIntoTheFloorIsLeftToTheExchanges) {
  // A thin cover over a step of the floor: its line would take the upper cells' floor away.
  const std::size_t n = 100;
  std::vector<double> floor(n), h(n);
  for (std::size_t i = 0; i < n; ++i) {
    floor[i] = i < 50 ? 0.05 : 0.0;
    h[i] = floor[i] + 1e-4;
  }
  const auto start = h;
  const auto r = relax_row_to_lines(h, floor, drop, false);
  EXPECT_TRUE(r.left_steep);
  EXPECT_EQ(h, start);
}

TEST(AvalancheLines, SlopesWithinTheDropAreLeftAlone) {
  const std::size_t n = 100;
  std::vector<double> h(n);
  for (std::size_t i = 0; i < n; ++i)
    h[i] = 0.2 - 0.999 * drop * double(i);
  const auto start = h;
  const std::vector<double> floor(n, 0.0);
  const auto r = relax_row_to_lines(h, floor, drop, false);
  EXPECT_EQ(h, start);
  EXPECT_EQ(r.moved, 0.0);
}

TEST(AvalancheLines, AFaceSpanningAWholeOpenRowRelaxes) {
  // The shortest open rows: a face may reach both ends (only a ring's face has no top or toe).
  const std::vector<std::vector<double>> rows = {{1e-3, 0.0}, {1e-3, 0.0, 0.0}};
  for (const auto& start : rows) {
    auto h = start;
    const std::vector<double> floor(h.size(), 0.0);
    const auto r = relax_row_to_lines(h, floor, drop, false);
    EXPECT_FALSE(r.left_steep) << h.size() << " cells";
    EXPECT_LE(steepest_drop(h, false), drop * (1.0 + 1e-9)) << h.size() << " cells";
    EXPECT_NEAR(total(h), total(start), 1e-18);
    auto exchanges = start;
    exchange_until_converged(exchanges, floor, false);
    EXPECT_LT(largest_difference(h, exchanges), 1e-15) << h.size() << " cells";
  }
}

TEST(AvalancheLines, TheModelsRelaxationTakesARowWhoseOnlySteepPairIsItsSeam) {
  // Three rows of a sliced ring, far apart across (no pair across rows is steep): the middle one
  // rises along x by 0.9 of the drop a cell, so that its one steep pair is the seam's. Relaxed by
  // the model's avalanches it is the row relaxed by lines alone, bit for bit, and the other rows
  // are untouched: the pass finds the row by its seam's run.
  const std::size_t nx = 64, ny = 3;
  const AvalancheSettings glass{std::tan(26.0 * M_PI / 180), std::tan(24.0 * M_PI / 180), 500};
  std::vector<double> h(nx * ny, 0.02), floor(nx * ny, 0.0);
  for (std::size_t i = 0; i < nx; ++i)
    h[nx + i] = 0.02 + 0.9 * drop * double(i);
  std::vector<double> alone(h.begin() + nx, h.begin() + 2 * nx);
  relax_row_to_lines(alone, std::vector<double>(nx, 0.0), drop, true);
  Avalanches avalanches({nx, ny, dx, 1.0, true, false}, glass);
  const auto before = h;
  const auto r = avalanches.relax(h, floor);
  EXPECT_GT(r.moved, 0.0);
  for (std::size_t i = 0; i < nx; ++i) {
    ASSERT_EQ(h[nx + i], alone[i]) << "cell " << i;
    ASSERT_EQ(h[i], before[i]);
    ASSERT_EQ(h[2 * nx + i], before[2 * nx + i]);
  }
}
