#include "dunes/io/profile_reader.hpp"

#include <array>
#include <cmath>

#include "dunes/io/netcdf.hpp"
#include "dunes/io/scene.hpp"

namespace dunes {

ReadProfile read_profile(const std::string& path, long time_index, const Grid1D& grid, long phase,
                         std::size_t ny) {
  auto fail = [&](const std::string& why) -> SceneError {
    return SceneError(path + ": initial.file: " + why);
  };
  try {
    nc::File file(path, nc::Mode::read);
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
    std::vector<double> x(nx);
    const std::array<std::size_t, 1> s0{0}, cx{nx};
    file.read(file.variable("x"), s0, cx, x.data());
    const double dx = nx > 1 ? (x.back() - x.front()) / static_cast<double>(nx - 1) : 0.0;
    if (std::abs(dx - grid.dx) > 1e-9 * grid.dx)
      throw fail("its cell size " + std::to_string(dx) +
                 " m differs from grid.length/grid.nx = " + std::to_string(grid.dx) + " m");
    ReadProfile out;
    out.h.resize(nx * file_ny);
    if (shape.size() == 1) {
      file.read(h_var, s0, cx, out.h.data());
      out.h.resize(nx * ny);
      for (std::size_t j = 1; j < ny; ++j)
        std::copy(out.h.begin(), out.h.begin() + nx, out.h.begin() + j * nx);
      return out;
    }
    const std::size_t records = shape[0];
    if (records == 0)
      throw fail("has no records");
    long index = time_index < 0 ? static_cast<long>(records) - 1 : time_index;
    if (phase > 0) {
      if (!file.has_variable("phase"))
        throw fail("initial.phase needs a 'phase' variable (a dunes output)");
      std::vector<double> phases(records);
      const std::array<std::size_t, 1> all{records};
      file.read(file.variable("phase"), s0, all, phases.data());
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
    if (shape.size() == 3) {
      const std::array<std::size_t, 3> start{static_cast<std::size_t>(index), 0, 0},
          count{1, file_ny, nx};
      file.read(h_var, start, count, out.h.data());
    } else {
      const std::array<std::size_t, 2> start{static_cast<std::size_t>(index), 0}, count{1, nx};
      file.read(h_var, start, count, out.h.data());
    }
    out.h.resize(nx * ny);
    for (std::size_t j = file_ny; j < ny; ++j) // a profile into several slices: repeat it
      std::copy(out.h.begin(), out.h.begin() + nx, out.h.begin() + j * nx);
    if (file.has_variable("time")) {
      const std::array<std::size_t, 1> ts{static_cast<std::size_t>(index)}, one{1};
      file.read(file.variable("time"), ts, one, &out.time);
    }
    for (double v : out.h)
      if (!std::isfinite(v))
        throw fail("h holds a value that is not finite");
    return out;
  } catch (const nc::Error& e) {
    throw fail(e.what());
  }
}

} // namespace dunes
