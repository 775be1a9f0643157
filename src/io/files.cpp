#include "dunes/io/files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "dunes/io/netcdf.hpp"
#include "dunes/io/scene.hpp"

namespace dunes {

namespace fs = std::filesystem;

namespace {
// The folder a file goes into ("." for a bare name).
fs::path folder_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

// Names longer than this are shown shortened (and refused as file names beyond PATH_MAX).
constexpr std::size_t shown_length = 240;
} // namespace

namespace {
std::string escape(std::string_view text, bool keep_lines) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n' && keep_lines)
      out += c;
    else if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}
} // namespace

std::string escaped(std::string_view message) {
  return escape(message, true);
}

bool has_control_character(std::string_view text) {
  return escape(text, false) != text;
}

std::string shown(std::string_view name) {
  const std::string out = escape(name, false);
  if (out.size() <= shown_length)
    return out;
  const std::size_t half = shown_length / 2;
  return out.substr(0, half) + "[... " + std::to_string(out.size() - 2 * half) +
         " characters ...]" + out.substr(out.size() - half);
}

std::string file_problem(const std::string& path, int error) {
  switch (error) {
  case ENOENT: {
    std::error_code e;
    const fs::path folder = folder_of(path);
    if (!fs::is_directory(folder, e))
      return "no such directory: " + shown(folder.string());
    return "no such file";
  }
  case ENOTDIR:
    return "a part of the name is not a directory";
  case EACCES:
  case EPERM:
    return "permission denied (the folder " + shown(folder_of(path).string()) +
           " or the file may not be written)";
  case EROFS:
    return "the folder " + shown(folder_of(path).string()) + " is on a read-only file system";
  case ENOSPC:
  case EDQUOT:
    return "no space left on device (the file system of " + shown(folder_of(path).string()) +
           " is full)";
  case EWOULDBLOCK:
    return "is open in another process";
  case ENAMETOOLONG:
    return "the name is too long";
  case EISDIR:
    return "is a directory";
  case EEXIST:
    return "exists; use --overwrite to replace it";
  default:
    return std::strerror(error);
  }
}

bool same_file(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty())
    return false;
  std::error_code e1, e2;
  if (fs::equivalent(a, b, e1))
    return true;
  const fs::path ca = fs::weakly_canonical(a, e1), cb = fs::weakly_canonical(b, e2);
  return !e1 && !e2 && ca == cb;
}

namespace {
// The folder of a file the run writes exists (created if need be) and takes a new file.
void prepare_folder(const std::string& path, const std::string& key) {
  const fs::path folder = folder_of(path);
  const std::string named = key + " = \"" + shown(path) + "\": ";
  std::error_code e;
  if (!fs::exists(folder, e)) {
    fs::create_directories(folder, e);
    if (e)
      throw SceneError(named + "cannot create the folder " + shown(folder.string()) + ": " +
                       file_problem(folder.string(), e.value()));
  }
  if (!fs::is_directory(folder, e))
    throw SceneError(named + shown(folder.string()) + " is not a directory");
  // A probe of the folder: access() would pass a read-only mount for root.
  const std::string probe = (folder / (".dunes-probe." + std::to_string(::getpid()))).string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0)
    throw SceneError(named + "cannot write in the folder " + shown(folder.string()) + ": " +
                     file_problem(probe, errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

// A name the run writes: not empty, not too long, not a directory, in a folder it can write.
void check_written_name(const std::string& path, const std::string& key) {
  if (path.empty())
    throw SceneError(key + ": the file name is empty");
  if (path.size() >= PATH_MAX)
    throw SceneError(key + " = \"" + shown(path) + "\": the name is " +
                     std::to_string(path.size()) + " characters long; at most " +
                     std::to_string(PATH_MAX - 1));
  std::error_code e;
  if (fs::is_directory(path, e))
    throw SceneError(key + " = \"" + shown(path) + "\": is a directory, not a file");
  prepare_folder(path, key);
}
} // namespace

void check_run_files(const Scene& scene, const RunFiles& files) {
  check_written_name(files.output, files.output_key);
  check_written_name(files.checkpoint, files.checkpoint_key);
  std::error_code e;
  if (!files.replace && fs::exists(files.output, e))
    throw SceneError(files.output_key + " = \"" + shown(files.output) +
                     "\": " + file_problem(files.output, EEXIST));
  const auto& p = scene.params;
  const bool from_file = p.initial.shape == InitialShape::file;
  // The files a run reads, by what names them.
  const std::vector<std::pair<std::string, std::string>> read{
      {scene.source, "the scene"},
      {from_file ? p.initial.file : std::string(), "initial.file"},
  };
  auto refuse_read = [&](const std::string& path, const std::string& key) {
    for (const auto& [other, what] : read)
      if (same_file(path, other))
        throw SceneError(key + " = \"" + shown(path) + "\": is " + what +
                         " (it would be replaced); write to another file");
  };
  refuse_read(files.output, files.output_key);
  refuse_read(files.checkpoint, files.checkpoint_key);
  if (same_file(files.checkpoint, files.output))
    throw SceneError(files.checkpoint_key + " = \"" + shown(files.checkpoint) +
                     "\": is the output file " + files.output_key +
                     " (each checkpoint would replace the records); give another name");
  if (same_file(files.output, files.restart))
    throw SceneError(files.output_key + " = \"" + shown(files.output) +
                     "\": is the checkpoint --restart continues from; write to another file");
}

FileBeside::FileBeside(std::string place)
    : place_(std::move(place)), temporary_(place_ + "." + std::to_string(::getpid()) + ".tmp") {
  std::error_code e;
  fs::remove(temporary_, e); // a stale one of an earlier process of this number
}

FileBeside::~FileBeside() {
  if (!placed_)
    ::unlink(temporary_.c_str());
}

namespace {
// Whether another process has the file at `path` open (HDF5 locks the files it opens).
bool open_elsewhere(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0)
    return false;
  const bool locked = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd); // releases the lock taken
  return locked;
}

void sync_folder(const std::string& path) {
  const int fd = ::open(folder_of(path).c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd); // the rename lasts (a folder that cannot be synced still holds it)
    ::close(fd);
  }
}
} // namespace

void FileBeside::put_in_place(Replace how) {
  const std::string named = shown(place_) + ": ";
  if (how == Replace::never) {
    // A link fails if the place is taken, atomically; the temporary name goes after.
    int error = ::link(temporary_.c_str(), place_.c_str()) == 0 ? 0 : errno;
    if (error == EPERM || error == EOPNOTSUPP || error == EMLINK) { // no hard links there
      std::error_code e;
      error = fs::exists(place_, e)                               ? EEXIST
              : ::rename(temporary_.c_str(), place_.c_str()) == 0 ? 0
                                                                  : errno;
      placed_ = error == 0;
    }
    if (error == EEXIST)
      throw nc::Error(named + file_problem(place_, error));
    if (error != 0)
      throw nc::WriteError(named + "cannot be created: " + file_problem(place_, error));
    if (!placed_)
      ::unlink(temporary_.c_str());
  } else {
    if (how == Replace::unless_open && open_elsewhere(place_))
      throw nc::Error(named + file_problem(place_, EWOULDBLOCK) +
                      " (a run writing it, or a program reading it); it is left as it is");
    if (::rename(temporary_.c_str(), place_.c_str()) != 0)
      throw nc::WriteError(named + "cannot be replaced: " + file_problem(place_, errno));
  }
  placed_ = true;
  sync_folder(place_);
}

void flush_to_disk(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int error = errno;
    if (fd >= 0)
      ::close(fd);
    throw nc::WriteError(shown(path) + ": flushing to disk: " + file_problem(path, error));
  }
  ::close(fd);
}

} // namespace dunes
