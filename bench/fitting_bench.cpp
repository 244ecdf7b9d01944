// Modal identification speed on 2000 bins, 30 model orders (2, 4, ..., 60): pole sweeps (LSCE,
// LSCF), the stabilization diagram, and the whole fit (poles, stabilization, selection, LSFD;
// with and without the Ceres refinement), single FRF and poly-reference (the four FRFs of a
// coupled 2x2 system).
//
// "default" is fit_modes with the library's defaults (an LSFD per order for the residue
// criterion, solved from its partial-fraction Gram matrix: fitting/internal/lsfd_gram.hpp);
// "reference" the previous algorithms, kept as options: the polynomial roots of every order from
// the companion matrix's Schur form, the LSCE Hankel matrix factored by
// Householder QR and the LSFD per order from scratch (a QR of the basis over every bin);
// "model residues" the estimator's own residues (residue_source = kModel, not the default).
// Before the benchmarks, the program times the whole fits these ways in this process and prints
// the ratios, beside issue #16's recorded figures for sdypy-EMA 0.29 on this machine (numpy,
// in-process there; sdypy-EMA cannot be installed here, so they are not re-measured).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numbers>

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

// H_xx, H_xy, H_yx, H_yy of two modes with shapes at 30 and 120 deg, 0.1 % noise.
const std::vector<Frf>& coupled_2000() {
  static const std::vector<Frf> frfs = testing::make_coupled_frfs(
      testing::kTwoModes, {std::numbers::pi / 6.0, 2.0 * std::numbers::pi / 3.0}, 0.5, 0.5, 2000,
      1e-3, 5);
  return frfs;
}

PoleSweepOptions thirty_orders(PoleMethod method, bool reference = false) {
  PoleSweepOptions o;
  o.method = method;
  o.min_order = 2;
  o.max_order = 60;
  o.order_step = 2;  // 2, 4, ..., 60: 30 orders
  o.lsce_gram = !reference;
  o.warm_started_roots = !reference;
  o.model_residues = !reference;
  return o;
}

// The fit with the library's default stabilization (an LSFD per order for the residue
// criterion, from the partial-fraction Gram matrix), the reference (the same LSFD per order from
// scratch by QR, the LSCE Hankel by QR), or the model residues (residue_source = kModel).
enum class Variant { kDefault, kReference, kModelResidues };

FitOptions whole_fit(PoleMethod method, Variant variant, bool refine) {
  FitOptions options;
  options.sweep = thirty_orders(method, variant == Variant::kReference);
  options.sweep.model_residues = variant == Variant::kModelResidues;
  options.stabilization.residue_source =
      variant == Variant::kModelResidues ? ResidueSource::kModel : ResidueSource::kLsfd;
  options.stabilization.lsfd_gram = variant != Variant::kReference;
  options.refine = refine;
  return options;
}

void BM_PoleSweep(benchmark::State& state, PoleMethod method, bool reference) {
  const auto band = select_band({frf_2000()}, 0.0, 0.0);
  const auto options = thirty_orders(method, reference);
  for (auto _ : state) {
    auto sweep = estimate_poles(*band, options);
    benchmark::DoNotOptimize(sweep);
  }
  state.counters["bins"] = static_cast<double>(band->bins());
}
BENCHMARK_CAPTURE(BM_PoleSweep, lsce, PoleMethod::kLsce, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PoleSweep, lsce_reference, PoleMethod::kLsce, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PoleSweep, lscf, PoleMethod::kLscf, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PoleSweep, lscf_reference, PoleMethod::kLscf, true)
    ->Unit(benchmark::kMillisecond);

void BM_StabilizationDiagram(benchmark::State& state, PoleMethod method, Variant variant) {
  const auto band = select_band({frf_2000()}, 0.0, 0.0);
  const auto options = whole_fit(method, variant, false);
  const auto sweep = estimate_poles(*band, options.sweep);
  for (auto _ : state) {
    auto diagram = build_stabilization_diagram(*band, *sweep, options.stabilization);
    benchmark::DoNotOptimize(diagram);
  }
}
BENCHMARK_CAPTURE(BM_StabilizationDiagram, lsce, PoleMethod::kLsce, Variant::kDefault)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StabilizationDiagram, lsce_reference, PoleMethod::kLsce, Variant::kReference)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StabilizationDiagram, lsce_model_residues, PoleMethod::kLsce,
                  Variant::kModelResidues)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StabilizationDiagram, lscf, PoleMethod::kLscf, Variant::kDefault)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StabilizationDiagram, lscf_reference, PoleMethod::kLscf, Variant::kReference)
    ->Unit(benchmark::kMillisecond);

void BM_FitModes(benchmark::State& state, PoleMethod method, bool poly_reference, Variant variant,
                 bool refine) {
  const std::vector<Frf> frfs = poly_reference ? coupled_2000() : std::vector<Frf>{frf_2000()};
  const FitOptions options = whole_fit(method, variant, refine);
  for (auto _ : state) {
    auto result = fit_modes(frfs, options);
    benchmark::DoNotOptimize(result);
  }
}
BENCHMARK_CAPTURE(BM_FitModes, lsce, PoleMethod::kLsce, false, Variant::kDefault, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FitModes, lsce_reference, PoleMethod::kLsce, false, Variant::kReference, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FitModes, lsce_model_residues, PoleMethod::kLsce, false,
                  Variant::kModelResidues, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FitModes, lscf, PoleMethod::kLscf, false, Variant::kDefault, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FitModes, lscf_reference, PoleMethod::kLscf, false, Variant::kReference, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FitModes, lsce_poly_reference_2x2, PoleMethod::kLsce, true, Variant::kDefault,
                  false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FitModes, lscf_poly_reference_2x2, PoleMethod::kLscf, true, Variant::kDefault,
                  false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FitModes, lsce_refined, PoleMethod::kLsce, false, Variant::kDefault, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FitModes, lsce_poly_reference_2x2_refined, PoleMethod::kLsce, true,
                  Variant::kDefault, true)
    ->Unit(benchmark::kMillisecond);

// Median CPU time (ms) of `runs` whole fits.
double median_ms(const std::vector<Frf>& frfs, const FitOptions& options, int runs) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    const std::clock_t start = std::clock();
    auto result = fit_modes(frfs, options);
    benchmark::DoNotOptimize(result);
    ms.push_back(1e3 * static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC);
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

void print_ratios() {
  struct Row {
    const char* name;
    PoleMethod method;
    bool poly;
    double sdypy_ms;  // issue #16, sdypy-EMA 0.29 on the same 2000-bin FRF (0: not given)
  };
  const Row rows[] = {{"LSCE whole fit, 1 FRF", PoleMethod::kLsce, false, 216.0},
                      {"LSCF whole fit, 1 FRF", PoleMethod::kLscf, false, 92.0},
                      {"LSCE whole fit, 2x2 FRFs", PoleMethod::kLsce, true, 0.0},
                      {"LSCF whole fit, 2x2 FRFs", PoleMethod::kLscf, true, 0.0}};
  std::printf(
      "whole fit = poles over 30 orders + stabilization + selection + LSFD (CPU ms, "
      "median of 5)\n");
  for (const Row& row : rows) {
    const std::vector<Frf> frfs = row.poly ? coupled_2000() : std::vector<Frf>{frf_2000()};
    const double before = median_ms(frfs, whole_fit(row.method, Variant::kReference, false), 5);
    const double after = median_ms(frfs, whole_fit(row.method, Variant::kDefault, false), 5);
    const double model = median_ms(frfs, whole_fit(row.method, Variant::kModelResidues, false), 5);
    std::printf(
        "%-26s reference %8.2f ms, default %7.2f ms (%5.1fx faster), model residues %7.2f ms",
        row.name, before, after, before / after, model);
    if (row.sdypy_ms > 0.0) {
      std::printf("; sdypy-EMA (issue #16's figure, this machine): %.0f ms = %.1fx default",
                  row.sdypy_ms, row.sdypy_ms / after);
    } else {
      std::printf("; no recorded sdypy-EMA figure");
    }
    std::printf("\n");
  }
}

// The LSCE pole sweep alone (issue #16: sdypy-EMA 163 ms on this machine).
void print_poles_alone() {
  const auto band = select_band({frf_2000()}, 0.0, 0.0);
  PoleSweepOptions options = thirty_orders(PoleMethod::kLsce, false);
  options.model_residues = false;
  std::vector<double> ms;
  for (int i = 0; i < 5; ++i) {
    const std::clock_t start = std::clock();
    auto sweep = estimate_poles(*band, options);
    benchmark::DoNotOptimize(sweep);
    ms.push_back(1e3 * static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC);
  }
  std::sort(ms.begin(), ms.end());
  std::printf("%-26s %7.2f ms; sdypy-EMA (issue #16's figure, this machine): 163 ms = %.1fx\n",
              "LSCE poles alone, 1 FRF", ms[2], 163.0 / ms[2]);
}

}  // namespace

int main(int argc, char** argv) {
  print_ratios();
  print_poles_alone();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
