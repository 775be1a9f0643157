// V12 of physics.md §11: the linearly implicit Rosenbrock-W step ROS2 (integrators/rosenbrock.hpp,
// §10.8). One step of a small sinusoid on a flat bed amplifies it by the scheme's factor R(z) at
// z = -i omega_d dt (the discrete dispersion relation of §6.3 through the scheme), stably far
// beyond the explicit limit; the step is of second order on a smooth bed; sand is conserved and
// the floor holds at steps many times the explicit limit; a reversed run is the mirror image of
// the forward one; the bed-change bound holds; a non-finite bed stops the step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <vector>

#include "dunes/integrators/rosenbrock.hpp"
#include "dunes/model/initial.hpp"
#include "dunes/physics/saturation.hpp"
#include "dunes/physics/stability.hpp"

using namespace dunes;
using cplx = std::complex<double>;

namespace {

// ROS2 on dh/dt = lambda h with W = 1 - g z: k1 = z h / d, k2 = (z (h + k1) - 2 k1) / d.
cplx ros2_amplification(cplx z) {
  const double g = RosenbrockStepper::gamma;
  const cplx d = 1.0 - g * z;
  return 1.0 + 2.0 * z / d + (0.5 * z * z - z) / (d * d);
}

// The V4 bed: 1 m of sand, r = u*/u_t = 2, L_sat = 12.65 mm, dx = L_sat / 4.
ModelParams v4_bed(std::size_t n) {
  ModelParams p;
  p.grid = {n, static_cast<double>(n) * 12.65e-3 / 4.0, Boundary::periodic};
  p.shear = {6.0, 0.4, false, 20.0, 0.25};
  p.transport.slope_mu = 0.6;
  p.transport.saturation_length = 12.65e-3;
  p.flow.u_star = 0.05;
  const double theta = p.flow.density * 0.05 * 0.05 /
                       ((p.grains.density - p.flow.density) * 9.81 * p.grains.diameter);
  p.transport.threshold_shields = theta / 4.0;
  p.avalanche.enabled = false;
  return p;
}

// Step controls that leave the step to the test: no bed-change bound, no longest step.
StepControl unbounded() {
  StepControl c;
  c.max_dh = 1e9;
  c.max_dt = 1e9;
  return c;
}

AdaptiveSettings loose() {
  AdaptiveSettings a;
  a.relative_tolerance = 0.9;
  a.absolute_tolerance = 1.0;
  return a;
}

cplx mode_of(const std::vector<double>& h, const Grid1D& g, double k) {
  cplx c = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i)
    c += (h[i] - 1.0) * std::exp(cplx(0.0, -k * g.x_centre(i)));
  return c * (2.0 / static_cast<double>(h.size()));
}

double sand_volume(const std::vector<double>& h, const std::vector<double>& floor, double dx) {
  double v = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i)
    v += (h[i] - floor[i]) * dx;
  return v;
}

ModelParams small_flume(std::size_t n, Boundary boundary) {
  ModelParams p;
  p.grid = {n, 2.0, boundary};
  p.flow.u_star = 0.103;
  return p;
}

InitialBed heap(const ModelParams& p, double centre) {
  InitialParams init;
  init.height = 0.05;
  init.length = 0.3;
  init.centre = centre;
  return make_initial_bed(Grid1D(p.grid.nx, p.grid.length, p.grid.boundary), init, p.grains);
}

} // namespace

TEST(V12, OneStepAmplifiesASmallSinusoidByTheSchemesFactorFarBeyondTheExplicitLimit) {
  const std::size_t n = 512;
  const ModelParams p = v4_bed(n);
  for (int mode : {8, 60, 200}) {
    for (double times_explicit : {0.5, 5.0, 50.0}) {
      SlicedModel model(p, std::vector<double>(n, 0.0));
      RosenbrockStepper stepper(model, loose());
      const double k = 2.0 * std::numbers::pi * mode / p.grid.length;
      const double a = 1e-6 * p.transport.saturation_length;
      State s;
      s.h.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        s.h[i] = 1.0 + a * std::cos(k * model.grid().x_centre(i));
      std::vector<double> q(n + 1);
      model.face_fluxes(s.h, 0.0, q);
      const double dt = times_explicit * model.stable_step(1.0);
      const cplx before = mode_of(s.h, model.grid(), k);
      stepper.plan_step(dt);
      const StepReport r = stepper.step(model, s, unbounded(), dt);
      ASSERT_EQ(r.dt, dt);
      const cplx measured = mode_of(s.h, model.grid(), k) / before;
      const Scales sc = model.scales();
      const LinearBed bed{6.0, 0.4, sc.tau0 * model.saturated_flux().derivative(sc.tau0),
                          sc.saturation_length, 0.25 / 0.6};
      const SaturationSettings sat{model.grid().dx / sc.saturation_length, p.transport.scheme, 1.0};
      const cplx z =
          cplx(0.0, -1.0) * omega_discrete(bed, k, model.grid().dx, relaxation_weight(sat)) * dt;
      const cplx expected = ros2_amplification(z);
      std::printf("V12: mode %3d at %4.1f x the explicit step: |R| %.6f (expected %.6f), "
                  "SSP-RK3 would give %.3g\n",
                  mode, times_explicit, std::abs(measured), std::abs(expected),
                  std::abs(ssprk3_amplification(z)));
      // W uses the largest response on the bed, which differs from the flat bed's by the
      // perturbation's relative size (up to 1e-4 at mode 200): so 2e-4 of the amplitude.
      EXPECT_LT(std::abs(measured - expected), 2e-4)
          << "mode " << mode << ", " << times_explicit << " x";
      if (z.real() < 0.0) { // a decaying mode stays bounded
        EXPECT_LE(std::abs(measured), 1.0 + 1e-9);
      }
    }
  }
}

TEST(V12, TheStepIsOfSecondOrderOnASmoothBed) {
  // A sinusoid of 1 mm and 1 m on 2 cm of sand (256 cells), no bubble, no avalanche: errors at
  // 1 s of steps dt, dt/2 and dt/4 (dt = 8 explicit limits) against steps of dt/64 fall by about
  // 4 at each halving.
  ModelParams p = small_flume(256, Boundary::periodic);
  p.shear.bubble = false;
  p.avalanche.enabled = false;
  std::vector<double> h0(256), floor(256, 0.0);
  for (std::size_t i = 0; i < h0.size(); ++i)
    h0[i] = 0.02 + 1e-3 * std::sin(2 * std::numbers::pi * 2 * (static_cast<double>(i) + 0.5) /
                                   static_cast<double>(h0.size()));
  const double end = 1.0;
  auto run = [&](int steps) {
    SlicedModel model(p, floor);
    RosenbrockStepper stepper(model, loose());
    State s;
    s.h = h0;
    for (int k = 0; k < steps; ++k) {
      stepper.plan_step(end / steps);
      stepper.step(model, s, unbounded(), end * (k + 1) / steps - s.time);
    }
    return s.h;
  };
  SlicedModel probe(p, floor);
  std::vector<double> q(257);
  probe.face_fluxes(h0, 0.0, q);
  const int coarse = static_cast<int>(std::ceil(end / (8.0 * probe.stable_step(1.0))));
  const std::vector<double> reference = run(64 * coarse);
  double previous = 0.0;
  for (int refine : {1, 2, 4}) {
    const std::vector<double> h = run(refine * coarse);
    double error = 0.0;
    for (std::size_t i = 0; i < h.size(); ++i)
      error = std::max(error, std::abs(h[i] - reference[i]));
    std::printf("V12 order: %d steps, max error %.3e m%s\n", refine * coarse, error,
                previous > 0.0 ? "" : " (8 explicit limits a step)");
    if (previous > 0.0) {
      const double order = std::log2(previous / error);
      std::printf("V12 order: observed %.2f\n", order);
      EXPECT_GT(order, 1.8);
      EXPECT_LT(order, 2.3);
    }
    previous = error;
  }
}

TEST(V12, SandIsConservedAndTheFloorHoldsAtManyTimesTheExplicitStep) {
  for (Boundary boundary : {Boundary::periodic, Boundary::open}) {
    ModelParams p = small_flume(256, boundary);
    p.flow.influx_fraction = boundary == Boundary::open ? 0.5 : 0.0;
    const InitialBed bed = heap(p, 0.0);
    SlicedModel model(p, bed.floor);
    RosenbrockStepper stepper(model, loose());
    State s;
    s.h = bed.h;
    StepControl c;
    c.max_dh = 1e9;
    c.max_dt = 0.02;
    double lowest = 0.0, longest = 0.0;
    while (s.time < 2.5) {
      const StepReport r = stepper.step(model, s, c, 2.5 - s.time);
      longest = std::max(longest, r.dt / r.dt_stability);
      for (std::size_t i = 0; i < bed.h.size(); ++i)
        lowest = std::min(lowest, s.h[i] - bed.floor[i]);
    }
    const double dx = model.grid().dx;
    const double v0 = sand_volume(bed.h, bed.floor, dx), v = sand_volume(s.h, bed.floor, dx);
    const double imbalance = std::abs(v - v0 - s.sand_in + s.sand_out) / v0;
    std::printf("V12 %s: %ld steps, the longest %.1f explicit limits, imbalance %.1e, lowest "
                "cover %.1e m\n",
                boundary == Boundary::open ? "open" : "ring", s.steps, longest, imbalance, lowest);
    EXPECT_EQ(s.time, 2.5);
    EXPECT_GT(longest, 5.0);
    EXPECT_LE(imbalance, 1e-12);
    EXPECT_GE(lowest, -1e-18); // round-off of a bare cell whose inflow equals its outflow
    if (boundary == Boundary::open) {
      EXPECT_GT(s.sand_in, 0.0);
      EXPECT_GT(s.sand_out, 0.0);
    }
  }
}

TEST(V12, AReversedRunIsTheMirrorImageOfTheForwardRun) {
  // With the step set by time.max_dt, and by the error estimate (whose sum runs in the flow's
  // order, so that its round-off is mirrored too).
  ModelParams p = small_flume(256, Boundary::periodic);
  const InitialBed bed = heap(p, 0.6);
  for (bool by_error : {false, true}) {
    auto run = [&](int direction, std::vector<double> h) {
      ModelParams q = p;
      q.flow.direction = direction;
      SlicedModel model(q, bed.floor);
      AdaptiveSettings tolerances = loose();
      StepControl c;
      c.max_dt = 0.01;
      if (by_error) {
        tolerances.relative_tolerance = 1e-3;
        tolerances.absolute_tolerance = 1e-7;
        c.max_dt = 1.0;
      }
      RosenbrockStepper stepper(model, tolerances);
      State s;
      s.h = std::move(h);
      while (s.time < 3.0)
        stepper.step(model, s, c, 3.0 - s.time);
      return s;
    };
    const State forward = run(+1, bed.h);
    std::vector<double> mirrored = bed.h;
    mirror_cells(mirrored);
    State reversed = run(-1, mirrored);
    mirror_cells(reversed.h);
    std::printf("V12 mirror, step by %s: %ld steps\n", by_error ? "the error" : "max_dt",
                forward.steps);
    EXPECT_EQ(forward.steps, reversed.steps);
    EXPECT_EQ(forward.h, reversed.h) << (by_error ? "by the error" : "by max_dt");
  }
}

TEST(V12, NoCellChangesInAStepByMoreThanTheBedChangeBound) {
  // Without avalanches, the step's change is the bed's change: the bound holds at every step and
  // sets some of them.
  ModelParams p = small_flume(256, Boundary::periodic);
  p.avalanche.enabled = false;
  const InitialBed bed = heap(p, 0.0);
  SlicedModel model(p, bed.floor);
  RosenbrockStepper stepper(model, loose());
  State s;
  s.h = bed.h;
  StepControl c;
  c.max_dh = 2e-5; // m
  double largest = 0.0;
  int near_the_bound = 0;
  for (int k = 0; k < 200; ++k) {
    const std::vector<double> before = s.h;
    stepper.step(model, s, c, 1e9);
    double change = 0.0;
    for (std::size_t i = 0; i < s.h.size(); ++i)
      change = std::max(change, std::abs(s.h[i] - before[i]));
    largest = std::max(largest, change);
    near_the_bound += change > 0.8 * c.max_dh;
  }
  std::printf("V12 bound: largest change %.3e m of %.1e, %d of 200 steps above 0.8 of it\n",
              largest, c.max_dh, near_the_bound);
  EXPECT_LE(largest, c.max_dh * (1.0 + 1e-12));
  EXPECT_GT(near_the_bound, 100);
}

TEST(V12, ANonFiniteBedIsANumericalErrorNotAnEndlessStep) {
  ModelParams p = small_flume(128, Boundary::periodic);
  const InitialBed bed = heap(p, 0.0);
  SlicedModel model(p, bed.floor);
  RosenbrockStepper stepper(model, loose());
  State s;
  s.h = bed.h;
  s.h[40] = std::nan("");
  EXPECT_THROW(stepper.step(model, s, StepControl{}, 1e9), NumericalError);
}
