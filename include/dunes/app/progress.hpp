#pragma once
// Progress of a long run on stderr: a bar on a terminal, periodic log lines otherwise. It names
// the phase (k of n) and what ends it: a known end (how far the phase is), or the steady
// criterion (how full its window is, with the max_duration guard as an upper bound); and it
// gives an estimated finish only where one is known (no steady phase, nor one of duration_tc,
// ahead), otherwise an upper bound from the guards where they bound the run.
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "dunes/base/params.hpp"

namespace dunes {

class Simulation;

class Progress {
public:
  // `schedule`: the run's phases; `steady_fill`: how full the current steady window is (0 to 1);
  // `label`: put before every line (e.g. the fidelity of a compare run); may be empty.
  Progress(std::vector<FlowPhaseParams> schedule, std::function<double()> steady_fill,
           std::FILE* out, std::string label = "");
  void update(const Simulation& sim);
  void finish(const Simulation& sim);
  // The text of a line (without the bar), for the state of `sim`.
  std::string describe(const Simulation& sim);

private:
  std::vector<FlowPhaseParams> schedule_;
  std::function<double()> steady_fill_;
  std::FILE* out_;
  std::string label_;
  bool terminal_;
  std::size_t phase_ = static_cast<std::size_t>(-1); // of the last line
  double phase_time_ = 0.0, phase_wall_ = 0.0;       // s, at the phase's first line
  double fraction_ = 0.0;                            // of the bar
  bool finished_ = false;
};

} // namespace dunes
