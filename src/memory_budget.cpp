#include "dunes/app/memory_budget.hpp"

#include <sys/resource.h>

#include <cmath>
#include <cstdio>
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
// What a run adds whatever its size (HDF5's and netCDF's state, the scene, the summaries:
// 11 MB measured), with room.
constexpr double fixed_bytes = 24.0 * 1024 * 1024;
constexpr double megabyte = 1024.0 * 1024.0;

// The process's address space now (VmSize of /proc/self/status; 0 where there is none).
double address_space_now() {
  std::ifstream status("/proc/self/status");
  std::string key;
  double kb = 0.0;
  while (status >> key) {
    if (key == "VmSize:") {
      status >> kb;
      return 1024.0 * kb;
    }
    status.ignore(1 << 12, '\n');
  }
  return 0.0;
}

// A worker thread's stack (RLIMIT_STACK, which glibc gives each new thread; 8 MiB if unlimited).
double thread_stack_bytes() {
  struct rlimit limit {};
  if (getrlimit(RLIMIT_STACK, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY)
    return 8.0 * megabyte;
  return static_cast<double>(limit.rlim_cur);
}

std::string megabytes(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f", std::ceil(bytes / megabyte));
  return text;
}

} // namespace

MemoryBudget memory_budget(const ModelParams& p, int threads) {
  MemoryBudget b;
  const std::size_t ny = p.slices.ny;
  b.cells = p.grid.nx * ny;
  b.model = ny <= 1 ? "profile" : p.slices.full_shear ? "full 3D" : "sliced";
  const double per_cell =
      ny > 1 && p.slices.full_shear ? full_bytes_per_cell : sliced_bytes_per_cell;
  b.needed = address_space_now() + fixed_bytes + per_cell * static_cast<double>(b.cells) +
             static_cast<double>(threads > 1 ? threads - 1 : 0) * thread_stack_bytes();
  struct rlimit limit {};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    b.allowed = static_cast<double>(limit.rlim_cur);
  return b;
}

std::string not_enough_memory(const MemoryBudget& b) {
  std::string text = "not enough memory for a " + b.model + " run of " + std::to_string(b.cells) +
                     " cells (" + megabytes(b.needed) + " MB needed";
  if (b.allowed)
    text += ", the address-space limit (ulimit -v) allows " + megabytes(*b.allowed) + " MB";
  return text + ")";
}

void require_memory(const MemoryBudget& b) {
  if (b.allowed && *b.allowed < b.needed)
    throw MemoryError(not_enough_memory(b));
}

} // namespace dunes
