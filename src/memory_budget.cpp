#include "dunes/app/memory_budget.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace dunes {

namespace {

// Address space a run adds per cell at its peak: the model (bench/memory_per_cell.cpp: 234 B a
// cell full, 193 sliced, with a reversed flow), the record buffers and HDF5's chunk and deflate
// buffers of the output, and the checkpoint written, read back and compared. Measured as the
// smallest `ulimit -v` under which a run with records and a checkpoint finishes (2026-12-19,
// `ci` preset): 543 B a cell full, 449 sliced, 451 for a profile, on 5e4 to 3e5 cells; taken
// with a fifth more, so that a run the check lets start does not fail later.
constexpr double full_bytes_per_cell = 650.0;
constexpr double sliced_bytes_per_cell = 540.0;
// The measured figures themselves bound what a run makes resident (every array is touched, and
// resident memory is at most the address space): the physical check uses them without the
// margin, so that it refuses no run that would fit.
constexpr double full_measured_bytes_per_cell = 543.0;
constexpr double sliced_measured_bytes_per_cell = 451.0;
// What a run adds whatever its size (HDF5's and netCDF's state, the scene, the summaries:
// 11 MB measured), with room.
constexpr double fixed_bytes = 24.0 * 1024 * 1024;
constexpr double megabyte = 1024.0 * 1024.0;

// A "Key: N kB" line of a /proc file in bytes (none where the file or the key is missing).
std::optional<double> kilobytes_of(const std::string& path, const std::string& wanted) {
  std::ifstream file(path);
  std::string key;
  double kb = 0.0;
  while (file >> key) {
    if (key == wanted && file >> kb)
      return 1024.0 * kb;
    file.ignore(1 << 12, '\n');
  }
  return std::nullopt;
}

// The process's address space and resident memory now (0 where /proc has none).
double address_space_now() {
  return kilobytes_of("/proc/self/status", "VmSize:").value_or(0.0);
}
double resident_now() {
  return kilobytes_of("/proc/self/status", "VmRSS:").value_or(0.0);
}

// A cgroup's memory limit file: a number of bytes, or "max" (v2) or a huge number (v1, "no limit"
// is the largest page-aligned 63-bit value) when there is none.
std::optional<double> cgroup_limit(const std::string& path) {
  std::ifstream file(path);
  std::string text;
  if (!(file >> text) || text == "max")
    return std::nullopt;
  char* end = nullptr;
  const double bytes = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !(bytes > 0.0) || bytes >= std::ldexp(1.0, 60))
    return std::nullopt;
  return bytes;
}

// A worker thread's stack (RLIMIT_STACK, which glibc gives each new thread; 8 MiB if unlimited).
double thread_stack_bytes() {
  struct rlimit limit {};
  if (getrlimit(RLIMIT_STACK, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY)
    return 8.0 * megabyte;
  return static_cast<double>(limit.rlim_cur);
}

// Keeps in `tightest` the smaller of it and `limit` (either may be none: no limit).
void keep_tighter(std::optional<double>& tightest, std::optional<double> limit) {
  if (limit)
    tightest = tightest ? std::min(*tightest, *limit) : *limit;
}

// The smallest limit of `file` in the cgroup directory `base` + `path` and every one above it up
// to `base`: a process is held by the tightest of its cgroup and its ancestors (a batch job's
// cgroup inside a slice, a container's inside the machine's).
std::optional<double> tightest_limit(const std::string& base, std::string path,
                                     const std::string& file) {
  std::optional<double> tightest;
  while (true) {
    keep_tighter(tightest, cgroup_limit(base + path + "/" + file));
    if (path.empty() || path == "/")
      return tightest;
    path.erase(path.find_last_of('/')); // the parent ("/a/b" -> "/a", "/a" -> "")
  }
}

// The memory limit of this process's cgroups, v2 (the "0::PATH" line of proc/self/cgroup, file
// memory.max) and v1 (the line naming the memory controller, file memory.limit_in_bytes), each
// walked up to its mount; without proc/self/cgroup, the mounts' own files.
std::optional<double> cgroup_memory_limit(const std::string& root) {
  const std::string v2 = root + "/sys/fs/cgroup", v1 = root + "/sys/fs/cgroup/memory";
  std::ifstream cgroups(root + "/proc/self/cgroup");
  std::optional<double> tightest;
  std::string line;
  bool listed = false;
  while (std::getline(cgroups, line)) {
    const auto first = line.find(':'), second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos)
      continue;
    listed = true;
    const std::string controllers = line.substr(first + 1, second - first - 1);
    const std::string path = line.substr(second + 1);
    if (controllers.empty())
      keep_tighter(tightest, tightest_limit(v2, path, "memory.max"));
    else if (("," + controllers + ",").find(",memory,") != std::string::npos)
      keep_tighter(tightest, tightest_limit(v1, path, "memory.limit_in_bytes"));
  }
  if (!listed) {
    keep_tighter(tightest, cgroup_limit(v2 + "/memory.max"));
    keep_tighter(tightest, cgroup_limit(v1 + "/memory.limit_in_bytes"));
  }
  return tightest;
}

} // namespace

std::string megabytes_text(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f", std::ceil(bytes / megabyte));
  return text;
}

PhysicalMemory read_physical_memory(const std::string& root) {
  PhysicalMemory m;
  m.limit = kilobytes_of(root + "/proc/meminfo", "MemTotal:");
  m.limit_source = "this machine has";
  m.available = kilobytes_of(root + "/proc/meminfo", "MemAvailable:");
  const auto cgroup = cgroup_memory_limit(root);
  if (cgroup && (!m.limit || *cgroup < *m.limit)) {
    m.limit = cgroup;
    m.limit_source = "the cgroup memory limit allows";
  }
  return m;
}

MemoryBudget memory_budget(const ModelParams& p, int threads) {
  MemoryBudget b;
  const std::size_t ny = p.slices.ny;
  b.cells = p.grid.nx * ny;
  b.model = ny <= 1 ? "profile" : p.slices.full_shear ? "full 3D" : "sliced";
  const bool full = ny > 1 && p.slices.full_shear;
  const double cells = static_cast<double>(b.cells);
  b.needed = address_space_now() + fixed_bytes +
             (full ? full_bytes_per_cell : sliced_bytes_per_cell) * cells +
             static_cast<double>(threads > 1 ? threads - 1 : 0) * thread_stack_bytes();
  b.resident = resident_now() + fixed_bytes +
               (full ? full_measured_bytes_per_cell : sliced_measured_bytes_per_cell) * cells;
  b.physical = read_physical_memory();
  struct rlimit limit {};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    b.allowed = static_cast<double>(limit.rlim_cur);
  return b;
}

namespace {

bool over_address_space(const MemoryBudget& b) {
  return b.allowed && *b.allowed < b.needed;
}
bool over_physical(const MemoryBudget& b) {
  return b.physical.limit && *b.physical.limit < b.resident;
}

} // namespace

std::string not_enough_memory(const MemoryBudget& b) {
  const std::string run =
      "not enough memory for a " + b.model + " run of " + std::to_string(b.cells) + " cells (";
  if (over_physical(b) && !over_address_space(b))
    return run + megabytes_text(b.resident) + " MB of memory needed, " + b.physical.limit_source +
           " " + megabytes_text(*b.physical.limit) + " MB)";
  std::string text = run + megabytes_text(b.needed) + " MB needed";
  if (b.allowed)
    text += ", the address-space limit (ulimit -v) allows " + megabytes_text(*b.allowed) + " MB";
  return text + ")";
}

void require_memory(const MemoryBudget& b) {
  if (over_address_space(b) || over_physical(b))
    throw MemoryError(not_enough_memory(b));
}

void require_memory_together(std::vector<MemoryBudget> budgets, unsigned jobs) {
  if (budgets.empty())
    return;
  std::sort(budgets.begin(), budgets.end(),
            [](const auto& a, const auto& b) { return a.resident > b.resident; });
  require_memory(budgets.front()); // the largest alone, with its own message
  const PhysicalMemory& physical = budgets.front().physical;
  const std::size_t at_once = std::min<std::size_t>(std::max(1u, jobs), budgets.size());
  double together = 0.0, fitting = 0.0;
  std::size_t fit = 0;
  for (std::size_t k = 0; k < at_once; ++k) {
    together += budgets[k].resident;
    if (physical.limit && together <= *physical.limit) {
      fitting = together;
      fit = k + 1;
    }
  }
  if (!physical.limit || together <= *physical.limit)
    return;
  throw MemoryError("not enough memory for " + std::to_string(at_once) +
                    " runs at once (the largest " + std::to_string(at_once) + " need " +
                    megabytes_text(together) + " MB of memory, " + physical.limit_source + " " +
                    megabytes_text(*physical.limit) + " MB); " + std::to_string(fit) +
                    " at once fit (" + megabytes_text(fitting) + " MB): -j " + std::to_string(fit));
}

std::optional<std::string> memory_warning(const MemoryBudget& b) {
  if (!b.physical.available || *b.physical.available >= b.resident)
    return std::nullopt;
  return "the run needs up to " + megabytes_text(b.resident) + " MB of memory and " +
         megabytes_text(*b.physical.available) +
         " MB are free now (MemAvailable): it may swap, and swapping slows every step";
}

} // namespace dunes
