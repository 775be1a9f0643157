// The files of a member beside its output: its lock, and what an attempt killed outright (a
// worker, or the sweep and so its workers) leaves behind.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "dunes/app/sweep.hpp"

namespace dunes::sweep {

namespace fs = std::filesystem;

MemberLock::MemberLock(const Spec& spec, const Member& member, std::size_t members, bool wait)
    : path_(member_path(spec, member.index, members, ".lock")) {
  // Close-on-exec: a worker's lock is its own, never inherited by what it starts.
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error(path_ + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0)
    return;
  if (wait) {
    std::printf("member %zu: waiting for an earlier worker of it to end\n", member.index);
    std::fflush(stdout);
    while (::flock(fd_, LOCK_EX) != 0)
      if (errno != EINTR)
        throw std::runtime_error(path_ + ": locking: " + std::strerror(errno));
    return;
  }
  ::close(fd_);
  fd_ = -1;
}

MemberLock::~MemberLock() {
  if (fd_ >= 0)
    ::close(fd_);
}

void MemberLock::release_and_remove() {
  if (fd_ < 0)
    return;
  fs::remove(path_);
  ::close(fd_);
  fd_ = -1;
}

void remove_stale_files(const Spec& spec, const Member& member, std::size_t members, bool done) {
  const std::string out = member_path(spec, member.index, members, ".nc");
  // The temporary files of an attempt (the output's and the checkpoint's, <name>.<pid>.tmp):
  // none is in use while the member's lock is held.
  const std::string prefix = fs::path(out).filename().string() + ".";
  std::error_code ignored;
  for (const auto& entry : fs::directory_iterator(spec.output_dir, ignored)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with(prefix) && name.ends_with(".tmp"))
      fs::remove(entry.path(), ignored);
  }
  if (done) { // nothing to resume: the attempt's output and its checkpoint
    fs::remove(out + ".part", ignored);
    fs::remove(out + ".part.ckpt", ignored);
  }
}

void tidy_members(const Spec& spec, const std::vector<Member>& members,
                  const std::vector<std::size_t>& selection) {
  for (std::size_t m : selection) {
    MemberLock lock(spec, members[m], members.size(), false);
    if (!lock.held()) // a worker (perhaps of an earlier sweep) is at it
      continue;
    const bool done = recorded(spec, members[m], members.size()).status == Status::done;
    remove_stale_files(spec, members[m], members.size(), done);
    if (done)
      lock.release_and_remove();
  }
}

bool no_space_left(const std::string& dir) {
  struct statvfs s {};
  return ::statvfs(dir.c_str(), &s) == 0 && s.f_bavail == 0;
}

} // namespace dunes::sweep
