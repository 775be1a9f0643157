#include "dunes/io/profile_reader.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <sys/wait.h>
#include <unistd.h>

#include "dunes/io/netcdf.hpp"
#include "dunes/io/scene.hpp"

namespace dunes {

namespace {

using Fail = std::function<SceneError(const std::string&)>;

// Longest time (s) reading one profile may take; a damaged file can make the library loop.
constexpr unsigned reading_time_limit = 60;

// Reads a one-dimensional variable of `length` values; any other shape is refused (the netCDF
// call would otherwise index past the start and count arrays).
std::vector<double> read_series(const nc::File& file, const std::string& name, std::size_t length,
                                const Fail& fail) {
  const int var = file.variable(name);
  const auto shape = file.variable_shape(var);
  if (shape.size() != 1 || shape[0] != length)
    throw fail("'" + name + "' must be one-dimensional with " + std::to_string(length) + " values");
  std::vector<double> values(length);
  const std::array<std::size_t, 1> start{0}, count{length};
  file.read(var, start, count, values.data());
  return values;
}

// The record of h(time, x) or h(time, y, x) to start from: `time_index` (-1: the last), or with
// phase > 0 the last record of that flow phase.
std::size_t record_index(const nc::File& file, std::size_t records, long time_index, long phase,
                         const Fail& fail) {
  if (records == 0)
    throw fail("has no records");
  long index = time_index < 0 ? static_cast<long>(records) - 1 : time_index;
  if (phase > 0) {
    if (!file.has_variable("phase"))
      throw fail("initial.phase needs a 'phase' variable (a dunes output)");
    const std::vector<double> phases = read_series(file, "phase", records, fail);
    index = -1;
    for (std::size_t r = 0; r < records; ++r)
      if (phases[r] == static_cast<double>(phase))
        index = static_cast<long>(r);
    if (index < 0)
      throw fail("has no record of phase " + std::to_string(phase) + " (initial.phase)");
  }
  if (index >= static_cast<long>(records))
    throw fail("initial.time_index = " + std::to_string(time_index) + " but the file has " +
               std::to_string(records) + " records");
  return static_cast<std::size_t>(index);
}

ReadProfile read_in_process(const std::string& path, long time_index, const Grid1D& grid,
                            long phase, std::size_t ny, const Fail& fail) {
  // The library's messages start with the path, which the error names already.
  auto reason = [&](const nc::Error& e) {
    const std::string what = e.what();
    return what.rfind(path + ": ", 0) == 0 ? what.substr(path.size() + 2) : what;
  };
  try {
    const nc::File file = [&] {
      try {
        return nc::File(path, nc::Mode::read);
      } catch (const nc::Error& e) {
        throw fail("cannot be read as a netCDF file (" + reason(e) + ")");
      }
    }();
    if (!file.has_variable("h") || !file.has_variable("x"))
      throw fail("needs a variable h and a coordinate x");
    const int h_var = file.variable("h");
    const auto shape = file.variable_shape(h_var);
    if (shape.empty() || shape.size() > 3)
      throw fail("h must be h(x), h(time, x) or h(time, y, x)");
    const std::size_t file_ny = shape.size() == 3 ? shape[1] : 1;
    if (file_ny != 1 && file_ny != ny)
      throw fail("h has " + std::to_string(file_ny) +
                 " slices but slices.ny = " + std::to_string(ny));
    const std::size_t nx = shape.back();
    if (nx != grid.nx)
      throw fail("h has " + std::to_string(nx) + " cells but grid.nx = " + std::to_string(grid.nx));
    const std::vector<double> x = read_series(file, "x", nx, fail);
    const double dx = nx > 1 ? (x.back() - x.front()) / static_cast<double>(nx - 1) : 0.0;
    if (!(std::abs(dx - grid.dx) <= 1e-9 * grid.dx)) // also refuses a NaN coordinate
      throw fail("its cell size " + std::to_string(dx) +
                 " m differs from grid.length/grid.nx = " + std::to_string(grid.dx) + " m");
    ReadProfile out;
    if (shape.size() == 1) {
      out.h = read_series(file, "h", nx, fail);
    } else {
      const std::size_t index = record_index(file, shape[0], time_index, phase, fail);
      out.h.resize(nx * file_ny);
      const std::array<std::size_t, 3> start{index, 0, 0}, count{1, file_ny, nx};
      if (shape.size() == 3)
        file.read(h_var, start, count, out.h.data());
      else // h(time, x): the same record without the y axis
        file.read(h_var, std::array<std::size_t, 2>{index, 0}, std::array<std::size_t, 2>{1, nx},
                  out.h.data());
      if (file.has_variable("time"))
        out.time = read_series(file, "time", shape[0], fail)[index];
    }
    out.h.resize(nx * ny);
    for (std::size_t j = file_ny; j < ny; ++j) // a profile into several slices: repeat it
      std::copy(out.h.begin(), out.h.begin() + nx, out.h.begin() + j * nx);
    for (double v : out.h)
      if (!std::isfinite(v))
        throw fail("h holds a value that is not finite");
    return out;
  } catch (const nc::Error& e) {
    throw fail(reason(e));
  }
}

// The profile crosses the pipe from the reading process as: status byte, then the time, the
// number of heights and the heights (status 'r'), or the error message (status 'e').
void send(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n <= 0)
      return;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
}

std::string receive_all(int fd) {
  std::string data;
  char buffer[65536];
  ssize_t n;
  while ((n = ::read(fd, buffer, sizeof buffer)) > 0 || (n < 0 && errno == EINTR))
    if (n > 0)
      data.append(buffer, static_cast<std::size_t>(n));
  return data;
}

[[noreturn]] void read_and_send(int fd, const std::function<ReadProfile()>& read) {
  ::alarm(reading_time_limit);
  try {
    const ReadProfile p = read();
    const std::uint64_t n = p.h.size();
    send(fd, "r", 1);
    send(fd, &p.time, sizeof p.time);
    send(fd, &n, sizeof n);
    send(fd, p.h.data(), n * sizeof(double));
  } catch (const std::exception& e) {
    send(fd, "e", 1);
    send(fd, e.what(), std::strlen(e.what()));
  }
  ::close(fd);
  std::_Exit(0); // no exit handlers: they belong to the parent
}

ReadProfile decode(const std::string& data, const Fail& fail) {
  if (data.size() > 1 && data[0] == 'e')
    throw SceneError(data.substr(1));
  ReadProfile p;
  std::uint64_t n = 0;
  const std::size_t head = 1 + sizeof p.time + sizeof n;
  if (data.size() >= head && data[0] == 'r') {
    std::memcpy(&p.time, data.data() + 1, sizeof p.time);
    std::memcpy(&n, data.data() + 1 + sizeof p.time, sizeof n);
    if (data.size() == head + n * sizeof(double)) {
      p.h.resize(n);
      std::memcpy(p.h.data(), data.data() + head, n * sizeof(double));
      return p;
    }
  }
  throw fail("the process reading it ended without a result");
}

} // namespace

// The netCDF and HDF5 libraries do not survive every damaged file (an HDF5 file with a broken
// link table can abort in free()), so the file is read in a child process: a crash or a hang
// there becomes an error here, and this process never runs the libraries on it.
ReadProfile read_profile(const std::string& path, long time_index, const Grid1D& grid, long phase,
                         std::size_t ny) {
  const Fail fail = [&](const std::string& why) {
    return SceneError(path + ": initial.file: " + why);
  };
  const auto read = [&] { return read_in_process(path, time_index, grid, phase, ny, fail); };
  int fds[2];
  if (::pipe(fds) != 0)
    return read();
  std::fflush(nullptr); // the child must not write out the parent's buffered output again
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return read();
  }
  if (child == 0) {
    ::close(fds[0]);
    read_and_send(fds[1], read);
  }
  ::close(fds[1]);
  const std::string data = receive_all(fds[0]);
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    if (signal == SIGALRM)
      throw fail("reading it took more than " + std::to_string(reading_time_limit) +
                 " s; the file is damaged");
    throw fail("the file is damaged: the netCDF library failed on it (" +
               std::string(strsignal(signal)) + ")");
  }
  ReadProfile p = decode(data, fail);
  if (p.h.size() != grid.nx * ny)
    throw fail("the process reading it returned " + std::to_string(p.h.size()) + " heights");
  return p;
}

} // namespace dunes
