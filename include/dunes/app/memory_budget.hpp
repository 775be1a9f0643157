#pragma once
// What a run needs of the process's address space, checked before the model is built: under a
// limit (ulimit -v, RLIMIT_AS) too small for it, FFTW's planner aborts and HDF5 crashes when an
// allocation fails, so a run that would not fit is refused while nothing is written yet.
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

#include "dunes/base/params.hpp"

namespace dunes {

// Not enough memory for a run: what it needs and what the process may have (exit status 3).
class MemoryError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

struct MemoryBudget {
  double needed = 0.0;           // bytes of address space the run will hold at its peak
  std::optional<double> allowed; // bytes the process may hold (none: no limit)
  std::size_t cells = 0;         // of the model
  std::string model = "profile"; // profile, sliced or full 3D
};

// The budget of a run of these parameters on `threads` worker threads, with the process's own
// address space now (the program and its libraries) and its limit.
MemoryBudget memory_budget(const ModelParams& p, int threads);

// "not enough memory for <what> (N MB needed, M MB allowed)": the message of both a refusal
// before the run and an allocation that failed during it.
std::string not_enough_memory(const MemoryBudget& budget);

// Throws MemoryError when the budget does not fit under the process's limit.
void require_memory(const MemoryBudget& budget);

} // namespace dunes
