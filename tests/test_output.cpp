// The netCDF output and the profile reader that starts a run from it.
#include <gtest/gtest.h>

#include <netcdf.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "netcdf_compare.hpp"

#include "dunes/io/output.hpp"
#include "dunes/io/profile_reader.hpp"
#include "dunes/io/scene.hpp"

using namespace dunes;

namespace {
std::string temp_path(const char* name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

void write_records(const std::string& path, const Grid1D& grid, int records, bool overwrite,
                   const std::string& scene_text = "[grid]\nnx = 16\nlength = 1.6\n") {
  const Scene scene = parse_scene(scene_text, "/somewhere/deep/tiny.toml");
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
  EXPECT_EQ(f.text_attribute(nc::global, "command_line"), "dunes run tiny.toml");
  EXPECT_EQ(f.text_attribute(nc::global, "title"), "dunes run of tiny.toml"); // not the path
  EXPECT_NE(f.text_attribute(nc::global, "scene_text").find("nx = 16"), std::string::npos);
  EXPECT_EQ(f.text_attribute(f.variable("h"), "units"), "m");
  EXPECT_EQ(f.text_attribute(f.variable("q"), "units"), "m2 s-1");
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

namespace {
// A global attribute's type and length (type 0: there is none).
std::pair<nc_type, std::size_t> attribute_type(const nc::File& f, int var, const char* name) {
  nc_type type = 0;
  std::size_t length = 0;
  if (nc_inq_att(f.id(), var, name, &type, &length) != NC_NOERR)
    return {0, 0};
  return {type, length};
}

nc_type variable_type(const nc::File& f, const char* name) {
  nc_type type = 0;
  nc_inq_vartype(f.id(), f.variable(name), &type);
  return type;
}

std::string sliced_output(const char* name) {
  const auto path = temp_path(name);
  const Grid1D grid(16, 1.6, Boundary::periodic);
  const Scene scene =
      parse_scene("[grid]\nnx = 16\nlength = 1.6\n[slices]\nny = 2\nwidth = 0.2\n", "sliced.toml");
  std::vector<double> floor(32, 0.0);
  OutputWriter out(path, grid, floor, scene, {"", true}, 2, 0.2);
  return path;
}
} // namespace

TEST(Output, TheTimeIsACfTimeInSecondsWithoutAnInventedDate) {
  const auto path = temp_path("dunes_test_time.nc");
  write_records(path, Grid1D(16, 1.6, Boundary::periodic), 1, true);
  const nc::File f(path, nc::Mode::read);
  const int time = f.variable("time");
  EXPECT_EQ(f.text_attribute(time, "standard_name"), "time");
  EXPECT_EQ(f.text_attribute(time, "units"), "s");
  EXPECT_EQ(f.text_attribute(time, "calendar"), "");
}

TEST(Output, LongNamesAreShortLabelsAndTheDetailIsInTheComment) {
  const auto path = temp_path("dunes_test_labels.nc");
  write_records(path, Grid1D(16, 1.6, Boundary::periodic), 1, true);
  const nc::File f(path, nc::Mode::read);
  int count = 0;
  nc_inq_nvars(f.id(), &count);
  for (int v = 0; v < count; ++v) {
    std::array<char, NC_MAX_NAME + 1> name{};
    nc_inq_varname(f.id(), v, name.data());
    const std::string label = f.text_attribute(v, "long_name");
    if (std::string(name.data()).starts_with("param_") || std::string(name.data()) == "x_bounds")
      continue; // a parameter's long_name is its scene key; bounds take x's attributes
    EXPECT_FALSE(label.empty()) << name.data();
    EXPECT_LE(label.size(), 30u) << name.data() << ": " << label;
    EXPECT_EQ(label.find('('), std::string::npos) << name.data() << ": " << label;
  }
  EXPECT_NE(f.text_attribute(f.variable("h"), "comment").find("floor"), std::string::npos);
}

TEST(Output, IndicesAndSignsAreIntegersWithNamedValues) {
  const auto path = temp_path("dunes_test_flags.nc");
  write_records(path, Grid1D(16, 1.6, Boundary::periodic), 3, true,
                "[[flow.phase]]\ndirection = 1\nduration = 1\n[[flow.phase]]\ndirection = 0\n"
                "duration = 1\n");
  const nc::File f(path, nc::Mode::read);
  EXPECT_EQ(variable_type(f, "phase"), NC_INT);
  EXPECT_EQ(variable_type(f, "flow_direction"), NC_INT);
  EXPECT_EQ(variable_type(f, "steps"), NC_INT64);
  EXPECT_EQ(f.text_attribute(f.variable("flow_direction"), "flag_meanings"),
            "against_x stopped along_x");
  EXPECT_EQ(attribute_type(f, f.variable("flow_direction"), "flag_values"),
            (std::pair<nc_type, std::size_t>{NC_INT, 3}));
  EXPECT_EQ(f.text_attribute(f.variable("phase"), "flag_meanings"),
            "phase_1_along_x phase_2_stopped");
  EXPECT_EQ(test::read_all(f, f.variable("phase")), (std::vector<double>{1, 1, 2}));
}

TEST(Output, ParametersAreAttributesOfTheirOwnTypeUnderCfNames) {
  const auto path = temp_path("dunes_test_parameters.nc");
  write_records(path, Grid1D(16, 1.6, Boundary::periodic), 1, true,
                "[grid]\nnx = 16\nlength = 1.6\n[[flow.phase]]\ndirection = -1\nu_star = 0.09\n"
                "duration = 2\n[[flow.phase]]\ndirection = 1\nduration = 3\n");
  const nc::File f(path, nc::Mode::read);
  EXPECT_EQ(attribute_type(f, nc::global, "param_grid_nx").first, NC_INT);
  EXPECT_EQ(test::global_attribute(path, "param_grid_nx"), 16.0);
  EXPECT_EQ(attribute_type(f, nc::global, "param_flow_u_star").first, NC_DOUBLE);
  EXPECT_EQ(f.text_attribute(nc::global, "param_grid_boundary"), "periodic"); // no quotes
  int count = 0;
  nc_inq_natts(f.id(), &count);
  for (int k = 0; k < count; ++k) { // CF names: letters, digits and underscores
    std::array<char, NC_MAX_NAME + 1> name{};
    nc_inq_attname(f.id(), NC_GLOBAL, k, name.data());
    EXPECT_EQ(
        std::string(name.data())
            .find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_"),
        std::string::npos)
        << name.data();
  }
  // The schedule's keys: one value per phase, along flow_phase.
  EXPECT_EQ(test::read_all(f, f.variable("param_flow_phase_u_star")),
            (std::vector<double>{0.09, test::global_attribute(path, "param_flow_u_star")}));
  EXPECT_EQ(test::read_all(f, f.variable("param_flow_phase_direction")),
            (std::vector<double>{-1.0, 1.0}));
  EXPECT_EQ(test::read_all(f, f.variable("flow_phase")), (std::vector<double>{1.0, 2.0}));
}

TEST(Output, TheFileSaysItsHistoryReferencesAndLayout) {
  const auto path = temp_path("dunes_test_history.nc");
  write_records(path, Grid1D(16, 1.6, Boundary::periodic), 1, true);
  const nc::File f(path, nc::Mode::read);
  const std::string history = f.text_attribute(nc::global, "history");
  EXPECT_NE(history.find("Z: dunes run tiny.toml"), std::string::npos) << history;
  EXPECT_NE(f.text_attribute(nc::global, "references").find("doi:"), std::string::npos);
  EXPECT_EQ(test::global_attribute(path, "output_layout_version"), OutputWriter::layout_version);
}

TEST(Output, TheCellsFacesAreTheirBounds) {
  const Grid1D grid(16, 1.6, Boundary::periodic);
  const auto path = temp_path("dunes_test_bounds.nc");
  write_records(path, grid, 1, true);
  const nc::File f(path, nc::Mode::read);
  EXPECT_EQ(f.text_attribute(f.variable("x"), "bounds"), "x_bounds");
  const auto bounds = test::read_all(f, f.variable("x_bounds"));
  const auto faces = test::read_all(f, f.variable("x_face"));
  ASSERT_EQ(bounds.size(), 2 * grid.nx);
  for (std::size_t i = 0; i < grid.nx; ++i) {
    EXPECT_EQ(bounds[2 * i], faces[i]);
    EXPECT_EQ(bounds[2 * i + 1], faces[i + 1]);
  }
}

TEST(Output, FieldsAreCompressedUnlessTheSceneSaysNot) {
  const Grid1D grid(16, 1.6, Boundary::periodic);
  for (const int level : {1, 0}) {
    const auto path = temp_path("dunes_test_deflate.nc");
    write_records(path, grid, 2, true, "[output]\ndeflate_level = " + std::to_string(level) + "\n");
    const nc::File f(path, nc::Mode::read);
    int shuffle = 0, deflate = 0, got = 0;
    nc_inq_var_deflate(f.id(), f.variable("h"), &shuffle, &deflate, &got);
    EXPECT_EQ(deflate, level > 0 ? 1 : 0);
    EXPECT_EQ(got, level);
    EXPECT_EQ(test::read_all(f, f.variable("h")).at(16 + 3), 0.01 + 0.003);
  }
}

TEST(Output, ASlicedBedsVolumesAreInCubicMetresAndOnlyItHasHorns) {
  const nc::File sliced(sliced_output("dunes_test_sliced.nc"), nc::Mode::read);
  for (const char* name : {"sand_volume", "sand_in", "sand_out"}) {
    EXPECT_EQ(sliced.text_attribute(sliced.variable(name), "units"), "m3") << name;
    EXPECT_EQ(sliced.text_attribute(sliced.variable(name), "long_name").find("per unit width"),
              std::string::npos)
        << name;
  }
  EXPECT_TRUE(sliced.has_variable("horn_length"));
  EXPECT_TRUE(sliced.has_variable("phase_horn_length"));
  const auto path = temp_path("dunes_test_profile_horns.nc");
  write_records(path, Grid1D(16, 1.6, Boundary::periodic), 1, true);
  const nc::File profile(path, nc::Mode::read);
  EXPECT_EQ(profile.text_attribute(profile.variable("sand_volume"), "units"), "m2");
  for (const char* name :
       {"horn_length", "horn_length_over_Ldrag", "dune_width", "phase_horn_length"})
    EXPECT_FALSE(profile.has_variable(name)) << name; // a profile has no horns: no NaN series
}

TEST(Output, APhasesSummaryIsWrittenAlongFlowPhaseAndNaNUntilItEnds) {
  const Grid1D grid(16, 1.6, Boundary::periodic);
  const auto path = temp_path("dunes_test_phase_summary.nc");
  {
    const Scene scene = parse_scene("", "tiny.toml");
    std::vector<double> floor(16, 0.0);
    OutputWriter out(path, grid, floor, scene, {"", true});
    const std::pair<std::string_view, double> summary[] = {
        {"phase_t_c", 4.0}, {"phase_direction", -1.0}, {"phase_horn_length", 1.0}};
    out.write_phase(1, summary);
  }
  const nc::File f(path, nc::Mode::read);
  const auto t_c = test::read_all(f, f.variable("phase_t_c"));
  ASSERT_EQ(t_c.size(), 2u);
  EXPECT_TRUE(std::isnan(t_c[0]));
  EXPECT_EQ(t_c[1], 4.0);
  EXPECT_EQ(test::read_all(f, f.variable("phase_direction")).at(1), -1.0);
  EXPECT_EQ(test::read_all(f, f.variable("flow_phase")).at(1), 2.0);
}
