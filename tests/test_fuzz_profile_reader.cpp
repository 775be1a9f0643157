// Fuzzing the initial-profile reader: small valid output files (one as a run writes it) with
// bytes flipped, overwritten, deleted, duplicated or cut off. Each read must give a profile of the
// grid's size with finite heights, or a SceneError naming the file and initial.file; never a
// crash or another exception. A fixed seed makes every run try the same cases.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <netcdf.h>

#include "dunes/io/netcdf.hpp"
#include "dunes/io/output.hpp"
#include "dunes/io/profile_reader.hpp"
#include "dunes/io/scene.hpp"
#include "fuzz_mutations.hpp"
#include "scratch_files.hpp"

using namespace dunes;
namespace fs = std::filesystem;

namespace {

constexpr std::size_t nx = 16;

// A three-record output of two phases, as a run writes it.
std::string full_output(const std::string& path, const Grid1D& grid) {
  const Scene scene = parse_scene("[grid]\nnx = 16\nlength = 1.6\n", "tiny.toml");
  {
    std::vector<double> floor(nx, 0.0), h(nx), q(nx + 1, 1e-5);
    OutputWriter out(path, grid, floor, scene, {"dunes run tiny.toml", true});
    for (int r = 0; r < 3; ++r) {
      for (std::size_t i = 0; i < nx; ++i)
        h[i] = 0.01 * r + 0.001 * static_cast<double>(i);
      Snapshot s;
      s.time = 10.0 * r;
      s.fields = {{"h", h}, {"h_flow", h}, {"tau", h}, {"q", q}, {"slope_angle", h}};
      s.series = {{"flow_direction", 1.0}, {"phase", r < 2 ? 1.0 : 2.0}};
      out.write(s);
    }
  }
  return test::read_file(path);
}

// The same records with only what the reader reads (h, x, time, phase): a smaller file whose
// every byte matters to the reader, so that most mutations reach it.
std::string minimal_output(const std::string& path) {
  {
    nc::File f(path, nc::Mode::overwrite);
    const int time = f.define_dimension("time", 0), x = f.define_dimension("x", nx);
    const int x_var = f.define_variable("x", NC_DOUBLE, {x});
    const int t_var = f.define_variable("time", NC_DOUBLE, {time});
    const int p_var = f.define_variable("phase", NC_DOUBLE, {time});
    const int h_var = f.define_variable("h", NC_DOUBLE, {time, x});
    f.end_definitions();
    std::vector<double> xs(nx), h(nx);
    for (std::size_t i = 0; i < nx; ++i)
      xs[i] = 0.1 * static_cast<double>(i) + 0.05;
    f.write(x_var, std::array<std::size_t, 1>{0}, std::array<std::size_t, 1>{nx}, xs.data());
    for (std::size_t r = 0; r < 3; ++r) {
      for (std::size_t i = 0; i < nx; ++i)
        h[i] = 0.01 * static_cast<double>(r) + 0.001 * static_cast<double>(i);
      const double t = 10.0 * static_cast<double>(r), phase = r < 2 ? 1.0 : 2.0;
      const std::array<std::size_t, 1> at{r}, one{1};
      f.write(t_var, at, one, &t);
      f.write(p_var, at, one, &phase);
      f.write(h_var, std::array<std::size_t, 2>{r, 0}, std::array<std::size_t, 2>{1, nx}, h.data());
    }
  }
  return test::read_file(path);
}

} // namespace

TEST(FuzzProfileReader, DamagedFilesAreReadOrRefusedCleanly) {
  const Grid1D grid(nx, 1.6, Boundary::periodic);
  const std::string path = (fs::temp_directory_path() / "dunes_fuzz_profile.nc").string();
  const std::vector<std::string> seeds = {minimal_output(path), full_output(path, grid)};
  for (const auto& seed : seeds) { // the seeds themselves read
    test::write_file(path, seed);
    ASSERT_EQ(read_profile(path, -1, grid).h.size(), nx);
  }

  test::Random random(test::fuzz_setting("DUNES_FUZZ_SEED", 20261214));
  const int cases = static_cast<int>(test::fuzz_setting("DUNES_FUZZ_CASES", 250));
  int tried = 0, refused = 0, read = 0, damaged = 0;
  double slowest = 0.0; // s
  const auto begin = std::chrono::steady_clock::now();
  for (int k = 0; k < cases && !HasFailure(); ++k, ++tried) {
    // Mostly the minimal file; one case in eight the whole output of a run.
    const std::size_t which = random.below(8) == 0 ? 1 : 0;
    std::string bytes = seeds[which];
    const std::size_t edits = 1 + random.below(4);
    for (std::size_t e = 0; e < edits; ++e)
      bytes = test::edit_bytes(bytes, random);
    test::write_file(path, bytes);
    // The last record, the first one, or the last of phase 1.
    const long time_index = random.below(2) == 0 ? -1 : 0;
    const long phase = random.below(3) == 0 ? 1 : 0;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      const ReadProfile p = read_profile(path, time_index, grid, phase);
      ++read;
      ASSERT_EQ(p.h.size(), nx);
      for (double h : p.h)
        ASSERT_TRUE(std::isfinite(h));
    } catch (const SceneError& e) {
      ++refused;
      damaged += std::string(e.what()).find("the file is damaged") != std::string::npos;
      EXPECT_EQ(std::string(e.what()).rfind(path + ": initial.file: ", 0), 0u) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "case " << k << ": " << typeid(e).name() << ": " << e.what();
    }
    slowest = std::max(
        slowest, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  std::printf("profile reader fuzzing: %d damaged files (from %zu and %zu bytes), %d refused (%d "
              "of them crashed or hung the netCDF library in the reading process), %d read; %.2f "
              "s, slowest case %.1f ms\n",
              tried, seeds[0].size(), seeds[1].size(), refused, damaged, read, total,
              1e3 * slowest);
  EXPECT_LT(slowest, 2.0) << "a read took longer than two seconds: a hang in the making";
  EXPECT_GT(refused, tried / 10);
}
