// Cost of one time step of the profile, sliced and full 3D models beside the cost of the FFTW
// transforms it needs. One SSP-RK3 step evaluates the fluxes three times, so it needs three
// r2c + c2r pairs: 1D, batched over the slices, or 2D with a second c2r for tau_y (full).
//   build/release/bench/bench_step --benchmark_repetitions=5 --benchmark_report_aggregates_only
// The step benchmarks also count the heap allocations made inside the timed steps
// (allocation_counter.cpp): `allocs_per_step` must be 0.
#include <benchmark/benchmark.h>
#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <vector>

#include "allocation_counter.hpp"
#include "cone_bed.hpp"
#include "dunes/base/parallel.hpp"
#include "dunes/base/vectorised.hpp"
#include "dunes/integrators/explicit.hpp"
#include "dunes/model/initial.hpp"
#include "dunes/model/model.hpp"

using namespace dunes;

namespace {

// Runs `step` once per benchmark iteration and reports the heap allocations per step.
template <class Step> void time_steps(benchmark::State& st, Step&& step) {
  const long before = bench::heap_allocations();
  for (auto _ : st)
    step();
  const long allocations = bench::heap_allocations() - before;
  st.counters["allocs_per_step"] =
      static_cast<double>(allocations) /
      static_cast<double>(std::max<benchmark::IterationCount>(1, st.iterations()));
}

// Flume case c on a 6 m ring of n cells.
struct FlumeStep {
  ModelParams params;
  InitialBed bed;
  explicit FlumeStep(std::size_t n) {
    params.grid = {n, 6.0, Boundary::periodic};
    params.flow.u_star = 0.103;
    InitialParams init;
    init.height = 0.073;
    init.length = 0.39;
    bed = make_initial_bed(Grid1D(n, 6.0, Boundary::periodic), init, params.grains);
  }
};

// The flume heap advanced 1 s, until it has a slip face and a bubble (so the bubble and the
// avalanches work too). Beyond 4096 cells the steps get short, so the bed is developed on 4096
// cells and interpolated linearly (along the ring) onto n.
std::vector<double> developed_flume_bed(std::size_t n) {
  const std::size_t coarse = std::min<std::size_t>(n, 4096);
  FlumeStep setup(coarse);
  SlicedModel model(setup.params, setup.bed.floor);
  ExplicitStepper stepper(model);
  State s;
  s.h = setup.bed.h;
  StepControl control;
  while (s.time < 1.0)
    stepper.step(model, s, control, 1e9);
  if (coarse == n)
    return s.h;
  std::vector<double> h(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x =
        (static_cast<double>(i) + 0.5) * static_cast<double>(coarse) / static_cast<double>(n) -
        0.5; // in coarse cells, from the first coarse centre
    const double left = std::floor(x), w = x - left;
    const auto a = static_cast<std::size_t>(left + static_cast<double>(coarse)) % coarse;
    h[i] = (1.0 - w) * s.h[a] + w * s.h[(a + 1) % coarse];
  }
  return h;
}

void BM_ProfileStep(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  FlumeStep setup(n);
  SlicedModel model(setup.params, setup.bed.floor);
  ExplicitStepper stepper(model);
  State s;
  s.h = developed_flume_bed(n);
  StepControl control;
  time_steps(st, [&] {
    stepper.step(model, s, control, 1e9);
    benchmark::DoNotOptimize(s.h.data());
  });
  st.counters["cells"] = static_cast<double>(n);
  st.counters["ns_per_cell"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
}

// The cone of cone_bed.hpp, advanced 20 steps so that it has avalanched and grown a bubble.
void sliced_step(benchmark::State& st) {
  const auto nx = static_cast<std::size_t>(st.range(0)), ny = static_cast<std::size_t>(st.range(1));
  bench::ConeBed bed(nx, ny, st.range(2) != 0);
  State s;
  s.h = bed.h;
  SlicedModel model(bed.params, bed.floor);
  ExplicitStepper stepper(model);
  StepControl control;
  for (int k = 0; k < 20; ++k)
    stepper.step(model, s, control, 1e9);
  time_steps(st, [&] {
    stepper.step(model, s, control, 1e9);
    benchmark::DoNotOptimize(s.h.data());
  });
  const double cells = static_cast<double>(nx * ny);
  st.counters["cells"] = cells;
  st.counters["ns_per_cell"] = benchmark::Counter(
      cells, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_SlicedStep(benchmark::State& st) {
  sliced_step(st);
}

// The same step on range(3) worker threads (base/parallel.hpp): the speed-up of threads within a
// run is the ratio of the 1-thread and the 2-thread times (the results are the same bits).
void BM_SlicedStepOnThreads(benchmark::State& st) {
  set_worker_threads(static_cast<int>(st.range(3)));
  sliced_step(st);
  set_worker_threads(1);
}

// The same with the loops of vectorised.hpp in their baseline builds only: what the AVX2 builds
// save (the same where the processor has no AVX2). With --benchmark_enable_random_interleaving
// the two alternate, which keeps the comparison fair on a machine whose speed drifts.
void BM_SlicedStepBaselineBuilds(benchmark::State& st) {
  const bool before = avx2_builds_in_use();
  use_avx2_builds(false);
  sliced_step(st);
  use_avx2_builds(before);
}

// The transforms of one flux evaluation: rows of n cells (batched, `rows` of them), or one 2D
// transform of rows x n with two inverse transforms (tau_x and tau_y) when `two_d` is set, with
// plans of the given planner level.
void fft_pairs(benchmark::State& st, unsigned planner) {
  const int n = static_cast<int>(st.range(0)), rows = static_cast<int>(st.range(1));
  const bool two_d = st.range(2) != 0;
  const int modes = n / 2 + 1;
  double* real = fftw_alloc_real(static_cast<std::size_t>(n * rows));
  fftw_complex* spec = fftw_alloc_complex(static_cast<std::size_t>(modes * rows));
  fftw_plan fwd = two_d ? fftw_plan_dft_r2c_2d(rows, n, real, spec, planner)
                        : fftw_plan_many_dft_r2c(1, &n, rows, real, nullptr, 1, n, spec, nullptr, 1,
                                                 modes, planner);
  fftw_plan bwd = two_d ? fftw_plan_dft_c2r_2d(rows, n, spec, real, planner)
                        : fftw_plan_many_dft_c2r(1, &n, rows, spec, nullptr, 1, modes, real,
                                                 nullptr, 1, n, planner);
  for (int i = 0; i < n * rows; ++i)
    real[i] = 1e-3 * (i % 17);
  for (auto _ : st) {
    fftw_execute(fwd);
    fftw_execute(bwd);
    if (two_d)
      fftw_execute(bwd);
    benchmark::DoNotOptimize(real);
  }
  fftw_destroy_plan(fwd);
  fftw_destroy_plan(bwd);
  fftw_free(real);
  fftw_free(spec);
}

// Measured plans: the fastest transforms FFTW has, the floor a step is compared with.
void BM_FftPairs(benchmark::State& st) {
  fft_pairs(st, FFTW_MEASURE);
}

// Estimated plans, as the shear kernels make them (reproducible from run to run, see
// physics/shear.hpp): what the step's transforms cost.
void BM_FftPairsEstimated(benchmark::State& st) {
  fft_pairs(st, FFTW_ESTIMATE);
}

} // namespace

BENCHMARK(BM_ProfileStep)
    ->Arg(1024)
    ->Arg(4096)
    ->Arg(16384)
    ->Arg(65536)
    ->Unit(benchmark::kMicrosecond);
// {n, rows, 2D}: the profile's transforms, one row of n cells.
void profile_sizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t n : {1024, 4096, 16384, 65536})
    b->Args({n, 1, 0});
  b->Unit(benchmark::kMicrosecond);
}
BENCHMARK(BM_FftPairs)->Apply(profile_sizes);
BENCHMARK(BM_FftPairsEstimated)->Apply(profile_sizes);

// {nx, ny, full}: sliced and full at 256 x 256 and 1024 x 256, full also at 512 x 512; each
// step beside the transforms it needs.
void bed_sizes(benchmark::internal::Benchmark* b) {
  for (const auto& args : std::vector<std::vector<std::int64_t>>{
           {256, 256, 0}, {1024, 256, 0}, {256, 256, 1}, {1024, 256, 1}, {512, 512, 1}})
    b->Args(args);
  b->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_SlicedStep)->Apply(bed_sizes);
// {nx, ny, full, threads}: the sizes of the threads' target, on one and two threads.
void threaded_sizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t threads : {1, 2})
    for (const auto& args : std::vector<std::vector<std::int64_t>>{{1024, 256, 0}, {512, 512, 1}}) {
      auto with = args;
      with.push_back(threads);
      b->Args(with);
    }
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}
BENCHMARK(BM_SlicedStepOnThreads)->Apply(threaded_sizes);
BENCHMARK(BM_SlicedStepBaselineBuilds)->Apply(bed_sizes);
BENCHMARK(BM_FftPairs)->Apply(bed_sizes);
BENCHMARK(BM_FftPairsEstimated)->Apply(bed_sizes);
BENCHMARK_MAIN();
