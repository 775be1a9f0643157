// Checkpoints and restarts: a run stopped at a checkpoint and restarted from it ends with the
// same output, bit for bit, and the same summary as the run that was never stopped; a restart
// of another scene is refused; and the guard's checkpoint holds the last good state.
#include <gtest/gtest.h>
#include <netcdf.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <ostream>
#include <span>
#include <string>

#include "netcdf_compare.hpp"
#include "scratch_files.hpp"

#include "dunes/app/run.hpp"
#include "dunes/diagnostics/horns.hpp"
#include "dunes/io/checkpoint.hpp"

using namespace dunes;
namespace fs = std::filesystem;

namespace {

// Two phases, the first ending when the dune is steady (near t = 8 s), the second reversed.
const std::string two_phases = "[output]\nevery = 1\ncheckpoint_every = 2.5\n"
                               "[diagnostics]\nevery = 0.25\n"
                               "[[flow.phase]]\ndirection = 1\nsteady = true\nmax_duration = 12\n"
                               "[[flow.phase]]\ndirection = -1\nduration = 4\n";
const std::string profile = "[grid]\nnx = 128\nlength = 1.0\n[initial]\nshape = \"heap\"\n"
                            "height = 0.02\nlength = 0.2\ncentre = 0.3\n";
const std::string sliced = "[grid]\nnx = 64\nlength = 1.0\n[slices]\nny = 8\nwidth = 0.2\n"
                           "[initial]\nshape = \"cone\"\nheight = 0.02\nradius = 0.1\n";
// An open bed that recirculates its sand, in a frame that follows the dune (State's inflow, the
// sand in transit and the frame's offset must travel).
const std::string following =
    "[grid]\nnx = 64\nlength = 1.0\nboundary = \"open\"\nfollow_dune = true\n[slices]\nny = 8\n"
    "width = 0.2\n[flow]\nrecirculate = true\n[initial]\nshape = \"cone\"\nheight = 0.02\n"
    "radius = 0.1\ncentre = 0.7\n";

// The profile with a flow history: the phases' flows spin up and reverse over about a second.
const std::string spinning = profile + "[flow]\nspin_up_time = 1.0\n";

// The profile with hysteresis of separation: a bubble persists down to 10 degrees.
const std::string remembering = profile + "[shear]\npersistence_angle_deg = 10.0\n";

fs::path scratch() {
  return test::scratch_dir("dunes_checkpoint_test");
}

RunOptions quiet(const fs::path& out) {
  RunOptions o;
  o.output_path = out.string();
  o.overwrite = true;
  o.progress = false;
  return o;
}

// Everything a summary says but the wall time and the output's name.
void expect_same_summary(const RunSummary& a, const RunSummary& b) {
  EXPECT_EQ(a.end_time, b.end_time);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.initial_volume, b.initial_volume);
  EXPECT_EQ(a.final_volume, b.final_volume);
  EXPECT_EQ(a.sand_in, b.sand_in);
  EXPECT_EQ(a.sand_out, b.sand_out);
  EXPECT_EQ(a.mass_error, b.mass_error);
  EXPECT_EQ(a.records, b.records);
  ASSERT_EQ(a.phases.size(), b.phases.size());
  for (std::size_t k = 0; k < a.phases.size(); ++k) {
    Archive x = Archive::saving(), y = Archive::saving();
    PhaseSummary pa = a.phases[k], pb = b.phases[k];
    serialize(x, pa);
    serialize(y, pb);
    for (const auto& [name, values] : x.table()) // NaN included: compare the bits
      EXPECT_EQ(std::memcmp(values.data(), y.table().at(name).data(), sizeof(double)), 0)
          << "phase " << k + 1 << " " << name;
  }
  ASSERT_EQ(a.horn_development_times.size(), b.horn_development_times.size());
  for (std::size_t k = 0; k < a.horn_development_times.size(); ++k)
    EXPECT_EQ(
        std::memcmp(&a.horn_development_times[k], &b.horn_development_times[k], sizeof(double)), 0);
}

struct RestartCase {
  const char* name;
  const std::string* bed;
  const char* integrator;
  double stop_at; // s: in the first phase or in the second
};

void PrintTo(const RestartCase& c, std::ostream* out) {
  *out << c.name;
}

class Restart : public testing::TestWithParam<RestartCase> {};

} // namespace

TEST_P(Restart, ContinuesBitForBit) {
  const RestartCase& c = GetParam();
  const Scene scene = parse_scene(*c.bed + two_phases, c.name,
                                  {std::string("time.integrator=\"") + c.integrator + "\""});
  const fs::path full = scratch() / (std::string(c.name) + "_full.nc");
  const fs::path part = scratch() / (std::string(c.name) + "_part.nc");
  fs::remove(part.string() + ".ckpt");
  const RunSummary whole = run_scene(scene, quiet(full));
  ASSERT_EQ(whole.phases.size(), 2u);
  ASSERT_TRUE(whole.phases[0].steady) << "the first phase must end on its plateau";

  RunOptions stopping = quiet(part);
  stopping.stop_at = c.stop_at;
  const RunSummary stopped = run_scene(scene, stopping);
  ASSERT_TRUE(stopped.interrupted);
  ASSERT_LT(stopped.end_time, whole.end_time);
  const std::string checkpoint = part.string() + ".ckpt";
  ASSERT_TRUE(fs::exists(checkpoint));
  EXPECT_FALSE(fs::exists(checkpoint + ".tmp"));

  RunOptions restarting = quiet(part);
  restarting.overwrite = false; // the output continues: no overwrite asked for
  restarting.restart = checkpoint;
  const RunSummary restarted = run_scene(scene, restarting);
  EXPECT_FALSE(restarted.interrupted);
  expect_same_summary(whole, restarted);
  EXPECT_EQ(test::bitwise_difference(full.string(), part.string()), "");
}

INSTANTIATE_TEST_SUITE_P(
    ProfileAndSlices, Restart,
    testing::Values(RestartCase{"profile_rk3_phase1", &profile, "ssp_rk3", 3.3},
                    RestartCase{"profile_rk3_phase2", &profile, "ssp_rk3", 9.1},
                    RestartCase{"profile_bs_phase1", &profile, "bogacki_shampine", 3.3},
                    RestartCase{"profile_bs_phase2", &profile, "bogacki_shampine", 9.6},
                    RestartCase{"profile_ros2_phase2", &profile, "ros2", 9.2},
                    RestartCase{"sliced_rk3_phase1", &sliced, "ssp_rk3", 4.2},
                    RestartCase{"sliced_ros2_phase1", &sliced, "ros2", 4.2},
                    RestartCase{"sliced_bs_phase2", &sliced, "bogacki_shampine", 10.1},
                    RestartCase{"following_rk3_phase2", &following, "ssp_rk3", 9.1},
                    RestartCase{"following_bs_phase1", &following, "bogacki_shampine", 4.2},
                    // stopped while the reversed flow decelerates through zero (physics.md §2.5)
                    RestartCase{"spinning_rk3_phase2", &spinning, "ssp_rk3", 9.3},
                    // the separation's memory of brinks travels (physics.md §3.1)
                    RestartCase{"remembering_rk3_phase1", &remembering, "ssp_rk3", 6.1}),
    [](const testing::TestParamInfo<RestartCase>& i) { return std::string(i.param.name); });

// A stopped phase after a reversed one: its horns are those of the reversed dune, also when the
// run restarts in it (the direction of the last moving flow travels in the checkpoint).
TEST(Checkpoint, ARestartInAStoppedPhaseMeasuresTheDuneOfTheLastMovingFlow) {
  const std::string reversed_then_stopped =
      "[output]\nevery = 0.5\ncheckpoint_every = 0.5\n[diagnostics]\nevery = 0.25\n"
      "[[flow.phase]]\ndirection = 1\nduration = 2\n"
      "[[flow.phase]]\ndirection = -1\nduration = 2\n"
      "[[flow.phase]]\ndirection = 0\nduration = 1.5\n";
  const Scene scene = parse_scene(sliced + reversed_then_stopped, "stopped.toml");
  const fs::path full = scratch() / "stopped_full.nc", part = scratch() / "stopped_part.nc";
  fs::remove(part.string() + ".ckpt");
  const RunSummary whole = run_scene(scene, quiet(full));
  RunOptions stopping = quiet(part);
  stopping.stop_at = 4.6; // in the stopped phase
  ASSERT_TRUE(run_scene(scene, stopping).interrupted);
  const Archive checkpoint = read_checkpoint(part.string() + ".ckpt", scene);
  EXPECT_EQ(checkpoint.table().at("simulation.phase").at(0), 2.0);
  RunOptions restarting = quiet(part);
  restarting.overwrite = false;
  restarting.restart = part.string() + ".ckpt";
  expect_same_summary(whole, run_scene(scene, restarting));
  EXPECT_EQ(test::bitwise_difference(full.string(), part.string()), "");

  // The horn length of every record of the stopped phase, facing -x.
  const InitialBed bed = initial_bed(scene);
  const Grid1D grid(64, 1.0, Boundary::periodic);
  const std::size_t cells = bed.floor.size();
  const auto h = test::read_all(full.string(), "h");
  const auto phase = test::read_all(full.string(), "phase");
  const auto horns = test::read_all(full.string(), "horn_length");
  const double edge = scene.params.diagnostics.edge_diameters * scene.params.model.grains.diameter;
  int stopped = 0;
  for (std::size_t r = 0; r < phase.size(); ++r) {
    if (phase[r] != 3.0)
      continue;
    const std::span<const double> bed_then(h.data() + r * cells, cells);
    const Planform facing =
        measure_planform(bed_then, bed.floor, grid.nx, grid.dx, 0.2 / 8, -1, edge, grid.periodic());
    EXPECT_EQ(horns[r], facing.horn_mean) << "record " << r;
    ++stopped;
  }
  EXPECT_EQ(stopped, 3);
}

namespace {
// The checkpoint of a run of `scene` into `out` stopped after t = 1 s.
std::string checkpoint_at_one_second(const Scene& scene, const fs::path& out) {
  RunOptions o = quiet(out);
  o.stop_at = 1.0;
  run_scene(scene, o);
  return out.string() + ".ckpt";
}
} // namespace

TEST(Checkpoint, ARestartOfAnotherSceneIsRefusedButOutputKeysMayChange) {
  const Scene scene = parse_scene(profile + two_phases, "first.toml");
  const std::string checkpoint = checkpoint_at_one_second(scene, scratch() / "refused.nc");
  // Another step control computes another run.
  const Scene other = parse_scene(profile + two_phases, "other.toml", {"time.cfl=0.5"});
  try {
    read_checkpoint(checkpoint, other);
    FAIL() << "a checkpoint of another scene was accepted";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(checkpoint), std::string::npos) << m;
    EXPECT_NE(m.find("time.cfl (checkpoint: 0.8, scene: 0.5)"), std::string::npos) << m;
  }
  // Where the output goes and how often checkpoints are written do not change the run.
  const Scene moved = parse_scene(profile + two_phases, "moved.toml",
                                  {"output.file=\"elsewhere.nc\"", "output.checkpoint_every=7",
                                   "output.checkpoint_wall_every=60"});
  EXPECT_NO_THROW(read_checkpoint(checkpoint, moved));
  EXPECT_NE(trajectory_fingerprint(scene), trajectory_fingerprint(other));
  EXPECT_EQ(trajectory_fingerprint(scene), trajectory_fingerprint(moved));
}

TEST(Checkpoint, ACheckpointOfAnotherLayoutIsRefusedAsSuch) {
  const std::string path = (scratch() / "old_layout.ckpt").string();
  {
    nc::File file(path, nc::Mode::overwrite);
    file.put_attribute(nc::global, "format", "dunes checkpoint 1");
    file.put_attribute(nc::global, "source", "dunes 0.1.0");
    file.end_definitions();
  }
  try {
    read_checkpoint(path, parse_scene(profile + two_phases, "old.toml"));
    FAIL() << "a checkpoint of another layout was read";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path + ": a checkpoint of another layout (\"dunes checkpoint 1\", written "
                            "by dunes 0.1.0)"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("cannot be continued here"), std::string::npos) << m;
  }
}

TEST(Checkpoint, ADamagedCheckpointIsRefusedOnRestart) {
  const Scene scene = parse_scene(profile + two_phases, "damaged.toml");
  const fs::path out = scratch() / "damaged.nc";
  const std::string checkpoint = checkpoint_at_one_second(scene, out);
  ASSERT_NO_THROW(read_checkpoint(checkpoint, scene));
  {
    // One value of the bed changes after the checkpoint was written (as a disk may change it).
    int id = -1, var = -1;
    ASSERT_EQ(nc_open(checkpoint.c_str(), NC_WRITE, &id), NC_NOERR);
    ASSERT_EQ(nc_inq_varid(id, "state.h", &var), NC_NOERR);
    const std::size_t at = 40;
    const double zero = 0.0;
    ASSERT_EQ(nc_put_var1_double(id, var, &at, &zero), NC_NOERR);
    ASSERT_EQ(nc_close(id), NC_NOERR);
  }
  try {
    read_checkpoint(checkpoint, scene);
    FAIL() << "a damaged checkpoint was read";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(checkpoint + ": the checkpoint is damaged"), std::string::npos) << m;
  }
  RunOptions restarting = quiet(out);
  restarting.overwrite = false;
  restarting.restart = checkpoint;
  EXPECT_THROW(run_scene(scene, restarting), SceneError);
  EXPECT_EQ(test::read_all(out.string(), "time").back(), 1.0); // the output as it was
}

TEST(Checkpoint, ARestartRefusesTheOutputOfAnotherRunAndOverwriteRemovesAStaleCheckpoint) {
  const Scene scene = parse_scene(profile + two_phases, "spliced.toml");
  const fs::path out = scratch() / "spliced.nc";
  const std::string checkpoint = checkpoint_at_one_second(scene, out);
  const fs::path saved = scratch() / "spliced_saved.ckpt";
  fs::copy_file(checkpoint, saved, fs::copy_options::overwrite_existing);
  // Another run replaces the output (without checkpoints of its own): the old one goes with it.
  const Scene again = parse_scene(profile + two_phases, "spliced.toml",
                                  {"output.checkpoint_every=0", "time.max_steps=100000"});
  ASSERT_TRUE(fs::exists(checkpoint));
  run_scene(again, quiet(out));
  EXPECT_FALSE(fs::exists(checkpoint));
  // The first run's checkpoint, put back, does not continue the second run's records.
  fs::copy_file(saved, checkpoint);
  const auto records = test::read_all(out.string(), "time").size();
  RunOptions restarting = quiet(out);
  restarting.overwrite = false;
  restarting.restart = checkpoint;
  try {
    run_scene(scene, restarting);
    FAIL() << "a restart spliced another run's records";
  } catch (const nc::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(out.string() + ": is the output of another run"), std::string::npos) << m;
  }
  EXPECT_EQ(test::read_all(out.string(), "time").size(), records);
}

TEST(Checkpoint, AFreshRunNeverReplacesACheckpointSilently) {
  const Scene scene = parse_scene(profile + "[time]\nduration = 0.5\n", "fresh.toml");
  const fs::path out = scratch() / "fresh.nc";
  const std::string checkpoint = out.string() + ".ckpt";
  test::write_file(checkpoint, "an earlier run's checkpoint");
  fs::remove(out);
  RunOptions o = quiet(out);
  o.overwrite = false;
  try {
    run_scene(scene, o);
    FAIL() << "an existing checkpoint was ignored";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("--restart " + checkpoint), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out)); // refused before the output was opened
  EXPECT_EQ(test::read_file(checkpoint), "an earlier run's checkpoint");
}

TEST(Checkpoint, ScheduledCheckpointsLeaveTheTrajectoryAsItIs) {
  const fs::path with = scratch() / "with.nc", without = scratch() / "without.nc";
  const RunSummary a = run_scene(parse_scene(profile + two_phases, "with.toml"), quiet(with));
  const RunSummary b =
      run_scene(parse_scene(profile + two_phases, "without.toml", {"output.checkpoint_every=0"}),
                quiet(without));
  expect_same_summary(a, b);
  EXPECT_EQ(test::bitwise_difference(with.string(), without.string()), "");
}

TEST(Checkpoint, TheGuardKeepsTheLastGoodStateInTheOutputAndTheCheckpoint) {
  const Scene scene = parse_scene(profile + two_phases, "broken.toml");
  const fs::path out = scratch() / "broken.nc";
  RunOptions o = quiet(out);
  std::vector<double> last_good;
  double last_good_time = 0.0;
  o.after_step = [&](Simulation& s) {
    if (s.state().steps == 400) { // the bed breaks after this step, outside the time loop
      last_good = s.state().h;
      last_good_time = s.state().time;
      s.state().h[37] = std::numeric_limits<double>::quiet_NaN();
    }
  };
  try {
    run_scene(scene, o);
    FAIL() << "a non-finite bed went unnoticed";
  } catch (const GuardError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("non-finite"), std::string::npos) << m;
    EXPECT_NE(m.find("in step 401"), std::string::npos) << m;
    EXPECT_NE(m.find("the bed before the step h (m) = nan at cell 37"), std::string::npos) << m;
  }
  // The output's last record and the checkpoint both hold the last good state.
  const auto times = test::read_all(out.string(), "time");
  const auto h = test::read_all(out.string(), "h");
  ASSERT_FALSE(times.empty());
  EXPECT_EQ(times.back(), last_good_time);
  const std::vector<double> last_record(h.end() - static_cast<long>(last_good.size()), h.end());
  EXPECT_EQ(last_record, last_good);
  const Archive a = read_checkpoint(out.string() + ".ckpt", scene);
  EXPECT_EQ(a.table().at("state.h"), last_good);
  EXPECT_EQ(a.table().at("state.time").at(0), last_good_time);
  EXPECT_EQ(a.table().at("state.steps").at(0), 400.0);
}
