// The output's records: on their schedule and at every phase end, the state's fields with the
// followed dune's series (a sliced bed's horns too), t_c settled when a phase ends, and its part
// of a checkpoint.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "netcdf_compare.hpp"
#include "observed_run.hpp"
#include "scratch_files.hpp"

using namespace dunes;
using test::ObservedRun;
using test::RecordedRun;

namespace {
std::string output_path(const char* name) {
  return (test::scratch_dir("dunes_record_writer_test") / name).string();
}

void serialize_records(Archive& a, RecordWriter& records) {
  a.part(RecordWriter::checkpoint_part, records,
         [](Archive& part, RecordWriter& r) { r.serialize(part); });
}
} // namespace

TEST(RecordWriter, WritesARecordOnItsScheduleAndAtEveryPhaseEnd) {
  const std::string path = output_path("schedule.nc");
  ObservedRun run(test::observed_profile, {"output.every=0.4"});
  run.phases({1, -1}, 1.0);
  {
    RecordedRun recorded(run, path);
    run.sim.run();
    EXPECT_EQ(recorded.records.records(), 7u);
  }
  const auto times = test::read_all(path, "time");
  const std::vector<double> expected{0.0, 0.4, 0.8, 1.0, 1.2, 1.6, 2.0};
  ASSERT_EQ(times.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k)
    EXPECT_NEAR(times[k], expected[k], 1e-12) << k;
  EXPECT_EQ(test::read_all(path, "phase"), (std::vector<double>{1, 1, 1, 1, 2, 2, 2}));
  EXPECT_EQ(test::read_all(path, "flow_direction"), (std::vector<double>{1, 1, 1, 1, -1, -1, -1}));
  const auto h = test::read_all(path, "h");
  EXPECT_EQ(std::vector<double>(h.end() - 128, h.end()), run.sim.state().h);
}

TEST(RecordWriter, ARecordShowsTheFollowedDuneAndOnASlicedBedItsHorns) {
  const std::string path = output_path("sliced.nc");
  ObservedRun run(test::observed_sliced, {"output.every=0.5"});
  run.phases({1}, 0.5);
  double horns = NAN, crest = NAN;
  {
    RecordedRun recorded(run, path);
    run.sim.run();
    horns = recorded.dune.planform(run.sim).horn_mean;
    crest = recorded.dune.tracker().samples().back().shape.height;
  }
  const auto& p = run.scene.params.model;
  const double drag_length = p.grains.density / p.flow.density * p.grains.diameter;
  EXPECT_GT(horns, 0.0);
  EXPECT_EQ(test::read_all(path, "horn_length").back(), horns);
  EXPECT_EQ(test::read_all(path, "horn_length_over_Ldrag").back(), horns / drag_length);
  EXPECT_GT(test::read_all(path, "dune_width").back(), 0.0);
  EXPECT_EQ(test::read_all(path, "crest_height").back(), crest);
}

TEST(RecordWriter, SettlingAPhaseGivesOnlyItsRecordsItsTimeScale) {
  const std::string path = output_path("settled.nc");
  ObservedRun run(test::observed_profile, {"output.every=0.5"});
  run.phases({1, -1}, 1.0);
  {
    RecordedRun recorded(run, path);
    run.sim.run();
    recorded.records.settle_phase(1, 1.0, 4.0);
  }
  const auto t_c = test::read_all(path, "t_c"), ratio = test::read_all(path, "t_over_tc");
  const auto times = test::read_all(path, "time");
  ASSERT_EQ(t_c.size(), 5u); // 0, 0.5 and 1 of the first phase, 1.5 and 2 of the second
  for (std::size_t r = 0; r < 3; ++r)
    EXPECT_NE(t_c[r], 4.0) << r; // the first phase's stay as they were
  for (std::size_t r = 3; r < 5; ++r) {
    EXPECT_EQ(t_c[r], 4.0);
    EXPECT_EQ(ratio[r], (times[r] - 1.0) / 4.0);
  }
}

TEST(RecordWriter, ItsPartOfACheckpointKeepsItsRecordsPhasesAndTimes) {
  const std::string path = output_path("saved.nc");
  ObservedRun run(test::observed_profile, {"output.every=0.5"});
  run.phases({1, -1}, 1.0);
  Archive saved = Archive::saving();
  {
    RecordedRun recorded(run, path);
    run.sim.run();
    serialize_records(saved, recorded.records);
  }
  Archive checkpoint = Archive::loading(saved.table(), "memory");
  EXPECT_EQ(RecordWriter::records_in(checkpoint), 5u);

  ObservedRun other(test::observed_profile, {"output.every=0.5"});
  RecordedRun continued(other, path, 5);
  serialize_records(checkpoint, continued.records);
  EXPECT_EQ(continued.records.records(), 5u);
  Archive again = Archive::saving();
  serialize_records(again, continued.records);
  EXPECT_EQ(again.table(), saved.table());
}

// A step's rounding can leave a cover of -6e-30 m on the bare floor: in the output it would read as
// sand below the floor (and make xarray's colour scale diverge about zero).
TEST(RecordWriter, TheBedIsWrittenNeverBelowTheFloor) {
  const std::string path = output_path("floor.nc");
  ObservedRun run(test::observed_profile, {"output.every=0.5"});
  run.phases({1}, 0.5);
  {
    RecordedRun recorded(run, path);
    run.sim.run();
    run.sim.state().h[0] = run.bed.floor[0] - 6e-30; // bare floor at x_0, as the heap leaves it
    recorded.records.write(run.sim);
  }
  const auto h = test::read_all(path, "h"), surface = test::read_all(path, "h_flow");
  EXPECT_EQ(h.at(h.size() - 128), run.bed.floor[0]);
  EXPECT_GE(surface.at(surface.size() - 128), run.bed.floor[0]);
}
