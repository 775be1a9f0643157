// Members on worker processes: each is `dunes sweep SWEEP --member I`, so members share no
// library state (netCDF-C/HDF5 and the FFTW planner are not thread-safe) and a member that
// crashes takes only itself down.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#if defined(__linux__)
#include <sys/prctl.h>
#endif
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>

#include "dunes/app/sweep.hpp"

extern char** environ;

namespace dunes::sweep {

namespace {

pid_t launch(const Spec& spec, std::size_t index, std::size_t members,
             const std::string& executable) {
  const std::string log = member_path(spec, index, members, ".log");
  const std::string member = std::to_string(index);
  std::vector<std::string> args{executable,      "sweep",       spec.path,
                                "--member",      member,        "--output-dir",
                                spec.output_dir, "--worker-of", std::to_string(getpid())};
  for (const auto& set : spec.command_sets)
    args.insert(args.end(), {"--set", set});
  std::vector<char*> argv;
  for (auto& a : args)
    argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  // Its own process group: a Ctrl-C reaches the sweep, which then stops each worker once.
  posix_spawnattr_setpgroup(&attributes, 0);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  pid_t pid = -1;
  const int status =
      posix_spawn(&pid, executable.c_str(), &files, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attributes);
  if (status != 0)
    throw std::runtime_error("cannot start " + executable + ": " + std::strerror(status));
  return pid;
}

std::string how_it_ended(int status) {
  if (WIFSIGNALED(status))
    return "the worker was killed by signal " + std::to_string(WTERMSIG(status));
  return "the worker exited with status " + std::to_string(WEXITSTATUS(status));
}

// What a worker that could not record its failure (its .failed file: a full disk) said of it:
// the last "member I failed: ..." line of its log, if that could be written.
std::string reason_in_log(const std::string& log, std::size_t index) {
  const std::string mark = "member " + std::to_string(index) + " failed: ";
  std::string reason;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.starts_with(mark) && line.size() > mark.size())
      reason = line.substr(mark.size());
  return reason;
}

// The reason of a member's failure when the worker recorded none (or an empty one).
std::string unrecorded_reason(const Spec& spec, std::size_t index, std::size_t members,
                              int status) {
  const std::string reason = reason_in_log(member_path(spec, index, members, ".log"), index);
  if (!reason.empty())
    return reason;
  if (no_space_left(spec.output_dir)) // nor could the worker write its log
    return "no space left on device (the file system of " + spec.output_dir + " is full); " +
           how_it_ended(status);
  return how_it_ended(status) + " without a result; see its log";
}

} // namespace

bool end_with_parent(long parent) {
#if defined(__linux__)
  prctl(PR_SET_PDEATHSIG, SIGTERM);
#endif
  // The sweep may have died before the signal was asked for: then the worker is another's child.
  return static_cast<long>(getppid()) == parent;
}

namespace {} // namespace

void run_workers(const Spec& spec, const std::vector<Member>& members,
                 const std::vector<std::size_t>& todo, unsigned jobs, const std::string& executable,
                 const volatile std::sig_atomic_t* stop) {
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, finished = 0;
  bool signalled = false;
  const std::size_t n = members.size();
  while (true) {
    const bool stopping = stop && *stop;
    while (!stopping && next < todo.size() && running.size() < std::max(1u, jobs)) {
      const std::size_t m = todo[next++];
      running.emplace(launch(spec, m, n, executable), m);
    }
    if (running.empty())
      return;
    if (stopping && !signalled) {
      for (const auto& [pid, m] : running)
        kill(pid, SIGTERM); // each ends its run cleanly and stays pending
      signalled = true;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR)
        continue; // a signal: look at `stop` again
      throw std::runtime_error(std::string("waiting for the workers: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end())
      continue;
    const std::size_t m = it->second;
    running.erase(it);
    Result r = recorded(spec, members[m], n);
    // A worker that died without a record (a crash, out of memory, a full disk) is recorded as
    // failed, with what is known of why.
    if ((r.status == Status::pending && !stopping) ||
        (r.status == Status::failed && r.error.empty())) {
      r.status = Status::failed;
      r.error = unrecorded_reason(spec, m, n, status);
      record_failure(spec, members[m], n, r);
    }
    ++finished;
    std::printf("[%zu/%zu] member %zu %s", finished, todo.size(), m, status_name(r.status));
    if (r.status == Status::done)
      std::printf(": T_dev/t_c = %.4g, T_rev/t_c = %.4g, Z/L = %.4g, %.1f s", r.T_dev_over_tc,
                  r.T_rev_over_tc, r.Z_over_L, r.wall_seconds);
    if (r.status == Status::failed)
      std::printf(": %s", r.error.c_str());
    std::printf("\n");
    std::fflush(stdout);
  }
}

} // namespace dunes::sweep
