// The progress of a run: the phase (k of n), what ends it, and an estimated finish only where
// one is known.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "observed_run.hpp"

#include "dunes/app/progress.hpp"

using namespace dunes;
using test::ObservedRun;

namespace {
FlowPhaseParams lasting(double duration) {
  FlowPhaseParams p;
  p.end = PhaseEnd::duration;
  p.duration = duration;
  return p;
}
FlowPhaseParams until_steady(double guard) {
  FlowPhaseParams p;
  p.end = PhaseEnd::steady;
  p.steady = true;
  p.max_duration = guard;
  return p;
}

// The progress lines of a run of two 0.5 s phases, taken after every step, as described by a
// Progress of `schedule`.
std::vector<std::string> lines_of(const std::vector<FlowPhaseParams>& schedule) {
  ObservedRun run(test::observed_profile);
  run.phases({1, -1}, 0.5);
  std::FILE* sink = std::tmpfile();
  Progress progress(
      schedule, [] { return 0.5; }, sink);
  std::vector<std::string> lines;
  run.sim.every_step([&](Simulation& s) { lines.push_back(progress.describe(s)); });
  run.sim.run();
  progress.finish(run.sim);
  lines.push_back(progress.describe(run.sim));
  std::fclose(sink);
  return lines;
}

bool any_has(const std::vector<std::string>& lines, const std::string& part) {
  for (const auto& l : lines)
    if (l.find(part) != std::string::npos)
      return true;
  return false;
}
} // namespace

TEST(Progress, ASteadyPhaseShowsHowFullItsWindowIsAndNoFinishOnlyItsGuardsBound) {
  const auto lines = lines_of({until_steady(0.5), lasting(0.5)});
  EXPECT_TRUE(
      any_has(lines, "phase 1 of 2 (until steady: window 50 % in band; guard at t = 0.5 s)"))
      << lines.front();
  EXPECT_TRUE(any_has(lines, "finish not known before the steady phases end (at most "));
  for (const auto& l : lines) // not while a steady phase is running; once it is over, known
    EXPECT_EQ(l.find("estimated finish"),
              l.starts_with("phase 1") ? std::string::npos : l.find("estimated finish"))
        << l;
  EXPECT_TRUE(any_has(lines, "phase 2 of 2 (ends at t = 1 s: "));
  EXPECT_TRUE(any_has(lines, "estimated finish in "));
  EXPECT_TRUE(lines.back().starts_with("finished at t = 1 s")) << lines.back();
}

TEST(Progress, KnownPhasesGiveAnEstimatedFinishAndASteadyOneAheadTakesItAway) {
  const auto known = lines_of({lasting(0.5), lasting(0.5)});
  EXPECT_TRUE(any_has(known, "phase 1 of 2 (ends at t = 0.5 s: "));
  EXPECT_TRUE(any_has(known, "estimated finish in "));
  const auto ahead = lines_of({lasting(0.5), until_steady(0.5)});
  EXPECT_TRUE(any_has(ahead, "phase 1 of 2 (ends at t = 0.5 s: "));
  EXPECT_TRUE(any_has(ahead, ", phase ends in "));
  EXPECT_FALSE(any_has(ahead, "estimated finish"));
}
