// Determinism: the same scene gives the same output, bit for bit, variable by variable, for the
// 2D profile, the sliced and the full 3D fidelity, run after run and on any number of threads
// (`--threads`; base/parallel.hpp says why, tests/test_parallel.cpp checks the model's steps).
#include <gtest/gtest.h>

#include <netcdf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "dunes/app/run.hpp"
#include "dunes/io/scene.hpp"
#include "scratch_files.hpp"

using namespace dunes;

namespace {

struct Variable {
  std::string name;
  nc_type type;
  std::string bytes; // the whole variable as stored
};

std::vector<Variable> variables_of(const std::string& path) {
  int id = -1;
  EXPECT_EQ(nc_open(path.c_str(), NC_NOWRITE, &id), NC_NOERR) << path;
  int count = 0;
  nc_inq_nvars(id, &count);
  std::vector<Variable> out;
  for (int v = 0; v < count; ++v) {
    char name[NC_MAX_NAME + 1];
    int rank = 0, dims[NC_MAX_VAR_DIMS];
    Variable var;
    nc_inq_var(id, v, name, &var.type, &rank, dims, nullptr);
    std::size_t size = 0, values = 1;
    nc_inq_type(id, var.type, nullptr, &size);
    for (int d = 0; d < rank; ++d) {
      std::size_t length = 0;
      nc_inq_dimlen(id, dims[d], &length);
      values *= length;
    }
    var.name = name;
    var.bytes.resize(values * size);
    if (values > 0) {
      EXPECT_EQ(nc_get_var(id, v, var.bytes.data()), NC_NOERR) << path << ": " << name;
    }
    out.push_back(std::move(var));
  }
  nc_close(id);
  return out;
}

// Largest difference between two equally long arrays of doubles (NaN where only one is NaN).
double largest_difference(const std::string& a, const std::string& b) {
  double largest = 0.0;
  for (std::size_t i = 0; i + sizeof(double) <= a.size(); i += sizeof(double)) {
    double x, y;
    std::memcpy(&x, a.data() + i, sizeof x);
    std::memcpy(&y, b.data() + i, sizeof y);
    if (std::isnan(x) != std::isnan(y))
      return NAN;
    if (!std::isnan(x))
      largest = std::max(largest, std::abs(x - y));
  }
  return largest;
}

void expect_bitwise_equal(const std::string& first, const std::string& second) {
  const auto a = variables_of(first), b = variables_of(second);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 10u); // the fields and the series are there
  for (std::size_t v = 0; v < a.size(); ++v) {
    ASSERT_EQ(a[v].name, b[v].name);
    ASSERT_EQ(a[v].bytes.size(), b[v].bytes.size()) << a[v].name;
    if (a[v].bytes != b[v].bytes)
      ADD_FAILURE() << a[v].name << " differs between " << first << " and " << second
                    << "; largest difference "
                    << (a[v].type == NC_DOUBLE ? largest_difference(a[v].bytes, b[v].bytes) : NAN);
  }
}

// Small scenes of the three fidelities, one second of flow each.
const char* profile_scene = "[grid]\nnx = 256\nlength = 1.0\n[initial]\nheight = 0.03\n"
                            "length = 0.3\n[time]\nduration = 1.0\n[output]\nevery = 0.25\n";
const char* sliced_scene = "[grid]\nnx = 64\nlength = 0.4\n[slices]\nny = 8\nwidth = 0.1\n"
                           "[initial]\nshape = \"cone\"\nheight = 0.01\nradius = 0.04\n"
                           "[time]\nduration = 1.0\n[output]\nevery = 0.25\n";

struct Fidelity {
  const char* name;
  const char* scene;
  std::vector<std::string> overrides;
};
const std::vector<Fidelity> fidelities = {{"profile", profile_scene, {}},
                                          {"sliced", sliced_scene, {}},
                                          {"full", sliced_scene, {"slices.shear=full"}}};

} // namespace

TEST(Determinism, RepeatedRunsInOneProcessAreBitwiseIdentical) {
  const auto dir = test::scratch_dir("dunes_determinism_test");
  for (const auto& f : fidelities) {
    SCOPED_TRACE(f.name);
    const Scene scene = parse_scene(f.scene, std::string(f.name) + ".toml", f.overrides);
    std::string outputs[2];
    for (int k = 0; k < 2; ++k) {
      outputs[k] = (dir / (std::string(f.name) + "_" + std::to_string(k) + ".nc")).string();
      const RunSummary s = run_scene(scene, {outputs[k], true, "dunes run", false});
      ASSERT_GT(s.steps, 10);
    }
    expect_bitwise_equal(outputs[0], outputs[1]);
  }
}

// Two runs of the fidelity's scene by the command line, each with its own `options`; outputs
// named after `label` and k.
std::array<std::string, 2> command_line_pair(const Fidelity& f, const std::string& label,
                                             const std::array<std::string, 2>& options) {
  const auto dir = test::scratch_dir("dunes_determinism_test");
  const auto scene = test::write_file(dir / (std::string(f.name) + ".toml"), f.scene);
  std::string set;
  for (const auto& o : f.overrides)
    set += " --set " + o;
  std::array<std::string, 2> outputs;
  for (int k = 0; k < 2; ++k) {
    outputs[k] = (dir / (std::string(f.name) + "_" + label + std::to_string(k) + ".nc")).string();
    const auto r = test::run_cli("run " + scene.string() + set + " -q --overwrite " + options[k] +
                                 " -o " + outputs[k]);
    EXPECT_EQ(r.status, 0) << r.output;
  }
  return outputs;
}

// Separate processes: the shear kernels plan their transforms with FFTW_ESTIMATE, since
// FFTW_MEASURE picks among algorithms by timing them and two processes then round differently
// (h by about 1e-16 m, tau by 1e-11 Pa after one second of a profile run).
TEST(Determinism, RepeatedRunsOfTheCommandLineAreBitwiseIdentical) {
  for (const auto& f : fidelities) {
    SCOPED_TRACE(f.name);
    const auto outputs = command_line_pair(f, "cli_", {"", ""});
    expect_bitwise_equal(outputs[0], outputs[1]);
  }
}

// Three threads, unevenly split, in tests/test_parallel.cpp.
TEST(Determinism, TheCommandLineGivesTheSameBitsOnOneAndTwoThreads) {
  for (const auto& f : fidelities) {
    SCOPED_TRACE(f.name);
    const auto outputs = command_line_pair(f, "threads_", {"--threads 1", "--threads 2"});
    expect_bitwise_equal(outputs[0], outputs[1]);
  }
}

TEST(Determinism, AThreadCountOutsideItsRangeIsRefused) {
  const auto dir = test::scratch_dir("dunes_determinism_test");
  const auto scene = test::write_file(dir / "profile.toml", profile_scene);
  for (const char* bad : {"0", "-1", "257", "two"}) {
    const auto r = test::run_cli("run " + scene.string() + " -q --overwrite --threads " + bad +
                                 " -o " + (dir / "refused.nc").string());
    EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("--threads"), std::string::npos) << r.output;
  }
}
