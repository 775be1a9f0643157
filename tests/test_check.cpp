// What `dunes check` prints: the effective scene as a scene file that reads back to the same
// parameters (`--toml`), and the warnings of a scene that will not do what it seems to.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dunes/app/run.hpp"

using namespace dunes;
namespace fs = std::filesystem;

namespace {
bool warns(const Scene& scene, const std::string& part) {
  for (const auto& w : scene_warnings(scene))
    if (w.find(part) != std::string::npos)
      return true;
  return false;
}
} // namespace

TEST(SceneToml, EveryRepositorySceneReadsBackToTheSameParameters) {
  std::size_t scenes = 0;
  for (const auto& entry :
       fs::recursive_directory_iterator(fs::path(DUNES_SOURCE_DIR) / "configs")) {
    if (entry.path().extension() != ".toml" ||
        entry.path().string().find("sweeps") != std::string::npos)
      continue;
    Scene scene;
    try {
      scene = load_scene(entry.path().string());
    } catch (const SceneError&) {
      continue; // a scene starting from an earlier run's output that is not there
    }
    const std::string text = scene_toml(scene);
    const Scene back = parse_scene(text, "back.toml");
    EXPECT_EQ(back.effective(), scene.effective()) << entry.path() << "\n" << text;
    // Valid TOML throughout: no [flow.phase[1]] tables, one of the two saturation lengths.
    EXPECT_EQ(text.find("[flow.phase["), std::string::npos) << entry.path();
    EXPECT_EQ(text.find("\nsaturation_length = ") != std::string::npos &&
                  text.find("\nsaturation_length_drag = ") != std::string::npos,
              false)
        << entry.path() << "\n"
        << text;
    if (!scene.params.schedule.empty()) {
      EXPECT_EQ(text.find("\nduration = 600"), std::string::npos) << text; // time.duration
    }
    ++scenes;
  }
  EXPECT_GE(scenes, 10u);
}

TEST(SceneToml, OverridesAndAnInitialFileAreWrittenAsTheSceneUsesThem) {
  const std::string source = std::string(DUNES_SOURCE_DIR) + "/configs/flume/case_c.toml";
  const Scene scene = load_scene(
      source, {"grid.nx=1024", "flow.phase[3].u_star=0.09", "transport.saturation_length=0.02"});
  const std::string text = scene_toml(scene);
  const Scene back = parse_scene(text, "back.toml");
  EXPECT_EQ(back.effective(), scene.effective());
  EXPECT_EQ(back.params.model.grid.nx, 1024u);
  EXPECT_EQ(back.params.schedule.at(2).u_star, 0.09);
  EXPECT_NE(text.find("# saturation_length_drag = "), std::string::npos) << text;
  // An initial file named relative to the scene's folder is written as an absolute path.
  const fs::path dir = fs::temp_directory_path() / "dunes_check_test";
  fs::create_directories(dir);
  std::ofstream(dir / "profile.nc") << "stands in for a run's output";
  std::ofstream(dir / "s.toml") << "[initial]\nshape = \"file\"\nfile = \"profile.nc\"\n";
  const std::string from_file = scene_toml(load_scene((dir / "s.toml").string()));
  EXPECT_NE(from_file.find("file = \"" + fs::absolute(dir / "profile.nc").string() + "\""),
            std::string::npos)
      << from_file;
}

TEST(SceneToml, TextWithQuotesAndBackslashesReadsBackAsItWas) {
  const Scene scene = parse_scene("[output]\nfile = 'out \"a\" \\ b\\\\.nc'\n", "quoted.toml");
  ASSERT_EQ(scene.params.output.file, "out \"a\" \\ b\\\\.nc");
  const std::string text = scene_toml(scene);
  const Scene back = parse_scene(text, "back.toml");
  EXPECT_EQ(back.params.output.file, scene.params.output.file) << text;
  EXPECT_EQ(back.effective(), scene.effective());
}

TEST(SceneWarnings, AGridUnderResolvingTheSaturationLengthOrAFlowBelowThresholdIsWarnedOf) {
  const std::string heap = "[initial]\nshape = \"heap\"\nheight = 0.02\nlength = 0.2\n";
  EXPECT_TRUE(
      scene_warnings(parse_scene("[grid]\nnx = 1024\nlength = 6.0\n" + heap, "ok.toml")).empty());
  EXPECT_TRUE(warns(parse_scene("[grid]\nnx = 256\nlength = 6.0\n" + heap, "coarse.toml"),
                    "under-resolves the saturation length"));
  EXPECT_TRUE(warns(parse_scene("[flow]\nu_star = 0.01\n" + heap, "slow.toml"),
                    "below the transport threshold"));
  EXPECT_TRUE(warns(parse_scene(heap + "[[flow.phase]]\ndirection = 1\nduration = 1\n"
                                       "[[flow.phase]]\ndirection = -1\nu_star = 0.01\n"
                                       "duration = 1\n",
                                "phases.toml"),
                    "phase 2's u* = 0.01 m/s is below the transport threshold"));
  // A stopped flow moves nothing by design.
  EXPECT_FALSE(warns(parse_scene("[flow]\nu_star = 0.01\ndirection = 0\n" + heap, "still.toml"),
                     "threshold"));
}
