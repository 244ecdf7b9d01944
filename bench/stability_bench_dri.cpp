// One posture's dynamic response as the gamma optimizer evaluates it: forced response (exact force
// harmonics x modal receptance, inverse FFT), both wall profiles with exact cusps, SLE, ISO
// roughness and both DRI definitions. Baselines in the same run: the same evaluation with a fresh
// workspace per call (FFTW planning and allocation included), and the forced response alone.
#include <benchmark/benchmark.h>

#include "stability/dynamic_response_index.hpp"

namespace {

using namespace redmill;
using namespace redmill::stability;

MillingJob paper_cut() {
  MillingJob job;
  job.tool = {3, 6e-3, 0.0};
  job.coefficients = {1661.8e6, 1240.8e6};
  job.cut = {MillingKind::kSlot, 1.0, 5000.0, 1.0e-3, 8e-6};
  job.modes.x.push_back(Mode{330.0, 0.04, 2.3, 0.0, {}});
  job.modes.y.push_back(Mode{300.0, 0.04, 2.3, 0.0, {}});
  return job;
}

void BM_DynamicResponseReusedWorkspace(benchmark::State& state) {
  const MillingJob job = paper_cut();
  DynamicResponseOptions options;
  DynamicResponseWorkspace workspace;
  for (auto _ : state) {
    auto s = dynamic_response(job, options, workspace);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_DynamicResponseReusedWorkspace)->Unit(benchmark::kMicrosecond);

void BM_DynamicResponseFreshWorkspace(benchmark::State& state) {
  const MillingJob job = paper_cut();
  DynamicResponseOptions options;
  for (auto _ : state) {
    auto s = dynamic_response(job, options);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_DynamicResponseFreshWorkspace)->Unit(benchmark::kMicrosecond);

void BM_DynamicResponseWithRunout(benchmark::State& state) {
  const MillingJob job = paper_cut();
  DynamicResponseOptions options;
  options.forced.runout.eccentricity_m = 2e-6;
  DynamicResponseWorkspace workspace;
  for (auto _ : state) {
    auto s = dynamic_response(job, options, workspace);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_DynamicResponseWithRunout)->Unit(benchmark::kMicrosecond);

void BM_ForcedResponseOnly(benchmark::State& state) {
  const MillingJob job = paper_cut();
  ForcedResponseOptions options;
  ForcedResponseWorkspace workspace;
  SteadyState steady;
  for (auto _ : state) {
    auto ok = forced_response(job, options, workspace, steady);
    benchmark::DoNotOptimize(ok);
  }
}
BENCHMARK(BM_ForcedResponseOnly)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
