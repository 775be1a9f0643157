#pragma once
// Runs the dunes command line as a user would (DUNES_CLI, set by tests/CMakeLists.txt) and keeps
// its exit status and output, for the tests of commands.
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace dunes::testing {

struct CliResult {
  int status;
  std::string output; // stdout and stderr
};

inline CliResult run_cli(const std::string& args) {
  const std::string command = std::string(DUNES_CLI) + " " + args + " 2>&1";
  CliResult r{0, ""};
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe))
    r.output += buffer;
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

} // namespace dunes::testing
