// One member of a sweep: its files, its run, and its recorded result.
#include <netcdf.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dunes/app/memory_budget.hpp"
#include "dunes/app/run.hpp"
#include "dunes/app/sweep.hpp"
#include "dunes/io/checkpoint.hpp"
#include "dunes/io/netcdf.hpp"
#include "dunes/io/param_table.hpp"
#include "dunes/io/scene.hpp"

namespace dunes::sweep {

namespace fs = std::filesystem;

const char* status_name(Status s) {
  return s == Status::done ? "done" : s == Status::failed ? "failed" : "pending";
}

const std::vector<Column>& result_columns() {
  static const std::vector<Column> columns{{"T_dev_over_tc", "1", &Result::T_dev_over_tc},
                                           {"T_rev_over_tc", "1", &Result::T_rev_over_tc},
                                           {"T_rev_over_T_dev", "1", &Result::T_rev_over_T_dev},
                                           {"T_dev_resolution", "s", &Result::T_dev_resolution},
                                           {"T_rev_resolution", "s", &Result::T_rev_resolution},
                                           {"Z_over_L", "1", &Result::Z_over_L},
                                           {"t_c_dev", "s", &Result::t_c_dev},
                                           {"L_eq_dev", "m", &Result::L_eq_dev},
                                           {"steps", "1", &Result::steps},
                                           {"end_time", "s", &Result::end_time},
                                           {"mass_error", "1", &Result::mass_error},
                                           {"wall_seconds", "s", &Result::wall_seconds}};
  return columns;
}

namespace {

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items)
    out += (out.empty() ? "" : " ") + s;
  return out;
}

Result summarise(const RunSummary& s) {
  Result r;
  r.status = Status::done;
  const CycleTimes c = cycle_times(s);
  r.T_dev_over_tc = c.dev;
  r.T_rev_over_tc = c.rev;
  r.T_rev_over_T_dev = c.rev_over_dev;
  r.T_dev_resolution = c.dev_resolution;
  r.T_rev_resolution = c.rev_resolution;
  const double nan = std::nan("");
  r.Z_over_L = s.phases.empty() ? nan : s.phases.front().last.Z_over_L;
  r.t_c_dev = s.phases.empty() ? nan : s.phases.front().t_c;
  r.L_eq_dev = s.phases.empty() ? nan : s.phases.front().L_eq;
  r.steps = static_cast<double>(s.steps);
  r.end_time = s.end_time;
  r.mass_error = s.mass_error;
  return r;
}

void check(int status, const std::string& path, const char* what) {
  if (status != NC_NOERR)
    throw nc::Error(path + ": " + what + ": " + nc_strerror(status));
}

// The completion marker: the member's identity and summary as global attributes.
void mark_done(const std::string& path, const Member& member, const Result& r) {
  int id = -1;
  check(nc_open(path.c_str(), NC_WRITE, &id), path, "reopening to mark it complete");
  auto text = [&](const char* name, const std::string& value) {
    check(nc_put_att_text(id, NC_GLOBAL, name, value.size(), value.c_str()), path, name);
  };
  check(nc_redef(id), path, "reopening definitions");
  text("sweep_overrides", joined(member.overrides));
  const double index = static_cast<double>(member.index);
  check(nc_put_att_double(id, NC_GLOBAL, "sweep_member", NC_DOUBLE, 1, &index), path, "member");
  for (const auto& c : result_columns()) {
    const std::string name = std::string("sweep_") + c.name;
    check(nc_put_att_double(id, NC_GLOBAL, name.c_str(), NC_DOUBLE, 1, &(r.*c.value)), path,
          c.name);
  }
  text("sweep_status", "done"); // last: the file is complete once this is there
  check(nc_close(id), path, "closing");
}

// Whether an interrupted attempt left a checkpoint of this member's scene beside its output, to
// continue from (a checkpoint of other parameters, or one without its output, is not).
bool resumable(const std::string& checkpoint, const std::string& part, const Scene& scene) {
  if (!fs::exists(checkpoint) || !fs::exists(part))
    return false;
  try {
    read_checkpoint(checkpoint, scene);
    return true;
  } catch (const std::exception& e) {
    std::printf("%s: not resumed (%s); the member starts afresh\n", checkpoint.c_str(), e.what());
    return false;
  }
}

} // namespace

std::string member_path(const Spec& spec, std::size_t index, std::size_t members,
                        const char* suffix) {
  const int digits = std::max(4, static_cast<int>(std::to_string(members - 1).size()));
  char name[32];
  std::snprintf(name, sizeof name, "member_%0*zu", digits, index);
  return (fs::path(spec.output_dir) / name).string() + suffix;
}

void record_failure(const Spec& spec, const Member& member, std::size_t members,
                    const Result& failed) {
  const std::string path = member_path(spec, member.index, members, ".failed");
  std::ofstream file(path);
  file << "error: " << failed.error << "\n"
       << "overrides: " << joined(member.overrides) << "\n"
       << "wall_seconds: " << format_value(failed.wall_seconds) << "\n";
  file.close();
  if (!file) { // a full disk: no record rather than one without its reason (the log has it)
    std::error_code ignored;
    fs::remove(path, ignored);
  }
}

Result run_member(const Spec& spec, const Member& member, std::size_t members,
                  const volatile std::sig_atomic_t* stop) {
  const std::string out = member_path(spec, member.index, members, ".nc");
  const std::string failure = member_path(spec, member.index, members, ".failed");
  const std::string part = out + ".part";
  fs::create_directories(spec.output_dir);
  MemberLock lock(spec, member, members, true);
  if (const Result earlier = recorded(spec, member, members); earlier.status == Status::done)
    return earlier; // a worker of an earlier sweep finished it meanwhile
  remove_stale_files(spec, member, members, false);
  fs::remove(failure);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  Result r;
  try {
    const Scene scene = load_scene(spec.scene_path, member.overrides);
    require_memory(memory_budget(scene.params.model, 1)); // before its files: a clean failure
    RunOptions options;
    options.output_path = part;
    options.overwrite = true; // a .part is what an interrupted attempt left
    const std::string checkpoint = checkpoint_path(scene.params, part);
    options.restart = resumable(checkpoint, part, scene) ? checkpoint : "";
    options.command_line = "dunes sweep " + spec.path + " --member " +
                           std::to_string(member.index) + " (" + joined(member.overrides) + ")";
    options.progress = false;
    options.stop = stop;
    const RunSummary s = run_scene(scene, options);
    if (s.interrupted)
      return Result{};
    r = summarise(s);
    r.wall_seconds = elapsed();
    mark_done(part, member, r);
    fs::rename(part, out);
    fs::remove(checkpoint); // the member is complete: nothing to resume
    lock.release_and_remove();
  } catch (const std::exception& e) {
    r = Result{};
    r.status = Status::failed;
    r.error = e.what();
    for (char& c : r.error)
      if (c == '\n')
        c = ' ';
    r.wall_seconds = elapsed();
    record_failure(spec, member, members, r);
  }
  return r;
}

namespace {

// The result a complete output records; nc::Error if it cannot be read.
Result read_result(const std::string& out, const Spec& spec, const Member& member) {
  nc::File file(out, nc::Mode::read);
  const std::string made_with = file.text_attribute(nc::global, "sweep_overrides");
  if (file.text_attribute(nc::global, "sweep_status") != "done")
    throw SceneError(out + ": not a complete sweep member (no sweep_status = \"done\"); "
                           "remove it to run the member again");
  if (made_with != joined(member.overrides))
    throw SceneError(out + ": made with other parameters (" + made_with + ") than member " +
                     std::to_string(member.index) + " of " + spec.path + " (" +
                     joined(member.overrides) + "); sweep into a new output directory");
  Result r;
  for (const auto& c : result_columns()) {
    const std::string name = std::string("sweep_") + c.name;
    check(nc_get_att_double(file.id(), NC_GLOBAL, name.c_str(), &(r.*c.value)), out, c.name);
  }
  r.status = Status::done;
  return r;
}

} // namespace

Result recorded(const Spec& spec, const Member& member, std::size_t members) {
  const std::string out = member_path(spec, member.index, members, ".nc");
  Result r;
  if (fs::exists(out)) {
    try {
      r = read_result(out, spec, member);
    } catch (const nc::Error& e) { // truncated or damaged: this member alone runs again
      r.status = Status::failed;
      r.error = std::string(e.what()) + ": the output is damaged; running the sweep again " +
                "(without --gather) runs member " + std::to_string(member.index) + " anew";
    }
  } else if (std::ifstream in(member_path(spec, member.index, members, ".failed")); in) {
    r.status = Status::failed;
    for (std::string line; std::getline(in, line);) {
      if (line.starts_with("error: "))
        r.error = line.substr(7);
      if (line.starts_with("wall_seconds: "))
        r.wall_seconds = std::stod(line.substr(14));
    }
  }
  return r;
}

std::vector<std::size_t> shard(std::size_t members, std::size_t k, std::size_t n) {
  std::vector<std::size_t> out;
  for (std::size_t i = k; i < members; i += n)
    out.push_back(i);
  return out;
}

} // namespace dunes::sweep
