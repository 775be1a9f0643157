#pragma once
// What a run needs of the process's address space and of physical memory, checked before the
// model is built: under a limit (ulimit -v, RLIMIT_AS) too small for it, FFTW's planner aborts and
// HDF5 crashes when an allocation fails; above the machine's memory or its control group's limit
// (a container's, a batch job's) the kernel kills the run, or it swaps on every step. A run that
// would not fit is refused while nothing is written yet.
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dunes/base/params.hpp"

namespace dunes {

// Not enough memory for a run: what it needs and what the process may have (exit status 3).
class MemoryError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// The physical memory a process may use: the smaller of the machine's memory and its control
// group's limit, and what the machine has free now.
struct PhysicalMemory {
  std::optional<double> limit;     // bytes (none: unknown)
  std::string limit_source;        // "this machine has" or "the cgroup memory limit allows"
  std::optional<double> available; // bytes free now without swapping (MemAvailable)
};

// Read under `root` ("" for this machine; tests give a directory that mimics one):
// proc/meminfo (MemTotal, MemAvailable) and the tightest memory limit of the process's cgroups
// and their ancestors (proc/self/cgroup; memory.max under sys/fs/cgroup for v2,
// memory.limit_in_bytes under sys/fs/cgroup/memory for v1); "max" or a value of 2^60 bytes or
// more is no limit.
PhysicalMemory read_physical_memory(const std::string& root = "");

struct MemoryBudget {
  double needed = 0.0;           // bytes of address space the run will hold at its peak
  std::optional<double> allowed; // bytes the process may hold (none: no limit)
  double resident = 0.0;         // bytes of physical memory the run will touch at its peak
  PhysicalMemory physical;       // what the machine gives the process
  std::size_t cells = 0;         // of the model
  std::string model = "profile"; // profile, sliced or full 3D
};

// The budget of a run of these parameters on `threads` worker threads, with the process's own
// address space now (the program and its libraries) and its limit.
MemoryBudget memory_budget(const ModelParams& p, int threads);

// "not enough memory for a <model> run of N cells (M MB needed, the address-space limit (ulimit
// -v) allows L MB)", or "(M MB of memory needed, this machine has L MB)" when the physical memory
// is what it exceeds: the message of both a refusal before the run and an allocation that failed
// during it.
std::string not_enough_memory(const MemoryBudget& budget);

// Bytes as whole megabytes (MiB, rounded up), as the messages give them.
std::string megabytes_text(double bytes);

// Throws MemoryError when the budget does not fit under the process's address-space limit or its
// physical memory.
void require_memory(const MemoryBudget& budget);

// Runs in `jobs` processes at once (a sweep's workers): throws MemoryError when the `jobs`
// largest budgets together exceed the physical memory, saying how many at once would fit.
void require_memory_together(std::vector<MemoryBudget> budgets, unsigned jobs);

// A warning when the run fits the machine but not what is free on it now (it may swap); none
// otherwise.
std::optional<std::string> memory_warning(const MemoryBudget& budget);

} // namespace dunes
