#include "dunes/io/netcdf.hpp"

#include <netcdf.h>
#include <sys/statvfs.h>

#include <cerrno>
#include <filesystem>

#include "dunes/io/files.hpp"

namespace dunes::nc {

namespace {
// Whether the file system that holds `path` has (next to) no room left: HDF5 reports a failed
// write as its own error, without the system's reason.
bool no_room_for(const std::string& path) {
  std::string folder = std::filesystem::path(path).parent_path().string();
  struct statvfs fs {};
  if (::statvfs(folder.empty() ? "." : folder.c_str(), &fs) != 0)
    return false;
  return static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize) < 1024.0 * 1024.0;
}
} // namespace

std::string problem(const std::string& path, int status) {
  const int error = errno;
  if (status == NC_EEXIST)
    return "exists; use --overwrite to replace it";
  if (status > 0) // the system's error number
    return file_problem(path, status);
  if (error == ENOSPC || error == EDQUOT || no_room_for(path))
    return file_problem(path, ENOSPC);
  return nc_strerror(status);
}

File::File(const std::string& path, Mode mode) : path_(path), writing_(mode != Mode::read) {
  if (path.empty())
    throw Error("the file name is empty");
  int status = NC_NOERR;
  switch (mode) {
  case Mode::create_new:
    status = nc_create(path.c_str(), NC_NETCDF4 | NC_NOCLOBBER, &id_);
    break;
  case Mode::overwrite:
    status = nc_create(path.c_str(), NC_NETCDF4 | NC_CLOBBER, &id_);
    break;
  case Mode::read:
    status = nc_open(path.c_str(), NC_NOWRITE, &id_);
    break;
  }
  if (status != NC_NOERR) {
    id_ = -1;
    throw Error(shown(path) + ": " + problem(path, status));
  }
}

File::~File() {
  if (id_ >= 0 && !failed_)
    nc_close(id_);
}

void File::close() {
  const int id = id_;
  id_ = -1;
  if (id >= 0 && !failed_)
    check(nc_close(id), "closing");
}

File::File(File&& other) noexcept
    : path_(std::move(other.path_)), id_(other.id_), writing_(other.writing_),
      failed_(other.failed_) {
  other.id_ = -1;
}

void File::check(int status, const std::string& what) const {
  if (status == NC_NOERR)
    return;
  const std::string why = problem(path_, status); // first: it reads errno
  const std::string message = shown(path_) + ": " + what + ": " + why;
  if (!writing_)
    throw Error(message);
  failed_ = true;
  throw WriteError(message);
}

int File::define_dimension(const std::string& name, std::size_t length) {
  int dim = -1;
  check(nc_def_dim(id_, name.c_str(), length == 0 ? NC_UNLIMITED : length, &dim),
        "defining dimension " + name);
  return dim;
}

int File::define_variable(const std::string& name, int type, const std::vector<int>& dims) {
  int var = -1;
  check(nc_def_var(id_, name.c_str(), type, static_cast<int>(dims.size()), dims.data(), &var),
        "defining variable " + name);
  return var;
}

void File::put_attribute(int var, const std::string& name, const std::string& value) {
  check(nc_put_att_text(id_, var, name.c_str(), value.size(), value.c_str()),
        "writing attribute " + name);
}

void File::put_attribute(int var, const std::string& name, double value) {
  check(nc_put_att_double(id_, var, name.c_str(), NC_DOUBLE, 1, &value),
        "writing attribute " + name);
}

void File::put_integer_attribute(int var, const std::string& name, long value) {
  const long long v = value;
  const bool fits = value >= NC_MIN_INT && value <= NC_MAX_INT;
  check(nc_put_att_longlong(id_, var, name.c_str(), fits ? NC_INT : NC_INT64, 1, &v),
        "writing attribute " + name);
}

void File::put_integer_attribute(int var, const std::string& name, std::span<const int> values) {
  check(nc_put_att_int(id_, var, name.c_str(), NC_INT, values.size(), values.data()),
        "writing attribute " + name);
}

void File::deflate(int var, int level, const std::vector<std::size_t>& chunk) {
  check(nc_def_var_chunking(id_, var, NC_CHUNKED, chunk.data()), "chunking a variable");
  check(nc_def_var_deflate(id_, var, 1, 1, level), "compressing a variable");
}

void File::fill_with(int var, double value) {
  check(nc_def_var_fill(id_, var, 0, &value), "setting a fill value");
}

void File::fill_with(int var, int value) {
  check(nc_def_var_fill(id_, var, 0, &value), "setting a fill value");
}

void File::end_definitions() {
  check(nc_enddef(id_), "ending definitions");
}
void File::sync() {
  check(nc_sync(id_), "flushing");
}

void File::write(int var, std::span<const std::size_t> start, std::span<const std::size_t> count,
                 const double* data) {
  check(nc_put_vara_double(id_, var, start.data(), count.data(), data), "writing");
}

void File::write(int var, std::span<const std::size_t> start, std::span<const std::size_t> count,
                 const int* data) {
  check(nc_put_vara_int(id_, var, start.data(), count.data(), data), "writing");
}

bool File::has_variable(const std::string& name) const {
  int var = -1;
  return nc_inq_varid(id_, name.c_str(), &var) == NC_NOERR;
}

int File::variable(const std::string& name) const {
  int var = -1;
  check(nc_inq_varid(id_, name.c_str(), &var), "no variable '" + name + "'");
  return var;
}

std::size_t File::dimension_length(const std::string& name) const {
  int dim = -1;
  check(nc_inq_dimid(id_, name.c_str(), &dim), "no dimension '" + name + "'");
  std::size_t len = 0;
  check(nc_inq_dimlen(id_, dim, &len), "dimension " + name);
  return len;
}

std::vector<std::size_t> File::variable_shape(int var) const {
  int ndims = 0;
  check(nc_inq_varndims(id_, var, &ndims), "variable rank");
  std::vector<int> dims(static_cast<std::size_t>(ndims));
  check(nc_inq_vardimid(id_, var, dims.data()), "variable dimensions");
  std::vector<std::size_t> shape;
  for (int d : dims) {
    std::size_t len = 0;
    check(nc_inq_dimlen(id_, d, &len), "dimension length");
    shape.push_back(len);
  }
  return shape;
}

void File::read(int var, std::span<const std::size_t> start, std::span<const std::size_t> count,
                double* data) const {
  check(nc_get_vara_double(id_, var, start.data(), count.data(), data), "reading");
}

std::string File::text_attribute(int var, const std::string& name) const {
  std::size_t len = 0;
  if (nc_inq_attlen(id_, var, name.c_str(), &len) != NC_NOERR)
    return "";
  std::string value(len, '\0');
  check(nc_get_att_text(id_, var, name.c_str(), value.data()), "attribute " + name);
  return value;
}

} // namespace dunes::nc
