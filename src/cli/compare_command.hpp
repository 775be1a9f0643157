#pragma once
// `dunes compare SCENE_2D SCENE_3D`: the 2D profile, the sliced 3D and the full 3D model of one
// scene, run one after the other, side by side: development and reversal times (of the 2D dune,
// of the barchan's central slice and from its horns) against the cost of each fidelity.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

namespace dunes::cli {

struct CompareCommand {
  CLI::App* app = nullptr;
  std::string scene_2d, scene_3d, dir = "out/compare";
  std::vector<std::string> overrides, overrides_3d;
  std::vector<std::string> fidelities{"2d", "sliced", "full"};
  bool overwrite = false; // replace the outputs of an earlier compare
  int threads = 1;        // within each run (base/parallel.hpp)
};

// The most threads `--threads` takes.
inline constexpr int max_threads = 256;

// Adds the subcommand to `app`; the options are parsed into the returned object.
std::unique_ptr<CompareCommand> add_compare_command(CLI::App& app);

// Runs the chosen fidelities and prints the table; `command` is recorded in the outputs.
int run_compare_command(const CompareCommand& command, const std::string& command_line);

} // namespace dunes::cli
