#pragma once
// A small RAII wrapper over the netCDF-C API: a file handle that closes itself, and calls that
// throw with the file name and the library's message instead of returning status codes.
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace dunes::nc {

// A file that cannot be opened, created or read (bad input: the CLI exits with status 2).
class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// A file being written that could not take what was written (a full disk, a lost device): the
// run failed, not its input (the CLI exits with status 3).
class WriteError : public Error {
public:
  using Error::Error;
};

enum class Mode { create_new, overwrite, read };

class File {
public:
  File(const std::string& path, Mode mode);
  ~File();
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  File(File&& other) noexcept;
  // Closes the file now and throws WriteError if what was written did not all reach it (the
  // destructor closes a file still open, but cannot say so).
  void close();

  int id() const { return id_; }
  const std::string& path() const { return path_; }
  // The open file was moved to `path` (its messages name it there).
  void moved_to(std::string path) { path_ = std::move(path); }

  int define_dimension(const std::string& name, std::size_t length); // 0 = unlimited
  int define_variable(const std::string& name, int type, const std::vector<int>& dims);
  void put_attribute(int var, const std::string& name, const std::string& value);
  void put_attribute(int var, const std::string& name, double value);
  void put_integer_attribute(int var, const std::string& name, long value);
  void put_integer_attribute(int var, const std::string& name, std::span<const int> values);
  // Compresses a variable with zlib at `level` (1 to 9) after a byte shuffle, in chunks of
  // `chunk` elements along its dimensions; before end_definitions.
  void deflate(int var, int level, const std::vector<std::size_t>& chunk);
  // The value a variable reads where nothing was written.
  void fill_with(int var, double value);
  void fill_with(int var, int value);
  void end_definitions();
  void sync();

  void write(int var, std::span<const std::size_t> start, std::span<const std::size_t> count,
             const double* data);
  void write(int var, std::span<const std::size_t> start, std::span<const std::size_t> count,
             const int* data);

  // Reading.
  int variable(const std::string& name) const; // throws if absent
  bool has_variable(const std::string& name) const;
  std::size_t dimension_length(const std::string& name) const;
  std::vector<std::size_t> variable_shape(int var) const;
  void read(int var, std::span<const std::size_t> start, std::span<const std::size_t> count,
            double* data) const;
  std::string text_attribute(int var, const std::string& name) const; // "" if absent

  // Checks a status code from a netCDF call: Error (WriteError for a file being written)
  // naming the file, what was done and why it failed, in words for people.
  void check(int status, const std::string& what) const;

private:
  std::string path_;
  int id_ = -1;
  bool writing_ = false;
  mutable bool failed_ = false; // a write failed: closing would flush into the failure again
};

// Why a netCDF call on `path` failed with `status`, in words for people ("exists; use
// --overwrite to replace it", "no space left on device", ...).
std::string problem(const std::string& path, int status);

inline constexpr int global = -1; // NC_GLOBAL

} // namespace dunes::nc
