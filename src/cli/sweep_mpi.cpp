// dunes-mpi: `mpirun -n P dunes-mpi sweep SWEEP.toml` (or `mpirun -n P dunes sweep ...`, which
// execs this) spreads the members of a sweep over P ranks, each running its members one after
// another in its own process, and gathers their results on rank 0, which writes the index.
// A separate executable, so that `dunes` itself neither links MPI nor needs mpirun.
#include <mpi.h>

#include <cstdio>
#include <cstring>
#include <filesystem>

#include "dunes/io/netcdf.hpp"
#include "dunes/io/scene.hpp"
#include "sweep_command.hpp"

namespace {

using dunes::sweep::Result;

// Results as bytes for the gather: per member its index, status, numbers and error.
void append(std::string& out, const void* data, std::size_t size) {
  out.append(static_cast<const char*>(data), size);
}
std::string encode(const std::vector<std::pair<std::size_t, Result>>& results) {
  std::string out;
  for (const auto& [m, r] : results) {
    const std::uint64_t index = m, status = static_cast<std::uint64_t>(r.status);
    const std::uint64_t length = r.error.size();
    append(out, &index, sizeof index);
    append(out, &status, sizeof status);
    for (const auto& c : dunes::sweep::result_columns())
      append(out, &(r.*c.value), sizeof(double));
    append(out, &length, sizeof length);
    out += r.error;
  }
  return out;
}
void decode(const std::string& bytes, std::vector<Result>& results) {
  std::size_t at = 0;
  auto take = [&](void* data, std::size_t size) {
    std::memcpy(data, bytes.data() + at, size);
    at += size;
  };
  while (at < bytes.size()) {
    std::uint64_t index = 0, status = 0, length = 0;
    take(&index, sizeof index);
    take(&status, sizeof status);
    Result& r = results.at(index);
    r.status = static_cast<dunes::sweep::Status>(status);
    for (const auto& c : dunes::sweep::result_columns())
      take(&(r.*c.value), sizeof(double));
    take(&length, sizeof length);
    r.error = bytes.substr(at, length);
    at += length;
  }
}

// Every rank's bytes, concatenated on rank 0.
std::string gather(const std::string& mine, int rank, int ranks) {
  const int size = static_cast<int>(mine.size());
  std::vector<int> sizes(static_cast<std::size_t>(ranks)), offsets(sizes.size());
  MPI_Gather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string all;
  if (rank == 0) {
    for (std::size_t r = 1; r < sizes.size(); ++r)
      offsets[r] = offsets[r - 1] + sizes[r - 1];
    all.resize(static_cast<std::size_t>(offsets.back() + sizes.back()));
  }
  MPI_Gatherv(mine.data(), size, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  return all;
}

int run(int argc, char** argv, int rank, int ranks) {
  CLI::App app{"dunes-mpi: the members of a sweep spread over MPI ranks"};
  app.require_subcommand(1);
  dunes::cli::SweepOptions o;
  dunes::cli::add_sweep_command(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = rank == 0 ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 1);
    return code == 0 ? 0 : 2;
  }
  if (o.member >= 0 || o.gather || o.jobs != 1) {
    if (rank == 0)
      std::fprintf(stderr, "dunes-mpi: error: --member, --gather and -j are for `dunes sweep`; "
                           "under MPI every rank is one worker\n");
    return 2;
  }
  dunes::cli::SweepPlan plan;
  try {
    plan = dunes::cli::plan_sweep(o); // on every rank: the same file gives the same members
  } catch (const dunes::SceneError& e) {
    if (rank == 0)
      std::fprintf(stderr, "dunes: error: %s\n", e.what());
    return 2;
  }
  const auto& stop = dunes::cli::install_stop_handlers();

  // Rank 0 decides what is left to run; then every rank takes every ranks-th member of that
  // list.
  std::vector<std::uint64_t> todo;
  int ok = 1;
  if (rank == 0) {
    try {
      std::filesystem::create_directories(plan.spec.output_dir); // members go there
      for (std::size_t m : dunes::cli::still_to_run(plan))
        todo.push_back(m);
      std::printf("%s: %zu members, %zu selected, %zu to run on %d MPI ranks; outputs in %s/\n",
                  o.file.c_str(), plan.members.size(), plan.selection.size(), todo.size(), ranks,
                  plan.spec.output_dir.c_str());
      std::fflush(stdout);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dunes: error: %s\n", e.what());
      ok = 0;
    }
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!ok)
    return 2;
  std::uint64_t count = todo.size();
  MPI_Bcast(&count, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  todo.resize(count);
  MPI_Bcast(todo.data(), static_cast<int>(count), MPI_UINT64_T, 0, MPI_COMM_WORLD);

  std::vector<std::pair<std::size_t, Result>> mine;
  for (std::size_t j = static_cast<std::size_t>(rank); j < todo.size() && !stop;
       j += static_cast<std::size_t>(ranks)) {
    const auto& member = plan.members[todo[j]];
    mine.emplace_back(member.index,
                      dunes::sweep::run_member(plan.spec, member, plan.members.size(), &stop));
    std::printf("rank %d: member %zu %s\n", rank, member.index,
                dunes::sweep::status_name(mine.back().second.status));
    std::fflush(stdout);
  }

  const std::string all = gather(encode(mine), rank, ranks);
  int status = 0;
  if (rank == 0) {
    // Members done before this run are read from their files; the others come from the ranks.
    std::vector<Result> results = dunes::cli::recorded_results(plan);
    decode(all, results);
    status = dunes::cli::finish_sweep(plan, results, o.shard.empty());
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return stop ? 128 + int(stop) : status;
}

} // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  int status = 2;
  try {
    status = run(argc, argv, rank, ranks);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dunes-mpi (rank %d): error: %s\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  MPI_Finalize();
  return status;
}
