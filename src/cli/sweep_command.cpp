#include "sweep_command.hpp"

#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "dunes/app/memory_budget.hpp"
#include "dunes/io/netcdf.hpp"
#include "dunes/io/scene.hpp"

namespace dunes::cli {

namespace {

constexpr int exit_bad_input = 2;
constexpr int exit_run_failed = 3;

volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_stop(int signal) {
  stop_signal = signal;
}

// "K/N" with 0 <= K < N.
std::pair<std::size_t, std::size_t> parse_shard(const std::string& text) {
  std::size_t k = 0, n = 0;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%zu/%zu%c", &k, &n, &rest) != 2 || n == 0 || k >= n)
    throw SceneError("--shard " + text + ": expected K/N with 0 <= K < N (e.g. --shard " +
                     "${SLURM_ARRAY_TASK_ID}/4 for --array=0-3)");
  return {k, n};
}

// Open MPI's launcher sets OMPI_COMM_WORLD_SIZE in every rank's environment.
long mpi_world_size() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  return size ? std::atol(size) : 0;
}

// The command that gathers the index of the sweep `o` runs: its file, output directory and
// `--set`s (a member made with other overrides is not taken for one of this sweep).
std::string gather_command(const SweepOptions& o) {
  std::string command = "dunes sweep " + o.file;
  if (!o.output_dir.empty())
    command += " -o " + o.output_dir;
  for (const auto& set : o.overrides)
    command += " --set " + set;
  return command + " --gather";
}

} // namespace

CLI::App* add_sweep_command(CLI::App& app, SweepOptions& o) {
  auto* sweep = app.add_subcommand(
      "sweep", "run the members of a parameter sweep and write their index (CSV and netCDF)");
  sweep->add_option("sweep", o.file, "sweep file (TOML)")->required();
  sweep->add_option("-j,--jobs", o.jobs, "worker processes running members at once")
      ->check(CLI::Range(1u, 1024u));
  sweep->add_option("-o,--output-dir", o.output_dir,
                    "directory of the members and the index (default: the file's output_dir)");
  sweep->add_option("--set", o.overrides,
                    "override a parameter of every member: section.key=value (repeatable)");
  auto* shard = sweep->add_option("--shard", o.shard,
                                  "run members i with i % N == K only (K/N; for job arrays)");
  auto* member = sweep->add_option("--member", o.member, "run member I only, in this process")
                     ->check(CLI::NonNegativeNumber);
  sweep->add_option("--worker-of", o.worker_of, "(set by a sweep for its workers)")
      ->group(""); // hidden: only a sweep starts its workers
  auto* gather = sweep->add_flag("--gather", o.gather,
                                 "write the index from the members' outputs, running nothing");
  shard->excludes(member)->excludes(gather);
  member->excludes(gather);
  return sweep;
}

SweepPlan plan_sweep(const SweepOptions& o) {
  SweepPlan plan;
  plan.spec = sweep::load_sweep(o.file);
  if (!o.output_dir.empty())
    plan.spec.output_dir = o.output_dir;
  plan.spec.command_sets = o.overrides;
  plan.members = sweep::expand(plan.spec);
  const std::size_t n = plan.members.size();
  if (o.member >= 0) {
    if (static_cast<std::size_t>(o.member) >= n)
      throw SceneError("--member " + std::to_string(o.member) + ": " + o.file +
                       " has members 0 to " + std::to_string(n - 1));
    plan.selection = {static_cast<std::size_t>(o.member)};
    // A worker checks its own member; the sweep that started it has checked them all.
    sweep::check_members(plan.spec, {plan.members[plan.selection.front()]});
    return plan;
  } else if (!o.shard.empty()) {
    const auto [k, count] = parse_shard(o.shard);
    plan.selection = sweep::shard(n, k, count);
  } else {
    plan.selection = sweep::shard(n, 0, 1);
  }
  sweep::check_members(plan.spec, plan.members);
  return plan;
}

std::vector<sweep::Result> recorded_results(const SweepPlan& plan) {
  std::vector<sweep::Result> results;
  for (const auto& m : plan.members)
    results.push_back(sweep::recorded(plan.spec, m, plan.members.size()));
  return results;
}

std::vector<std::size_t> still_to_run(const SweepPlan& plan) {
  std::vector<std::size_t> todo;
  for (std::size_t m : plan.selection)
    if (sweep::recorded(plan.spec, plan.members[m], plan.members.size()).status !=
        sweep::Status::done)
      todo.push_back(m);
  return todo;
}

int finish_sweep(const SweepPlan& plan, const std::vector<sweep::Result>& results,
                 bool write_index) {
  if (write_index)
    sweep::write_index(plan.spec, plan.members, results);
  std::printf("%-7s", "member");
  for (const auto& [key, value] : plan.members.front().values)
    std::printf(" %14s", key.c_str());
  std::printf(" %-8s %10s %10s %11s %8s %9s\n", "status", "T_dev/t_c", "T_rev/t_c", "T_rev/T_dev",
              "Z/L", "wall (s)");
  int status = 0;
  for (std::size_t m : plan.selection) {
    const auto& r = results[m];
    std::printf("%-7zu", m);
    for (const auto& [key, value] : plan.members[m].values)
      std::printf(" %14s", value.c_str());
    std::printf(" %-8s %10.4g %10.4g %11.4g %8.4g %9.1f\n", sweep::status_name(r.status),
                r.T_dev_over_tc, r.T_rev_over_tc, r.T_rev_over_T_dev, r.Z_over_L, r.wall_seconds);
    if (r.status == sweep::Status::failed) {
      std::printf("        error: %s\n", r.error.c_str());
      status = exit_run_failed;
    } else if (r.status == sweep::Status::pending && status == 0) {
      status = 1;
    }
  }
  if (write_index)
    std::printf("index: %s/index.csv, %s/index.nc\n", plan.spec.output_dir.c_str(),
                plan.spec.output_dir.c_str());
  return status;
}

// The members still to run, `jobs` at a time in processes of their own, before any starts: a
// member too large alone is named, and a sweep whose largest members would not fit the machine
// together is refused with the -j that fits.
void require_sweep_memory(const SweepPlan& plan, unsigned jobs) {
  std::vector<MemoryBudget> budgets;
  for (std::size_t m : still_to_run(plan)) {
    const auto& member = plan.members[m];
    budgets.push_back(
        memory_budget(load_scene(plan.spec.scene_path, member.overrides).params.model, 1));
    try {
      require_memory(budgets.back());
    } catch (const MemoryError& e) {
      throw MemoryError(plan.spec.path + ": member " + std::to_string(member.index) + " (" +
                        sweep::member_values_text(member) + "): " + e.what());
    }
  }
  require_memory_together(std::move(budgets), jobs);
}

const volatile std::sig_atomic_t& install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0; // no SA_RESTART: a wait returns with EINTR
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  return stop_signal;
}

int run_sweep_command(const SweepOptions& o, int argc, char** argv) {
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  if (mpi_world_size() > 1 && (o.member >= 0 || o.gather)) {
    std::fprintf(stderr, "dunes: error: --member and --gather would run on every MPI rank at "
                         "once; run them without mpirun\n");
    return exit_bad_input;
  }
  if (mpi_world_size() > 1) {
    // Under mpirun: the MPI build of the same command spreads the members over the ranks.
    std::string mpi = (std::filesystem::path(self).parent_path() / "dunes-mpi").string();
    std::vector<char*> args{mpi.data()};
    for (int i = 1; i < argc; ++i)
      args.push_back(argv[i]);
    args.push_back(nullptr);
    execv(mpi.c_str(), args.data());
    std::fprintf(stderr,
                 "dunes: error: launched by mpirun (OMPI_COMM_WORLD_SIZE = %ld) but %s cannot "
                 "be run; configure with Open MPI (libopenmpi-dev) to build it\n",
                 mpi_world_size(), mpi.c_str());
    return exit_bad_input;
  }
  try {
    const SweepPlan plan = plan_sweep(o);
    if (o.member < 0 && !o.gather)
      require_sweep_memory(plan, o.jobs);
    const auto& stop = install_stop_handlers();
    std::filesystem::create_directories(plan.spec.output_dir); // members and logs go there
    if (o.member >= 0) { // a worker, or one member run by hand
      if (o.worker_of >= 0 && !sweep::end_with_parent(o.worker_of)) {
        std::printf("member %ld pending: the sweep that started it has ended\n", o.member);
        return 128 + SIGTERM;
      }
      const auto& member = plan.members[static_cast<std::size_t>(o.member)];
      const sweep::Result r = sweep::run_member(plan.spec, member, plan.members.size(), &stop);
      std::printf("member %ld %s%s%s\n", o.member, sweep::status_name(r.status),
                  r.error.empty() ? "" : ": ", r.error.c_str());
      // Its files are closed: without the library's exit handlers, which flush a file that
      // failed on a full disk once more and crash (the sweep would see a signal, not the reason).
      std::fflush(stdout);
      std::fflush(stderr);
      std::_Exit(stop ? 128 + int(stop) : r.status == sweep::Status::done ? 0 : exit_run_failed);
    }
    if (!o.gather) {
      const auto todo = still_to_run(plan);
      std::printf("%s: %zu members, %zu selected, %zu to run on %u worker%s; outputs in %s/\n",
                  o.file.c_str(), plan.members.size(), plan.selection.size(), todo.size(), o.jobs,
                  o.jobs == 1 ? "" : "s", plan.spec.output_dir.c_str());
      std::fflush(stdout);
      sweep::tidy_members(plan.spec, plan.members, plan.selection); // what a kill left
      sweep::run_workers(plan.spec, plan.members, todo, o.jobs, self, &stop);
      sweep::tidy_members(plan.spec, plan.members, plan.selection);
    }
    const bool whole = o.shard.empty();
    const int status = finish_sweep(plan, recorded_results(plan), whole);
    if (!whole)
      std::printf("shard %s finished; `%s` writes the index\n", o.shard.c_str(),
                  gather_command(o).c_str());
    return stop ? 128 + int(stop) : status;
  } catch (const SceneError& e) {
    std::fprintf(stderr, "dunes: error: %s\n", e.what());
    return exit_bad_input;
  } catch (const nc::WriteError& e) { // a full disk
    std::fprintf(stderr, "dunes: the sweep failed: %s\n", e.what());
    return exit_run_failed;
  } catch (const nc::Error& e) {
    std::fprintf(stderr, "dunes: error: %s\n", e.what());
    return exit_bad_input;
  } catch (const std::filesystem::filesystem_error& e) { // e.g. an output directory not writable
    std::fprintf(stderr, "dunes: error: %s\n", e.what());
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dunes: the sweep failed: %s\n", e.what());
    return exit_run_failed;
  }
}

} // namespace dunes::cli
