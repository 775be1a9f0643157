// Sweeps under faults: a sweep killed outright, a member's output damaged after it was complete,
// the files an attempt left behind, a full disk (tests/sweeps/tiny_cycle.toml).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <signal.h>
#include <string>
#include <thread>
#include <unistd.h>

#include "cli_runner.hpp"
#include "scratch_files.hpp"
#include "small_disk.hpp"

namespace fs = std::filesystem;
using dunes::test::run_cli;

namespace {

// A fresh directory with the tiny scene and a sweep of `values` of u* over it.
fs::path sweep_dir(const std::string& name, const std::string& values) {
  const fs::path dir = fs::temp_directory_path() / "dunes_sweep_faults" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(fs::path(DUNES_SOURCE_DIR) / "tests/sweeps/tiny_cycle.toml", dir / "tiny.toml");
  dunes::test::write_file(dir / "sweep.toml", "scene = \"tiny.toml\"\n[[axis]]\nkey = "
                                              "\"flow.u_star\"\nvalues = [" +
                                                  values + "]\n");
  return dir;
}

// The processes whose command line names `text` (workers of a sweep into that directory).
int processes_naming(const std::string& text) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    std::string cmdline = dunes::test::read_file(entry.path() / "cmdline");
    for (char& c : cmdline)
      if (c == '\0')
        c = ' ';
    if (cmdline.find("--member") != std::string::npos && cmdline.find(text) != std::string::npos)
      ++count;
  }
  return count;
}

// The names in `dir` that end with one of the suffixes an attempt leaves.
std::string leftovers(const fs::path& dir) {
  std::string names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    for (const char* suffix : {".tmp", ".part", ".ckpt", ".lock"})
      if (name.ends_with(suffix))
        names += name + " ";
  }
  return names;
}

} // namespace

TEST(SweepFaults, ASweepKilledOutrightLeavesNoWorkerRunningAndResumesToTheEnd) {
  const fs::path dir = sweep_dir("killed", "0.1, 0.12");
  const fs::path out = dir / "out";
  const std::string sweep =
      (dir / "sweep.toml").string() + " -o " + out.string() + " --set grid.nx=2048";
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string command = std::string(DUNES_CLI) + " sweep " + sweep + " -j 2 > " +
                                (dir / "first.log").string() + " 2>&1";
    execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Both members under way: their outputs are there.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!(fs::exists(out / "member_0000.nc.part") && fs::exists(out / "member_0001.nc.part")) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(processes_naming(out.string()), 2);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  // Each worker is told to stop (SIGTERM), writes its checkpoint and ends.
  for (int k = 0; k < 100 && processes_naming(out.string()) > 0; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(processes_naming(out.string()), 0);

  const auto resumed = run_cli("sweep " + sweep + " -j 2");
  EXPECT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("2 to run"), std::string::npos) << resumed.output;
  EXPECT_TRUE(fs::exists(out / "member_0000.nc"));
  EXPECT_TRUE(fs::exists(out / "member_0001.nc"));
  EXPECT_EQ(leftovers(out), "");
}

TEST(SweepFaults, ADamagedMemberIsNamedWithHowToRunItAgainAndTheRestGoOn) {
  const fs::path dir = sweep_dir("damaged", "0.1, 0.12");
  const fs::path out = dir / "out";
  const std::string sweep = (dir / "sweep.toml").string() + " -o " + out.string();
  ASSERT_EQ(run_cli("sweep " + sweep).status, 0);
  fs::resize_file(out / "member_0000.nc", fs::file_size(out / "member_0000.nc") / 2);

  const auto gathered = run_cli("sweep " + sweep + " --gather");
  EXPECT_EQ(gathered.status, 3) << gathered.output; // a failed member, not bad input
  EXPECT_NE(gathered.output.find("member_0000.nc"), std::string::npos) << gathered.output;
  EXPECT_NE(gathered.output.find("the output is damaged; running the sweep again (without "
                                 "--gather) runs member 0 anew"),
            std::string::npos)
      << gathered.output;
  const std::string csv = dunes::test::read_file(out / "index.csv");
  EXPECT_NE(csv.find("\n0,0.1,failed,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n1,0.12,done,"), std::string::npos) << csv;

  const auto again = run_cli("sweep " + sweep);
  EXPECT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("1 to run"), std::string::npos) << again.output;
  EXPECT_NE(dunes::test::read_file(out / "index.csv").find("\n0,0.1,done,"), std::string::npos);
}

TEST(SweepFaults, WhatAKilledAttemptLeftIsRemovedWhenTheSweepRunsAgain) {
  const fs::path dir = sweep_dir("stale", "0.1, 0.12");
  const fs::path out = dir / "out";
  const std::string sweep = (dir / "sweep.toml").string() + " -o " + out.string();
  ASSERT_EQ(run_cli("sweep " + sweep).status, 0);
  // As a worker killed outright leaves them: temporary files of an output and a checkpoint
  // being written, a checkpoint of a member that finished, a member pending with its own.
  fs::remove(out / "member_0001.nc");
  for (const char* name : {"member_0000.nc.part.ckpt", "member_0000.nc.part.4242.tmp",
                           "member_0001.nc.part.ckpt.4243.tmp", "member_0001.nc.part.4243.tmp"})
    dunes::test::write_file(out / name, "left behind");
  const auto again = run_cli("sweep " + sweep);
  EXPECT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(leftovers(out), "");
}

TEST(SweepFaults, AFullDiskNamesTheReasonOfEachFailedMember) {
  const fs::path dir = sweep_dir("full", "0.1, 0.12");
  const fs::path disk = dir / "disk";
  const auto text = dunes::test::on_small_disk(
      disk, "300k",
      std::string(DUNES_CLI) + " sweep " + (dir / "sweep.toml").string() + " -o " +
          (disk / "out").string() + " --set grid.nx=1024 --set output.every=0.5; s=$?; ls " +
          (disk / "out").string() + "; (exit $s)");
  if (!text)
    GTEST_SKIP() << "no tmpfs mount here";
  EXPECT_NE(text->find("status=3"), std::string::npos) << *text;
  EXPECT_NE(text->find("member 0 failed: no space left on device"), std::string::npos) << *text;
  EXPECT_NE(text->find("member 1 failed: no space left on device"), std::string::npos) << *text;
  EXPECT_EQ(text->find("failed: \n"), std::string::npos) << *text;
  EXPECT_EQ(text->find(".tmp"), std::string::npos) << *text;
  EXPECT_EQ(text->find("index.nc.part"), std::string::npos) << *text;
}
