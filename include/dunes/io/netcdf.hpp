#pragma once
// A small RAII wrapper over the netCDF-C API: a file handle that closes itself, and calls that
// throw with the file name and the library's message instead of returning status codes.
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace dunes::nc {

class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

enum class Mode { create_new, overwrite, read };

class File {
public:
  File(const std::string& path, Mode mode);
  ~File();
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  File(File&& other) noexcept;

  int id() const { return id_; }
  const std::string& path() const { return path_; }

  int define_dimension(const std::string& name, std::size_t length); // 0 = unlimited
  int define_variable(const std::string& name, int type, const std::vector<int>& dims);
  void put_attribute(int var, const std::string& name, const std::string& value);
  void put_attribute(int var, const std::string& name, double value);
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

  // Checks a status code from a netCDF call.
  void check(int status, const std::string& what) const;

private:
  std::string path_;
  int id_ = -1;
};

inline constexpr int global = -1; // NC_GLOBAL

} // namespace dunes::nc
