// Cost of one time step of the profile model beside the cost of the FFTW transforms it needs.
// One SSP-RK3 step evaluates the fluxes three times, so it needs three r2c + c2r pairs.
//   build/release/bench/bench_step --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>
#include <fftw3.h>

#include <complex>
#include <vector>

#include "dunes/initial.hpp"
#include "dunes/integrators/explicit.hpp"
#include "dunes/model.hpp"

using namespace dunes;

namespace {

// Flume case c on a 6 m ring of n cells, advanced until the heap has a slip face and a bubble.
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

void BM_ProfileStep(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  FlumeStep setup(n);
  SlicedModel model(setup.params, setup.bed.floor);
  ExplicitStepper stepper(model);
  State s;
  s.h = setup.bed.h;
  StepControl control;
  while (s.time < 1.0) // a developed slip face, so the bubble and avalanches work too
    stepper.step(model, s, control, 1e9);
  for (auto _ : st) {
    stepper.step(model, s, control, 1e9);
    benchmark::DoNotOptimize(s.h.data());
  }
  st.counters["cells"] = static_cast<double>(n);
  st.counters["ns_per_cell"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
}

void BM_FftPair(benchmark::State& st) {
  const auto n = static_cast<int>(st.range(0));
  double* real = fftw_alloc_real(static_cast<std::size_t>(n));
  fftw_complex* spec = fftw_alloc_complex(static_cast<std::size_t>(n / 2 + 1));
  fftw_plan fwd = fftw_plan_dft_r2c_1d(n, real, spec, FFTW_MEASURE);
  fftw_plan bwd = fftw_plan_dft_c2r_1d(n, spec, real, FFTW_MEASURE);
  for (int i = 0; i < n; ++i)
    real[i] = 1e-3 * (i % 17);
  for (auto _ : st) {
    fftw_execute(fwd);
    fftw_execute(bwd);
    benchmark::DoNotOptimize(real);
  }
  fftw_destroy_plan(fwd);
  fftw_destroy_plan(bwd);
  fftw_free(real);
  fftw_free(spec);
}

} // namespace

BENCHMARK(BM_ProfileStep)->Arg(1024)->Arg(4096)->Arg(16384)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FftPair)->Arg(1024)->Arg(4096)->Arg(16384)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
