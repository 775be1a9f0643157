// The memory a run needs against what the process may have: the address-space limit, the
// machine's memory and its control group's limit (include/dunes/app/memory_budget.hpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "dunes/app/memory_budget.hpp"
#include "scratch_files.hpp"

namespace {

using dunes::test::write_file;
namespace fs = std::filesystem;

constexpr double MiB = 1024.0 * 1024.0;
constexpr double GiB = 1024.0 * MiB;

// A directory that looks like a machine's /proc and /sys to read_physical_memory.
struct FakeMachine {
  fs::path root;
  explicit FakeMachine(const std::string& name) : root(dunes::test::scratch_dir(name)) {
    fs::remove_all(root);
    fs::create_directories(root / "proc");
  }
  ~FakeMachine() { fs::remove_all(root); }
  void meminfo(double total_kb, double available_kb) const {
    write_file(root / "proc" / "meminfo", "MemTotal:       " + std::to_string(long(total_kb)) +
                                              " kB\nMemFree:         1000 kB\nMemAvailable:   " +
                                              std::to_string(long(available_kb)) +
                                              " kB\nBuffers:            0 kB\n");
  }
  void cgroup_v2(const std::string& max) const {
    fs::create_directories(root / "sys" / "fs" / "cgroup");
    write_file(root / "sys" / "fs" / "cgroup" / "memory.max", max + "\n");
  }
  void cgroup_v1(const std::string& limit) const {
    fs::create_directories(root / "sys" / "fs" / "cgroup" / "memory");
    write_file(root / "sys" / "fs" / "cgroup" / "memory" / "memory.limit_in_bytes", limit + "\n");
  }
  // The process's cgroups (proc/self/cgroup) and a limit file at `dir` under the mount.
  void cgroups(const std::string& lines) const {
    fs::create_directories(root / "proc" / "self");
    write_file(root / "proc" / "self" / "cgroup", lines);
  }
  void limit_at(const fs::path& dir, const std::string& file, const std::string& value) const {
    fs::create_directories(root / dir);
    write_file(root / dir / file, value + "\n");
  }
  dunes::PhysicalMemory read() const { return dunes::read_physical_memory(root.string()); }
};

dunes::MemoryBudget budget_of(double resident, dunes::PhysicalMemory physical) {
  dunes::MemoryBudget b;
  b.needed = b.resident = resident;
  b.physical = std::move(physical);
  b.cells = 1u << 20;
  b.model = "full 3D";
  return b;
}

} // namespace

TEST(MemoryBudget, WithoutACgroupLimitTheMachinesMemoryIsTheLimit) {
  const FakeMachine m("dunes_memory_machine");
  m.meminfo(16.0 * 1024 * 1024, 12.0 * 1024 * 1024);
  const auto p = m.read();
  ASSERT_TRUE(p.limit && p.available);
  EXPECT_DOUBLE_EQ(*p.limit, 16.0 * GiB);
  EXPECT_DOUBLE_EQ(*p.available, 12.0 * GiB);
  EXPECT_EQ(p.limit_source, "this machine has");
}

TEST(MemoryBudget, ACgroupV2LimitBelowTheMachinesMemoryIsTheLimit) {
  const FakeMachine m("dunes_memory_v2");
  m.meminfo(16.0 * 1024 * 1024, 12.0 * 1024 * 1024);
  m.cgroup_v2("2147483648");
  const auto p = m.read();
  ASSERT_TRUE(p.limit);
  EXPECT_DOUBLE_EQ(*p.limit, 2.0 * GiB);
  EXPECT_EQ(p.limit_source, "the cgroup memory limit allows");
}

TEST(MemoryBudget, ACgroupV1LimitIsReadWhenThereIsNoV2File) {
  const FakeMachine m("dunes_memory_v1");
  m.meminfo(16.0 * 1024 * 1024, 12.0 * 1024 * 1024);
  m.cgroup_v1("1073741824");
  ASSERT_TRUE(m.read().limit);
  EXPECT_DOUBLE_EQ(*m.read().limit, 1.0 * GiB);
}

TEST(MemoryBudget, ACgroupThatSaysNoLimitLeavesTheMachinesMemory) {
  const FakeMachine v2("dunes_memory_v2_max");
  v2.meminfo(8.0 * 1024 * 1024, 4.0 * 1024 * 1024);
  v2.cgroup_v2("max");
  EXPECT_DOUBLE_EQ(*v2.read().limit, 8.0 * GiB);
  const FakeMachine v1("dunes_memory_v1_none");
  v1.meminfo(8.0 * 1024 * 1024, 4.0 * 1024 * 1024);
  v1.cgroup_v1("9223372036854771712"); // v1's "unlimited"
  EXPECT_DOUBLE_EQ(*v1.read().limit, 8.0 * GiB);
  EXPECT_EQ(v1.read().limit_source, "this machine has");
}

TEST(MemoryBudget, ACgroupLimitAboveTheMachinesMemoryIsNotTheLimit) {
  const FakeMachine m("dunes_memory_v2_above");
  m.meminfo(8.0 * 1024 * 1024, 4.0 * 1024 * 1024);
  m.cgroup_v2("68719476736");
  EXPECT_DOUBLE_EQ(*m.read().limit, 8.0 * GiB);
}

TEST(MemoryBudget, AMachineWithoutProcOrCgroupFilesKnowsNoLimit) {
  const FakeMachine m("dunes_memory_bare");
  const auto p = m.read();
  EXPECT_FALSE(p.limit);
  EXPECT_FALSE(p.available);
  EXPECT_NO_THROW(dunes::require_memory(budget_of(1e15, p)));
  EXPECT_FALSE(dunes::memory_warning(budget_of(1e15, p)));
}

TEST(MemoryBudget, ARunAboveTheCgroupLimitIsRefusedNamingTheLimit) {
  dunes::PhysicalMemory p{1.0 * GiB, "the cgroup memory limit allows", 0.9 * GiB};
  try {
    dunes::require_memory(budget_of(3.0 * GiB, p));
    FAIL() << "a run of 3 GiB was let start under a limit of 1 GiB";
  } catch (const dunes::MemoryError& e) {
    EXPECT_EQ(std::string(e.what()), "not enough memory for a full 3D run of 1048576 cells "
                                     "(3072 MB of memory needed, the cgroup memory limit "
                                     "allows 1024 MB)");
  }
}

TEST(MemoryBudget, ARunAboveWhatIsFreeButWithinTheMachineIsWarnedAndNotRefused) {
  dunes::PhysicalMemory p{16.0 * GiB, "this machine has", 2.0 * GiB};
  const auto b = budget_of(3.0 * GiB, p);
  EXPECT_NO_THROW(dunes::require_memory(b));
  const auto warning = dunes::memory_warning(b);
  ASSERT_TRUE(warning);
  EXPECT_NE(warning->find("3072 MB of memory and 2048 MB are free now"), std::string::npos)
      << *warning;
  EXPECT_FALSE(dunes::memory_warning(budget_of(1.0 * GiB, p)));
}

TEST(MemoryBudget, ASmallRunFitsThisMachineAndItsBudgetCountsWhatIsResidentNow) {
  dunes::ModelParams params;
  params.grid.nx = 1024;
  const auto b = dunes::memory_budget(params, 1);
  EXPECT_GT(b.resident, 1024 * 540.0);
  EXPECT_NO_THROW(dunes::require_memory(b));
}

TEST(MemoryBudget, RunsAtOnceThatDoNotFitTogetherAreRefusedWithTheJobsThatFit) {
  const dunes::PhysicalMemory p{10.0 * GiB, "this machine has", 10.0 * GiB};
  const std::vector<dunes::MemoryBudget> runs{budget_of(1.0 * GiB, p), budget_of(4.0 * GiB, p),
                                              budget_of(4.0 * GiB, p), budget_of(3.0 * GiB, p)};
  EXPECT_NO_THROW(dunes::require_memory_together(runs, 2)); // 4 + 4 GiB
  try {
    dunes::require_memory_together(runs, 3); // 4 + 4 + 3 GiB
    FAIL() << "three runs of 11 GiB together were let start on 10 GiB";
  } catch (const dunes::MemoryError& e) {
    EXPECT_EQ(std::string(e.what()),
              "not enough memory for 3 runs at once (the largest 3 need 11264 MB of memory, this "
              "machine has 10240 MB); 2 at once fit (8192 MB): -j 2");
  }
  EXPECT_NO_THROW(dunes::require_memory_together({budget_of(4.0 * GiB, p)}, 8)); // one to run
}

TEST(MemoryBudget, ARunTooLargeAloneIsRefusedWithItsOwnMessage) {
  const dunes::PhysicalMemory p{2.0 * GiB, "this machine has", 2.0 * GiB};
  try {
    dunes::require_memory_together({budget_of(1.0 * GiB, p), budget_of(3.0 * GiB, p)}, 1);
    FAIL() << "a run of 3 GiB was let start on 2 GiB";
  } catch (const dunes::MemoryError& e) {
    EXPECT_NE(std::string(e.what()).find("(3072 MB of memory needed, this machine has 2048 MB)"),
              std::string::npos)
        << e.what();
  }
}

TEST(MemoryBudget, ALimitOnTheProcesssOwnV1CgroupBelowTheMountIsFound) {
  const FakeMachine m("dunes_memory_v1_nested");
  m.meminfo(16.0 * 1024 * 1024, 12.0 * 1024 * 1024);
  m.cgroups("4:memory:/batch/job_7\n1:cpu:/\n0::/\n");
  m.cgroup_v1("9223372036854771712"); // the mount's root: no limit
  m.limit_at("sys/fs/cgroup/memory/batch", "memory.limit_in_bytes", "9223372036854771712");
  m.limit_at("sys/fs/cgroup/memory/batch/job_7", "memory.limit_in_bytes", "3221225472");
  ASSERT_TRUE(m.read().limit);
  EXPECT_DOUBLE_EQ(*m.read().limit, 3.0 * GiB);
  EXPECT_EQ(m.read().limit_source, "the cgroup memory limit allows");
}

TEST(MemoryBudget, AV2ParentsLimitHoldsItsChildren) {
  const FakeMachine m("dunes_memory_v2_nested");
  m.meminfo(16.0 * 1024 * 1024, 12.0 * 1024 * 1024);
  m.cgroups("0::/user.slice/session/app\n");
  m.limit_at("sys/fs/cgroup/user.slice", "memory.max", "5368709120"); // 5 GiB
  m.limit_at("sys/fs/cgroup/user.slice/session/app", "memory.max", "max");
  EXPECT_DOUBLE_EQ(*m.read().limit, 5.0 * GiB);
}
