#pragma once
// Runs the dunes command line (DUNES_CLI) as a user would, for the CLI tests.
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace dunes::test {

struct CliResult {
  int status = -1;    // exit status; -1 when the program did not exit normally
  int signal = 0;     // the signal that ended the shell running it, if one did
  std::string output; // stdout and stderr
};

// Runs a shell command line (its stderr joined to its stdout).
inline CliResult run_shell(const std::string& command_line) {
  const std::string command = command_line + " 2>&1";
  CliResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe)
    return r;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe))
    r.output += buffer;
  const int raw = pclose(pipe);
  if (WIFEXITED(raw))
    r.status = WEXITSTATUS(raw); // a shell reports a child killed by signal s as 128 + s
  else if (WIFSIGNALED(raw))
    r.signal = WTERMSIG(raw);
  return r;
}

inline CliResult run_cli(const std::string& args) {
  return run_shell(std::string(DUNES_CLI) + " " + args);
}

} // namespace dunes::test
