// The BMI 2.0 of the dune model, one group per area: control, information, time, values, grids,
// two instances at once, unknown names. Small scenes (64 cells): the file runs in about a second.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "dunes/app/bmi.hpp"
#include "dunes/app/fields.hpp"
#include "dunes/app/memory_budget.hpp"
#include "dunes/app/run.hpp"
#include "dunes/base/grid.hpp"
#include "dunes/simulation/simulation.hpp"
#include "netcdf_compare.hpp"
#include "scratch_files.hpp"

using namespace dunes;

namespace {

const std::string bed = "bed_surface__elevation";
const std::string stress = "bed_surface_flow__shear_stress";
const std::string flux = "bed_sand__bulk_volume_flux_per_unit_width";
const std::string surface = "flow_bottom_surface__elevation";
const std::string u_star = "bed_surface_flow__shear_speed";
const std::string direction = "bed_surface_flow__x_direction_sign";

// An off-centre heap on a short ring (water defaults), so that its mirror image differs.
const std::string small_heap = [] {
  std::ifstream in(DUNES_SOURCE_DIR "/tests/small_heap.toml");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}();

Scene scene(const std::vector<std::string>& overrides = {}) {
  return parse_scene(small_heap + "[time]\nduration = 20.0\n", "<bmi test>", overrides);
}

BmiDunes initialized(const Scene& s = scene()) {
  BmiDunes m;
  m.InitializeScene(s);
  return m;
}

std::vector<double> values(BmiDunes& m, const std::string& name) {
  std::vector<double> v(static_cast<std::size_t>(m.GetGridSize(m.GetVarGrid(name))));
  m.GetValue(name, v.data());
  return v;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

} // namespace

TEST(BmiControl, InitializeReadsTheSceneFile) {
  BmiDunes m;
  m.Initialize(DUNES_SOURCE_DIR "/configs/verification/flat_bed_sinusoid.toml");
  EXPECT_EQ(m.GetCurrentTime(), 0.0);
  EXPECT_EQ(m.GetEndTime(), 60.0);   // time.duration
  EXPECT_EQ(m.GetGridSize(0), 1024); // grid.nx
  EXPECT_THROW(m.Initialize(DUNES_SOURCE_DIR "/tests/no_such_scene.toml"), SceneError);
}

TEST(BmiControl, UpdateUntilIsTheSimulationsOwnRun) {
  // The BMI drives the existing time loop: the same bed, bit for bit, as Simulation::run.
  const Scene s = scene();
  InitialBed b = initial_bed(s);
  SlicedModel model(s.params.model, b.floor);
  Simulation sim(model, State{.h = b.h}, simulation_settings(s.params, b));
  sim.run(3.7);

  BmiDunes m = initialized(s);
  m.UpdateUntil(3.7);
  EXPECT_EQ(m.GetCurrentTime(), 3.7);
  EXPECT_EQ(values(m, bed), sim.state().h);
}

TEST(BmiControl, UpdateTakesOneStableStep) {
  BmiDunes m = initialized();
  for (int i = 0; i < 3; ++i) {
    const double t = m.GetCurrentTime(), dt = m.GetTimeStep();
    m.Update();
    EXPECT_DOUBLE_EQ(m.GetCurrentTime(), t + dt);
  }
  EXPECT_GT(m.GetCurrentTime(), 0.0);
}

TEST(BmiControl, UpdateUntilRefusesThePast) {
  BmiDunes m = initialized();
  m.UpdateUntil(1.0);
  m.UpdateUntil(1.0); // already there: nothing to do
  EXPECT_EQ(m.GetCurrentTime(), 1.0);
  EXPECT_THROW(m.UpdateUntil(0.5), std::invalid_argument);
  EXPECT_THROW(m.UpdateUntil(NAN), std::invalid_argument);
}

TEST(BmiControl, FinalizeEndsTheModelAndInitializeStartsAgain) {
  BmiDunes m = initialized();
  m.UpdateUntil(1.0);
  m.Finalize();
  EXPECT_THROW(m.GetCurrentTime(), std::logic_error);
  EXPECT_THROW(m.Update(), std::logic_error);
  m.InitializeScene(scene());
  EXPECT_EQ(m.GetCurrentTime(), 0.0);
}

TEST(BmiControl, ABedWrittenThroughThePointerBelowTheFloorIsRefusedAtTheNextUpdate) {
  BmiDunes m = initialized();
  m.UpdateUntil(0.5);
  auto* h = static_cast<double*>(m.GetValuePtr(bed));
  const std::vector<double> before(h, h + 64);
  h[7] = m.Floor()[7] - 1.0;
  EXPECT_NE(message_of([&] { m.Update(); }).find("cell 7"), std::string::npos);
  EXPECT_NE(message_of([&] { m.UpdateUntil(1.0); }).find("below the non-erodible floor"),
            std::string::npos);
  EXPECT_EQ(m.GetCurrentTime(), 0.5); // nothing was stepped
  h[7] = before[7];
  m.UpdateUntil(1.0);
  EXPECT_EQ(m.GetCurrentTime(), 1.0);
}

TEST(BmiControl, AnInterruptCheckEndsUpdateUntilAtTheLastWholeStep) {
  BmiDunes m = initialized();
  int calls = 0;
  m.SetInterruptCheck([&calls] { return ++calls == 3; }, 0.0);
  EXPECT_THROW(m.UpdateUntil(20.0), BmiInterrupted);
  EXPECT_EQ(calls, 3);
  const double t = m.GetCurrentTime();
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t, 20.0);
  // The same bed as the whole steps to that time taken without interruption.
  BmiDunes plain = initialized();
  while (plain.GetCurrentTime() < t)
    plain.Update();
  EXPECT_EQ(plain.GetCurrentTime(), t);
  EXPECT_EQ(values(plain, bed), values(m, bed));
  m.SetInterruptCheck({}, 0.0);
  m.UpdateUntil(2.0 * t); // it goes on from there
  EXPECT_EQ(m.GetCurrentTime(), 2.0 * t);
}

TEST(BmiControl, AReversedFlowSetByTheDriverIsTheMirrorImage) {
  BmiDunes forward = initialized(), reversed = initialized();
  std::vector<double> h = values(reversed, bed);
  mirror_cells(h);
  reversed.SetValue(bed, h.data());
  int minus = -1;
  reversed.SetValue(direction, &minus);
  forward.UpdateUntil(4.0);
  reversed.UpdateUntil(4.0);
  std::vector<double> back = values(reversed, bed);
  mirror_cells(back);
  EXPECT_EQ(back, values(forward, bed));
}

// A heap under a flow that runs 2 s, stops for 1 s and runs back for 2 s.
const std::string reversal = "[[flow.phase]]\ndirection = 1\nduration = 2.0\n"
                             "[[flow.phase]]\ndirection = 0\nduration = 1.0\n"
                             "[[flow.phase]]\ndirection = -1\nduration = 2.0\n";

int direction_of(BmiDunes& m) {
  int d = 2;
  m.GetValue(direction, &d);
  return d;
}

Scene scheduled(const std::string& schedule = reversal) {
  return parse_scene(small_heap + schedule, "<scheduled>", {"output.every=0.5"});
}

TEST(BmiSchedule, AModelFollowsItsScheduleAsDunesRunDoes) {
  // The run's own bed, bit for bit: the BMI steps the run that `dunes run` wires.
  RunOptions quiet;
  quiet.progress = false;
  quiet.write_output = false;
  SceneRun run(scheduled(), quiet);
  run.run();

  BmiDunes m = initialized(scheduled());
  EXPECT_EQ(m.GetEndTime(), 5.0);
  m.UpdateUntil(2.0); // the first phase's end: the stopped flow has begun
  EXPECT_EQ(m.GetCurrentTime(), 2.0);
  EXPECT_EQ(direction_of(m), 0);
  EXPECT_EQ(m.Diagnostics().phase, 2u);
  m.UpdateUntil(3.0);
  EXPECT_EQ(direction_of(m), -1);
  EXPECT_EQ(m.Diagnostics().phase, 3u);
  m.UpdateUntil(5.0);
  EXPECT_EQ(m.GetCurrentTime(), 5.0);
  EXPECT_TRUE(m.Diagnostics().finished);
  EXPECT_EQ(values(m, bed), run.simulation().state().h);
}

TEST(BmiSchedule, TheScheduleSetsTheFlowAndItsEndIsTheModelsEnd) {
  BmiDunes m = initialized(scheduled());
  double fast = 0.09;
  EXPECT_NE(message_of([&] { m.SetValue(u_star, &fast); }).find("[[flow.phase]]"),
            std::string::npos);
  m.UpdateUntil(100.0); // stops at the schedule's end
  EXPECT_EQ(m.GetCurrentTime(), 5.0);
  EXPECT_EQ(m.GetEndTime(), 5.0);
  EXPECT_THROW(m.Update(), std::logic_error);
  EXPECT_THROW(m.UpdateUntil(6.0), std::logic_error);
}

TEST(BmiSchedule, UpdateTakesOneStepOfTheSchedule) {
  BmiDunes m = initialized(scheduled());
  for (int i = 0; i < 3; ++i) {
    const double t = m.GetCurrentTime(), dt = m.GetTimeStep();
    m.Update();
    EXPECT_GT(m.GetCurrentTime(), t);
    EXPECT_LE(m.GetCurrentTime(), t + dt * (1.0 + 1e-12)); // the schedule's events may shorten it
  }
}

TEST(BmiSchedule, ASteadyPhaseEndsWhenTheDuneIsSteady) {
  BmiDunes m = initialized(scheduled("[[flow.phase]]\ndirection = 1\nsteady = true\n"
                                     "max_duration = 400.0\n"));
  EXPECT_EQ(m.GetEndTime(), 400.0); // the guard bounds it until it ends
  m.UpdateUntil(400.0);
  const BmiDiagnostics d = m.Diagnostics();
  EXPECT_TRUE(d.finished);
  EXPECT_TRUE(d.steady);
  EXPECT_LT(m.GetCurrentTime(), 400.0);
  EXPECT_EQ(m.GetEndTime(), m.GetCurrentTime());
}

TEST(BmiSchedule, DiagnosticsAreThoseOfTheRunsLastSample) {
  BmiDunes m = initialized(scheduled());
  m.UpdateUntil(1.0);
  const BmiDiagnostics d = m.Diagnostics();
  EXPECT_TRUE(d.found);
  EXPECT_EQ(d.phase, 1u);
  EXPECT_EQ(d.phases, 3u);
  EXPECT_LE(d.time, 1.0);
  EXPECT_GT(d.time, 0.9);
  EXPECT_GT(d.crest_height, 0.0);
  EXPECT_GT(d.dune_length, d.stoss_length);
  EXPECT_GT(d.stoss_length, 0.0);
  EXPECT_GT(d.t_c, 0.0);
  EXPECT_FALSE(d.steady);
  // Without a schedule, of the bed itself.
  BmiDunes driven = initialized();
  const BmiDiagnostics now = driven.Diagnostics();
  EXPECT_EQ(now.phase, 0u);
  EXPECT_NEAR(now.crest_height, 0.02, 0.002); // the heap's height (initial.height)
  EXPECT_GT(now.t_c, 0.0);
}

TEST(BmiSchedule, WritesTheOutputThatDunesRunWrites) {
  const auto dir = test::scratch_dir("bmi_schedule");
  const std::string by_bmi = (dir / "bmi.nc").string(), by_run = (dir / "run.nc").string();
  RunOptions options;
  options.output_path = by_run;
  options.overwrite = true;
  options.progress = false;
  run_scene(scheduled(), options);
  BmiDunes m;
  m.InitializeScene(scheduled(), {by_bmi, true});
  m.UpdateUntil(2.5);
  m.UpdateUntil(5.0);
  m.Finalize();
  EXPECT_EQ(test::read_all(by_bmi, "h"), test::read_all(by_run, "h"));
  EXPECT_EQ(test::read_all(by_bmi, "phase"), test::read_all(by_run, "phase"));
  // A scene without a schedule has no phases to record.
  EXPECT_THROW(m.InitializeScene(scene(), {by_bmi, true}), SceneError);
}

TEST(BmiInfo, VariablesAreTheFieldTablesWithTheirUnits) {
  BmiDunes m = initialized();
  EXPECT_EQ(m.GetComponentName(), "dunes");
  EXPECT_EQ(m.GetInputVarNames(), (std::vector<std::string>{bed, direction, u_star}));
  EXPECT_EQ(m.GetInputItemCount(), 3);
  const auto outputs = m.GetOutputVarNames();
  EXPECT_EQ(m.GetOutputItemCount(), static_cast<int>(outputs.size()));
  for (const auto& name : {bed, surface, stress, flux, direction, u_star})
    EXPECT_NE(std::find(outputs.begin(), outputs.end(), name), outputs.end()) << name;
  for (const auto& f : output_fields()) {
    if (f.bmi == BmiRole::none)
      continue;
    const std::string name(f.csdms_name);
    EXPECT_EQ(m.GetVarUnits(name), f.units) << name;
    EXPECT_EQ(m.GetVarLocation(name), "node") << name;
    const int grid = m.GetVarGrid(name);
    EXPECT_EQ(m.GetVarNbytes(name), m.GetVarItemsize(name) * m.GetGridSize(grid)) << name;
  }
  EXPECT_EQ(m.GetVarUnits(stress), "Pa");
  EXPECT_EQ(m.GetVarUnits(flux), "m2 s-1");
  EXPECT_EQ(m.GetVarType(bed), "double");
  EXPECT_EQ(m.GetVarItemsize(bed), 8);
  EXPECT_EQ(m.GetVarType(direction), "int"); // flow.direction is an integer parameter
  EXPECT_EQ(m.GetVarItemsize(direction), 4);
  EXPECT_EQ(m.GetVarNbytes(flux), 8 * 65);
}

TEST(BmiTime, SecondsFromZeroToTheScenesDuration) {
  BmiDunes m = initialized(scene({"time.duration=7.5"}));
  EXPECT_EQ(m.GetTimeUnits(), "s");
  EXPECT_EQ(m.GetStartTime(), 0.0);
  EXPECT_EQ(m.GetEndTime(), 7.5);
  EXPECT_EQ(m.GetCurrentTime(), 0.0);
  const double dt = m.GetTimeStep();
  EXPECT_GT(dt, 0.0);
  EXPECT_LE(dt, 10.0); // time.max_dt
}

TEST(BmiTime, TheStepFollowsTheFlow) {
  BmiDunes m = initialized(scene({"time.max_dt=3.0"}));
  const double moving = m.GetTimeStep();
  EXPECT_LT(moving, 3.0); // the stability limit or the bed-change cap binds
  int stopped = 0;
  m.SetValue(direction, &stopped);
  EXPECT_EQ(m.GetTimeStep(), 3.0); // nothing moves: the longest step
  m.Update();
  EXPECT_EQ(m.GetCurrentTime(), 3.0);
}

TEST(BmiTime, TheTimeStepIsTheOneTheSimulationThenTakes) {
  // The same scene in a Simulation beside the BMI, both changed alike between steps.
  const Scene s = scene();
  BmiDunes m = initialized(s);
  InitialBed b = initial_bed(s);
  SlicedModel model(s.params.model, b.floor);
  Simulation sim(model, State{.h = b.h}, simulation_settings(s.params, b));
  auto expect_the_announced_step = [&] {
    const double announced = m.GetTimeStep();
    m.Update();
    sim.step();
    EXPECT_EQ(sim.last_step().dt, announced);
    EXPECT_EQ(values(m, bed), sim.state().h);
  };
  for (int i = 0; i < 3; ++i)
    expect_the_announced_step();
  std::vector<double> h = sim.state().h; // a bed changed from outside
  h[20] += 1e-3;
  m.SetValue(bed, h.data());
  sim.state().h = h;
  expect_the_announced_step();
  int stopped = 0; // and a stopped flow: only avalanches act, for the longest step
  m.SetValue(direction, &stopped);
  model.set_flow(Flow{.u_star = model.flow().u_star, .direction = 0});
  expect_the_announced_step();
  EXPECT_EQ(sim.last_step().dt, s.params.time.max_dt);
}

TEST(BmiTime, AnAdaptiveStepStaysWithinTheAnnouncedOneAndAskingChangesNothing) {
  // GetTimeStep evaluates the bed's fluxes in the stepper, between the integrator's steps; the
  // Simulation beside it is never asked.
  const Scene s = scene({"time.integrator=bogacki_shampine"});
  BmiDunes m = initialized(s);
  InitialBed b = initial_bed(s);
  SlicedModel model(s.params.model, b.floor);
  Simulation sim(model, State{.h = b.h}, simulation_settings(s.params, b));
  for (int i = 0; i < 100; ++i) {
    const double announced = m.GetTimeStep();
    EXPECT_GT(announced, 0.0);
    const double t = m.GetCurrentTime();
    m.Update();
    sim.step();
    EXPECT_LE(m.GetCurrentTime() - t, announced) << i;
  }
  EXPECT_EQ(m.GetCurrentTime(), sim.state().time);
  EXPECT_EQ(values(m, bed), sim.state().h);
}

TEST(BmiValues, GetValueAndThePointerSeeTheModelsBed) {
  const Scene s = scene();
  BmiDunes m = initialized(s);
  EXPECT_EQ(values(m, bed), initial_bed(s).h);
  auto* h = static_cast<double*>(m.GetValuePtr(bed));
  auto* tau = static_cast<double*>(m.GetValuePtr(stress));
  m.UpdateUntil(2.0);
  EXPECT_EQ(static_cast<double*>(m.GetValuePtr(bed)), h); // the storage stays put
  EXPECT_EQ(std::vector<double>(h, h + 64), values(m, bed));
  EXPECT_EQ(std::vector<double>(tau, tau + 64), values(m, stress));
  h[5] += 1e-4; // a driver may change the bed in place
  EXPECT_EQ(values(m, bed)[5], h[5]);
}

TEST(BmiValues, StressScalesWithTheShearVelocitySquared) {
  // tau = rho u*^2 (1 + tau_hat1) with tau_hat1 from the topography alone (physics.md §2.1).
  BmiDunes m = initialized();
  const std::vector<double> before = values(m, stress);
  double u = 0.0;
  m.GetValue(u_star, &u);
  EXPECT_EQ(u, 0.103);
  double slower = 0.08;
  m.SetValue(u_star, &slower);
  const std::vector<double> after = values(m, stress);
  const double ratio = (0.08 * 0.08) / (0.103 * 0.103);
  double largest = 0.0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_NEAR(after[i], ratio * before[i], 1e-12 * before[i]) << i;
    largest = std::max(largest, before[i]);
  }
  EXPECT_GT(largest, 1000.0 * 0.103 * 0.103); // the speed-up over the heap
}

TEST(BmiValues, FluxFollowsTheFlowDirection) {
  BmiDunes m = initialized();
  const std::vector<double> q = values(m, flux);
  EXPECT_EQ(q.front(), q.back()); // a ring: face 0 is face nx
  EXPECT_GT(*std::max_element(q.begin(), q.end()), 0.0);
  EXPECT_GE(*std::min_element(q.begin(), q.end()), 0.0);
  int minus = -1;
  m.SetValue(direction, &minus);
  const std::vector<double> back = values(m, flux);
  EXPECT_LT(*std::min_element(back.begin(), back.end()), 0.0);
  EXPECT_LE(*std::max_element(back.begin(), back.end()), 0.0);
  int stopped = 0;
  m.SetValue(direction, &stopped);
  for (double v : values(m, flux))
    EXPECT_EQ(v, 0.0);
  for (double v : values(m, stress))
    EXPECT_EQ(v, 0.0);
  EXPECT_EQ(values(m, surface), values(m, bed));
}

TEST(BmiValues, InputsOutsideTheirAllowedValuesAreRefused) {
  BmiDunes m = initialized();
  double too_fast = 11.0;
  const std::string why = message_of([&] { m.SetValue(u_star, &too_fast); });
  EXPECT_NE(why.find("flow.u_star"), std::string::npos) << why;
  EXPECT_NE(why.find("[0, 10]"), std::string::npos) << why;
  int sideways = 2;
  EXPECT_THROW(m.SetValue(direction, &sideways), std::invalid_argument);
  int now = 0;
  m.GetValue(direction, &now);
  EXPECT_EQ(now, 1); // unchanged

  std::vector<double> h = values(m, bed);
  const std::vector<double> kept = h;
  h[7] = -1e-3; // below the floor at 0
  const std::string below = message_of([&] { m.SetValue(bed, h.data()); });
  EXPECT_NE(below.find("floor"), std::string::npos) << below;
  EXPECT_EQ(values(m, bed), kept); // nothing changed
  double tau = 1.0;
  EXPECT_NE(message_of([&] { m.SetValue(stress, &tau); }).find("is an output"), std::string::npos);
  EXPECT_THROW(m.GetValuePtr(u_star), std::invalid_argument);
}

TEST(BmiValues, AtIndices) {
  BmiDunes m = initialized();
  int inds[] = {3, 40};
  double set[] = {0.004, 0.005}, got[2] = {};
  m.SetValueAtIndices(bed, inds, 2, set);
  m.GetValueAtIndices(bed, got, inds, 2);
  EXPECT_EQ(got[0], 0.004);
  EXPECT_EQ(got[1], 0.005);
  EXPECT_EQ(values(m, bed)[40], 0.005);
  int zero[] = {0}, minus[] = {-1};
  m.SetValueAtIndices(direction, zero, 1, minus);
  int dir = 0;
  m.GetValueAtIndices(direction, &dir, zero, 1);
  EXPECT_EQ(dir, -1);
  int outside[] = {64};
  EXPECT_THROW(m.GetValueAtIndices(bed, got, outside, 1), std::out_of_range);
  EXPECT_THROW(m.SetValueAtIndices(bed, outside, 1, set), std::out_of_range);
  int one[] = {1};
  EXPECT_THROW(m.GetValueAtIndices(u_star, got, one, 1), std::out_of_range);
}

TEST(BmiGrid, AProfileIsOneSliceOfUnitWidth) {
  BmiDunes m = initialized();
  const double dx = 0.4 / 64;
  int shape[2];
  double spacing[2], origin[2];
  const int cells = m.GetVarGrid(bed), faces = m.GetVarGrid(flux), scalar = m.GetVarGrid(u_star);
  EXPECT_EQ(m.GetGridType(cells), "uniform_rectilinear");
  EXPECT_EQ(m.GetGridRank(cells), 2);
  EXPECT_EQ(m.GetGridSize(cells), 64);
  m.GetGridShape(cells, shape);
  EXPECT_EQ(shape[0], 1);
  EXPECT_EQ(shape[1], 64);
  m.GetGridSpacing(cells, spacing);
  EXPECT_EQ(spacing[0], 1.0);
  EXPECT_DOUBLE_EQ(spacing[1], dx);
  m.GetGridOrigin(cells, origin);
  EXPECT_EQ(origin[0], 0.5);
  EXPECT_DOUBLE_EQ(origin[1], 0.5 * dx); // nodes at the cell centres
  EXPECT_EQ(m.GetGridType(faces), "uniform_rectilinear");
  m.GetGridShape(faces, shape);
  EXPECT_EQ(shape[1], 65);
  m.GetGridOrigin(faces, origin);
  EXPECT_EQ(origin[1], 0.0);
  EXPECT_EQ(m.GetVarGrid(stress), cells);
  EXPECT_EQ(m.GetGridType(scalar), "scalar");
  EXPECT_EQ(m.GetGridRank(scalar), 0);
  EXPECT_EQ(m.GetGridSize(scalar), 1);
  EXPECT_EQ(m.GetVarGrid(direction), scalar);
}

TEST(BmiGrid, ASlicedBedIsRowMajorNyByNx) {
  const Scene s = scene({"slices.ny=4", "slices.width=0.02"});
  BmiDunes m = initialized(s);
  const int cells = m.GetVarGrid(bed);
  int shape[2];
  double spacing[2];
  m.GetGridShape(cells, shape);
  EXPECT_EQ(shape[0], 4);
  EXPECT_EQ(shape[1], 64);
  m.GetGridSpacing(cells, spacing);
  EXPECT_DOUBLE_EQ(spacing[0], 0.005);
  EXPECT_EQ(m.GetVarNbytes(bed), 8 * 4 * 64);
  EXPECT_EQ(m.GetGridSize(m.GetVarGrid(flux)), 4 * 65);
  EXPECT_EQ(values(m, bed), initial_bed(s).h); // slice j at [64 j, 64 (j + 1))
}

TEST(BmiGrid, FunctionsOfOtherGridTypesAndUnknownGridsAreRefused) {
  BmiDunes m = initialized();
  const int scalar = m.GetVarGrid(u_star);
  int shape[2];
  double xs[65];
  EXPECT_THROW(m.GetGridShape(scalar, shape), std::logic_error);
  EXPECT_THROW(m.GetGridX(0, xs), std::logic_error);
  EXPECT_THROW(m.GetGridNodeCount(0), std::logic_error);
  EXPECT_THROW(m.GetGridFaceNodes(0, shape), std::logic_error);
  const std::string why = message_of([&] { m.GetGridSize(3); });
  EXPECT_NE(why.find("no grid 3"), std::string::npos) << why;
  EXPECT_THROW(m.GetGridType(-1), std::invalid_argument);
}

TEST(BmiTwoInstances, EachKeepsItsOwnState) {
  // Stepped alternately, with different flows, each ends as it would alone.
  BmiDunes fast = initialized(), slow = initialized();
  double u = 0.08;
  slow.SetValue(u_star, &u);
  for (int i = 0; i < 4; ++i) {
    fast.Update();
    slow.Update();
  }
  fast.UpdateUntil(3.0);
  slow.UpdateUntil(3.0);

  BmiDunes alone = initialized();
  for (int i = 0; i < 4; ++i)
    alone.Update();
  alone.UpdateUntil(3.0);
  EXPECT_EQ(values(fast, bed), values(alone, bed));
  EXPECT_NE(values(slow, bed), values(alone, bed));
  std::vector<BmiDunes> moved;
  moved.push_back(std::move(slow)); // a model moves with its state
  EXPECT_EQ(moved[0].GetCurrentTime(), 3.0);
}

TEST(BmiNames, OtherCsdmsNamesReachTheSameVariableAndAreNotListed) {
  BmiDunes m = initialized();
  EXPECT_EQ(m.GetValuePtr("topographic__elevation"), m.GetValuePtr(bed)); // Landlab's name
  double slow = 0.04;
  m.SetValue("bed_surface_flow__shear_velocity", &slow); // the earlier name of the speed
  EXPECT_EQ(values(m, u_star), std::vector<double>{0.04});
  EXPECT_EQ(m.GetVarUnits("bed_surface_flow__shear_velocity"), "m s-1");
  const auto names = m.GetOutputVarNames();
  EXPECT_EQ(std::count(names.begin(), names.end(), "topographic__elevation"), 0);
  EXPECT_EQ(std::count(names.begin(), names.end(), "bed_surface_flow__shear_velocity"), 0);
  EXPECT_EQ(std::count(names.begin(), names.end(), u_star), 1);
  EXPECT_THROW(m.GetVarUnits("shear_velocity"), std::invalid_argument); // not a CSDMS name
}

TEST(BmiValues, TheSlopeAngleIsThatOfTheCurrentBed) {
  BmiDunes m = initialized();
  auto* h = static_cast<double*>(m.GetValuePtr(bed));
  std::vector<double> ramp(64);
  for (std::size_t i = 0; i < 64; ++i)
    ramp[i] = 0.01 + 0.001 * static_cast<double>(std::min<std::size_t>(i, 20));
  m.SetValue(bed, ramp.data());
  EXPECT_EQ(h[30], ramp[30]);
  const std::vector<double> slope = values(m, "bed_surface__slope_angle");
  const double dx = 0.4 / 64.0;
  EXPECT_NEAR(slope[10], std::atan(0.001 / dx) * 180.0 / std::numbers::pi, 1e-9); // degree
  EXPECT_NEAR(slope[40], 0.0, 1e-12);
}

TEST(BmiUnknownNames, AreRefusedWithTheValidOnes) {
  BmiDunes m = initialized();
  double buffer[64];
  int index[] = {0};
  const std::vector<std::function<void()>> uses = {
      [&] { m.GetVarGrid("bed_elevation"); },
      [&] { m.GetVarType("bed_elevation"); },
      [&] { m.GetVarUnits("bed_elevation"); },
      [&] { m.GetVarItemsize("bed_elevation"); },
      [&] { m.GetVarNbytes("bed_elevation"); },
      [&] { m.GetVarLocation("bed_elevation"); },
      [&] { m.GetValue("bed_elevation", buffer); },
      [&] { m.GetValuePtr("bed_elevation"); },
      [&] { m.GetValueAtIndices("bed_elevation", buffer, index, 1); },
      [&] { m.SetValue("bed_elevation", buffer); },
      [&] { m.SetValueAtIndices("bed_elevation", index, 1, buffer); }};
  for (const auto& use : uses) {
    const std::string why = message_of(use);
    EXPECT_NE(why.find("'bed_elevation'"), std::string::npos) << why;
    for (const auto& name : m.GetOutputVarNames())
      EXPECT_NE(why.find(name), std::string::npos) << why;
  }
  BmiDunes fresh; // names are known before Initialize, the sizes are not
  EXPECT_EQ(fresh.GetVarUnits(bed), "m");
  EXPECT_THROW(fresh.GetVarNbytes(bed), std::logic_error);
}

TEST(BmiControl, AFlowHistoryWithoutAScheduleIsRefusedWithTheKey) {
  // Without a schedule the driver sets the flow; a spin-up time would have no phases to follow.
  BmiDunes m;
  std::string message = "(nothing thrown)";
  try {
    m.InitializeScene(scene({"flow.spin_up_time=4.7"}));
    m.Update();
  } catch (const std::exception& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("spin_up_time"), std::string::npos) << message;
  EXPECT_NE(message.find("[[flow.phase]]"), std::string::npos) << message;
}

// Under an address-space limit too small for the scene, Initialize refuses it with the run's
// message instead of building it (FFTW's planner would abort). In a child process, whose limit
// the test sets; skipped under the sanitizers, which reserve terabytes of address space.
TEST(BmiControl, AModelThatWouldNotFitIsRefusedBeforeItIsBuilt) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "a sanitized build cannot run under an address-space limit";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  GTEST_SKIP() << "a sanitized build cannot run under an address-space limit";
#endif
#endif
  const Scene wide = scene({"grid.nx=4096", "slices.ny=512", "slices.shear=full"});
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const dunes::MemoryBudget now = dunes::memory_budget(wide.params.model, 1);
    // Room for the program as it is, not for 2 million cells of a full 3D bed (1.3 GB).
    const rlim_t limit = static_cast<rlim_t>(now.needed - 650.0 * 4096 * 512 + 200e6);
    const struct rlimit as { limit, limit };
    setrlimit(RLIMIT_AS, &as);
    try {
      BmiDunes m;
      m.InitializeScene(wide);
    } catch (const dunes::MemoryError& e) {
      _exit(std::string(e.what()).find("not enough memory for a full 3D run of 2097152 cells") ==
                    std::string::npos
                ? 2
                : 0);
    } catch (...) {
      _exit(3);
    }
    _exit(1); // built
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "the child ended by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: the model was built; 2: another message; 3: another "
                                       "exception";
}
