// Stability lobes: a two-degree-of-freedom lobe diagram of 400 spindle speeds at the default
// accuracy (automatic steps, within 1 % of converged; depth resolved to 0.1 %) on 2 threads, and
// the matrix-free Arnoldi solver against a straightforward dense implementation (dense products
// of the full step matrices, dense QR eigenvalues) on the same grid, in the same run.
#include <benchmark/benchmark.h>

#include <chrono>

#include "stability/lobes.hpp"
#include "tests/stability/stability_fixtures.hpp"

namespace {

using namespace redmill::stability;

// Insperger & Stepan's benchmark mode in x plus a y mode: 2 teeth, down milling a_e/D = 0.5.
MillingJob two_dof_job() {
  MillingJob job = testing::benchmark_material_cut(2, 0.02, MillingKind::kDown, 0.5, 10000);
  job.modes.x.push_back(testing::benchmark_mode());
  job.modes.y.push_back(testing::stiffness_mode(1100.0, 0.015, 2.0e6));
  return *validated(job);
}

LobeOptions lobe_options(int points, int threads) {
  LobeOptions o;
  o.rpm_min = 5000;
  o.rpm_max = 25000;
  o.rpm_points = points;
  o.depth_max_m = 10e-3;
  o.depth_tolerance = 1e-3;
  o.threads = threads;
  o.zero_order = false;
  return o;
}

void BM_Lobes400SpeedsDefaultAccuracy(benchmark::State& state) {
  const MillingJob job = two_dof_job();
  const LobeOptions o = lobe_options(400, int(state.range(0)));
  long evaluations = 0;
  int max_steps = 0;
  int unconverged = 0;
  for (auto _ : state) {
    auto result = stability_lobes(job, o);
    benchmark::DoNotOptimize(result);
    evaluations = 0;
    unconverged = 0;
    for (const auto& p : result->points) {
      evaluations += p.evaluations;
      unconverged += p.converged ? 0 : 1;
    }
    max_steps = result->max_steps;
  }
  state.counters["evaluations"] = double(evaluations);
  state.counters["max_steps"] = max_steps;
  state.counters["unconverged"] = unconverged;
}
BENCHMARK(BM_Lobes400SpeedsDefaultAccuracy)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

// Same grid (fixed steps per period), same depth search, 8 speeds, one thread: matrix-free
// Arnoldi vs the dense map and dense eigenvalues. Counter dense_over_krylov is the speed ratio.
void BM_DenseVersusKrylov(benchmark::State& state) {
  const MillingJob job = two_dof_job();
  const LobeOptions o = lobe_options(8, 1);
  SdmOptions krylov;
  krylov.steps = int(state.range(0));
  SdmOptions dense = krylov;
  dense.eigen_solver = SdmEigenSolver::kDense;
  double t_krylov = 0.0;
  double t_dense = 0.0;
  double max_difference = 0.0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    auto a = stability_lobes(job, o, krylov);
    auto t1 = std::chrono::steady_clock::now();
    auto b = stability_lobes(job, o, dense);
    auto t2 = std::chrono::steady_clock::now();
    t_krylov += std::chrono::duration<double>(t1 - t0).count();
    t_dense += std::chrono::duration<double>(t2 - t1).count();
    for (std::size_t i = 0; i < a->points.size(); ++i) {
      max_difference = std::max(max_difference,
                                std::abs(a->points[i].depth_limit_m - b->points[i].depth_limit_m) /
                                    b->points[i].depth_limit_m);
    }
  }
  state.counters["krylov_s"] = t_krylov / double(state.iterations());
  state.counters["dense_s"] = t_dense / double(state.iterations());
  state.counters["dense_over_krylov"] = t_dense / t_krylov;
  state.counters["max_rel_depth_difference"] = max_difference;
}
BENCHMARK(BM_DenseVersusKrylov)
    ->Arg(40)
    ->Arg(80)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

// Issue #16: the same two modes with shapes turned 25 deg off the axes (a coupled 2 x 2 model,
// modal matrix U) against the diagonal 2-DOF job, 101 speeds, one thread, same options, in the
// same run. Counter coupled_over_diagonal is the time ratio (goal <= 1.5).
void BM_CoupledVersusDiagonalLobes101(benchmark::State& state) {
  const MillingJob diagonal = two_dof_job();
  MillingJob coupled = diagonal;
  const double a = 25.0 * 3.14159265358979323846 / 180.0;
  coupled.modes.x.clear();
  coupled.modes.y.clear();
  coupled.modes.oriented = {{diagonal.modes.x[0], {std::cos(a), std::sin(a), 0.0}},
                            {diagonal.modes.y[0], {-std::sin(a), std::cos(a), 0.0}}};
  coupled = *validated(coupled);
  const LobeOptions o = lobe_options(101, 1);
  double t_diagonal = 0.0, t_coupled = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto d = stability_lobes(diagonal, o);
    const auto t1 = std::chrono::steady_clock::now();
    auto c = stability_lobes(coupled, o);
    const auto t2 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(d);
    benchmark::DoNotOptimize(c);
    t_diagonal += std::chrono::duration<double>(t1 - t0).count();
    t_coupled += std::chrono::duration<double>(t2 - t1).count();
  }
  state.counters["diagonal_s"] = t_diagonal / double(state.iterations());
  state.counters["coupled_s"] = t_coupled / double(state.iterations());
  state.counters["coupled_over_diagonal"] = t_coupled / t_diagonal;
}
BENCHMARK(BM_CoupledVersusDiagonalLobes101)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
