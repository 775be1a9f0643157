// The diagnostics of a run: the tracker's samples on their schedule and at phase ends, the horn
// series of a sliced bed, one sample per time, and its part of a checkpoint.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "observed_run.hpp"

#include "dunes/observers/diagnostics_sampler.hpp"

using namespace dunes;
using test::ObservedRun;

TEST(DiagnosticsSampler, SamplesTheDuneOnItsScheduleAndWhereAPhaseBeginsOrEnds) {
  ObservedRun run(test::observed_profile, {"diagnostics.every=0.4"});
  run.phases({1, -1}, 1.0);
  DiagnosticsSampler dune(run.scene.params, run.model);
  dune.attach(run.sim);
  run.sim.run();
  std::vector<double> times, phases;
  for (const DuneSample& s : dune.tracker().samples()) {
    times.push_back(s.time);
    phases.push_back(static_cast<double>(s.phase));
  }
  // The second phase's begins with a sample of its own at its start.
  const std::vector<double> expected{0.0, 0.4, 0.8, 1.0, 1.0, 1.2, 1.6, 2.0};
  ASSERT_EQ(times.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k)
    EXPECT_NEAR(times[k], expected[k], 1e-12) << k;
  EXPECT_EQ(phases, (std::vector<double>{0, 0, 0, 0, 1, 1, 1, 1}));
  EXPECT_FALSE(dune.sliced());
  EXPECT_TRUE(dune.horn_times().empty()); // a profile has no horns
}

TEST(DiagnosticsSampler, WithoutAnIntervalEachPhaseIsSampledAThousandthOfItsTcApart) {
  ObservedRun run(test::observed_profile); // diagnostics.every = 0: from t_c
  EXPECT_EQ(run.scene.params.diagnostics.every, 0.0);
  DiagnosticsSampler dune(run.scene.params, run.model);
  run.phases({1}, 1.0); // the drive of the first phase, for its t_c
  const double t_c = dune.phase_time_scale(run.sim);
  ASSERT_TRUE(std::isfinite(t_c) && t_c > 0.0);
  const double interval = t_c / DiagnosticsSampler::samples_per_tc;
  run.phases({1}, 25.0 * interval);
  dune.attach(run.sim);
  run.sim.run();
  const auto& samples = dune.tracker().samples();
  ASSERT_EQ(samples.size(), 26u); // the phase's start and 25 more
  EXPECT_NEAR(samples[1].time - samples[0].time, interval, 1e-12 * t_c);
  EXPECT_NEAR(samples.back().time, 25.0 * interval, 1e-12 * t_c);
  // A given interval is taken as it is.
  ObservedRun given(test::observed_profile, {"diagnostics.every=0.4"});
  DiagnosticsSampler fixed(given.scene.params, given.model);
  EXPECT_EQ(fixed.sample_interval(given.sim), 0.4);
}

TEST(DiagnosticsSampler, APhaseWithoutADuneOrAFlowIsSampledAtTheRecordsInterval) {
  // No t_c to time a development by: the samples follow the records (output.every), so that the
  // steps landing on them stay long.
  auto sample_times = [](const std::string& text, const std::vector<int>& directions) {
    ObservedRun run(text, {"output.every=0.25"});
    run.phases(directions, 1.0);
    DiagnosticsSampler dune(run.scene.params, run.model);
    dune.attach(run.sim);
    run.sim.run();
    std::vector<double> times;
    for (const DuneSample& s : dune.tracker().samples())
      times.push_back(s.time);
    return times;
  };
  const std::string flat = "[grid]\nnx = 128\nlength = 1.0\n[initial]\nshape = \"flat\"\n"
                           "sand_thickness = 0.05\n";
  EXPECT_EQ(sample_times(flat, {1}), (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0}));
  // A heap is timed by its t_c: a thousandth of it, far below the records' interval.
  EXPECT_GT(sample_times(test::observed_profile, {1}).size(), 100u);
}

TEST(DiagnosticsSampler, OnASlicedBedTheHornLengthIsSampledWithTheDune) {
  ObservedRun run(test::observed_sliced, {"diagnostics.every=0.5"});
  run.phases({1}, 1.0);
  DiagnosticsSampler dune(run.scene.params, run.model);
  std::vector<double> horns_then;
  run.sim.every(0.5, [&](Simulation& s) { horns_then.push_back(dune.planform(s).horn_mean); });
  dune.attach(run.sim);
  run.sim.run();
  ASSERT_TRUE(dune.sliced());
  EXPECT_EQ(dune.horn_times(), (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(dune.horn_lengths(), horns_then);
  EXPECT_GT(dune.horn_lengths().back(), 0.0);
}

TEST(DiagnosticsSampler, TakesOneSampleAtATime) {
  ObservedRun run(test::observed_profile);
  run.phases({1}, 0.5);
  DiagnosticsSampler dune(run.scene.params, run.model);
  dune.attach(run.sim);
  run.sim.run();
  const std::size_t taken = dune.tracker().samples().size();
  const DuneSample& now = dune.sample_now(run.sim); // at the end: the end's sample
  EXPECT_EQ(&now, &dune.tracker().samples().back());
  EXPECT_EQ(dune.tracker().samples().size(), taken);
  run.sim.step();
  dune.sample_now(run.sim);
  dune.sample_now(run.sim);
  EXPECT_EQ(dune.tracker().samples().size(), taken + 1);
  EXPECT_EQ(dune.tracker().samples().back().time, run.sim.state().time);
}

TEST(DiagnosticsSampler, ItsPartOfACheckpointGivesBackWhatItFollowed) {
  ObservedRun run(test::observed_sliced, {"diagnostics.every=0.25"});
  run.phases({1}, 1.0);
  DiagnosticsSampler dune(run.scene.params, run.model);
  dune.attach(run.sim);
  run.sim.run();
  Archive saved = Archive::saving();
  dune.serialize(saved);

  ObservedRun other(test::observed_sliced, {"diagnostics.every=0.25"});
  DiagnosticsSampler loaded(other.scene.params, other.model);
  Archive loading = Archive::loading(saved.table(), "memory");
  loaded.serialize(loading);
  EXPECT_EQ(loaded.horn_times(), dune.horn_times());
  EXPECT_EQ(loaded.horn_lengths(), dune.horn_lengths());
  ASSERT_EQ(loaded.tracker().samples().size(), dune.tracker().samples().size());
  EXPECT_EQ(loaded.tracker().samples().back().crest_position,
            dune.tracker().samples().back().crest_position);
  Archive again = Archive::saving();
  loaded.serialize(again);
  EXPECT_EQ(again.table(), saved.table());
}

TEST(DiagnosticsSampler, AStoppedPhaseMeasuresTheHornsOfTheDuneOfTheLastMovingFlow) {
  ObservedRun run(test::observed_sliced, {"diagnostics.every=0.5"});
  run.phases({1, -1, 0}, 2.0);
  DiagnosticsSampler dune(run.scene.params, run.model);
  const double edge = dune.settings().edge_height;
  auto horns = [&](const Simulation& s, int direction) {
    const Grid1D& g = s.model().grid();
    return measure_planform(s.state().h, s.model().floor(), g.nx, g.dx, s.model().slice_width(),
                            direction, edge, g.periodic())
        .horn_mean;
  };
  std::vector<double> reversed, forward; // the stopped phase's, facing -x and +x
  run.sim.every(0.5, [&](Simulation& s) {
    if (s.phase() == 2) {
      reversed.push_back(horns(s, -1));
      forward.push_back(horns(s, 1));
    }
  });
  dune.attach(run.sim);
  run.sim.run();
  ASSERT_EQ(reversed.size(), 4u); // 4.5 to 6 s
  ASSERT_NE(reversed, forward) << "the dune must face one way";
  const auto& sampled = dune.horn_lengths();
  EXPECT_EQ(std::vector<double>(sampled.end() - 4, sampled.end()), reversed);
  EXPECT_EQ(dune.tracker().samples().back().shape.crest_x,
            dune.shape_now(run.sim).crest_x); // the tracker faces the same way
}
