// Modal identification speed: pole sweeps (LSCE, LSCF) over 30 model orders on 2000 bins, the
// stabilization diagram with per-order LSFD residues, and the whole fit.
#include <benchmark/benchmark.h>

#include "fitting/modal_fit.hpp"
#include "tests/fitting/synthetic.hpp"

namespace {

using namespace redmill;
using namespace redmill::fitting;

const Frf& frf_2000() {
  static const Frf frf =
      testing::make_frf(testing::kTwoModes, FrfForm::kReceptance, 0.5, 0.5, 2000, 1e-3, 3);
  return frf;
}

PoleSweepOptions thirty_orders(PoleMethod method) {
  PoleSweepOptions o;
  o.method = method;
  o.min_order = 2;
  o.max_order = 60;
  o.order_step = 2;  // 2, 4, ..., 60: 30 orders
  return o;
}

void BM_PoleSweep(benchmark::State& state, PoleMethod method) {
  const auto band = select_band({frf_2000()}, 0.0, 0.0);
  const auto options = thirty_orders(method);
  for (auto _ : state) {
    auto sweep = estimate_poles(*band, options);
    benchmark::DoNotOptimize(sweep);
  }
  state.counters["bins"] = static_cast<double>(band->bins());
}
BENCHMARK_CAPTURE(BM_PoleSweep, lsce_30_orders_2000_bins, PoleMethod::kLsce)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PoleSweep, lscf_30_orders_2000_bins, PoleMethod::kLscf)
    ->Unit(benchmark::kMillisecond);

void BM_StabilizationDiagram(benchmark::State& state) {
  const auto band = select_band({frf_2000()}, 0.0, 0.0);
  const auto sweep = estimate_poles(*band, thirty_orders(PoleMethod::kLsce));
  for (auto _ : state) {
    auto diagram = build_stabilization_diagram(*band, *sweep);
    benchmark::DoNotOptimize(diagram);
  }
}
BENCHMARK(BM_StabilizationDiagram)->Unit(benchmark::kMillisecond);

void BM_FitModes(benchmark::State& state, PoleMethod method) {
  FitOptions options;
  options.sweep = thirty_orders(method);
  for (auto _ : state) {
    auto result = fit_modes(frf_2000(), options);
    benchmark::DoNotOptimize(result);
  }
}
BENCHMARK_CAPTURE(BM_FitModes, lsce_whole_fit, PoleMethod::kLsce)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FitModes, lscf_whole_fit, PoleMethod::kLscf)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
