#pragma once
// Parameter sweeps: a base scene, axes of `--set` keys (value lists or ranges) combined as a
// cartesian product or zipped, one run per member with its own output file, and an index table
// (CSV and netCDF) of every member's summary. A member's output is complete when it carries the
// attribute sweep_status = "done" under its final name; re-running skips complete members.
#include <csignal>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace dunes::sweep {

// One axis moves one key, or several keys together (values[i][k] is point i of keys[k]).
// Values are written as a scene file would write them ("0.077", "1024", "\"heap\"").
struct Axis {
  std::vector<std::string> keys; // "section.key"
  std::vector<std::vector<std::string>> values;
  std::vector<bool> numeric; // per key: the values are numbers (index coordinates of doubles)
  long line = 0;             // of the [[axis]] table in the sweep file
};

enum class Combine { product, zip };

struct Spec {
  std::string path;       // the sweep file
  std::string scene_path; // the base scene, resolved against the sweep file's directory
  std::string output_dir; // relative paths are relative to the working directory
  Combine combine = Combine::product;
  std::vector<std::string> fixed;        // "section.key=value" applied to every member first
  std::vector<std::string> command_sets; // `--set` of the command line, after `fixed`
  std::vector<Axis> axes;
};

struct Member {
  std::size_t index = 0;
  // The swept keys and values of this member, in axis order.
  std::vector<std::pair<std::string, std::string>> values;
  std::vector<std::string> overrides; // fixed, then swept, as `--set` strings
};

// Parses and checks a sweep file: keys against the parameter table, values against their
// ranges. Throws SceneError naming the file, line, key and allowed values.
Spec parse_sweep(const std::string& text, const std::string& path);
Spec load_sweep(const std::string& path);

// The members in order: for a product the last axis varies fastest; zipped axes must have
// equal lengths.
std::vector<Member> expand(const Spec& spec);

// A member's values as "key = value, ..." (its axes' keys), for messages that name it.
std::string member_values_text(const Member& member);

// Loads the base scene with every member's overrides, so that a contradiction (e.g. a heap
// given both its mass and its length) is refused before anything runs.
void check_members(const Spec& spec, const std::vector<Member>& members);

enum class Status { pending, done, failed };
const char* status_name(Status s);

// What the index holds per member; numbers not known are NaN.
inline constexpr double unknown = std::numeric_limits<double>::quiet_NaN();
struct Result {
  Status status = Status::pending;
  std::string error;              // failed: the message
  double T_dev_over_tc = unknown; // development time over t_c of the first phase (NaN: none)
  double T_rev_over_tc = unknown; // the first later phase against the first flow (NaN: none)
  double T_rev_over_T_dev = unknown;
  // s: the intervals between the diagnostics samples T_dev and T_rev lie between
  double T_dev_resolution = unknown, T_rev_resolution = unknown;
  double Z_over_L = unknown; // the developed dune: end of the first phase
  double t_c_dev = unknown;  // s, of the first phase
  double L_eq_dev = unknown; // m, the developed length
  double steps = unknown;
  double end_time = unknown; // s
  double mass_error = unknown;
  double wall_seconds = unknown; // of the member's run (not compared between runs)
};

// The summary numbers of a Result in index order, with their column names and units.
struct Column {
  const char* name;
  const char* units;
  double Result::*value;
};
const std::vector<Column>& result_columns();

// DIR/member_0007 + suffix (digits for the largest index, at least 4): ".nc" the output (written
// as .nc.part and renamed when complete), ".failed" the error of a failed run, ".log" a worker's
// output.
std::string member_path(const Spec& spec, std::size_t index, std::size_t members,
                        const char* suffix);

// Writes DIR/member_NNNN.failed with the result's error and wall time.
void record_failure(const Spec& spec, const Member& member, std::size_t members,
                    const Result& failed);

// Runs one member in this process (progress off). A numerical failure or bad input found only
// now is recorded (status failed) rather than thrown; an interrupted run leaves it pending.
Result run_member(const Spec& spec, const Member& member, std::size_t members,
                  const volatile std::sig_atomic_t* stop = nullptr);

// The recorded state of a member from its files: done (read from its output), failed (with the
// message) or pending. A complete output made with other overrides is refused (SceneError).
Result recorded(const Spec& spec, const Member& member, std::size_t members);

// The lock of one member (DIR/member_NNNN.lock, flock): a worker holds it while it runs the
// member, so that a worker left running by a sweep that was killed and one of the sweep resumed
// never write the same files. With `wait`, waits for it (an earlier worker ends soon: it has a
// parent-death signal); without, held() says whether it was free.
class MemberLock {
public:
  MemberLock(const Spec& spec, const Member& member, std::size_t members, bool wait);
  ~MemberLock();
  MemberLock(const MemberLock&) = delete;
  MemberLock& operator=(const MemberLock&) = delete;
  bool held() const { return fd_ >= 0; }
  void release_and_remove(); // of a finished member: no worker will want it again

private:
  std::string path_;
  int fd_ = -1;
};

// Removes what an attempt at the member killed outright left (its <name>.<pid>.tmp files) and,
// of a done member, the .part output and checkpoint it no longer needs. Call with its lock held.
void remove_stale_files(const Spec& spec, const Member& member, std::size_t members, bool done);

// remove_stale_files for each selected member whose lock is free (and the lock of a done one).
void tidy_members(const Spec& spec, const std::vector<Member>& members,
                  const std::vector<std::size_t>& selection);

// Whether the file system of `dir` has no block left for this user (a full disk).
bool no_space_left(const std::string& dir);

// In a worker: asks for SIGTERM when the sweep (process `parent`) dies, so that a sweep killed
// outright (SIGKILL) leaves no worker running on; false if it has died already.
bool end_with_parent(long parent);

// Members i with i % n == k (0 <= k < n): one shard of a job array.
std::vector<std::size_t> shard(std::size_t members, std::size_t k, std::size_t n);

// Writes DIR/index.csv and DIR/index.nc (dimension `member`, swept keys as coordinates).
void write_index(const Spec& spec, const std::vector<Member>& members,
                 const std::vector<Result>& results);

// Runs the members listed (indices into `members`) on `jobs` worker processes, each
// `executable sweep SWEEP --member I -o DIR`, its output in DIR/member_NNNN.log. Returns when all
// have ended or `stop` is set (then the running workers are signalled and awaited). A worker
// that dies without recording a result is recorded as failed with its exit status.
void run_workers(const Spec& spec, const std::vector<Member>& members,
                 const std::vector<std::size_t>& todo, unsigned jobs, const std::string& executable,
                 const volatile std::sig_atomic_t* stop);

} // namespace dunes::sweep
