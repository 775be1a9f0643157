// The `dunes` command line: run and check scenes.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "dunes/io/netcdf.hpp"
#include "dunes/run.hpp"
#include "dunes/simulation.hpp"
#include "dunes/version.hpp"

namespace {

constexpr int exit_bad_input = 2;
constexpr int exit_run_failed = 3;

std::string joined(int argc, char** argv) {
  std::string out;
  for (int i = 0; i < argc; ++i)
    out += (i ? " " : "") + std::string(argv[i]);
  return out;
}

void print_summary(const dunes::RunSummary& s) {
  std::printf("run finished: t = %.6g s, %ld steps, %.2f s wall\n", s.end_time, s.steps,
              s.wall_seconds);
  std::printf("output: %s (%zu records)\n", s.output_path.c_str(), s.records);
  std::printf("sand volume per unit width: initial %.9g m2, final %.9g m2, in %.3g m2, out %.3g "
              "m2\n",
              s.initial_volume, s.final_volume, s.sand_in, s.sand_out);
  std::printf("mass balance error (relative): %.3e\n", s.mass_error);
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"dunes: continuum sand-dune morphodynamics (minimal model)"};
  app.set_version_flag("--version", dunes::version_string());
  app.require_subcommand(1);

  std::string scene_path, output_path;
  std::vector<std::string> overrides;
  bool overwrite = false, quiet = false;

  auto* run = app.add_subcommand("run", "run a scene and write its netCDF output");
  run->add_option("scene", scene_path, "scene file (TOML)")->required();
  run->add_option("-o,--output", output_path, "output file (default: the scene's output.file)");
  run->add_option("--set", overrides, "override a parameter: section.key=value (repeatable)");
  run->add_flag("--overwrite", overwrite, "replace an existing output file");
  run->add_flag("-q,--quiet", quiet, "no progress lines");

  auto* check = app.add_subcommand("check", "check a scene, print its parameters and scales");
  check->add_option("scene", scene_path, "scene file (TOML)")->required();
  check->add_option("--set", overrides, "override a parameter: section.key=value (repeatable)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : exit_bad_input;
  }

  try {
    const dunes::Scene scene = dunes::load_scene(scene_path, overrides);
    if (*check) {
      std::cout << dunes::describe_scene(scene);
      return 0;
    }
    const dunes::RunSummary summary =
        dunes::run_scene(scene, {output_path, overwrite, joined(argc, argv), !quiet});
    print_summary(summary);
    return 0;
  } catch (const dunes::SceneError& e) {
    std::fprintf(stderr, "dunes: error: %s\n", e.what());
    return exit_bad_input;
  } catch (const dunes::nc::Error& e) {
    std::fprintf(stderr, "dunes: error: %s\n", e.what());
    return exit_bad_input;
  } catch (const dunes::NumericalError& e) {
    std::fprintf(stderr, "dunes: the run failed: %s\n", e.what());
    return exit_run_failed;
  }
}
