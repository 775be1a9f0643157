// The time loop: exact landing on scheduled times, the end time, and the finite-state guard.
#include <gtest/gtest.h>

#include <vector>

#include "dunes/simulation.hpp"

using namespace dunes;

namespace {
ModelParams ring() {
  ModelParams p;
  p.grid = {128, 1.0, Boundary::periodic};
  return p;
}
std::vector<double> bump(std::size_t n) {
  std::vector<double> h(n, 0.0);
  for (std::size_t i = 40; i < 60; ++i)
    h[i] = 0.01;
  return h;
}
} // namespace

TEST(Simulation, CallbacksLandExactlyOnTheirTimes) {
  ProfileModel model(ring(), std::vector<double>(128, 0.0));
  State s;
  s.h = bump(128);
  SimulationSettings settings;
  settings.end_time = 1.0;
  Simulation sim(model, s, settings);
  std::vector<double> times;
  sim.every(0.3, [&](Simulation& r) { times.push_back(r.state().time); });
  sim.run();
  ASSERT_EQ(times.size(), 5u); // 0, 0.3, 0.6, 0.9 and the end
  EXPECT_EQ(times[0], 0.0);
  EXPECT_DOUBLE_EQ(times[1], 0.3);
  EXPECT_DOUBLE_EQ(times[3], 0.9);
  EXPECT_EQ(times[4], 1.0);
  EXPECT_EQ(sim.state().time, 1.0);
}

TEST(Simulation, StoppedFlowMovesNothingButAvalanches) {
  ModelParams p = ring();
  p.flow.direction = 0;
  ProfileModel model(p, std::vector<double>(128, 0.0));
  State s;
  s.h = bump(128); // a vertical step: avalanches flatten it to the dynamic angle
  SimulationSettings settings;
  settings.end_time = 5.0;
  Simulation sim(model, s, settings);
  sim.run();
  const auto& h = sim.state().h;
  double steepest = 0.0;
  for (std::size_t i = 0; i + 1 < h.size(); ++i)
    steepest = std::max(steepest, std::abs(h[i + 1] - h[i]) / model.grid().dx);
  EXPECT_LE(steepest, std::tan(24.0 * M_PI / 180.0) * (1 + 1e-6));
  EXPECT_LE(sim.state().steps, 2); // nothing else to resolve: the longest step applies
}

TEST(Simulation, MaxStepsIsAGuard) {
  ProfileModel model(ring(), std::vector<double>(128, 0.0));
  State s;
  s.h = bump(128);
  SimulationSettings settings;
  settings.end_time = 100.0;
  settings.max_steps = 10;
  Simulation sim(model, s, settings);
  EXPECT_THROW(sim.run(), NumericalError);
}
