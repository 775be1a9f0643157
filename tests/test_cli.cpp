// The dunes command line, run as a user would: exit codes, messages and files.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.hpp"
#include "scratch_files.hpp"

#include "dunes/reference_docs.hpp"

namespace fs = std::filesystem;

namespace {

dunes::test::CliResult run(const std::string& args) {
  return dunes::test::run_cli(args);
}

fs::path scratch() {
  return dunes::test::scratch_dir("dunes_cli_test");
}

fs::path write_scene(const std::string& name, const std::string& text) {
  return dunes::test::write_file(scratch() / name, text);
}

const char* tiny = "[grid]\nnx = 128\nlength = 1.0\n[initial]\nheight = 0.02\nlength = 0.2\n"
                   "[time]\nduration = 2\n[output]\nevery = 1\n";

} // namespace

TEST(Cli, VersionNamesTheCodeAndLibraries) {
  const auto r = run("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("dunes 0."), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("commit"), std::string::npos);
  EXPECT_NE(r.output.find("netCDF"), std::string::npos);
}

TEST(Cli, CheckPrintsParametersAndScales) {
  const auto r = run("check " + write_scene("ok.toml", tiny).string());
  EXPECT_EQ(r.status, 0) << r.output;
  for (const char* part : {"[grid]", "nx = 128", "L_drag = ", "L_sat = ", "shields_number",
                           "q_sat_flat", "stability_step_flat_bed"})
    EXPECT_NE(r.output.find(part), std::string::npos) << part;
}

TEST(Cli, ConfigPrintsTheGeneratedReferenceTexts) {
  EXPECT_EQ(run("config --markdown").output, dunes::parameters_markdown());
  EXPECT_EQ(run("config --template").output, dunes::scene_template(dunes::Fluid::water));
  const auto air = run("config --template --fluid air");
  EXPECT_EQ(air.output, dunes::scene_template(dunes::Fluid::air));
  const auto r = run("check " + write_scene("template.toml", air.output).string());
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST(Cli, ConfigUsageErrorsExitWithStatusTwo) {
  const auto none = run("config");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.output.find("--template or --markdown"), std::string::npos) << none.output;
  EXPECT_EQ(run("config --template --markdown").status, 2);
  const auto sand = run("config --template --fluid sand");
  EXPECT_EQ(sand.status, 2);
  EXPECT_NE(sand.output.find("water"), std::string::npos) << sand.output;
}

TEST(Cli, BadSceneExitsWithStatusTwoAndAClearMessage) {
  const auto r = run("check " + write_scene("bad.toml", "[grains]\ndiamter = 1\n").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("bad.toml:2:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("did you mean 'diameter'"), std::string::npos);
  EXPECT_EQ(run("run /nonexistent.toml").status, 2);
  EXPECT_EQ(run("").status, 2);
  EXPECT_EQ(run("run " + write_scene("ok.toml", tiny).string() + " --set grid.nx=-5").status, 2);
}

TEST(Cli, RunWritesOutputAndNeverOverwritesSilently) {
  const fs::path scene = write_scene("run.toml", tiny);
  const fs::path out = scratch() / "run.nc";
  fs::remove(out);
  auto r = run("run " + scene.string() + " -q -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("mass balance error"), std::string::npos);
  const auto size = fs::file_size(out);
  r = run("run " + scene.string() + " -q -o " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("File exists"), std::string::npos) << r.output;
  EXPECT_EQ(fs::file_size(out), size);
  r = run("run " + scene.string() + " -q --overwrite -o " + out.string());
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST(Cli, RunStartsFromAnEarlierOutput) {
  const fs::path first = scratch() / "first.nc";
  auto r = run("run " + write_scene("first.toml", tiny).string() + " -q --overwrite -o " +
               first.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path scene = write_scene(
      "next.toml",
      "[grid]\nnx = 128\nlength = 1.0\n[initial]\nshape = \"file\"\nfile = \"first.nc\"\n"
      "[time]\nduration = 1\n[flow]\ndirection = -1\n");
  r = run("run " + scene.string() + " -q --overwrite -o " + (scratch() / "next.nc").string());
  EXPECT_EQ(r.status, 0) << r.output;
  const fs::path wrong = write_scene(
      "wrong.toml",
      "[grid]\nnx = 64\nlength = 1.0\n[initial]\nshape = \"file\"\nfile = \"first.nc\"\n");
  r = run("run " + wrong.string() + " -q --overwrite -o " + (scratch() / "wrong.nc").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("initial.file: h has 128 cells but grid.nx = 64"), std::string::npos)
      << r.output;
}

TEST(Cli, CompareRunsTheThreeFidelities) {
  const fs::path two = write_scene("c2d.toml", tiny);
  const fs::path three =
      write_scene("c3d.toml", "[grid]\nnx = 64\nlength = 1.0\n[slices]\nny = 8\nwidth = 0.2\n"
                              "[initial]\nshape = \"cone\"\nheight = 0.02\nradius = 0.1\n"
                              "[time]\nduration = 1\n[output]\nevery = 1\n");
  const auto r = run("compare " + two.string() + " " + three.string() + " -o " +
                     (scratch() / "compare").string());
  EXPECT_EQ(r.status, 0) << r.output;
  for (const char* row : {"2D profile", "sliced 3D", "full 3D", "T_dev/t_c", "wall (s)"})
    EXPECT_NE(r.output.find(row), std::string::npos) << row << "\n" << r.output;
  EXPECT_TRUE(fs::exists(scratch() / "compare" / "full_3D.nc"));
  // A chosen subset, the 3D runs on their own grid.
  const auto some = run("compare " + two.string() + " " + three.string() +
                        " --fidelities 2d,sliced --set-3d slices.ny=4 -o " +
                        (scratch() / "compare_some").string());
  EXPECT_EQ(some.status, 0) << some.output;
  EXPECT_EQ(some.output.find("full 3D"), std::string::npos) << some.output;
  EXPECT_NE(some.output.find(std::to_string(64 * 4)), std::string::npos) << some.output;
  EXPECT_FALSE(fs::exists(scratch() / "compare_some" / "full_3D.nc"));
  EXPECT_EQ(run("compare " + two.string() + " " + three.string() + " --fidelities 2d,fast").status,
            2);
}

TEST(Cli, SigintEndsARunCleanlyWithAFinalRecord) {
  const fs::path scene = write_scene(
      "long.toml", "[grid]\nnx = 512\nlength = 2.0\n[initial]\nheight = 0.05\nlength = 0.3\n"
                   "[time]\nduration = 100000\n[output]\nevery = 1000\n");
  const fs::path out = scratch() / "interrupted.nc";
  const std::string cmd = "sh -c '" + std::string(DUNES_CLI) + " run " + scene.string() +
                          " -q --overwrite -o " + out.string() +
                          " & pid=$!; sleep 1; kill -INT $pid; wait $pid; echo status=$?'";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string text;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe))
    text += buffer;
  pclose(pipe);
  EXPECT_NE(text.find("status=130"), std::string::npos) << text;
  // The file is valid and its last record is the moment of the interruption (not t = 0).
  const auto r = run("check " + write_scene("from_interrupted.toml",
                                            "[grid]\nnx = 512\nlength = 2.0\n[initial]\n"
                                            "shape = \"file\"\nfile = \"interrupted.nc\"\n")
                                    .string());
  EXPECT_EQ(r.status, 0) << r.output;
}
