// The time loop: exact landing on scheduled times, the end time, and the finite-state guard.
#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "dunes/diagnostics/shape.hpp"
#include "dunes/physics/flow_history.hpp"
#include "dunes/simulation/simulation.hpp"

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
  SlicedModel model(ring(), std::vector<double>(128, 0.0));
  State s;
  s.h = bump(128);
  SimulationSettings settings;
  Simulation sim(model, s, settings);
  std::vector<double> times;
  sim.every(0.3, [&](Simulation& r) { times.push_back(r.state().time); });
  sim.run(1.0);
  ASSERT_EQ(times.size(), 5u); // 0, 0.3, 0.6, 0.9 and the end
  EXPECT_EQ(times[0], 0.0);
  EXPECT_DOUBLE_EQ(times[1], 0.3);
  EXPECT_DOUBLE_EQ(times[3], 0.9);
  EXPECT_EQ(times[4], 1.0);
  EXPECT_EQ(sim.state().time, 1.0);
}

TEST(Simulation, APhasesOwnIntervalIsSetWhenThePhaseStartsAndCountedFromItsStart) {
  SlicedModel model(ring(), std::vector<double>(128, 0.0));
  State s;
  s.h = bump(128);
  Simulation sim(model, s, SimulationSettings{});
  const Flow flow{0.2, 1};
  auto lasting = [](double d) { return [d](const Simulation&) { return d; }; };
  sim.set_phases({{flow, lasting(0.5), {}}, {flow, lasting(0.6), {}}});
  std::vector<double> times;
  // 0.2 s in the first phase, 0.25 s in the second (from its start at 0.5 s).
  sim.every_phase([](const Simulation& r) { return r.phase() == 0 ? 0.2 : 0.25; },
                  [&](Simulation& r) { times.push_back(r.state().time); });
  sim.run();
  const std::vector<double> expected{0.0, 0.2, 0.4, 0.5, 0.75, 1.0, 1.1};
  ASSERT_EQ(times.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k)
    EXPECT_NEAR(times[k], expected[k], 1e-12) << k;
}

TEST(Simulation, AStepTakesTheAllowedLengthOrLandsOnItsTarget) {
  SlicedModel model(ring(), std::vector<double>(128, 0.0));
  State s;
  s.h = bump(128);
  SimulationSettings settings;
  // The length the stepper allows from the initial bed.
  std::vector<double> q(model.flux_size()), dhdt(model.cells());
  model.face_fluxes(s.h, 0.0, q);
  model.tendency(q, dhdt);
  const double allowed = allowed_step(model, dhdt, settings.control);
  ASSERT_GT(allowed, 0.0);
  ASSERT_LT(allowed, settings.control.max_dt);

  Simulation sim(model, s, settings);
  int observed = 0;
  sim.every_step([&](Simulation&) { ++observed; });
  sim.step();
  EXPECT_EQ(sim.state().time, allowed);
  const double target = sim.state().time + allowed / 3.0;
  sim.step(target);
  EXPECT_EQ(sim.state().time, target);
  EXPECT_EQ(sim.state().steps, 2);
  EXPECT_EQ(observed, 2);
}

TEST(Simulation, StoppedFlowMovesNothingButAvalanches) {
  ModelParams p = ring();
  p.flow.direction = 0;
  SlicedModel model(p, std::vector<double>(128, 0.0));
  State s;
  s.h = bump(128); // a vertical step: avalanches flatten it to the dynamic angle
  SimulationSettings settings;
  Simulation sim(model, s, settings);
  sim.run(5.0);
  const auto& h = sim.state().h;
  double steepest = 0.0;
  for (std::size_t i = 0; i + 1 < h.size(); ++i)
    steepest = std::max(steepest, std::abs(h[i + 1] - h[i]) / model.grid().dx);
  EXPECT_LE(steepest, std::tan(24.0 * M_PI / 180.0) * (1 + 1e-6));
  EXPECT_LE(sim.state().steps, 2); // nothing else to resolve: the longest step applies
}

TEST(Simulation, MaxStepsIsAGuard) {
  SlicedModel model(ring(), std::vector<double>(128, 0.0));
  State s;
  s.h = bump(128);
  SimulationSettings settings;
  settings.max_steps = 10;
  Simulation sim(model, s, settings);
  EXPECT_THROW(sim.run(100.0), NumericalError);
}

TEST(Simulation, PhasesChangeTheFlowExactlyOnTime) {
  SlicedModel model(ring(), std::vector<double>(128, 0.0));
  State s;
  s.h = bump(128);
  Simulation sim(model, s, SimulationSettings{});
  auto lasting = [](double d) { return [d](const Simulation&) { return d; }; };
  sim.set_phases({Phase{{0.103, +1}, lasting(0.25), {}}, Phase{{0.0, 0}, lasting(0.1), {}},
                  Phase{{0.08, -1}, lasting(0.3), {}}});
  std::vector<std::pair<double, int>> starts;
  std::vector<double> ends, records;
  sim.on_phase_start(
      [&](Simulation& r) { starts.emplace_back(r.state().time, r.model().flow().direction); });
  sim.on_phase_end([&](Simulation& r) { ends.push_back(r.state().time); });
  sim.every(0.2, [&](Simulation& r) { records.push_back(r.state().time); });
  sim.run();
  ASSERT_EQ(starts.size(), 3u);
  EXPECT_EQ(starts[1].first, 0.25);
  EXPECT_EQ(starts[1].second, 0);
  EXPECT_EQ(starts[2].second, -1);
  EXPECT_EQ(ends[2], 0.25 + 0.1 + 0.3);
  EXPECT_EQ(sim.model().flow().u_star, 0.08);
  // Records at 0, 0.2, each phase end (0.25, 0.35), 0.4, 0.6 and the end 0.65, none twice.
  const std::vector<double> expected{0.0, 0.2, 0.25, 0.35, 0.4, 0.6, 0.65};
  ASSERT_EQ(records.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k)
    EXPECT_NEAR(records[k], expected[k], 1e-12);
}

TEST(Simulation, ACriterionEndsAPhaseEarly) {
  SlicedModel model(ring(), std::vector<double>(128, 0.0));
  State s;
  s.h = bump(128);
  Simulation sim(model, s, SimulationSettings{});
  sim.set_phases({Phase{{0.103, 1},
                        [](const Simulation&) { return 10.0; },
                        [](const Simulation& r) { return r.state().steps >= 5; }},
                  Phase{{0.103, -1}, [](const Simulation&) { return 0.01; }, {}}});
  bool early = false;
  sim.on_phase_end([&](Simulation& r) {
    if (r.phase() == 0)
      early = r.phase_ended_early();
  });
  sim.run();
  EXPECT_TRUE(early);
  EXPECT_LT(sim.state().time, 1.0);
}

TEST(Simulation, RecirculationFeedsTheOutflowBackAcrossTheWidth) {
  // An open bed of 4 slices, sand only on slice 1: what leaves downwind during a step enters
  // every slice upwind during the next, at the mean rate over the width.
  ModelParams p;
  p.grid = {64, 0.5, Boundary::open};
  p.slices.ny = 4;
  p.slices.width = 0.04;
  p.flow.recirculate = true;
  const std::size_t nx = 64, ny = 4;
  SlicedModel model(p, std::vector<double>(nx * ny, 0.0));
  State s;
  s.h.assign(nx * ny, 0.0);
  for (std::size_t i = 56; i < 64; ++i)
    s.h[nx + i] = 0.004; // at the outlet, so that sand leaves at once
  SimulationSettings settings;
  Simulation sim(model, s, settings);
  const double v0 = sand_volume(s.h, model.floor(), model.grid().dx * model.slice_width());
  for (int k = 0; k < 200; ++k) {
    const double rate = sim.state().inlet_flux;
    sim.step();
    const State& st = sim.state();
    // This step's inflow: the recirculated rate in every slice (the inlet face of each).
    for (std::size_t j = 0; j < ny; ++j)
      ASSERT_EQ(model.fields().q[j * (nx + 1)], rate);
    // The next step's rate brings back, over a step as long as this one, what is in transit.
    ASSERT_GE(st.sand_in_transit, 0.0);
    ASSERT_DOUBLE_EQ(st.inlet_flux, st.sand_in_transit / (sim.last_step().dt * model.width()));
    // The domain's sand and the sand in transit add up to the initial sand.
    const double v = sand_volume(st.h, model.floor(), model.grid().dx * model.slice_width());
    ASSERT_NEAR(v + st.sand_in_transit, v0, 1e-15) << "step " << k;
  }
  const State& st = sim.state();
  EXPECT_GT(st.sand_out, 0.1 * v0);
  EXPECT_GT(st.sand_in, 0.1 * v0);
  // The sand came back on every slice, not only on the one it left from.
  for (std::size_t j = 0; j < ny; ++j)
    EXPECT_GT(model.fields().q[j * (nx + 1) + 4], 0.0) << "slice " << j;
}

TEST(Simulation, TheGuardStopsANonFiniteRunAndKeepsTheLastGoodState) {
  SlicedModel model(ring(), std::vector<double>(128, 0.0));
  State s;
  s.h = bump(128);
  Simulation sim(model, s, SimulationSettings{});
  std::vector<double> good;
  sim.every_step([&](Simulation& r) {
    if (r.state().steps == 20) {
      good = r.state().h;
      r.state().h[45] = 1e308; // finite, but no transform survives it
    }
  });
  std::vector<std::pair<CheckpointReason, long>> checkpoints;
  sim.on_checkpoint(0.0, 0.0, [&](Simulation& r, CheckpointReason why) {
    checkpoints.emplace_back(why, r.state().steps);
  });
  std::vector<double> records;
  sim.every(100.0, [&](Simulation& r) { records.push_back(r.state().time); });
  try {
    sim.run(1000.0);
    FAIL() << "the run went on";
  } catch (const GuardError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("in step 21"), std::string::npos) << m;
    // Every term is finite on that bed; its step is not.
    EXPECT_NE(m.find("the first non-finite term: the bed after the step h (m"), std::string::npos)
        << m;
    EXPECT_NE(m.find(" at cell "), std::string::npos) << m;
    EXPECT_NE(m.find("after step 20"), std::string::npos) << m;
  }
  // The state the failing step began from: the injected value is part of it.
  EXPECT_EQ(sim.state().steps, 20);
  good[45] = 1e308;
  EXPECT_EQ(sim.state().h, good);
  ASSERT_EQ(checkpoints.size(), 1u); // the guard's, with that state
  EXPECT_EQ(checkpoints[0].first, CheckpointReason::guard);
  EXPECT_EQ(checkpoints[0].second, 20);
  ASSERT_EQ(records.size(), 2u); // the start and a final record of the last good state
  EXPECT_EQ(records[1], sim.state().time);
}

TEST(Simulation, ALoadedLoopContinuesExactly) {
  auto make = [](SlicedModel& m) {
    State s;
    s.h = bump(128);
    SimulationSettings settings;
    settings.integrator = Integrator::bogacki_shampine;
    return Simulation(m, s, settings);
  };
  SlicedModel model_a(ring(), std::vector<double>(128, 0.0));
  Simulation a = make(model_a);
  std::optional<Archive> saved;
  State at_checkpoint;
  a.every(0.25, [](Simulation&) {});
  a.on_checkpoint(0.4, 0.0, [&](Simulation& r, CheckpointReason) {
    if (saved)
      return;
    saved = Archive::saving();
    r.serialize(*saved);
    at_checkpoint = r.state();
  });
  a.run(1.0);
  ASSERT_TRUE(saved);

  SlicedModel model_b(ring(), std::vector<double>(128, 0.0));
  State from = at_checkpoint;
  SimulationSettings settings;
  settings.integrator = Integrator::bogacki_shampine;
  Simulation b(model_b, from, settings);
  b.every(0.25, [](Simulation&) {});
  b.on_checkpoint(0.4, 0.0, [](Simulation&, CheckpointReason) {});
  Archive loading = Archive::loading(saved->table(), "memory");
  b.serialize(loading);
  b.run(1.0); // the same phase: the loaded one continues
  EXPECT_EQ(b.state().time, a.state().time);
  EXPECT_EQ(b.state().steps, a.state().steps);
  EXPECT_EQ(b.state().h, a.state().h);
}

namespace {
// Two phases of a ring under a flow history: +x from still water for 3 s, then -x for 3 s.
std::vector<Phase> forward_then_reversed(double u_star) {
  Phase forward, reversed;
  forward.flow = {u_star, 1};
  forward.duration = [](const Simulation&) { return 3.0; };
  reversed.flow = {u_star, -1};
  reversed.duration = [](const Simulation&) { return 3.0; };
  return {forward, reversed};
}
} // namespace

TEST(Simulation, WithAFlowHistoryEveryStepSeesTheClosedFormFlowAtItsStart) {
  SlicedModel model(ring(), std::vector<double>(128, 0.0));
  State s;
  s.h = bump(128);
  SimulationSettings settings;
  settings.friction_length = 0.103; // m: a time constant of 1 s at u* = 0.103 m/s
  Simulation sim(model, s, settings);
  sim.set_phases(forward_then_reversed(0.103));
  std::size_t checked = 0;
  double u_at_reversal = 0.0;
  sim.on_phase_start([&](Simulation& r) {
    if (r.phase() == 1)
      u_at_reversal = signed_u_star(r.model().flow());
  });
  sim.every_step([&](Simulation& r) {
    const double began = r.state().time - r.last_step().dt;
    const double start = r.phase() == 0 ? 0.0 : u_at_reversal;
    const double expected =
        flow_history_u_star(start, signed_u_star(r.drive()), 0.103, began - r.phase_start());
    const double tolerance = 1e-9 * 0.103; // the history snaps onto its drive within this
    EXPECT_NEAR(signed_u_star(r.model().flow()), expected, tolerance) << "at " << began;
    EXPECT_LE(r.last_step().dt, 0.02 * 1.0 + 1e-15); // 2 % of the time constant
    ++checked;
  });
  sim.run();
  EXPECT_GT(checked, 100u);
  EXPECT_GT(u_at_reversal, 0.99 * 0.103); // three time constants of spin-up
  EXPECT_NEAR(signed_u_star(sim.model().flow()), -0.103 * std::tanh(3.0 - 0.25 * 3.14159265), 1e-3);
}

TEST(Simulation, WithoutAFlowHistoryEachPhaseTakesItsFlowAtOnce) {
  SlicedModel model(ring(), std::vector<double>(128, 0.0));
  State s;
  s.h = bump(128);
  Simulation sim(model, s, SimulationSettings{});
  sim.set_phases(forward_then_reversed(0.103));
  sim.every_step([&](Simulation& r) { EXPECT_EQ(r.model().flow(), r.drive()); });
  sim.run();
}

TEST(Simulation, ALoadedLoopsModelKnowsItsLastMovingFlow) {
  auto phases = [](Simulation& s) {
    std::vector<Phase> all;
    for (int direction : {1, -1, 0})
      all.push_back({{0.103, direction}, [](const Simulation&) { return 0.3; }, {}});
    s.set_phases(all);
  };
  SimulationSettings settings;
  settings.control.max_dt = 0.05; // steps in the stopped phase too
  SlicedModel model_a(ring(), std::vector<double>(128, 0.0));
  State s;
  s.h = bump(128);
  Simulation a(model_a, s, settings);
  phases(a);
  std::optional<Archive> saved;
  State at_checkpoint;
  a.on_checkpoint(0.7, 0.0, [&](Simulation& r, CheckpointReason) { // in the stopped phase
    saved = Archive::saving();
    r.serialize(*saved);
    at_checkpoint = r.state();
  });
  a.run();
  ASSERT_TRUE(saved);

  SlicedModel model_b(ring(), std::vector<double>(128, 0.0));
  Simulation b(model_b, at_checkpoint, settings);
  phases(b);
  b.on_checkpoint(0.7, 0.0, [](Simulation&, CheckpointReason) {});
  Archive loading = Archive::loading(saved->table(), "memory");
  b.serialize(loading);
  EXPECT_EQ(model_b.flow().direction, 0);
  EXPECT_EQ(model_b.last_moving_direction(), -1);
  b.run();
  EXPECT_EQ(b.state().h, a.state().h);
  EXPECT_EQ(model_b.last_moving_direction(), -1);
}
