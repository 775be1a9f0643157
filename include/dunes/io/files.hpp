#pragma once
// The files a run writes: where they may go, how a new one is put in its place, and what a
// failure on one says (in words for people, not the library's codes). docs/checkpoints.md says
// what these guarantee.
#include <string>
#include <string_view>

namespace dunes {

struct Scene;

// A name as a message shows it: control characters escaped (\n, \x00, ...), and a name longer
// than a few hundred characters shortened in the middle.
std::string shown(std::string_view name);
// A message as a terminal shows it: control characters escaped but its line breaks.
std::string escaped(std::string_view message);
// Whether a text holds a control character (NUL, a line break, an escape, ...).
bool has_control_character(std::string_view text);

// Why an operation on `path` failed with the system's error number `error`, in words for
// people: "no such directory: out/flume", "is open in another process", "no space left on
// device", ...
std::string file_problem(const std::string& path, int error);

// The files of one run, checked before anything is written: the output and the checkpoint are
// not the scene, the initial file, a directory or each other (nor the output the checkpoint a
// restart reads), their names are not empty or too long, their folders exist (they are
// created if need be) and can be written, and an existing output is only there to be replaced.
// `output_key` and `checkpoint_key` name where each name came from ("-o", "output.file", ...).
// Throws SceneError naming the file and the key.
struct RunFiles {
  std::string output, output_key;
  std::string checkpoint, checkpoint_key;
  std::string restart;  // the checkpoint a restart reads, or empty
  bool replace = false; // an existing output may be replaced (--overwrite, a restart)
};
void check_run_files(const Scene& scene, const RunFiles& files);

// Whether two names are one file (or would be, once created).
bool same_file(const std::string& a, const std::string& b);

// A new file written under a temporary name beside its place (`<place>.<pid>.tmp`) and moved
// there by place(): a file at the place is replaced only then, so a run that fails before
// leaves it as it was. The temporary file is removed if it was never placed.
class FileBeside {
public:
  explicit FileBeside(std::string place);
  ~FileBeside();
  FileBeside(const FileBeside&) = delete;
  FileBeside& operator=(const FileBeside&) = delete;

  const std::string& temporary() const { return temporary_; }
  const std::string& place() const { return place_; }

  enum class Replace {
    never,       // a file at the place is refused ("exists; use --overwrite")
    unless_open, // refused while another process has it open
    always,      // (a checkpoint: the run's own file)
  };
  // Moves the temporary file to the place (atomically), and makes the move durable. Throws
  // nc::Error when the place is taken (as `how` says), nc::WriteError when the move fails.
  void put_in_place(Replace how);

private:
  std::string place_, temporary_;
  bool placed_ = false;
};

// The written data of `path` reach the disk (fsync); throws nc::WriteError if they cannot.
void flush_to_disk(const std::string& path);

} // namespace dunes
