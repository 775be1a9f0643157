#pragma once
// `dunes sweep`: the command line of parameter sweeps, shared by `dunes` and `dunes-mpi`.
#include <CLI/CLI.hpp>

#include <csignal>
#include <string>
#include <vector>

#include "dunes/app/sweep.hpp"

namespace dunes::cli {

struct SweepOptions {
  std::string file;
  std::string output_dir;             // empty: the sweep file's output_dir
  std::vector<std::string> overrides; // --set for every member
  unsigned jobs = 1;
  std::string shard;   // "K/N", 0 <= K < N
  long member = -1;    // run this member only, in this process
  long worker_of = -1; // the sweep process that started this worker (none: run by hand)
  bool gather = false;
};

// Adds the `sweep` subcommand to `app`; the options are filled when it parses.
CLI::App* add_sweep_command(CLI::App& app, SweepOptions& options);

// The sweep file checked and expanded, with the members this invocation is about.
struct SweepPlan {
  sweep::Spec spec;
  std::vector<sweep::Member> members;
  std::vector<std::size_t> selection; // all members, one shard, or one member
};
// Throws SceneError for a bad file, key, value, member index or shard.
SweepPlan plan_sweep(const SweepOptions& options);

// Members of the selection not yet done (pending or failed: a failed one is tried again).
std::vector<std::size_t> still_to_run(const SweepPlan& plan);

// The state of every member as recorded in the output directory.
std::vector<sweep::Result> recorded_results(const SweepPlan& plan);

// Prints the selection as a table (and writes the index of all members if asked); returns the
// exit status: 0 if every member of the selection is done, 3 if one failed, 1 if one is pending.
int finish_sweep(const SweepPlan& plan, const std::vector<sweep::Result>& results,
                 bool write_index);

// SIGINT and SIGTERM set the returned flag (not restarting system calls, so waits return).
const volatile std::sig_atomic_t& install_stop_handlers();

// Runs `dunes sweep` (threads are worker processes of `executable`); exit status as above, 2 for
// bad input, 128 + signal when interrupted.
int run_sweep_command(const SweepOptions& options, int argc, char** argv);

} // namespace dunes::cli
