// Bad input through the real command line: the corpus of malformed scenes in tests/malformed/,
// plus initial-profile files with the wrong content and unreadable scene files made here (binary
// files are not committed). Each must be refused with exit status 2, no crash, and a message that
// names the file, the line where there is one, and the key.
#include <gtest/gtest.h>

#include <netcdf.h>
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "dunes/io/netcdf.hpp"
#include "scratch_files.hpp"

namespace fs = std::filesystem;
using dunes::test::run_cli;

namespace {

struct Case {
  std::string label;    // what is wrong
  std::string scene;    // the scene file given to the CLI (or a path that is not one)
  std::string set;      // extra CLI arguments (--set ...)
  std::string names;    // the file the message must name
  long line = 0;        // the line it must name ("file:line:"), 0 if none applies
  std::string fragment; // the key or a part of the expected message
};

// The corpus: each file's first line is "# expect line N: FRAGMENT" or "# expect: FRAGMENT".
std::vector<Case> corpus() {
  const std::regex header(R"(^# expect(?: line (\d+))?: (.+)$)");
  std::vector<Case> cases;
  for (const auto& entry : fs::directory_iterator(fs::path(DUNES_SOURCE_DIR) / "tests/malformed")) {
    if (entry.path().extension() != ".toml")
      continue;
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);
    std::smatch m;
    Case c{entry.path().stem().string(), entry.path().string(), "", entry.path().string(), 0, ""};
    if (std::regex_match(first, m, header)) {
      c.line = m[1].matched ? std::stol(m[1].str()) : 0;
      c.fragment = m[2].str();
    }
    cases.push_back(c);
  }
  std::sort(cases.begin(), cases.end(),
            [](const Case& a, const Case& b) { return a.label < b.label; });
  return cases;
}

fs::path scratch() {
  return dunes::test::scratch_dir("dunes_malformed_test");
}

fs::path write_text(const std::string& name, const std::string& text) {
  return dunes::test::write_file(scratch() / name, text);
}

constexpr std::size_t nx = 16; // cells of the profile files; the scenes below expect 16 over 1.6 m

// A netCDF profile file: h over (time, x), (time, y, x), (x) or any dimensions named in `dims`
// (sizes from `sizes`), optionally with an x coordinate, every h value `value`.
struct ProfileFile {
  std::vector<std::string> dims{"time", "x"};
  std::vector<std::size_t> sizes{2, nx};
  bool with_x = true;
  std::vector<std::string> x_dims{"x"};
  nc_type h_type = NC_DOUBLE;
  double value = 0.01;
};

fs::path write_profile(const std::string& name, const ProfileFile& spec) {
  const fs::path path = scratch() / name;
  dunes::nc::File f(path.string(), dunes::nc::Mode::overwrite);
  std::vector<int> ids;
  for (std::size_t d = 0; d < spec.dims.size(); ++d)
    ids.push_back(f.define_dimension(spec.dims[d], spec.dims[d] == "time" ? 0 : spec.sizes[d]));
  const int h = f.define_variable("h", spec.h_type, ids);
  int x = -1;
  if (spec.with_x) {
    std::vector<int> x_ids;
    for (const auto& d : spec.x_dims)
      x_ids.push_back(ids[static_cast<std::size_t>(
          std::find(spec.dims.begin(), spec.dims.end(), d) - spec.dims.begin())]);
    x = f.define_variable("x", NC_DOUBLE, x_ids);
  }
  f.end_definitions();
  std::size_t total = 1;
  for (std::size_t s : spec.sizes)
    total *= s;
  const std::vector<std::size_t> start(spec.dims.size(), 0);
  if (spec.h_type == NC_DOUBLE && total > 0)
    f.write(h, start, spec.sizes, std::vector<double>(total, spec.value).data());
  if (spec.with_x) {
    std::vector<double> xs(spec.x_dims.size() == 1 ? nx : 2 * nx);
    for (std::size_t i = 0; i < xs.size(); ++i)
      xs[i] = 0.1 * static_cast<double>(i % nx) + 0.05;
    const bool per_record = spec.x_dims.size() == 2;
    const std::vector<std::size_t> x_start(spec.x_dims.size(), 0);
    const std::vector<std::size_t> x_count =
        per_record ? std::vector<std::size_t>{2, nx} : std::vector<std::size_t>{nx};
    f.write(x, x_start, x_count, xs.data());
  }
  return path;
}

// A scene that starts from `profile` on a grid of `cells` cells over 1.6 m, plus `extra` lines.
fs::path profile_scene(const std::string& name, const fs::path& profile, std::size_t cells = nx,
                       const std::string& extra = "") {
  return write_text(name + ".toml", "[grid]\nnx = " + std::to_string(cells) +
                                        "\nlength = 1.6\n[initial]\nshape = \"file\"\nfile = \"" +
                                        profile.string() + "\"\n" + extra +
                                        "[time]\nduration = 1.0\n");
}

Case profile_case(const std::string& label, const fs::path& profile, const std::string& fragment,
                  std::size_t cells = nx, const std::string& extra = "") {
  return {label, profile_scene(label, profile, cells, extra).string(),
          "",    profile.string(),
          0,     "initial.file: " + fragment};
}

// Files made here: initial profiles with the wrong grid or content, and unreadable scenes.
std::vector<Case> generated() {
  std::vector<Case> cases;
  const fs::path good = write_profile("good.nc", {});
  cases.push_back(profile_case("profile_wrong_nx", good, "h has 16 cells but grid.nx = 32", 32));
  cases.push_back({"profile_wrong_spacing",
                   write_text("profile_wrong_spacing.toml",
                              "[grid]\nnx = 16\nlength = 3.2\n[initial]\nshape = \"file\"\n"
                              "file = \"" +
                                  good.string() + "\"\n")
                       .string(),
                   "", good.string(), 0, "initial.file: its cell size"});
  ProfileFile sliced;
  sliced.dims = {"time", "y", "x"};
  sliced.sizes = {1, 3, nx};
  cases.push_back(profile_case("profile_wrong_slices", write_profile("sliced.nc", sliced),
                               "h has 3 slices but slices.ny = 4", nx, "[slices]\nny = 4\n"));
  ProfileFile no_x;
  no_x.with_x = false;
  cases.push_back(profile_case("profile_without_x", write_profile("no_x.nc", no_x),
                               "needs a variable h and a coordinate x"));
  ProfileFile x_2d;
  x_2d.x_dims = {"time", "x"};
  cases.push_back(profile_case("profile_x_two_dimensional", write_profile("x_2d.nc", x_2d),
                               "'x' must be one-dimensional with 16 values"));
  ProfileFile nan_h;
  nan_h.dims = {"x"};
  nan_h.sizes = {nx};
  nan_h.value = std::nan("");
  cases.push_back(profile_case("profile_h_not_finite", write_profile("nan_h.nc", nan_h),
                               "h holds a value that is not finite"));
  ProfileFile four;
  four.dims = {"time", "z", "y", "x"};
  four.sizes = {1, 1, 1, nx};
  cases.push_back(profile_case("profile_h_four_dimensional", write_profile("four.nc", four),
                               "h must be h(x), h(time, x) or h(time, y, x)"));
  ProfileFile empty;
  empty.sizes = {0, nx};
  cases.push_back(
      profile_case("profile_without_records", write_profile("empty.nc", empty), "has no records"));
  ProfileFile text_h;
  text_h.h_type = NC_CHAR;
  text_h.dims = {"x"};
  text_h.sizes = {nx};
  cases.push_back(profile_case("profile_h_is_text", write_profile("text_h.nc", text_h),
                               "reading: NetCDF: Attempt to convert between text & numbers"));
  cases.push_back(profile_case("profile_time_index_past_end", good,
                               "initial.time_index = 5 but the file has 2 records", nx,
                               "time_index = 5\n"));
  cases.push_back(profile_case("profile_phase_without_phase_series", good,
                               "initial.phase needs a 'phase' variable", nx, "phase = 2\n"));
  // Truncated and garbled files.
  std::ifstream in(good, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::string unreadable = "cannot be read as a netCDF file";
  cases.push_back(profile_case("profile_truncated",
                               write_text("truncated.nc", bytes.substr(0, bytes.size() / 2)),
                               unreadable));
  cases.push_back(profile_case("profile_empty_file", write_text("empty_file.nc", ""), unreadable));
  cases.push_back(profile_case("profile_not_netcdf",
                               write_text("garbage.nc", "CDF\x01 this is not a netCDF file"),
                               unreadable));
  // Scene files that cannot be read as text scenes.
  cases.push_back({"scene_missing", (scratch() / "no_such_scene.toml").string(), "",
                   (scratch() / "no_such_scene.toml").string(), 0, "cannot read the scene file"});
  const fs::path dir = scratch() / "a_directory.toml";
  fs::create_directories(dir);
  cases.push_back({"scene_is_a_directory", dir.string(), "", dir.string(), 0, "is a directory"});
  const fs::path utf8 = write_text("invalid_utf8.toml", "[grid]\nnx = 128 # \xff\xfe\n");
  cases.push_back({"scene_invalid_utf8", utf8.string(), "", utf8.string(), 2, "TOML syntax error"});
  const char with_nul[] = "[grid]\nnx = 1\0"
                          "28\n";
  const fs::path nul = write_text("nul_byte.toml", std::string(with_nul, sizeof with_nul - 1));
  cases.push_back({"scene_nul_byte", nul.string(), "", nul.string(), 2, "TOML syntax error"});
  // Overrides on the command line get the same checks.
  const fs::path ok = write_text("ok.toml", "[grid]\nnx = 128\nlength = 1.0\n");
  cases.push_back({"set_without_value", ok.string(), "--set grid.nx", "--set grid.nx", 0,
                   "expected section.key=value"});
  cases.push_back({"set_misspelt_key", ok.string(), "--set flow.ustar=0.1", "--set flow.ustar", 0,
                   "did you mean 'u_star'"});
  cases.push_back({"set_nan", ok.string(), "--set grains.diameter=nan", "--set grains.diameter", 0,
                   "not a finite number"});
  return cases;
}

std::string first_line(const std::string& text) {
  return text.substr(0, text.find('\n'));
}

// Runs `dunes check` (and, where the input is read at the start of a run, `dunes run`) on each
// case and checks the refusal; prints the table of cases.
void expect_refused(const std::vector<Case>& cases) {
  const std::string out = (scratch() / "out.nc").string();
  std::printf("%-40s %4s  %s\n", "case", "exit", "first line of the message");
  for (const Case& c : cases) {
    SCOPED_TRACE(c.label);
    ASSERT_FALSE(c.fragment.empty()) << c.scene << ": its first line must be \"# expect...\"";
    const auto check = run_cli("check " + c.scene + " " + c.set);
    const std::string message = first_line(check.output);
    std::printf("%-40s %4d  %.200s\n", c.label.c_str(), check.status, message.c_str());
    EXPECT_EQ(check.signal, 0);
    ASSERT_EQ(check.status, 2) << check.output;
    EXPECT_EQ(message.rfind("dunes: error: ", 0), 0u) << message;
    const std::string where = c.line > 0 ? c.names + ":" + std::to_string(c.line) + ":" : c.names;
    EXPECT_NE(message.find(where), std::string::npos) << "lacks " << where << ": " << message;
    EXPECT_NE(message.find(c.fragment), std::string::npos)
        << "lacks '" << c.fragment << "': " << message;
    if (c.fragment.find("initial.file") == std::string::npos && c.label.rfind("scene_", 0) != 0)
      continue; // the rest is read by the same code for check and run
    fs::remove(out);
    const auto run = run_cli("run " + c.scene + " " + c.set + " -q -o " + out);
    EXPECT_EQ(run.status, 2) << run.output;
    EXPECT_EQ(first_line(run.output), message);
    EXPECT_FALSE(fs::exists(out)) << "a refused run wrote " << out;
  }
}

} // namespace

TEST(Malformed, EveryCorpusSceneIsRefusedClearlyWithStatusTwo) {
  const std::vector<Case> cases = corpus();
  ASSERT_GE(cases.size(), 50u) << "the corpus of tests/malformed/ is too small";
  expect_refused(cases);
  std::printf("%zu malformed scenes of tests/malformed/ refused\n", cases.size());
}

TEST(Malformed, BadProfilesUnreadableScenesAndOverridesAreRefused) {
  const std::vector<Case> cases = generated();
  expect_refused(cases);
  std::printf("%zu malformed profiles, scene files and overrides refused\n", cases.size());
}

// Files that are not regular files (a FIFO would block the reading for ever, /dev/zero never
// ends), a scene too large to be one, and control characters in strings and overrides (a NUL
// would cut a name short, a line break smuggle in TOML; neither is echoed raw).
TEST(Malformed, FifosDevicesHugeScenesAndControlCharactersAreRefused) {
  std::vector<Case> cases;
  const fs::path fifo = scratch() / "fifo.nc";
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const fs::path from_fifo = profile_scene("profile_is_a_fifo", fifo);
  cases.push_back({"profile_is_a_fifo", from_fifo.string(), "", from_fifo.string(), 6,
                   "is not a regular file (a FIFO, a device or a socket)"});
  for (const char* device : {"/dev/zero", "/dev/urandom"})
    cases.push_back({std::string("scene_") + device, device, "", device, 0,
                     "is not a regular file (a FIFO, a device or a socket)"});
  const fs::path scene_fifo = scratch() / "fifo.toml";
  fs::remove(scene_fifo);
  ASSERT_EQ(mkfifo(scene_fifo.c_str(), 0600), 0);
  cases.push_back(
      {"scene_fifo", scene_fifo.string(), "", scene_fifo.string(), 0, "is not a regular file"});
  const fs::path huge = write_text("huge.toml", std::string(5u << 20, '#'));
  cases.push_back({"scene_huge", huge.string(), "", huge.string(), 0,
                   "is 5242880 bytes long; a scene file holds at most 4194304"});
  const fs::path nul = write_text("nul_in_string.toml", "[output]\nfile = \"a.nc\\u0000b\"\n");
  cases.push_back({"scene_nul_in_a_string", nul.string(), "", nul.string(), 2,
                   "[output] file = \"a.nc\\x00b\": holds a control character"});
  const fs::path escape =
      write_text("escape_in_choice.toml", "[initial]\nshape = \"he\\u001b[31map\"\n");
  cases.push_back({"scene_escape_in_a_choice", escape.string(), "", escape.string(), 2,
                   "[initial] shape = \"he\\x1b[31map\": not a known choice"});
  const fs::path ok = write_text("ok.toml", "[grid]\nnx = 128\nlength = 1.0\n");
  cases.push_back({"set_with_a_line_break", ok.string(),
                   "--set \"$(printf 'grid.nx=64\\n[time]\\nduration=1')\"",
                   "--set grid.nx=64\\n[time]\\nduration=1", 0, "holds a control character"});
  expect_refused(cases);
  for (const Case& c : cases) // no raw escape in any message
    EXPECT_EQ(run_cli("check " + c.scene + " " + c.set).output.find('\x1b'), std::string::npos);
}
