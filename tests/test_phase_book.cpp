// The book of a run's phases: an ended phase's summary, its variables along flow_phase in the
// output and its records' final t_c; a sliced bed's development time from the horns; thousands
// of phases; and its part of a checkpoint, which puts the summaries in a continued output again.
#include <gtest/gtest.h>

#include <netcdf.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "netcdf_compare.hpp"
#include "observed_run.hpp"
#include "scratch_files.hpp"

#include "dunes/app/run.hpp"
#include "dunes/io/param_table.hpp"
#include "dunes/io/scene.hpp"
#include "dunes/observers/phase_book.hpp"

using namespace dunes;
using test::ObservedRun;

namespace {
std::string output_path(const char* name) {
  return (test::scratch_dir("dunes_phase_book_test") / name).string();
}

// The summary `name` of phase k (from 1) in the output.
double summary(const std::string& path, const std::string& name, std::size_t k) {
  return test::read_all(path, name).at(k - 1);
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// A run's observers as run_scene attaches them, the phase book last.
struct Observed : test::RecordedRun {
  Observed(ObservedRun& run, const std::string& path)
      : RecordedRun(run, path), book(output, dune, records, run.scene.params) {
    book.attach(run.sim);
  }
  PhaseBook book;
};
} // namespace

TEST(PhaseBook, AnEndedPhaseIsSummarisedInTheOutputAndGivesItsRecordsItsTimeScale) {
  const std::string path = output_path("phases.nc");
  ObservedRun run(test::observed_profile, {"output.every=0.5"});
  run.phases({1, -1}, 1.0);
  std::vector<PhaseSummary> phases;
  {
    Observed o(run, path);
    run.sim.run();
    phases = o.book.phases();
    EXPECT_TRUE(std::isnan(o.book.horn_development_times().at(1))); // a profile has no horns
  }
  ASSERT_EQ(phases.size(), 2u);
  EXPECT_EQ(phases[1].index, 1u);
  EXPECT_EQ(phases[1].direction, -1);
  EXPECT_EQ(phases[1].start, 1.0);
  EXPECT_EQ(phases[1].end, 2.0);
  EXPECT_EQ(summary(path, "phase_direction", 1), 1.0);
  EXPECT_EQ(summary(path, "phase_t_c", 2), phases[1].t_c);
  EXPECT_EQ(summary(path, "phase_L_eq", 2), phases[1].L_eq);
  EXPECT_FALSE(nc::File(path, nc::Mode::read).has_variable("phase_horn_length"));
  const auto t_c = test::read_all(path, "t_c");
  ASSERT_EQ(t_c.size(), 5u);
  EXPECT_EQ(t_c, (std::vector<double>{phases[0].t_c, phases[0].t_c, phases[0].t_c, phases[1].t_c,
                                      phases[1].t_c}));
}

TEST(PhaseBook, OnASlicedBedTheHornLengthGivesADevelopmentTimeToo) {
  const std::string path = output_path("horns.nc");
  ObservedRun run(test::observed_sliced, {"diagnostics.every=0.25"});
  run.phases({1}, 1.0);
  double horns = NAN, development = 0.0;
  {
    Observed o(run, path);
    run.sim.run();
    horns = o.dune.horn_lengths().back();
    development = o.book.horn_development_times().at(0);
  }
  EXPECT_GT(horns, 0.0);
  EXPECT_EQ(summary(path, "phase_horn_length", 1), horns);
  EXPECT_TRUE(same_bits(summary(path, "phase_development_time_horns", 1), development));
}

TEST(PhaseBook, ALoadedBookPutsTheSummariesOfItsPhasesInTheOutputAgain) {
  ObservedRun run(test::observed_profile);
  run.phases({1, -1}, 0.5);
  Archive saved = Archive::saving();
  std::vector<PhaseSummary> phases;
  {
    Observed o(run, output_path("saved.nc"));
    run.sim.run();
    o.book.serialize(saved);
    phases = o.book.phases();
  }
  const std::string path = output_path("loaded.nc");
  ObservedRun other(test::observed_profile);
  {
    Observed o(other, path);
    Archive loading = Archive::loading(saved.table(), "memory");
    o.book.serialize(loading);
    ASSERT_EQ(o.book.phases().size(), 2u);
  }
  EXPECT_EQ(summary(path, "phase_direction", 2), -1.0);
  EXPECT_EQ(summary(path, "phase_t_c", 2), phases[1].t_c);
  EXPECT_EQ(summary(path, "phase_end", 1), 0.5);
}

// Each phase's summary and parameters once lived in global attributes (phaseK_name), the whole
// list rewritten at every phase's end: thousands of phases took a time growing with their square
// (2000: 33 s, 3000: 116 s) and then failed in HDF5. Now the file's attributes do not grow with
// the phases.
TEST(PhaseBook, ThousandsOfShortPhasesRunToTheEndWithEverySummaryInTheOutput) {
  constexpr std::size_t count = 2000;
  std::string scene = "[grid]\nnx = 16\nlength = 0.2\n[initial]\nshape = \"heap\"\n"
                      "height = 0.01\nlength = 0.08\n[output]\nevery = 1000.0\n"
                      "[diagnostics]\nevery = 0.01\n";
  for (std::size_t k = 0; k < count; ++k)
    scene +=
        std::string("[[flow.phase]]\ndirection = ") + (k % 2 ? "-1" : "1") + "\nduration = 0.01\n";
  const std::string path = output_path("many_phases.nc");
  RunOptions options;
  options.output_path = path;
  options.overwrite = true;
  options.progress = false;
  const RunSummary done = run_scene(parse_scene(scene, "many.toml"), options);
  EXPECT_EQ(done.phases.size(), count);
  const auto directions = test::read_all(path, "phase_direction");
  ASSERT_EQ(directions.size(), count);
  EXPECT_EQ(directions.back(), -1.0);
  EXPECT_EQ(test::read_all(path, "param_flow_phase_direction").at(count - 2), 1.0);
  EXPECT_NEAR(summary(path, "phase_end", count), 0.01 * count, 1e-9);
  int attributes = 0;
  nc_inq_natts(nc::File(path, nc::Mode::read).id(), &attributes);
  EXPECT_LT(static_cast<std::size_t>(attributes), parameter_table().size() + 20);
}
