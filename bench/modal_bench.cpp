// FRF estimation speed: five hits of 25 600 samples (1 s at 25.6 kHz) to an averaged H1 FRF with
// coherence (target: under 20 ms; issue #14 part 6: within 2x of the bare FFTs). The baseline in
// the same run is the bare FFT work (ten real FFTs of 25 600 samples into one reused spectrum),
// so the ratio says what the checks, windows and averaging cost on top (docs/frf.md "Speed").
//
// BM_FiveHitsToAveragedFrfReused is the main comparison: estimate_frf into one FrfResult kept
// across iterations, as the baseline keeps its spectrum. BM_FiveHitsToAveragedFrf is the
// returning call: its result (f_hz, values, coherence: 400 kB for these records) is fresh memory
// at every call, and with glibc's default heap trimming freeing it hands the pages back to the
// kernel, so each call also pays the page faults of writing its result. Both run with the default
// allocator; the ratios against the baseline (medians when repeated) are printed after the table.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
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

void BM_FiveHitsToAveragedFrfReused(benchmark::State& state) {
  const auto hits = five_hits();
  redmill::FrfOptions options;
  options.force_window_fraction = 0.01;
  options.exp_window_final_value = 0.01;
  redmill::FrfResult result;
  for (auto _ : state) {
    const auto ok = redmill::estimate_frf(hits, options, result);
    if (!ok || result.accepted != 5) state.SkipWithError("hits not accepted");
    benchmark::DoNotOptimize(result.frf.values.data());
  }
}
BENCHMARK(BM_FiveHitsToAveragedFrfReused)->Unit(benchmark::kMillisecond);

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

// The console table, then each estimation's time over the baseline's from the same run (the
// median of the repetitions when there are several).
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      const std::string name = run.run_name.function_name;
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if (run.run_type == Run::RT_Iteration && !from_median_[name]) {
        times_[name] = {run.GetAdjustedCPUTime(), run.GetAdjustedRealTime()};
      } else if (median) {
        times_[name] = {run.GetAdjustedCPUTime(), run.GetAdjustedRealTime()};
        from_median_[name] = true;
      }
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto baseline = times_.find("BM_BaselineTenFfts");
    if (baseline == times_.end()) return;
    for (const char* name : {"BM_FiveHitsToAveragedFrfReused", "BM_FiveHitsToAveragedFrf"}) {
      const auto it = times_.find(name);
      if (it == times_.end()) continue;
      std::printf("%s / BM_BaselineTenFfts: %.2fx CPU (%.3f / %.3f ms), %.2fx wall\n", name,
                  it->second.first / baseline->second.first, it->second.first,
                  baseline->second.first, it->second.second / baseline->second.second);
    }
  }

 private:
  std::map<std::string, std::pair<double, double>> times_;  // CPU, wall
  std::map<std::string, bool> from_median_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
