#pragma once
// `dunes config --template [--fluid air]` prints a scene with every key; `dunes config
// --markdown` prints the reference page docs/parameters.md (reference_docs.hpp).
#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace dunes::cli {

struct ConfigCommand {
  CLI::App* app = nullptr;
  bool scene_template = false, markdown = false;
  std::string fluid = "water";
};

// Adds the subcommand to `app`; the options are parsed into the returned object.
std::unique_ptr<ConfigCommand> add_config_command(CLI::App& app);

// Prints what was asked for; the exit status (2 for a usage error).
int run_config_command(const ConfigCommand& command);

} // namespace dunes::cli
