// Threads within a run (base/parallel.hpp): the loops visit every piece once, and every fidelity
// steps to the same bits on one, two and three threads, forward and reversed, on a ring and on
// an open bed, with each transverse law.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "dunes/base/parallel.hpp"
#include "dunes/integrators/explicit.hpp"
#include "dunes/integrators/rosenbrock.hpp"
#include "dunes/model/model.hpp"

using namespace dunes;

namespace {

// Restores one worker however a test ends.
struct Threads {
  explicit Threads(int n) { set_worker_threads(n); }
  ~Threads() { set_worker_threads(1); }
};

struct Case {
  std::string name;
  std::size_t nx, ny;
  Boundary boundary;
  bool periodic_y, full;
  Coupling coupling;
  int direction;
};

ModelParams params_of(const Case& c) {
  ModelParams p;
  p.grid = {c.nx, 0.4, c.boundary};
  p.flow.direction = c.direction;
  p.slices.ny = c.ny;
  p.slices.width = 0.1;
  p.slices.periodic = c.periodic_y;
  p.slices.coupling = c.coupling;
  p.slices.diffusivity = 1e-5;
  p.slices.full_shear = c.full;
  return p;
}

// A cone steeper than repose, off the axis of the slices, on a bare floor.
std::vector<double> cone(const Case& c) {
  std::vector<double> h(c.nx * c.ny);
  const double dx = 0.4 / static_cast<double>(c.nx), dy = 0.1 / static_cast<double>(c.ny);
  for (std::size_t j = 0; j < c.ny; ++j)
    for (std::size_t i = 0; i < c.nx; ++i) {
      const double x = (static_cast<double>(i) + 0.5) * dx - 0.15;
      const double y = c.ny > 1 ? (static_cast<double>(j) + 0.5) * dy - 0.04 : 0.0;
      h[j * c.nx + i] = std::max(0.0, 0.02 - 0.6 * std::hypot(x, y));
    }
  return h;
}

struct Outcome {
  std::vector<double> h, tau, q;
};

// 25 steps (with avalanches) of the case on `threads` workers: SSP-RK3, or the linearly implicit
// ROS2 at steps of up to 4 explicit limits.
Outcome run(const Case& c, int threads, bool implicit = false) {
  const Threads workers(threads);
  SlicedModel model(params_of(c), std::vector<double>(c.nx * c.ny, 0.0));
  ExplicitStepper explicit_stepper(model);
  RosenbrockStepper implicit_stepper(model, AdaptiveSettings{});
  Stepper& stepper = implicit ? static_cast<Stepper&>(implicit_stepper) : explicit_stepper;
  State s;
  s.h = cone(c);
  const StepControl control;
  for (int k = 0; k < 25; ++k) {
    if (implicit) // four times the explicit scheme's step from this bed
      implicit_stepper.plan_step(4.0 * explicit_stepper.next_step(model, s, control));
    stepper.step(model, s, control, 1e9);
  }
  return {s.h, model.fields().tau, model.fields().q};
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

} // namespace

TEST(Parallel, ParallelForVisitsEveryIndexOnceOnAnyNumberOfThreads) {
  for (int threads : {1, 2, 3, 7}) {
    const Threads workers(threads);
    std::vector<std::atomic<int>> visits(1001);
    parallel_for(visits.size(), [&](std::size_t i) { visits[i].fetch_add(1); });
    for (const auto& v : visits)
      ASSERT_EQ(v.load(), 1) << threads << " threads";
  }
}

TEST(Parallel, RangesAreContiguousAndCoverEveryIndexOnce) {
  for (int threads : {1, 2, 3, 8}) {
    const Threads workers(threads);
    for (std::size_t count : {0u, 1u, 2u, 5u, 64u}) {
      std::vector<std::atomic<int>> visits(count);
      const std::size_t ranges = parallel_ranges(count, [&](std::size_t begin, std::size_t end) {
        EXPECT_LE(begin, end);
        for (std::size_t i = begin; i < end; ++i)
          visits[i].fetch_add(1);
      });
      EXPECT_LE(ranges, static_cast<std::size_t>(threads));
      for (std::size_t r = 0; r < ranges; ++r)
        EXPECT_LE(range_start(count, ranges, r), range_start(count, ranges, r + 1));
      for (const auto& v : visits)
        EXPECT_EQ(v.load(), 1) << count << " indices on " << threads << " threads";
    }
  }
}

namespace {
const std::vector<Case>& fidelities() {
  static const std::vector<Case> cases = {
      {"profile", 256, 1, Boundary::periodic, true, false, Coupling::none, 1},
      {"sliced ring, flux-proportional", 64, 13, Boundary::periodic, true, false,
       Coupling::flux_proportional, 1},
      {"sliced ring reversed", 64, 13, Boundary::periodic, true, false, Coupling::flux_proportional,
       -1},
      {"sliced open, walls, linear", 64, 10, Boundary::open, false, false, Coupling::linear, 1},
      {"full ring", 64, 14, Boundary::periodic, true, true, Coupling::flux_proportional, 1},
      {"full open reversed, walls", 64, 9, Boundary::open, false, true, Coupling::linear, -1},
  };
  return cases;
}

void expect_same_bits_on_any_thread_count(bool implicit) {
  for (const Case& c : fidelities()) {
    SCOPED_TRACE(c.name);
    const Outcome one = run(c, 1, implicit);
    ASSERT_GT(*std::max_element(one.tau.begin(), one.tau.end()), 0.0); // the flow moves sand
    for (int threads : {2, 3}) {
      const Outcome many = run(c, threads, implicit);
      EXPECT_TRUE(same_bits(one.h, many.h)) << "h on " << threads << " threads";
      EXPECT_TRUE(same_bits(one.tau, many.tau)) << "tau on " << threads << " threads";
      EXPECT_TRUE(same_bits(one.q, many.q)) << "q on " << threads << " threads";
    }
  }
}
} // namespace

TEST(Parallel, EveryFidelityStepsToTheSameBitsOnOneTwoAndThreeThreads) {
  expect_same_bits_on_any_thread_count(false);
}

TEST(Parallel, TheLinearlyImplicitStepGivesTheSameBitsOnOneTwoAndThreeThreads) {
  expect_same_bits_on_any_thread_count(true);
}
