// The dune tracker on a synthetic dune translated around the ring: unwrapped crest, displacement,
// speed, t_c, static fractions and the phase summary.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dunes/diagnostics/timescale.hpp"
#include "dunes/diagnostics/tracker.hpp"

using namespace dunes;

namespace {
constexpr std::size_t n = 2000;
constexpr double P = 2.0, dx = P / n;

// A triangle 0.3 m long, 30 mm high, its crest at xc (ring), stoss 0.24 m.
std::vector<double> dune_at(double xc) {
  std::vector<double> h(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double x = (static_cast<double>(i) + 0.5) * dx - xc;
    x -= P * std::floor(x / P + 0.5);
    if (x > -0.24 && x <= 0.0)
      h[i] = 0.03 * (x + 0.24) / 0.24;
    else if (x > 0.0 && x < 0.06)
      h[i] = 0.03 * (0.06 - x) / 0.06;
  }
  return h;
}

TrackerSettings settings() {
  return {1.15e-3, 1.0, 0.02, 2.5, 1.15e-3, 0.007, true};
}
} // namespace

TEST(Tracker, FollowsADuneAroundTheRing) {
  const Grid1D grid(n, P, Boundary::periodic);
  const std::vector<double> floor(n, 0.0);
  DuneTracker tracker(grid, floor, settings());
  const double speed = 0.01; // m/s
  tracker.begin_phase(0.0, dune_at(1.5), Flow{0.103, 1}, 1, 0);
  for (int k = 1; k <= 100; ++k) {
    const double t = k * 1.0;
    const auto h = dune_at(std::fmod(1.5 + speed * t, P));
    tracker.after_step(h);
    tracker.sample(t, h, 1);
  }
  const DuneSample& last = tracker.samples().back();
  EXPECT_NEAR(last.displacement, 1.0, 2 * dx); // crossed x = 0 on the way
  EXPECT_NEAR(last.crest_position, 2.5, 2 * dx);
  EXPECT_NEAR(last.speed, speed, 1e-4);
  const double L = 0.3 * (1.0 - 1.15e-3 / 0.03); // between the toes at the edge height
  EXPECT_NEAR(last.shape.length, L, 1e-6);
  EXPECT_NEAR(last.Lstoss_over_L, 0.8, 0.01);
  EXPECT_NEAR(last.turnover, last.shape.length / speed, 1.0);
  EXPECT_NEAR(last.t_c, time_scale_tc(last.shape.length, 2.5, 1.15e-3, 0.103, 0.007), 1e-9);
  // The dune moved by more than its length: every grain was lifted once, but the shape is the
  // same, so the overlap at the crest is complete.
  EXPECT_NEAR(last.never_eroded, 0.0, 1e-12);
  EXPECT_NEAR(last.overlap, 1.0, 0.01);
  // An unchanging shape is steady from the start of the phase.
  const PhaseSummary p = tracker.end_phase(100.0);
  EXPECT_TRUE(p.steady);
  EXPECT_NEAR(p.development_time, 0.0, 1e-12);
  EXPECT_NEAR(p.L_eq, L, 1e-6);
}

TEST(Tracker, ReversedPhaseMeasuresTheStossOnTheOtherSide) {
  const Grid1D grid(n, P, Boundary::periodic);
  const std::vector<double> floor(n, 0.0);
  DuneTracker tracker(grid, floor, settings());
  tracker.begin_phase(0.0, dune_at(1.0), Flow{0.103, -1}, -1, 1);
  const DuneSample& s = tracker.samples().back();
  EXPECT_NEAR(s.Lstoss_over_L, 0.2, 0.01);
  EXPECT_EQ(s.phase, 1u);
  EXPECT_EQ(s.displacement, 0.0);
}

namespace {
// The ring's dune shrunk about x = 1 m at a fixed shape: h(x) -> scale h(1 + (x - 1) / scale).
std::vector<double> shrunk(double scale) {
  const std::vector<double> h = dune_at(1.0);
  std::vector<double> out(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = 1.0 + ((static_cast<double>(i) + 0.5) * dx - 1.0) / scale;
    const long k = std::lround(x / dx - 0.5);
    if (k >= 0 && k < static_cast<long>(n))
      out[i] = scale * h[static_cast<std::size_t>(k)];
  }
  return out;
}

// Follows a dune that shrinks as exp(-rate t) for `samples` seconds, one sample a second.
PhaseSummary follow_shrinking_dune(const TrackerSettings& s, double rate, int samples) {
  const Grid1D grid(n, P, Boundary::periodic);
  const std::vector<double> floor(n, 0.0);
  DuneTracker tracker(grid, floor, s);
  tracker.begin_phase(0.0, shrunk(1.0), Flow{0.103, 1}, 1, 0);
  for (int k = 1; k <= samples; ++k) {
    const auto h = shrunk(std::exp(-rate * k));
    tracker.after_step(h);
    tracker.sample(k * 1.0, h, 1);
    EXPECT_NEAR(tracker.samples().back().Lstoss_over_L, 0.8, 0.03);
  }
  // area ~ scale^2
  EXPECT_NEAR(tracker.samples().back().sand, 0.5 * 0.3 * 0.03 * std::exp(-2 * rate * samples),
              2e-6);
  return tracker.end_phase(samples * 1.0);
}
} // namespace

TEST(Tracker, ADuneLosingItsSandIsNotSteadyEvenAtAFixedShape) {
  // Z/L and L_stoss/L stay constant while its t_c, hence the steady window, shrinks with it
  // (0.3 m -> 0.04 m long). Its sand is not steady, so neither is the dune.
  EXPECT_FALSE(follow_shrinking_dune(settings(), 0.01, 200).steady);
}

TEST(Tracker, WithoutTheSandInTheCriterionADuneShrinkingAtAFixedShapeIsSteady) {
  // diagnostics.steady_sand = false: an open bed's barchan that loses sand at a steady shape.
  TrackerSettings s = settings();
  s.steady_sand = false;
  const PhaseSummary p = follow_shrinking_dune(s, 0.002, 200); // 0.3 m -> 0.2 m long
  EXPECT_TRUE(p.steady);
  EXPECT_LT(p.development_time, 50.0);
  // The same dune with its sand in the criterion is not.
  EXPECT_FALSE(follow_shrinking_dune(settings(), 0.002, 200).steady);
}

TEST(Tracker, NoDuneIsNeverSteady) {
  const Grid1D grid(n, P, Boundary::periodic);
  const std::vector<double> floor(n, 0.0), flat(n, 0.0);
  DuneTracker tracker(grid, floor, settings());
  tracker.begin_phase(0.0, flat, Flow{0.103, 1}, 1, 0);
  for (int k = 1; k <= 50; ++k)
    tracker.sample(k * 1.0, flat, 1);
  EXPECT_FALSE(tracker.end_phase(50.0).steady);
}

TEST(Tracker, PositionsStayInTheLabWhenTheFrameFollowsTheDune) {
  // The dune keeps its place in a frame that moves 2 cells per step along +x: its crest moves
  // in the lab by the frame's offset, the shape superposed crest on crest is unchanged, and the
  // lowest surfaces move with the frame (every grain is lifted once the dune has passed).
  const Grid1D grid(n, P, Boundary::open);
  const std::vector<double> floor(n, 0.0);
  DuneTracker tracker(grid, floor, settings());
  const auto h = dune_at(1.0);
  tracker.begin_phase(0.0, h, Flow{0.103, 1}, 1, 0);
  for (int k = 1; k <= 300; ++k) {
    tracker.after_step(h, 2.0 * k * dx);
    tracker.sample(k * 1.0, h, 1);
  }
  const DuneSample& last = tracker.samples().back();
  EXPECT_NEAR(last.displacement, 600 * dx, 1e-9);
  EXPECT_NEAR(last.speed, 2.0 * dx, 1e-9);
  EXPECT_NEAR(last.overlap, 1.0, 1e-12);
  EXPECT_NEAR(last.never_eroded, 0.0, 1e-12); // moved twice its length over the same place
}
