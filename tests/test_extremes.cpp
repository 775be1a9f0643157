// The extremes matrix: small scenes at the edges of what the model takes (the transport
// threshold, far above it, L_sat against dx and the domain, steep and tiny heaps, a long run,
// huge profiles, many slices, frequent reversals, no sand, sand everywhere), each run as
// `dunes run` runs it and checked record by record; the table is printed at the end
// (docs/validation.md, "The extremes matrix"). Tolerances and step counts are as measured.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "dunes/io/param_table.hpp"
#include "dunes/physics/transport.hpp"
#include "extremes_harness.hpp"

using namespace dunes;
using namespace dunes::test;

namespace {

const auto* const printer = ::testing::AddGlobalTestEnvironment(new MatrixPrinter);

// The off-centre heap on a short ring of tests/small_heap.toml (water defaults: L_sat = 12.65 mm,
// dx = 6.25 mm).
// The diagnostics' samples are 0.1 s apart (not the default t_c / 1000): the step counts
// measured below include the steps landed on them.
const std::string heap_ring = "[grid]\nnx = 64\nlength = 0.4\n"
                              "[initial]\nshape = \"heap\"\nheight = 0.02\nlength = 0.12\n"
                              "centre = 0.15\n[diagnostics]\nevery = 0.1\n";
std::string small_heap(double duration, const std::string& extra = "") {
  return heap_ring + "[time]\nduration = " + std::to_string(duration) + "\n" + extra;
}

// A number as written in a scene: 17 digits, so it reads back bit for bit; or `digits` of them.
std::string number(double v, int digits = 17) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return text;
}

// Steepest |dh/dx| between neighbours of a profile on a ring.
double steepest_slope(const std::vector<double>& h, double dx) {
  double steepest = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i)
    steepest = std::max(steepest, std::abs(h[(i + 1) % h.size()] - h[i]) / dx);
  return steepest;
}

const Scales water = derive_scales(default_parameters(Fluid::water).model);

// The largest shear velocity (m/s) whose stress rho_f u*^2 does not exceed the transport
// threshold of the water defaults: the threshold to the last bit.
double threshold_u_star() {
  double u = std::sqrt(water.tau_threshold / 1000.0);
  while (1000.0 * u * u > water.tau_threshold)
    u = std::nextafter(u, 0.0);
  return u;
}

// The override giving the default flow a Shields number theta (the threshold is 0.047).
std::string u_star_at_shields(double theta) {
  return "flow.u_star=" + number(std::sqrt(theta / water.shields) * 0.103);
}

// A heap on a ring whose cell centres and heap are exact binary fractions (0.5 m, 64 cells), so
// that the heaps at `centre` and at 0.5 m - `centre` are exact mirror images; `phases` phases of
// 3 ms (3 steps) each, alternating from `first_direction`.
std::string reversing(double centre, int first_direction, int phases) {
  std::string text = "[grid]\nnx = 64\nlength = 0.5\n[initial]\nshape = \"heap\"\nheight = 0.02\n"
                     "length = 0.125\ncentre = " +
                     number(centre) + "\n[time]\nmax_dt = 0.001\n[output]\nevery = 1.0\n";
  for (int k = 0; k < phases; ++k)
    text += "[[flow.phase]]\ndirection = " +
            std::to_string(k % 2 == 0 ? first_direction : -first_direction) +
            "\nduration = 0.003\n";
  return text;
}

} // namespace

TEST(Extremes, AtTheThresholdNothingMoves) {
  const std::string flat_bed = "[grid]\nnx = 64\nlength = 0.4\n"
                               "[initial]\nshape = \"flat\"\nsand_thickness = 0.005\n"
                               "[time]\nduration = 100.0\n"
                               "[output]\nevery = 10.0\n[diagnostics]\nevery = 10.0\n";
  const double u = threshold_u_star();
  RowRecorder rec;
  // 100 s of the longest step (time.max_dt = 10 s): no stress response limits it.
  const CaseRun run = run_checked(rec, "threshold", "u* = u_t (to the last bit), flat 5 mm sand",
                                  flat_bed, {"flow.u_star=" + number(u)}, {0.0, 10, 10});
  for (std::size_t r = 0; r < run.h.size(); ++r)
    EXPECT_EQ(run.h[r], run.h[0]) << "record " << r;
  EXPECT_EQ(run.largest_flux, 0.0);
  // One bit above, sand moves (a flux of about 1e-28 m^2/s): the threshold is sharp.
  const CaseRun above = run_case("threshold_plus_one_bit", flat_bed,
                                 {"flow.u_star=" + number(std::nextafter(u, 1.0))});
  EXPECT_GT(above.largest_flux, 0.0);
  rec.note("1 bit above: max q = " + number(above.largest_flux, 3) + " m2/s");
}

TEST(Extremes, JustAboveTheThreshold) {
  RowRecorder rec;
  // 3.6e-16 and 2022 steps measured (0.1 s apart: the diagnostics' samples are landed on).
  const CaseRun run =
      run_checked(rec, "above_threshold", "theta = 1.1 theta_t, heap, 200 s", small_heap(200.0),
                  {u_star_at_shields(0.0517)}, {1e-14, 2000, 2100});
  EXPECT_GT(run.largest_flux, 0.0);
}

TEST(Extremes, FarAboveTheThreshold) {
  RowRecorder rec; // 9.4e-15 and 22724 steps measured
  run_checked(rec, "far_above_threshold", "theta = 3, heap, 5 s", small_heap(5.0),
              {u_star_at_shields(3.0)}, {1e-13, 11000, 45000});
}

TEST(Extremes, SaturationLengthBelowTheCell) {
  RowRecorder rec; // 7.9e-14 and 9605 steps measured
  run_checked(rec, "lsat_below_dx", "L_sat = dx/4 = 1.56 mm, heap, 5 s", small_heap(5.0),
              {"transport.saturation_length=0.0015625"}, {1e-12, 4800, 19000});
}

TEST(Extremes, SaturationLengthAboveAQuarterOfTheDomain) {
  RowRecorder rec; // 1.8e-16 and 655 steps measured
  run_checked(rec, "lsat_above_quarter", "L_sat = 0.3 L = 0.12 m, heap, 20 s", small_heap(20.0),
              {"transport.saturation_length=0.12"}, {1e-14, 330, 1300});
}

TEST(Extremes, HeapSteeperThanRepose) {
  RowRecorder rec;
  // 7.4e-16 and 2022 steps measured; cells with next to no sand may end up to 2.4e-21 m below
  // the floor (round-off in the flux differences).
  const CaseRun run =
      run_checked(rec, "steep_heap", "heap 30 mm x 30 mm (63 deg), 5 s",
                  small_heap(5.0, "[output]\nevery = 0.01\n"),
                  {"initial.height=0.03", "initial.length=0.03"}, {1e-14, 1000, 4000});
  const double dx = 0.4 / 64;
  ASSERT_GE(run.h.size(), 3u);
  EXPECT_GT(steepest_slope(run.h[0], dx), 1.5); // the initial heap: about 63 degrees
  const double repose = std::tan(26.0 * M_PI / 180.0);
  for (std::size_t r = 1; r < run.h.size(); ++r) // relaxed from the first step on
    EXPECT_LE(steepest_slope(run.h[r], dx), repose * (1.0 + 1e-9)) << "record " << r;
  rec.note("steepest slope " + number(steepest_slope(run.h[0], dx), 3) + " -> " +
           number(steepest_slope(run.h.back(), dx), 3));
}

TEST(Extremes, DuneBelowTheMinimumSize) {
  RowRecorder rec; // 8.1e-16 and 11207 steps measured
  const CaseRun run = run_checked(
      rec, "below_min_size", "nx=128, heap 1 mm x 15 mm (1.2 L_sat), 20 s", small_heap(20.0),
      {"grid.nx=128", "initial.height=0.001", "initial.length=0.015"}, {1e-13, 5600, 22500});
  const double top0 = *std::max_element(run.h.front().begin(), run.h.front().end());
  const double top = *std::max_element(run.h.back().begin(), run.h.back().end());
  EXPECT_LT(top, 0.1 * top0); // flattened: spread over the ring as a thin cover
  rec.note("highest h " + number(top0, 3) + " -> " + number(top, 3) + " m");
}

TEST(Extremes, EmptyDomain) {
  RowRecorder rec;
  // The step stays the stability limit of a sandy flat bed (16800 steps measured), though
  // nothing can move.
  const CaseRun run = run_checked(
      rec, "empty", "nx=64, no sand, 60 s",
      "[grid]\nnx = 64\nlength = 0.4\n[initial]\nshape = \"flat\"\n[time]\nduration = 60.0\n", {},
      {0.0, 8000, 33000});
  for (const auto& h : run.h)
    EXPECT_EQ(*std::max_element(h.begin(), h.end()), 0.0);
  EXPECT_EQ(run.largest_flux, 0.0); // no sand moving round the ring (physics/saturation.hpp)
}

TEST(Extremes, SandEverywhere) {
  RowRecorder rec; // 2.2e-15 and 8488 steps measured
  const CaseRun run =
      run_checked(rec, "sand_everywhere", "heap on 5 mm of sand, 20 s", small_heap(20.0),
                  {"initial.sand_thickness=0.005"}, {1e-13, 4000, 17000});
  EXPECT_GT(run.min_cover, 0.0); // no bare floor in any record
}

// Steps of the long run: 10^6, fewer under the sanitizers (tests/CMakeLists.txt).
#ifndef DUNES_EXTREMES_LONG_STEPS
#define DUNES_EXTREMES_LONG_STEPS 1000000
#endif

TEST(Extremes, LongRun) {
  constexpr long steps = DUNES_EXTREMES_LONG_STEPS;
  const double half = 0.5e-3 * static_cast<double>(steps); // s: two phases of steps/2 x 1 ms
  const std::string scene = heap_ring +
                            "[time]\nmax_dt = 0.001\n[output]\nevery = " + number(half / 5.0) +
                            "\n[[flow.phase]]\nduration = " + number(half) +
                            "\n[[flow.phase]]\nduration = " + number(half) + "\n";
  RowRecorder rec;
  if (steps < 1000000)
    rec.note("reduced from 10^6 steps in this (sanitizer) build");
  // 7.0e-14 measured after 10^6 steps, growing about linearly; the 1 ms step is always the
  // longest allowed (time.max_dt), so the count is exact but for steps landed on records.
  const CaseRun run =
      run_checked(rec, "long_run", "nx=64, 2 x " + std::to_string(steps / 2) + " steps of 1 ms",
                  scene, {}, {1e-12, steps, steps + 100});
  ASSERT_EQ(run.summary.phases.size(), 2u);
  const DuneSample &mid = run.summary.phases[0].last, &end = run.summary.phases[1].last;
  const double drift_Z_over_L = std::abs(end.Z_over_L / mid.Z_over_L - 1.0);
  const double drift_stoss = std::abs(end.Lstoss_over_L / mid.Lstoss_over_L - 1.0);
  char note[160];
  std::snprintf(note, sizeof note, "Z/L %.5f -> %.5f (%.1e), Ls/L %.4f -> %.4f (%.1e)",
                mid.Z_over_L, end.Z_over_L, drift_Z_over_L, mid.Lstoss_over_L, end.Lstoss_over_L,
                drift_stoss);
  rec.note(note);
  std::printf("long run: %ld steps, mass error %.2e (largest in a record %.2e), %s\n",
              run.summary.steps, run.summary.mass_error, run.volume_drift, note);
  // Steady from about t = 100 s on; 7.5e-4 and 9.6e-4 measured after 10^6 steps, where Z/L
  // wavers by 0.2 % and L_stoss/L by 0.6 % from record to record (the crest crossing cells).
  EXPECT_LE(drift_Z_over_L, 5e-3);
  EXPECT_LE(drift_stoss, 1e-2);
}

class DxOverSaturationLength : public ::testing::TestWithParam<int> {};

TEST_P(DxOverSaturationLength, Runs) {
  const int nx = GetParam();
  const double L_sat = 0.0125; // m
  char label[32];
  std::snprintf(label, sizeof label, "dx = %.3g L_sat", 0.4 / nx / L_sat);
  // At most 9.0e-16 measured; 4602, 920, 253, 144 steps (the step falls with dx).
  const long measured = nx == 640 ? 4602 : nx == 128 ? 920 : nx == 32 ? 253 : 144;
  RowRecorder rec;
  run_checked(rec, label, "nx=" + std::to_string(nx) + ", L_sat = 12.5 mm, heap, 1 s",
              small_heap(1.0),
              {"grid.nx=" + std::to_string(nx), "transport.saturation_length=0.0125"},
              {1e-13, measured / 2, measured * 2});
}

INSTANTIATE_TEST_SUITE_P(Extremes, DxOverSaturationLength, ::testing::Values(640, 128, 32, 16));

TEST(Extremes, ProfileOfTwoToTheTwentyCells) {
  RowRecorder rec; // 0 measured; 4 steps (on the heap the stability step is below 1 ms)
  const CaseRun run = run_checked(
      rec, "profile_2^20", "nx=2^20, 6554 m, flume heap, 3 ms",
      "[grid]\nnx = 1048576\nlength = 6553.6\n[time]\nduration = 0.003\nmax_dt = 0.001\n"
      "[output]\nevery = 1.0\n[diagnostics]\nevery = 1.0\n",
      {}, {1e-14, 3, 4});
  EXPECT_NE(run.h.back(), run.h.front());
}

class ThousandThinSlices : public ::testing::TestWithParam<const char*> {};

TEST_P(ThousandThinSlices, Run) {
  const std::string shear = GetParam(); // slices.shear: the sliced or the full 3D stress
  RowRecorder rec; // 0 measured; the step is the transverse limit ~dy^2 (a few us): 6 steps
  const CaseRun run = run_checked(
      rec, shear == "full" ? "1000_slices_full3d" : "1000_slices",
      "nx=8, ny=1000, dy=0.1 mm, " + shear + " shear, 20 us",
      "[grid]\nnx = 8\nlength = 0.4\n[slices]\nny = 1000\nshear = \"" + shear +
          "\"\n[initial]\nshape = \"gaussian_hill\"\nheight = 0.01\nradius = 0.03\n"
          "[time]\nduration = 2e-5\n[output]\nevery = 1.0\n[diagnostics]\nevery = 1.0\n",
      {}, {1e-14, 5, 10});
  EXPECT_NE(run.h.back(), run.h.front());
}

INSTANTIATE_TEST_SUITE_P(Extremes, ThousandThinSlices, ::testing::Values("slices", "full"));

TEST(Extremes, ReversalsEveryFewSteps) {
  RowRecorder mirrored_rec, rec; // rec's row comes first; 6.9e-16 and 180 steps measured
  const CaseRun run = run_checked(rec, "reversals", "60 phases of 3 steps, +x/-x, and its mirror",
                                  reversing(0.15625, 1, 60), {}, {1e-14, 180, 240});
  const CaseRun mirror =
      run_checked(mirrored_rec, "reversals_mirror", "the mirror image: -x/+x, heap mirrored",
                  reversing(0.5 - 0.15625, -1, 60), {}, {1e-14, 180, 240});
  ASSERT_EQ(run.h.size(), mirror.h.size());
  ASSERT_GT(run.h.size(), 60u); // a record at every phase end
  // The mirrored run is the mirror image of the first, record by record, bit for bit.
  for (std::size_t r = 0; r < run.h.size(); ++r) {
    const std::vector<double> h(run.h[r].rbegin(), run.h[r].rend());
    EXPECT_EQ(mirror.h[r], h) << "record " << r;
    std::vector<double> q(run.q[r].rbegin(), run.q[r].rend());
    for (double& v : q)
      v = -v;
    EXPECT_EQ(mirror.q[r], q) << "record " << r;
  }
  EXPECT_NE(run.h.back(), run.h.front()); // and the sand moved
  mirrored_rec.note("the mirror image, bit for bit, in all " + std::to_string(run.h.size()) +
                    " records");
}

TEST(Extremes, Baseline) {
  RowRecorder rec; // 2.2e-15 and 4228 steps measured
  run_checked(rec, "baseline", "tests/small_heap.toml, 10 s", small_heap(10.0), {},
              {1e-13, 2100, 8500});
}
