#include "compare_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "dunes/app/memory_budget.hpp"
#include "dunes/app/run.hpp"

namespace dunes::cli {

std::unique_ptr<CompareCommand> add_compare_command(CLI::App& app) {
  auto c = std::make_unique<CompareCommand>();
  c->app = app.add_subcommand(
      "compare", "run a 2D scene and a 3D scene with sliced and full shear, side by side");
  c->app->add_option("scene_2d", c->scene_2d, "2D scene (TOML)")->required();
  c->app->add_option("scene_3d", c->scene_3d, "sliced 3D scene (TOML)")->required();
  c->app->add_option("--set", c->overrides, "override a parameter in every run (repeatable)");
  c->app->add_option("--set-3d", c->overrides_3d,
                     "override a parameter of the 3D runs only, e.g. a coarser grid (repeatable)");
  c->app
      ->add_option("--fidelities", c->fidelities,
                   "which runs, in this order (default: 2d sliced full)")
      ->check(CLI::IsMember({"2d", "sliced", "full"}))
      ->delimiter(',');
  c->app->add_option("-o,--output-dir", c->dir, "directory of the outputs");
  c->app->add_flag("--overwrite", c->overwrite, "replace the outputs of an earlier compare");
  c->app->add_option("--threads", c->threads, "threads within each run (default 1)")
      ->check(CLI::Range(1, max_threads));
  return c;
}

namespace {

const char* label_of(const std::string& fidelity) {
  return fidelity == "2d" ? "2D profile" : fidelity == "full" ? "full 3D" : "sliced 3D";
}

std::string output_of(const CompareCommand& c, const std::string& fidelity) {
  std::string out = c.dir + "/" + label_of(fidelity) + ".nc";
  std::replace(out.begin(), out.end(), ' ', '_');
  return out;
}

// A number of the table, or why there is none: "not steady" when its phases are `present` (a
// phase ended, at its guard or its duration, before the dune or its horns were steady), "-"
// when the run has no such phase (or no horns).
std::string cell(double value, bool present) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return !std::isnan(value) ? text : present ? "not steady" : "-";
}

} // namespace

int run_compare_command(const CompareCommand& c, const std::string& command_line) {
  if (!c.overwrite) // refused before anything runs
    for (const std::string& fidelity : c.fidelities)
      if (std::filesystem::exists(output_of(c, fidelity)))
        throw SceneError(output_of(c, fidelity) +
                         ": an output of an earlier compare is there; --overwrite replaces it");
  // Every run's scene and memory before the first runs, so that a compare that could not finish
  // (a bad key of a later scene, too little memory for its full 3D run) writes nothing.
  std::vector<Scene> scenes;
  for (const std::string& fidelity : c.fidelities) {
    const bool flat = fidelity == "2d";
    std::vector<std::string> set = c.overrides;
    if (!flat) {
      set.insert(set.end(), c.overrides_3d.begin(), c.overrides_3d.end());
      set.push_back(fidelity == "full" ? "slices.shear=full" : "slices.shear=slices");
    }
    scenes.push_back(load_scene(flat ? c.scene_2d : c.scene_3d, set));
    require_memory(memory_budget(scenes.back().params.model, c.threads));
  }
  std::filesystem::create_directories(c.dir);
  std::printf("%-11s %10s %10s %12s %15s %15s %15s %8s %10s %12s\n", "fidelity", "T_dev/t_c",
              "T_rev/t_c", "T_rev/T_dev", "horns T_dev/tc", "horns T_rev/tc", "horns rev/dev",
              "cells", "steps", "wall (s)");
  for (std::size_t k = 0; k < c.fidelities.size(); ++k) {
    const std::string& fidelity = c.fidelities[k];
    const bool flat = fidelity == "2d";
    const Scene& scene = scenes[k];
    RunOptions options{output_of(c, fidelity), c.overwrite, command_line, true};
    options.progress_label = label_of(fidelity); // on stderr, the table on stdout
    const RunSummary s = run_scene(scene, options);
    const CycleTimes t = cycle_times(s);
    const bool dev = !s.phases.empty(), rev = reversal_phase(s.phases).has_value();
    std::printf("%-11s %10s %10s %12s %15s %15s %15s %8zu %10ld %12.2f\n", label_of(fidelity),
                cell(t.dev, dev).c_str(), cell(t.rev, rev).c_str(),
                cell(t.rev_over_dev, dev && rev).c_str(), cell(t.dev_horns, !flat && dev).c_str(),
                cell(t.rev_horns, !flat && rev).c_str(),
                cell(t.rev_over_dev_horns, !flat && dev && rev).c_str(), s.cells, s.steps,
                s.wall_seconds);
    std::fflush(stdout);
  }
  std::printf("(not steady: the phase ended, at its max_duration guard or its duration, before the "
              "dune was steady; -: no such phase, or no horns on a profile)\n");
  std::printf("outputs in %s/\n", c.dir.c_str());
  return 0;
}

} // namespace dunes::cli
