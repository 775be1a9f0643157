// The netCDF output and the profile reader that starts a run from it.
#include <gtest/gtest.h>

#include <netcdf.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "dunes/io/output.hpp"
#include "dunes/io/profile_reader.hpp"
#include "dunes/io/scene.hpp"

using namespace dunes;

namespace {
std::string temp_path(const char* name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

void write_records(const std::string& path, const Grid1D& grid, int records, bool overwrite) {
  const Scene scene = parse_scene("[grid]\nnx = 16\nlength = 1.6\n", "tiny.toml");
  std::vector<double> floor(grid.nx, 0.0), h(grid.nx), q(grid.nx + 1, 1e-5);
  OutputWriter out(path, grid, floor, scene, {"dunes run tiny.toml", overwrite});
  for (int r = 0; r < records; ++r) {
    for (std::size_t i = 0; i < grid.nx; ++i)
      h[i] = 0.01 * r + 0.001 * static_cast<double>(i);
    Snapshot s;
    s.time = 10.0 * r;
    s.fields = {{"h", h}, {"h_flow", h}, {"tau", h}, {"q", q}, {"slope_angle", h}};
    s.series = {{"flow_direction", 1.0}, {"sand_volume", 0.5}, {"phase", r < 2 ? 1.0 : 2.0}};
    out.write(s);
  }
}
} // namespace

TEST(Output, RecordsAndMetadataCanBeReadBack) {
  const Grid1D grid(16, 1.6, Boundary::periodic);
  const auto path = temp_path("dunes_test_output.nc");
  write_records(path, grid, 3, true);
  nc::File f(path, nc::Mode::read);
  EXPECT_EQ(f.dimension_length("time"), 3u);
  EXPECT_EQ(f.dimension_length("x"), 16u);
  EXPECT_EQ(f.dimension_length("x_face"), 17u);
  EXPECT_EQ(f.text_attribute(nc::global, "Conventions"), "CF-1.8");
  EXPECT_EQ(f.text_attribute(nc::global, "param:grid.nx"), "16");
  EXPECT_EQ(f.text_attribute(nc::global, "command_line"), "dunes run tiny.toml");
  EXPECT_NE(f.text_attribute(nc::global, "scene_text").find("nx = 16"), std::string::npos);
  EXPECT_EQ(f.text_attribute(f.variable("h"), "units"), "m");
  EXPECT_EQ(f.text_attribute(f.variable("q"), "units"), "m2 s-1");
  EXPECT_NE(f.text_attribute(f.variable("time"), "units").find("seconds since"), std::string::npos);
  std::array<std::size_t, 1> start{2}, one{1};
  double t = 0.0;
  f.read(f.variable("time"), start, one, &t);
  EXPECT_DOUBLE_EQ(t, 20.0);
}

TEST(Output, SeriesLeftOutAreNaNAndCanBeRewritten) {
  const Grid1D grid(16, 1.6, Boundary::periodic);
  const auto path = temp_path("dunes_test_rewrite.nc");
  {
    const Scene scene = parse_scene("", "tiny.toml");
    std::vector<double> floor(16, 0.0), h(16, 0.1), q(17, 0.0);
    OutputWriter out(path, grid, floor, scene, {"", true});
    for (int r = 0; r < 3; ++r) {
      Snapshot s;
      s.time = r;
      s.fields = {{"h", h}, {"h_flow", h}, {"tau", h}, {"q", q}, {"slope_angle", h}};
      out.write(s);
    }
    const std::vector<double> ratio{0.5, 1.0};
    out.rewrite_series("t_over_tc", 1, ratio);
  }
  nc::File f(path, nc::Mode::read);
  std::array<double, 3> v{};
  const std::array<std::size_t, 1> start{0}, count{3};
  f.read(f.variable("t_over_tc"), start, count, v.data());
  EXPECT_TRUE(std::isnan(v[0]));
  EXPECT_EQ(v[1], 0.5);
  EXPECT_EQ(v[2], 1.0);
  f.read(f.variable("crest_height"), start, count, v.data());
  EXPECT_TRUE(std::isnan(v[2]));
}

TEST(Output, AnExistingFileIsNotOverwrittenSilently) {
  const Grid1D grid(16, 1.6, Boundary::periodic);
  const auto path = temp_path("dunes_test_keep.nc");
  write_records(path, grid, 2, true);
  EXPECT_THROW(write_records(path, grid, 1, false), nc::Error);
  nc::File f(path, nc::Mode::read); // still the two records
  EXPECT_EQ(f.dimension_length("time"), 2u);
}

TEST(Output, ARestartContinuesTheFileAfterTheRecordsItKeeps) {
  const Grid1D grid(16, 1.6, Boundary::periodic);
  const std::string path = temp_path("dunes_output_continued.nc");
  write_records(path, grid, 5, true);
  const Scene scene = parse_scene("[grid]\nnx = 16\nlength = 1.6\n", "tiny.toml");
  std::vector<double> floor(grid.nx, 0.0), h(grid.nx, 0.5), q(grid.nx + 1, 0.0);
  {
    OutputWriter out(path, grid, floor, scene, {"dunes run --restart", false, true, 3});
    EXPECT_EQ(out.records(), 3u);
    Snapshot s;
    s.time = 25.0;
    s.fields = {{"h", h}, {"h_flow", h}, {"tau", h}, {"q", q}, {"slope_angle", h}};
    out.write(s);
  }
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(path).parent_path())) {
    const std::string name = entry.path().filename().string();
    EXPECT_FALSE(name.rfind("dunes_output_continued.nc.", 0) == 0 && name.ends_with(".tmp"))
        << name << " is left beside the output";
  }
  const nc::File f(path, nc::Mode::read);
  ASSERT_EQ(f.dimension_length("time"), 4u); // the kept three, then the new one
  std::array<double, 4> t{};
  const std::array<std::size_t, 1> start{0}, count{4};
  f.read(f.variable("time"), start, count, t.data());
  EXPECT_EQ(t, (std::array<double, 4>{0.0, 10.0, 20.0, 25.0}));
  std::vector<double> kept(grid.nx);
  const std::array<std::size_t, 2> at{2, 0}, row{1, grid.nx};
  f.read(f.variable("h"), at, row, kept.data());
  EXPECT_EQ(kept[3], 0.01 * 2 + 0.001 * 3);
  // A file with fewer records than the checkpoint kept is not this run's.
  EXPECT_THROW(OutputWriter(path, grid, floor, scene, {"", false, true, 9}), nc::Error);
}

TEST(ProfileReader, ReadsTheLastOrAChosenRecord) {
  const Grid1D grid(16, 1.6, Boundary::periodic);
  const auto path = temp_path("dunes_test_profile.nc");
  write_records(path, grid, 3, true);
  const ReadProfile last = read_profile(path, -1, grid);
  EXPECT_DOUBLE_EQ(last.h[0], 0.02);
  EXPECT_DOUBLE_EQ(last.time, 20.0);
  const ReadProfile first = read_profile(path, 0, grid);
  EXPECT_DOUBLE_EQ(first.h[5], 0.005);
  // The last record of phase 1 is record 1 (records 0 and 1 belong to phase 1).
  const ReadProfile phase_end = read_profile(path, -1, grid, 1);
  EXPECT_DOUBLE_EQ(phase_end.time, 10.0);
  EXPECT_THROW(read_profile(path, -1, grid, 3), SceneError);
}

TEST(ProfileReader, RefusesAnotherGridOrRecord) {
  const Grid1D grid(16, 1.6, Boundary::periodic);
  const auto path = temp_path("dunes_test_profile2.nc");
  write_records(path, grid, 2, true);
  try {
    read_profile(path, -1, Grid1D(32, 1.6, Boundary::periodic));
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("initial.file: h has 16 cells but grid.nx = 32"),
              std::string::npos)
        << e.what();
  }
  try {
    read_profile(path, -1, Grid1D(16, 3.2, Boundary::periodic));
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("cell size"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_profile(path, 5, grid), SceneError);
  EXPECT_THROW(read_profile(temp_path("no_such_file.nc"), -1, grid), SceneError);
}
