// Sweeps: sweep files and their checks, product and zip expansion, the members' runs on worker
// processes, the index, resuming and a failed member, on tests/sweeps/tiny_cycle.toml (0.3 s).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

#include <netcdf.h>

#include "cli_runner.hpp"
#include "dunes/app/memory_budget.hpp"
#include "dunes/app/run.hpp"
#include "dunes/app/sweep.hpp"
#include "dunes/io/checkpoint.hpp"
#include "dunes/io/netcdf.hpp"
#include "dunes/io/scene.hpp"

namespace fs = std::filesystem;
using namespace dunes::sweep;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "dunes_sweep_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(fs::path(DUNES_SOURCE_DIR) / "tests/sweeps/tiny_cycle.toml", dir / "tiny.toml");
  return dir;
}

Spec parsed(const fs::path& dir, const std::string& text) {
  return parse_sweep(text, (dir / "sweep.toml").string());
}

std::string refusal(const fs::path& dir, const std::string& text) {
  try {
    parsed(dir, text);
  } catch (const dunes::SceneError& e) {
    return e.what();
  }
  return "(accepted)";
}

// Why check_members refuses the members of `spec` ("(accepted)" if it does not).
std::string member_refusal(const Spec& spec) {
  try {
    check_members(spec, expand(spec));
  } catch (const dunes::SceneError& e) {
    return e.what();
  }
  return "(accepted)";
}

using dunes::test::run_cli;

std::string read(const fs::path& p) {
  std::stringstream s;
  s << std::ifstream(p).rdbuf();
  return s.str();
}

} // namespace

TEST(SweepFile, ProductVariesTheLastAxisFastest) {
  const auto dir = scratch("product");
  const Spec spec = parsed(dir, R"(scene = "tiny.toml"
set = ["grid.nx = 64"]
[[axis]]
key = "flow.u_star"
values = [0.08, 0.1]
[[axis]]
key = "initial.height"
values = [0.01, 0.012, 0.014]
)");
  EXPECT_EQ(spec.scene_path, (dir / "tiny.toml").string());
  EXPECT_EQ(spec.output_dir, "out/sweeps/sweep");
  const auto members = expand(spec);
  ASSERT_EQ(members.size(), 6u);
  EXPECT_EQ(members[1].overrides,
            (std::vector<std::string>{"grid.nx=64", "flow.u_star=0.08", "initial.height=0.012"}));
  EXPECT_EQ(members[3].values[0].second, "0.1");
  EXPECT_EQ(members[3].values[1].second, "0.01");
  EXPECT_EQ(members[5].index, 5u);
}

TEST(SweepFile, ZipPairsPointsAndKeysAxesMoveTogether) {
  const auto dir = scratch("zip");
  const Spec spec = parsed(dir, R"(scene = "tiny.toml"
combine = "zip"
[[axis]]
key = "flow.u_star"
values = [0.08, 0.1, 0.12]
[[axis]]
keys = ["initial.height", "initial.length"]
start = [0.01, 0.1]
stop = [0.02, 0.3]
count = 3
)");
  const auto members = expand(spec);
  ASSERT_EQ(members.size(), 3u);
  EXPECT_EQ(
      members[2].overrides,
      (std::vector<std::string>{"flow.u_star=0.12", "initial.height=0.02", "initial.length=0.3"}));
  EXPECT_EQ(members[1].values[1].second, "0.015");
  EXPECT_EQ(members[1].values[2].second, "0.2");
  EXPECT_NE(refusal(dir, R"(scene = "tiny.toml"
combine = "zip"
[[axis]]
key = "flow.u_star"
values = [0.08, 0.1]
[[axis]]
key = "initial.height"
values = [0.01]
)")
                .find("equal length"),
            std::string::npos);
}

TEST(SweepFile, PhaseKeysAreSweptByTheirNumber) {
  const auto dir = scratch("phase");
  const Spec spec = parsed(dir, R"(scene = "tiny.toml"
[[axis]]
key = "flow.phase[2].u_star"
values = [0.08, 0.12]
)");
  const auto members = expand(spec);
  ASSERT_EQ(members.size(), 2u);
  EXPECT_EQ(members[1].overrides, (std::vector<std::string>{"flow.phase[2].u_star=0.12"}));
  check_members(spec, members); // both are valid scenes
  const std::string file = (dir / "sweep.toml").string();
  const std::string range = refusal(dir, R"(scene = "tiny.toml"
[[axis]]
key = "flow.phase[2].u_star"
values = [0.1, 50.0]
)");
  EXPECT_NE(range.find(file + ":4:16: [flow.phase] u_star = 50.0: out of range"), std::string::npos)
      << range;
  const std::string misspelt = refusal(dir, R"(scene = "tiny.toml"
[[axis]]
key = "flow.phase[2].u_stra"
values = [0.1]
)");
  EXPECT_NE(misspelt.find("did you mean 'flow.phase[2].u_star'"), std::string::npos) << misspelt;
  const Spec missing = parsed(dir, R"(scene = "tiny.toml"
[[axis]]
key = "flow.phase[3].u_star"
values = [0.1]
)");
  const std::string m = member_refusal(missing);
  EXPECT_NE(m.find("member 0 (flow.phase[3].u_star = 0.1)"), std::string::npos) << m;
  EXPECT_NE(m.find("the scene has 2 phases: K must be in [1, 2]"), std::string::npos) << m;
}

TEST(SweepFile, RangesLinearLogAndIntegers) {
  const auto dir = scratch("ranges");
  const Spec spec = parsed(dir, R"(scene = "tiny.toml"
[[axis]]
key = "grid.nx"
start = 64
stop = 256
count = 3
spacing = "log"
)");
  const auto members = expand(spec);
  ASSERT_EQ(members.size(), 3u);
  EXPECT_EQ(members[0].values[0].second, "64");
  EXPECT_EQ(members[1].values[0].second, "128");
  EXPECT_EQ(members[2].values[0].second, "256");
  const std::string bad = refusal(dir, R"(scene = "tiny.toml"
[[axis]]
key = "grid.nx"
start = 64
stop = 129
count = 3
)");
  EXPECT_NE(bad.find("is an integer but point 2 of the range is 96.5"), std::string::npos) << bad;
}

TEST(SweepFile, BadInputNamesFileLineKeyAndAllowedRange) {
  const auto dir = scratch("bad");
  const std::string file = (dir / "sweep.toml").string();
  const std::string range = refusal(dir, R"(scene = "tiny.toml"
[[axis]]
key = "flow.u_star"
values = [0.1, -0.5]
)");
  EXPECT_NE(range.find(file + ":4:16: [flow] u_star = -0.5: out of range; allowed: "),
            std::string::npos)
      << range;
  const std::string unknown = refusal(dir, R"(scene = "tiny.toml"
[[axis]]
key = "flow.u_stra"
values = [0.1]
)");
  EXPECT_NE(unknown.find(file + ":3:7: unknown key 'flow.u_stra'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("did you mean 'flow.u_star'"), std::string::npos) << unknown;
  EXPECT_NE(refusal(dir, "scene = \"tiny.toml\"\nsteps = 3\n").find(file + ":2:9: unknown key"),
            std::string::npos);
  EXPECT_NE(refusal(dir, "[[axis]]\nkey = \"flow.u_star\"\nvalues = [0.1]\n").find("scene"),
            std::string::npos);
  const std::string axis = "[[axis]]\nkey = \"flow.u_star\"\nvalues = [0.1]\n";
  EXPECT_NE(refusal(dir, "scene = \"tiny.toml\"\ncombine = \"all\"\n" + axis)
                .find(file + ":2:11: combine = \"all\": allowed: \"product\" or \"zip\""),
            std::string::npos);
  EXPECT_NE(refusal(dir, "scene = \"tiny.toml\"\noutput_dir = 3\n" + axis)
                .find(file + ":2:14: output_dir must be a string"),
            std::string::npos);
  EXPECT_NE(refusal(dir, "scene = \"tiny.toml\"\n").find("at least one [[axis]]"),
            std::string::npos);
  const std::string fixed =
      refusal(dir, "scene = \"tiny.toml\"\nset = [\"grid.nx=1\"]\n[[axis]]\nkey = "
                   "\"flow.u_star\"\nvalues = [0.1]\n");
  EXPECT_NE(fixed.find(file + ":2:"), std::string::npos) << fixed;
  EXPECT_NE(fixed.find("[grid] nx = 1: out of range"), std::string::npos) << fixed;
}

TEST(SweepFile, ContradictoryMembersAreRefusedBeforeAnyRun) {
  const auto dir = scratch("contradiction");
  // The tiny heap has a height and a length: a mass as well contradicts them.
  const Spec spec = parsed(dir, R"(scene = "tiny.toml"
[[axis]]
key = "initial.mass"
values = [0.0, 1.0]
)");
  const std::string m = member_refusal(spec);
  EXPECT_NE(m.find("member 1 (initial.mass = 1.0)"), std::string::npos) << m;
  EXPECT_NE(m.find("exactly one of initial.height and initial.length"), std::string::npos) << m;
}

TEST(SweepFile, ShardsCoverEveryMemberOnce) {
  std::vector<int> seen(10, 0);
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t m : shard(10, k, 3))
      ++seen[m];
  EXPECT_EQ(seen, std::vector<int>(10, 1));
  EXPECT_EQ(shard(10, 2, 3), (std::vector<std::size_t>{2, 5, 8}));
}

TEST(SweepIndex, NumbersAreWrittenInTheShortestTextThatReadsBack) {
  const auto dir = scratch("index_text");
  const Spec spec = parsed(dir, "scene = \"tiny.toml\"\noutput_dir = \"" + (dir / "out").string() +
                                    "\"\n[[axis]]\nkey = \"flow.u_star\"\nvalues = [0.1]\n");
  Result r;
  r.status = Status::done;
  r.end_time = 76.7;
  r.T_dev_over_tc = 0.1 + 0.2; // 0.30000000000000004: 17 digits are its shortest
  write_index(spec, expand(spec), {r});
  const std::string csv = read(dir / "out/index.csv");
  EXPECT_NE(csv.find(",76.7,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",0.30000000000000004,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("76.700000000000003"), std::string::npos) << csv;
}

TEST(SweepRun, BadSweepExitsTwoAndRunsNothing) {
  const auto dir = scratch("cli_bad");
  std::ofstream(dir / "sweep.toml") << "scene = \"tiny.toml\"\noutput_dir = \"" +
                                           (dir / "out").string() +
                                           "\"\n[[axis]]\nkey = \"grid.nx\"\nvalues = [128, 2]\n";
  const auto r = run_cli("sweep " + (dir / "sweep.toml").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("sweep.toml:5:16: [grid] nx = 2: out of range"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// Three members, one of which fails (too few steps allowed); then resumed.
TEST(SweepRun, IndexFailedMemberAndResume) {
  const auto dir = scratch("cli_run");
  const fs::path out = dir / "out";
  std::ofstream(dir / "sweep.toml") << "scene = \"tiny.toml\"\n[[axis]]\nkeys = "
                                       "[\"flow.u_star\", \"time.max_steps\"]\n"
                                       "values = [[0.1, 100000], [0.12, 5], [0.14, 100000]]\n";
  const std::string sweep = (dir / "sweep.toml").string() + " -o " + out.string();
  const auto first = run_cli("sweep " + sweep + " -j 2");
  EXPECT_EQ(first.status, 3) << first.output; // a member failed
  EXPECT_NE(first.output.find("3 to run on 2 workers"), std::string::npos) << first.output;

  const std::string csv = read(out / "index.csv");
  std::istringstream lines(csv);
  std::string header, row;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("member,flow.u_star,time.max_steps,status,T_dev_over_tc,", 0), 0u)
      << header;
  std::vector<std::string> rows;
  while (std::getline(lines, row))
    rows.push_back(row);
  ASSERT_EQ(rows.size(), 3u) << csv;
  EXPECT_EQ(rows[0].rfind("0,0.1,100000,done,", 0), 0u) << rows[0];
  EXPECT_EQ(rows[1].rfind("1,0.12,5,failed,nan,nan,", 0), 0u) << rows[1];
  EXPECT_NE(rows[1].find("time.max_steps = 5"), std::string::npos) << rows[1];
  EXPECT_EQ(rows[2].rfind("2,0.14,100000,done,", 0), 0u) << rows[2];
  EXPECT_TRUE(fs::exists(out / "member_0000.nc"));
  EXPECT_TRUE(fs::exists(out / "member_0001.failed"));
  EXPECT_TRUE(fs::exists(out / "index.nc"));

  // The developed dune of a finished member is in the index: a steady development time.
  std::istringstream fields(rows[0]);
  std::vector<std::string> f;
  for (std::string x; std::getline(fields, x, ',');)
    f.push_back(x);
  EXPECT_GT(std::stod(f[4]), 0.0);
  // T with its resolution: the interval between the samples it was interpolated between.
  EXPECT_NE(header.find(",T_rev_over_T_dev,T_dev_resolution,T_rev_resolution,Z_over_L,"),
            std::string::npos)
      << header;
  EXPECT_GT(std::stod(f[7]), 0.0);
  EXPECT_GT(std::stod(f[9]), 0.0); // Z/L

  // Resumed: done members are not run again, the failed one is tried again.
  const auto mtime = fs::last_write_time(out / "member_0000.nc");
  const auto second = run_cli("sweep " + sweep);
  EXPECT_EQ(second.status, 3) << second.output;
  EXPECT_NE(second.output.find("1 to run on 1 worker"), std::string::npos) << second.output;
  EXPECT_EQ(fs::last_write_time(out / "member_0000.nc"), mtime);
  EXPECT_EQ(read(out / "index.csv").substr(0, csv.find("\n1,")), csv.substr(0, csv.find("\n1,")));

  // A member removed is run again; --gather alone runs nothing.
  fs::remove(out / "member_0002.nc");
  const auto gathered = run_cli("sweep " + sweep + " --gather");
  EXPECT_NE(read(out / "index.csv").find("2,0.14,100000,pending,"), std::string::npos);
  EXPECT_EQ(gathered.status, 3) << gathered.output;
  const auto third = run_cli("sweep " + sweep + " --shard 0/2");
  EXPECT_NE(third.output.find("2 selected, 1 to run"), std::string::npos) << third.output;
  // The hint names the command that gathers this sweep's index, its directory included.
  EXPECT_NE(third.output.find("`dunes sweep " + sweep + " --gather` writes the index"),
            std::string::npos)
      << third.output;
  EXPECT_TRUE(fs::exists(out / "member_0002.nc"));
}

// An interrupted member leaves its output (.part) and a checkpoint (.part.ckpt), as a run
// stopped by a signal does; the next attempt continues from there, and a finished member keeps
// no checkpoint.
TEST(SweepRun, AnInterruptedMemberResumesFromItsCheckpointAndAFinishedOneKeepsNone) {
  const auto dir = scratch("resume");
  const Spec spec = parsed(dir, "scene = \"tiny.toml\"\noutput_dir = \"" + (dir / "out").string() +
                                    "\"\n[[axis]]\nkey = \"flow.u_star\"\nvalues = [0.1]\n");
  const auto members = expand(spec);
  const std::string out = member_path(spec, 0, 1, ".nc"), part = out + ".part";
  fs::create_directories(spec.output_dir);
  const dunes::Scene scene = dunes::load_scene(spec.scene_path, members[0].overrides);
  dunes::RunOptions interrupted;
  interrupted.output_path = part;
  interrupted.progress = false;
  interrupted.stop_at = 0.1; // s: stopped halfway through the development
  ASSERT_TRUE(dunes::run_scene(scene, interrupted).interrupted);
  const std::string checkpoint = dunes::checkpoint_path(scene.params, part);
  ASSERT_TRUE(fs::exists(checkpoint));
  // A mark in the interrupted attempt's first record: a continued output carries it on.
  int id = -1, h = -1;
  ASSERT_EQ(nc_open(part.c_str(), NC_WRITE, &id), NC_NOERR);
  ASSERT_EQ(nc_inq_varid(id, "h", &h), NC_NOERR);
  const std::size_t first[2] = {0, 0};
  const double mark = 0.125;
  ASSERT_EQ(nc_put_var1_double(id, h, first, &mark), NC_NOERR);
  ASSERT_EQ(nc_close(id), NC_NOERR);

  const Result resumed = run_member(spec, members[0], 1);
  ASSERT_EQ(resumed.status, Status::done) << resumed.error;
  ASSERT_TRUE(fs::exists(out));
  EXPECT_FALSE(fs::exists(checkpoint));
  EXPECT_FALSE(fs::exists(out + ".ckpt"));
  {
    const dunes::nc::File file(out, dunes::nc::Mode::read);
    double value = 0.0;
    ASSERT_EQ(nc_get_var1_double(file.id(), file.variable("h"), first, &value), NC_NOERR);
    EXPECT_EQ(value, mark); // continued, not started afresh
  }
  // The same numbers as a member run in one go.
  const auto fresh_dir = scratch("resume_fresh");
  const Spec fresh =
      parsed(fresh_dir, "scene = \"tiny.toml\"\noutput_dir = \"" + (fresh_dir / "out").string() +
                            "\"\n[[axis]]\nkey = \"flow.u_star\"\nvalues = [0.1]\n");
  const Result whole = run_member(fresh, expand(fresh)[0], 1);
  EXPECT_EQ(resumed.T_dev_over_tc, whole.T_dev_over_tc);
  EXPECT_EQ(resumed.T_rev_over_T_dev, whole.T_rev_over_T_dev);
  EXPECT_EQ(resumed.steps, whole.steps);
}

TEST(SweepRun, OutputsOfOtherParametersAreNotTakenForMembers) {
  const auto dir = scratch("cli_changed");
  const fs::path out = dir / "out";
  auto write = [&](const char* u) {
    std::ofstream(dir / "sweep.toml") << "scene = \"tiny.toml\"\n[[axis]]\nkey = "
                                         "\"flow.u_star\"\nvalues = [" +
                                             std::string(u) + "]\n";
  };
  write("0.1");
  const std::string sweep = (dir / "sweep.toml").string() + " -o " + out.string();
  EXPECT_EQ(run_cli("sweep " + sweep).status, 0);
  write("0.12");
  const auto r = run_cli("sweep " + sweep);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("made with other parameters"), std::string::npos) << r.output;
}

TEST(SweepRun, CommandLineSetReachesEveryWorker) {
  const auto dir = scratch("cli_set");
  std::ofstream(dir / "sweep.toml") << "scene = \"tiny.toml\"\n[[axis]]\nkey = "
                                       "\"flow.u_star\"\nvalues = [0.1, 0.12]\n";
  const auto r = run_cli("sweep " + (dir / "sweep.toml").string() + " -o " +
                         (dir / "out").string() + " -j 2 --set time.max_steps=3");
  EXPECT_EQ(r.status, 3) << r.output;
  const std::string csv = read(dir / "out/index.csv");
  EXPECT_NE(csv.find("0,0.1,failed,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("1,0.12,failed,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("time.max_steps = 3"), std::string::npos) << csv;
  const auto bad = run_cli("sweep " + (dir / "sweep.toml").string() + " --set grid.nx=3");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("[grid] nx = 3: out of range; allowed: an integer in"),
            std::string::npos)
      << bad.output;
}

// Full 3D members of a third of this machine's memory each, four at once: refused before any
// member runs, with the -j that fits.
TEST(SweepRun, MembersThatCannotFitTheMachineTogetherAreRefusedBeforeAnyRuns) {
  const auto limit = dunes::read_physical_memory().limit;
  if (!limit)
    GTEST_SKIP() << "this machine does not say how much memory it has";
  // 543 B a cell of a full 3D run (src/memory_budget.cpp); at most 2^24 cells a run.
  const std::size_t rows =
      std::min<std::size_t>(4096, static_cast<std::size_t>(*limit / 3.0 / 543.0 / 4096.0));
  if (rows < 2)
    GTEST_SKIP() << "this machine has too little memory for a member of 4096 x 2 cells";
  const int jobs = static_cast<int>(*limit / (543.0 * 4096.0 * static_cast<double>(rows))) + 1;
  if (jobs > 32)
    GTEST_SKIP() << "this machine holds 32 members of 2^24 cells at once";
  const auto dir = scratch("cli_memory");
  std::string values;
  for (int k = 0; k < jobs; ++k)
    values += (k ? ", " : "") + std::to_string(0.1 + 0.01 * k);
  std::ofstream(dir / "sweep.toml")
      << "scene = \"tiny.toml\"\noutput_dir = \"" + (dir / "out").string() +
             "\"\n[[axis]]\nkey = \"flow.u_star\"\nvalues = [" + values + "]\n";
  const auto r = run_cli("sweep " + (dir / "sweep.toml").string() + " -j " + std::to_string(jobs) +
                         " --set grid.nx=4096 --set slices.ny=" + std::to_string(rows) +
                         " --set slices.shear=full");
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("not enough memory for " + std::to_string(jobs) + " runs at once"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(" at once fit ("), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}
