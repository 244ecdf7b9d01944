// FRF estimation speed: five hits of 25 600 samples (1 s at 25.6 kHz) to an averaged H1 FRF with
// coherence (target: under 20 ms). The baseline in the same run is the bare FFT work (ten real
// FFTs of 25 600 samples), so the ratio says what the checks, windows and averaging cost on top
// (docs/frf.md "Speed": figures before and after the shared plans and the reused workspace).
//
// The FRF's result (f_hz, values, coherence: 400 kB for these records) is fresh memory at every
// call. With glibc's default heap trimming, freeing one iteration's result hands those pages back
// to the kernel, so the next iteration takes about a hundred page faults writing its result;
// BM_FiveHitsToAveragedFrfHeapKept runs the same estimation with trimming off (mallopt, glibc
// only), which is what a process that keeps its FRFs (campaign processing) or reuses its heap
// sees. It runs last because the setting stays for the rest of the process.
#include <benchmark/benchmark.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <cmath>
#include <random>
#include <vector>

#include "modal/frf_estimation.hpp"
#include "modal/internal/real_fft.hpp"

namespace {

constexpr int kSamples = 25600;
constexpr double kFs = 25600.0;

std::vector<redmill::ImpactRecord> five_hits() {
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 1e-3);
  std::vector<redmill::ImpactRecord> hits;
  for (int h = 0; h < 5; ++h) {
    redmill::ImpactRecord r;
    r.sample_rate_hz = kFs;
    r.force = Eigen::VectorXd::Zero(kSamples);
    r.response = Eigen::VectorXd::Zero(kSamples);
    const double peak = 80.0 + 5.0 * h;
    for (int k = 0; k < kSamples; ++k) {
      const double t = k / kFs;
      const double u = (t - 0.001) / 0.00025;  // 0.25 ms pulse at 1 ms
      if (u >= 0.0 && u <= 1.0) r.force[k] = peak * std::pow(std::sin(M_PI * u), 2);
      r.force[k] += noise(rng);
      if (t > 0.001) {
        for (double f : {810.0, 900.0, 2640.0}) {
          r.response[k] += peak * std::exp(-2.0 * M_PI * f * 0.002 * (t - 0.001)) *
                           std::sin(2.0 * M_PI * f * (t - 0.001));
        }
      }
      r.response[k] += noise(rng);
    }
    hits.push_back(std::move(r));
  }
  return hits;
}

void BM_FiveHitsToAveragedFrf(benchmark::State& state) {
  const auto hits = five_hits();
  redmill::FrfOptions options;
  options.force_window_fraction = 0.01;
  options.exp_window_final_value = 0.01;
  for (auto _ : state) {
    auto result = redmill::estimate_frf(hits, options);
    if (!result || result->accepted != 5) state.SkipWithError("hits not accepted");
    benchmark::DoNotOptimize(result);
  }
}
BENCHMARK(BM_FiveHitsToAveragedFrf)->Unit(benchmark::kMillisecond);

void BM_BaselineTenFfts(benchmark::State& state) {
  const auto hits = five_hits();
  Eigen::VectorXcd spectrum;
  for (auto _ : state) {
    redmill::RealFft fft(kSamples);
    for (const auto& h : hits) {
      fft.forward(h.force, spectrum);
      benchmark::DoNotOptimize(spectrum.data());
      fft.forward(h.response, spectrum);
      benchmark::DoNotOptimize(spectrum.data());
    }
  }
}
BENCHMARK(BM_BaselineTenFfts)->Unit(benchmark::kMillisecond);

#if defined(__GLIBC__)
void BM_FiveHitsToAveragedFrfHeapKept(benchmark::State& state) {
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  BM_FiveHitsToAveragedFrf(state);
}
BENCHMARK(BM_FiveHitsToAveragedFrfHeapKept)->Unit(benchmark::kMillisecond);
#endif

}  // namespace

BENCHMARK_MAIN();
