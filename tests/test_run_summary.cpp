// What a run's summary derives from its phases: which phase is the reversal, and the development
// and reversal times of cycle_times.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dunes/app/run.hpp"

using namespace dunes;

namespace {
// A phase of flow `direction`, steady after T (s) when T >= 0.
PhaseSummary phase(int direction, double T = -1.0) {
  PhaseSummary p;
  p.direction = direction;
  p.steady = T >= 0.0;
  p.development_time = p.steady ? T : 0.0;
  p.development_resolution = p.steady ? 0.01 * T : 0.0;
  p.t_c = 10.0;
  return p;
}

RunSummary run_of(std::vector<PhaseSummary> phases) {
  RunSummary s;
  s.phases = std::move(phases);
  for (std::size_t k = 0; k < s.phases.size(); ++k)
    s.phases[k].index = k;
  return s;
}
} // namespace

TEST(RunSummary, TheReversalIsTheFirstLaterPhaseAgainstTheFirstFlow) {
  EXPECT_EQ(reversal_phase(run_of({phase(1), phase(-1)}).phases), 1u);
  EXPECT_EQ(reversal_phase(run_of({phase(1), phase(0), phase(-1), phase(1)}).phases), 2u);
  EXPECT_EQ(reversal_phase(run_of({phase(-1), phase(-1), phase(0), phase(1)}).phases), 3u);
  EXPECT_EQ(reversal_phase(run_of({phase(1), phase(1), phase(0)}).phases), std::nullopt);
  EXPECT_EQ(reversal_phase(run_of({phase(0), phase(1), phase(-1)}).phases), std::nullopt);
  EXPECT_EQ(reversal_phase({}), std::nullopt);
}

TEST(RunSummary, CycleTimesAreThoseOfTheDevelopmentAndTheReversal) {
  const CycleTimes c = cycle_times(run_of({phase(1, 20.0), phase(0), phase(-1, 5.0)}));
  EXPECT_DOUBLE_EQ(c.dev, 2.0);
  EXPECT_DOUBLE_EQ(c.rev, 0.5);
  EXPECT_DOUBLE_EQ(c.rev_over_dev, 0.25);
}

TEST(RunSummary, CycleTimesCarryTheResolutionOfEachTime) {
  const CycleTimes c = cycle_times(run_of({phase(1, 20.0), phase(0), phase(-1, 5.0)}));
  EXPECT_DOUBLE_EQ(c.dev_resolution, 0.2);
  EXPECT_DOUBLE_EQ(c.rev_resolution, 0.05);
  EXPECT_TRUE(std::isnan(cycle_times(run_of({phase(1), phase(-1, 5.0)})).dev_resolution));
}

TEST(RunSummary, AnUnsteadyReversalLeavesItsTimeUnknownThoughALaterPhaseIsSteady) {
  const CycleTimes c = cycle_times(run_of({phase(1, 20.0), phase(-1), phase(-1, 5.0)}));
  EXPECT_DOUBLE_EQ(c.dev, 2.0);
  EXPECT_TRUE(std::isnan(c.rev));
  EXPECT_TRUE(std::isnan(c.rev_over_dev));
}
