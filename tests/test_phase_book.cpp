// The book of a run's phases: an ended phase's summary, its attributes in the output and its
// records' final t_c; a sliced bed's development time from the horns; and its part of a
// checkpoint, which puts the attributes in a continued output again.
#include <gtest/gtest.h>

#include <netcdf.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "netcdf_compare.hpp"
#include "observed_run.hpp"
#include "scratch_files.hpp"

#include "dunes/observers/phase_book.hpp"

using namespace dunes;
using test::ObservedRun;

namespace {
std::string output_path(const char* name) {
  return (test::scratch_dir("dunes_phase_book_test") / name).string();
}

double attribute(const std::string& path, const std::string& name) {
  return test::global_attribute(path, name);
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
  EXPECT_EQ(attribute(path, "phase1_direction"), 1.0);
  EXPECT_EQ(attribute(path, "phase2_t_c"), phases[1].t_c);
  EXPECT_EQ(attribute(path, "phase2_L_eq"), phases[1].L_eq);
  EXPECT_TRUE(std::isnan(attribute(path, "phase1_horn_length")));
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
  EXPECT_EQ(attribute(path, "phase1_horn_length"), horns);
  EXPECT_TRUE(same_bits(attribute(path, "phase1_development_time_horns"), development));
}

TEST(PhaseBook, ALoadedBookPutsTheAttributesOfItsPhasesInTheOutputAgain) {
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
  EXPECT_EQ(attribute(path, "phase2_direction"), -1.0);
  EXPECT_EQ(attribute(path, "phase2_t_c"), phases[1].t_c);
  EXPECT_EQ(attribute(path, "phase1_end"), 0.5);
}
