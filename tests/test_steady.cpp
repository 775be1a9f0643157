// The plateau criterion on synthetic series: a step, an exponential relaxation, a noisy plateau,
// and how the development time moves with the criterion's window and tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "dunes/diagnostics/steady.hpp"

using namespace dunes;

namespace {
struct Series {
  std::vector<double> t;
  std::vector<std::vector<double>> f;
};
Series sample(double end, double dt, auto fn) {
  Series s;
  s.f.resize(1);
  for (double t = 0.0; t <= end + 1e-12; t += dt) {
    s.t.push_back(t);
    s.f[0].push_back(fn(t));
  }
  return s;
}
} // namespace

TEST(Steady, StepIsSteadyFromTheStep) {
  // Falling until t = 30, then a step onto a plateau.
  const auto s = sample(100.0, 0.5, [](double t) { return t < 30.0 ? 0.3 - 0.003 * t : 0.12; });
  const auto p = find_plateau(s.t, s.f, {10.0, 0.01}, 0.0);
  ASSERT_TRUE(p);
  // The entry lies between the last sample outside (29.5) and the first inside (30).
  EXPECT_GT(p->start, 29.5);
  EXPECT_LE(p->start, 30.0);
  EXPECT_DOUBLE_EQ(p->first_sample, 30.0);
  EXPECT_DOUBLE_EQ(p->resolution, 0.5);
  EXPECT_DOUBLE_EQ(p->detected, 40.0);
  // An unchanging series is steady from the start.
  const auto flat = sample(50.0, 0.5, [](double) { return 0.2; });
  const auto q = find_plateau(flat.t, flat.f, {10.0, 0.01}, 0.0);
  ASSERT_TRUE(q);
  EXPECT_DOUBLE_EQ(q->start, 0.0);
  EXPECT_DOUBLE_EQ(q->resolution, 0.0); // in the band from the first sample on
}

TEST(Steady, RampIntoAPlateauEntersWithinTheTolerance) {
  // 0.3 - 0.003 t down to 0.12 at t = 60: within 1 % (0.0012) of 0.12 from t = 59.6.
  const auto s = sample(200.0, 0.1, [](double t) { return std::max(0.12, 0.3 - 0.003 * t); });
  const auto p = find_plateau(s.t, s.f, {10.0, 0.01}, 0.0);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->start, 59.6, 1e-9); // a straight line is interpolated exactly
}

TEST(Steady, TheEntryIsFoundBetweenSamplesAndDoesNotMoveWithTheSamplingInterval) {
  // 1 + 0.5 exp(-t/10) sampled 0.5 s, 0.1 s and 0.02 s apart: the entries agree within a fifth
  // of the coarser interval (rounded to samples they would move by up to a whole one), each with
  // its interval as its resolution. What remains is the settled value's own dependence on when
  // the plateau is detected, which moves with the sampling too.
  std::vector<double> starts;
  for (double dt : {0.5, 0.1, 0.02}) {
    const auto s = sample(300.0, dt, [](double t) { return 1.0 + 0.5 * std::exp(-t / 10.0); });
    const auto p = find_plateau(s.t, s.f, {20.0, 0.01}, 0.0);
    ASSERT_TRUE(p);
    EXPECT_NEAR(p->resolution, dt, 1e-9);
    EXPECT_LE(p->start, p->first_sample);
    EXPECT_GT(p->start, p->first_sample - dt);
    starts.push_back(p->start);
  }
  EXPECT_NEAR(starts[0], starts[2], 0.2 * 0.5);
  EXPECT_NEAR(starts[1], starts[2], 0.2 * 0.1);
}

TEST(Steady, ExponentialRelaxationEntersItsBandWhereExpected) {
  // f = 1 + a exp(-t/tau): within tol of ~1 from t = tau ln(a/tol).
  const double a = 0.5, tau = 10.0;
  const auto s = sample(300.0, 0.1, [&](double t) { return 1.0 + a * std::exp(-t / tau); });
  std::printf("T_dev of 1 + 0.5 exp(-t/10) against window and tolerance:\n");
  for (double tol : {0.005, 0.01, 0.02, 0.05}) {
    for (double window : {10.0, 20.0, 40.0}) {
      const auto p = find_plateau(s.t, s.f, {window, tol}, 0.0);
      ASSERT_TRUE(p);
      std::printf(
          "  tol %.3f window %4.0f: T_dev = %6.2f (tau ln(a/tol) = %6.2f), detected %6.2f\n", tol,
          window, p->start, tau * std::log(a / tol), p->detected);
      // The settled value f_s (mean of the newest quarter window) still lies above the asymptote
      // at detection, so the entry is where f = f_s (1 + tol): slightly before tau ln(a/tol),
      // the closer the longer the window. f_s is taken at the middle of that quarter.
      const double f_s = 1.0 + a * std::exp(-(p->detected - window / 8.0) / tau);
      const double entry = tau * std::log(a / (f_s * (1.0 + tol) - 1.0));
      EXPECT_NEAR(p->start, entry, 0.3);
      EXPECT_LE(p->start, tau * std::log(a / tol) + 0.1);
    }
  }
}

TEST(Steady, NoisyPlateauIsFoundOnlyWhenTheNoiseFitsTheBand) {
  unsigned seed = 7;
  auto noise = [&] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / 16777216.0 - 0.5; // uniform in [-0.5, 0.5)
  };
  // 0.12 +- 0.4 % noise after a ramp that ends at t = 20.
  std::vector<double> t, f;
  for (int k = 0; k <= 1000; ++k) {
    t.push_back(0.1 * k);
    f.push_back((t.back() < 20.0 ? 0.2 - 0.004 * t.back() : 0.12) * (1.0 + 0.008 * noise()));
  }
  const std::vector<std::vector<double>> series{f};
  const auto found = find_plateau(t, series, {10.0, 0.01}, 0.0);
  ASSERT_TRUE(found);
  EXPECT_NEAR(found->start, 20.0, 0.5);
  EXPECT_FALSE(find_plateau(t, series, {10.0, 0.002}, 0.0)); // tighter than the noise
}

TEST(Steady, AllSeriesMustBeSteadyAndOnlyThePhaseCounts) {
  Series s = sample(100.0, 1.0, [](double t) { return t < 20.0 ? 2.0 : 1.0; });
  s.f.emplace_back();
  for (double t : s.t)
    s.f[1].push_back(t < 50.0 ? 3.0 + t : 53.0);
  const auto p = find_plateau(s.t, s.f, {10.0, 0.01}, 0.0);
  ASSERT_TRUE(p);
  // The second series enters 53 (1 - 0.01) = 52.47 at t = 49.47, on its straight line.
  EXPECT_NEAR(p->start, 49.47, 1e-9);
  // From t = 60 on only: the plateau can't start before the phase.
  const auto later = find_plateau(s.t, s.f, {10.0, 0.01}, 60.0);
  ASSERT_TRUE(later);
  EXPECT_DOUBLE_EQ(later->start, 60.0);
  EXPECT_DOUBLE_EQ(later->detected, 70.0);
}

namespace {
// The plateau by the criterion's words alone, window by window in full (the search without its
// quick rejection of windows), for comparison.
std::optional<Plateau> plateau_by_definition(const Series& s, const SteadyCriterion& c,
                                             double from) {
  std::size_t begin = 0;
  while (begin < s.t.size() && s.t[begin] < from)
    ++begin;
  auto within = [&](double f, double m) { return std::abs(f - m) <= c.tolerance * std::abs(m); };
  for (std::size_t last = begin; last < s.t.size(); ++last) {
    std::size_t first = begin;
    while (s.t[last] - s.t[first] > c.window)
      ++first;
    if (s.t[last] - from < c.window || last - first < 2)
      continue;
    std::size_t recent = last;
    while (recent > first && s.t[last] - s.t[recent - 1] <= 0.25 * c.window)
      --recent;
    bool steady = true;
    std::vector<double> means;
    for (const auto& f : s.f) {
      double mean = 0.0;
      for (std::size_t i = recent; i <= last; ++i)
        mean += f[i];
      means.push_back(mean / static_cast<double>(last - recent + 1));
      for (std::size_t i = first; i <= last; ++i)
        steady = steady && within(f[i], means.back());
    }
    if (steady) {
      std::size_t start = first;
      while (start > begin) {
        bool inside = true;
        for (std::size_t k = 0; k < s.f.size(); ++k)
          inside = inside && within(s.f[k][start - 1], means[k]);
        if (!inside)
          break;
        --start;
      }
      return Plateau{s.t[last], s.t[start], s.t[start], 0.0};
    }
  }
  return std::nullopt;
}
} // namespace

TEST(Steady, TheSearchFindsThePlateauOfTheDefinitionOnNoisySeriesWithGaps) {
  // Relaxations with noise near the band's width, steps back out of the band and missing samples
  // (NaN): the quick rejection of windows must never change which window is steady first.
  unsigned state = 12345;
  auto uniform = [&] { // in [-1, 1)
    state = state * 1664525u + 1013904223u;
    return static_cast<double>(state >> 8) / static_cast<double>(1u << 23) - 1.0;
  };
  int found = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double noise = 0.004 + 0.02 * (0.5 + 0.5 * uniform());
    const double kick_at = 40.0 + 40.0 * (0.5 + 0.5 * uniform());
    Series s;
    s.f.resize(2);
    for (double t = 0.0; t <= 160.0; t += 0.5) {
      s.t.push_back(t);
      const double kick = t > kick_at && t < kick_at + 3.0 ? 0.1 : 0.0;
      s.f[0].push_back(0.12 + 0.05 * std::exp(-t / 15.0) + kick + noise * 0.12 * uniform());
      s.f[1].push_back(
          uniform() > 0.995 ? NAN : 0.6 - 0.1 * std::exp(-t / 25.0) + 0.3 * noise * uniform());
    }
    const SteadyCriterion c{20.0 + 20.0 * (0.5 + 0.5 * uniform()), 0.02};
    const double from = trial % 3 == 0 ? 10.0 : 0.0;
    const auto fast = find_plateau(s.t, s.f, c, from);
    const auto reference = plateau_by_definition(s, c, from);
    ASSERT_EQ(fast.has_value(), reference.has_value()) << "trial " << trial;
    if (fast) {
      ++found;
      EXPECT_EQ(fast->detected, reference->detected) << "trial " << trial;
      EXPECT_EQ(fast->first_sample, reference->first_sample) << "trial " << trial;
    }
  }
  std::printf("plateau search against the definition: %d of 200 series steady\n", found);
  EXPECT_GT(found, 20);
  EXPECT_LT(found, 190);
}
