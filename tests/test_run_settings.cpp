// What a run takes from its scene for the time loop (app/run.hpp, simulation_settings): here the
// bed-change bound of a step, which follows the grid and the angle of repose (physics.md §10.4).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dunes/app/run.hpp"
#include "dunes/io/scene.hpp"

using namespace dunes;

namespace {
double tan_deg(double deg) {
  return std::tan(deg * std::numbers::pi / 180.0);
}
} // namespace

TEST(RunSettings, TheBedChangeBoundIsAFractionOfOneCellsRiseAtTheDynamicAngle) {
  const Scene profile = parse_scene("[grid]\nnx = 400\nlength = 2.0\n[avalanche]\n"
                                    "dynamic_angle_deg = 22.0\n[time]\nmax_dh_repose_fraction = "
                                    "0.5\n",
                                    "profile.toml");
  EXPECT_DOUBLE_EQ(bed_change_bound(profile.params), 0.5 * 0.005 * tan_deg(22.0));
  // On a sliced bed the shorter side of a cell: a slope across the slices is as steep.
  const Scene sliced = parse_scene("[grid]\nnx = 100\nlength = 2.0\n[slices]\nny = 40\n"
                                   "width = 0.4\n",
                                   "sliced.toml");
  const double f = sliced.params.time.max_dh_repose_fraction;
  EXPECT_DOUBLE_EQ(bed_change_bound(sliced.params),
                   f * 0.01 * tan_deg(sliced.params.model.avalanche.dynamic_angle_deg));
}

TEST(RunSettings, WaterAndAirShareOneFractionAndTheBoundScalesWithTheirGrids) {
  const Scene water = parse_scene("", "water.toml");
  const Scene air = parse_scene("[flow]\nfluid = \"air\"\n", "air.toml");
  EXPECT_EQ(water.params.time.max_dh_repose_fraction, air.params.time.max_dh_repose_fraction);
  const double dx_water =
      water.params.model.grid.length / static_cast<double>(water.params.model.grid.nx);
  const double dx_air =
      air.params.model.grid.length / static_cast<double>(air.params.model.grid.nx);
  EXPECT_DOUBLE_EQ(bed_change_bound(air.params) / bed_change_bound(water.params),
                   dx_air * tan_deg(air.params.model.avalanche.dynamic_angle_deg) /
                       (dx_water * tan_deg(water.params.model.avalanche.dynamic_angle_deg)));
}
