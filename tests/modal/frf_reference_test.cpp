// The fused passes of estimate_frf / assess_hit (issue #14, speed) against straightforward
// implementations of the same definitions: one complex accumulation per bin, one scalar scan per
// statistic.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstring>
#include <random>

#include "modal/frf_estimation.hpp"
#include "modal/hit_quality.hpp"
#include "modal/internal/real_fft.hpp"
#include "tests/modal/impact_simulation.hpp"

namespace redmill {
namespace {

constexpr double kFs = 10240.0;
constexpr int kN = 10240;

std::vector<ImpactRecord> noisy_hits() {
  const auto system = testing::two_dof_system();
  std::vector<ImpactRecord> hits = {testing::simulate_hit(system, {{0.010, 0.0040, 100.0}}, kFs, kN,
                                                          ResponseQuantity::kAcceleration),
                                    testing::simulate_hit(system, {{0.012, 0.0036, 70.0}}, kFs, kN,
                                                          ResponseQuantity::kAcceleration),
                                    testing::simulate_hit(system, {{0.009, 0.0044, 130.0}}, kFs, kN,
                                                          ResponseQuantity::kAcceleration)};
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (auto& h : hits) {
    const double force_sd = 1e-3 * h.force.cwiseAbs().maxCoeff();
    const double response_sd = 1e-3 * h.response.cwiseAbs().maxCoeff();
    for (int k = 0; k < kN; ++k) {
      h.force[k] += force_sd * noise(rng);
      h.response[k] += response_sd * noise(rng);
    }
  }
  return hits;
}

struct ReferenceSpectra {
  Eigen::VectorXd gff, gxx;
  Eigen::VectorXcd gfx;
};

ReferenceSpectra reference_spectra(const std::vector<ImpactRecord>& hits, const FrfOptions& o) {
  const double sigma = -std::log(o.exp_window_final_value) * kFs / (kN - 1);
  const int kept = static_cast<int>(std::ceil(o.force_window_fraction * kN));
  const int taper = static_cast<int>(std::round(o.force_window_taper_fraction * kN));
  RealFft fft(kN);
  ReferenceSpectra s{Eigen::VectorXd::Zero(kN / 2 + 1), Eigen::VectorXd::Zero(kN / 2 + 1),
                     Eigen::VectorXcd::Zero(kN / 2 + 1)};
  for (const auto& hit : hits) {
    Eigen::VectorXd force = hit.force;
    Eigen::VectorXd response = hit.response;
    for (int k = 0; k < kN; ++k) {
      const double w = std::exp(-sigma * k / kFs);
      double fw = 1.0;
      if (k >= kept) {
        const int j = k - kept + 1;
        fw = j <= taper ? 0.5 * (1.0 + std::cos(M_PI * j / (taper + 1.0))) : 0.0;
      }
      force[k] *= fw * w;
      response[k] *= w;
    }
    Eigen::VectorXcd f, x;
    fft.forward(force, f);
    fft.forward(response, x);
    for (int k = 0; k <= kN / 2; ++k) {
      s.gff[k] += std::norm(f[k]);
      s.gxx[k] += std::norm(x[k]);
      s.gfx[k] += std::conj(f[k]) * x[k];
    }
  }
  return s;
}

void expect_matches_reference(FrfEstimator estimator, FrfForm form, double exp_final = 0.05,
                              double force_fraction = 0.05) {
  const auto hits = noisy_hits();
  FrfOptions options;
  options.estimator = estimator;
  options.form = form;
  options.align_trigger = false;
  options.force_window_fraction = force_fraction;
  options.force_window_taper_fraction = 0.01;
  options.exp_window_final_value = exp_final;
  auto result = estimate_frf(hits, options);
  ASSERT_TRUE(result) << result.error().message;
  ASSERT_EQ(result->accepted, 3);
  const auto ref = reference_spectra(hits, options);
  const double sigma = -std::log(options.exp_window_final_value) * kFs / (kN - 1);
  const double df = kFs / kN;
  ASSERT_GT(result->frf.f_hz.size(), kN / 2 - 2);
  for (Eigen::Index j = 0; j < result->frf.f_hz.size(); ++j) {
    const auto k = static_cast<Eigen::Index>(std::lround(result->frf.f_hz[j] / df));
    const std::complex<double> ratio = estimator == FrfEstimator::kH1
                                           ? ref.gfx[k] / ref.gff[k]
                                           : ref.gxx[k] / std::conj(ref.gfx[k]);
    const std::complex<double> expected =
        ratio * frf_conversion_factor(ResponseQuantity::kAcceleration, form,
                                      2.0 * M_PI * result->frf.f_hz[j], sigma);
    ASSERT_LE(std::abs(result->frf.values[j] - expected), 1e-12 * std::abs(expected))
        << "bin " << k;
    const double coherence = std::min(1.0, std::norm(ref.gfx[k]) / (ref.gff[k] * ref.gxx[k]));
    ASSERT_NEAR(result->frf.coherence[j], coherence, 1e-12 * coherence) << "bin " << k;
  }
}

TEST(FrfReference, AveragedH1EqualsAPerBinComplexAccumulation) {
  expect_matches_reference(FrfEstimator::kH1, FrfForm::kReceptance);
  expect_matches_reference(FrfEstimator::kH1, FrfForm::kAccelerance);
}

TEST(FrfReference, AveragedH2EqualsAPerBinComplexAccumulation) {
  expect_matches_reference(FrfEstimator::kH2, FrfForm::kMobility);
}

// The per-thread workspace keeps windows and per-bin conversion factors between calls; a call
// with other windows or another output form must not reuse the old ones.
TEST(FrfReference, ConsecutiveCallsWithOtherWindowsAndFormsEachMatchTheReference) {
  expect_matches_reference(FrfEstimator::kH1, FrfForm::kReceptance, 0.05, 0.05);
  expect_matches_reference(FrfEstimator::kH1, FrfForm::kReceptance, 0.3, 0.05);
  expect_matches_reference(FrfEstimator::kH1, FrfForm::kReceptance, 0.3, 0.2);
  expect_matches_reference(FrfEstimator::kH1, FrfForm::kMobility, 0.3, 0.2);
  expect_matches_reference(FrfEstimator::kH1, FrfForm::kReceptance, 1.0, 0.05);
}

Eigen::VectorXd shifted(const Eigen::VectorXd& v, Eigen::Index shift) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(v.size());
  for (Eigen::Index k = 0; k < v.size(); ++k) {
    if (k - shift >= 0 && k - shift < v.size()) out[k] = v[k - shift];
  }
  return out;
}

// estimate_frf judges each hit from statistics gathered in its own passes over the channels; the
// reports must equal assess_hit's on the same (converted, shifted, windowed) channels, whether
// the record is in SI or in volts and whether the trigger alignment moved it.
TEST(FrfReference, HitReportsEqualAssessHitOnTheSameChannels) {
  for (int variant = 0; variant < 3; ++variant) {
    auto hits = noisy_hits();
    hits[1].force.segment(400, 40) += 0.4 * hits[1].force.segment(102, 40);  // a double hit
    const double volts_per_n = 0.0225;
    const double volts_per_si = 0.31;
    if (variant == 2) {
      for (auto& h : hits) {
        h.force_unit = ChannelUnit::kVolt;
        h.response_unit = ChannelUnit::kVolt;
        h.force_sensitivity_v_per_n = volts_per_n;
        h.response_sensitivity_v_per_si = volts_per_si;
        h.force *= volts_per_n;
        h.response *= volts_per_si;
      }
    }
    FrfOptions options;
    options.align_trigger = variant == 1;
    options.pretrigger_samples = 40;
    options.exp_window_final_value = 0.1;
    options.force_window_fraction = 0.05;
    auto result = estimate_frf(hits, options);
    ASSERT_TRUE(result) << result.error().message;
    std::vector<double> peaks;
    std::vector<Eigen::VectorXd> forces, responses;
    for (const auto& h : hits) {
      forces.push_back(variant == 2 ? Eigen::VectorXd(h.force * (1.0 / volts_per_n)) : h.force);
      responses.push_back(variant == 2 ? Eigen::VectorXd(h.response * (1.0 / volts_per_si))
                                       : h.response);
      peaks.push_back(forces.back().cwiseAbs().maxCoeff());
    }
    std::vector<double> sorted = peaks;
    std::sort(sorted.begin(), sorted.end());
    const double median_peak = sorted[1];
    const double decay = -std::log(options.exp_window_final_value) * kFs / (kN - 1);
    for (std::size_t h = 0; h < hits.size(); ++h) {
      Eigen::VectorXd force = forces[h];
      Eigen::VectorXd response = responses[h];
      if (options.align_trigger) {
        Eigen::Index trigger = 0;
        while (std::abs(force[trigger]) < options.trigger_level_fraction * peaks[h]) ++trigger;
        const Eigen::Index shift = options.pretrigger_samples - trigger;
        ASSERT_NE(shift, 0);
        force = shifted(force, shift);
        response = shifted(response, shift);
      }
      for (Eigen::Index k = 0; k < kN; ++k) {
        response[k] *= std::exp(-decay * static_cast<double>(k) / kFs);
      }
      const ImpactRecord& record = hits[h];
      const HitQualityReport expected =
          assess_hit(record, force, response, median_peak, options.quality);
      const HitQualityReport& got = result->hits[h];
      const std::string where = "variant " + std::to_string(variant) + " hit " + std::to_string(h);
      EXPECT_EQ(got.assessment.accepted, expected.assessment.accepted) << where;
      EXPECT_EQ(got.assessment.reason, expected.assessment.reason) << where;
      EXPECT_EQ(got.assessment.peak_force_n, expected.assessment.peak_force_n) << where;
      EXPECT_EQ(got.peak_index, expected.peak_index) << where;
      EXPECT_EQ(got.trigger_index, expected.trigger_index) << where;
      EXPECT_EQ(got.second_pulse_ratio, expected.second_pulse_ratio) << where;
      EXPECT_EQ(got.second_pulse_delay_s, expected.second_pulse_delay_s) << where;
      EXPECT_EQ(got.spectral_dip_ratio, expected.spectral_dip_ratio) << where;
      EXPECT_EQ(got.force_clipped_samples, expected.force_clipped_samples) << where;
      EXPECT_EQ(got.response_clipped_samples, expected.response_clipped_samples) << where;
      EXPECT_EQ(got.force_snr, expected.force_snr) << where;
      EXPECT_EQ(got.response_tail_ratio, expected.response_tail_ratio) << where;
    }
    EXPECT_EQ(result->hits[1].assessment.reason, "double_hit") << "variant " << variant;
  }
}

// Scalar definitions of the hit statistics the vectorised scans compute.
struct ReferenceHit {
  int peak_index = 0;
  double second_ratio = 0.0;
  int second_delay_samples = 0;
};

ReferenceHit reference_hit(const Eigen::VectorXd& f, double pulse_end_fraction) {
  ReferenceHit r;
  double peak = -1.0;
  for (int k = 0; k < f.size(); ++k) {
    if (std::abs(f[k]) > peak) {
      peak = std::abs(f[k]);
      r.peak_index = k;
    }
  }
  const double sign = f[r.peak_index] >= 0.0 ? 1.0 : -1.0;
  int end = r.peak_index;
  while (end < f.size() && sign * f[end] >= pulse_end_fraction * peak) ++end;
  double second = 0.0;
  int second_index = end;
  for (int k = end; k < f.size(); ++k) {
    if (sign * f[k] > second) {
      second = sign * f[k];
      second_index = k;
    }
  }
  r.second_ratio = second / peak;
  r.second_delay_samples = second_index - r.peak_index;
  return r;
}

int reference_flat_top(const Eigen::VectorXd& v, double tolerance) {
  double extreme = 0.0;
  for (double x : v) extreme = std::max(extreme, std::abs(x));
  const double level = extreme * (1.0 - tolerance);
  int best = 0, run = 0;
  double run_sign = 0.0;
  for (double x : v) {
    if (std::abs(x) < level) {
      run = 0;
      continue;
    }
    const double sign = x >= 0.0 ? 1.0 : -1.0;
    run = run == 0 || sign == run_sign ? run + 1 : 1;
    run_sign = sign;
    best = std::max(best, run);
  }
  return best;
}

TEST(HitQualityReference, PeakSecondPulseAndFlatTopsEqualScalarScans) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  const HitQualityOptions options;
  // Negative main pulse with a tie at its extreme, a second same-sign pulse with a tie, flat tops
  // straddling the 64-sample blocks of the scan and a sign flip at the extreme level.
  for (int variant = 0; variant < 4; ++variant) {
    ImpactRecord record;
    record.sample_rate_hz = kFs;
    record.force = Eigen::VectorXd::Zero(1000);
    record.response = Eigen::VectorXd::Zero(1000);
    for (int k = 0; k < 1000; ++k) {
      record.force[k] = noise(rng);
      record.response[k] = noise(rng);
    }
    const double sign = variant % 2 == 0 ? 1.0 : -1.0;
    const int start = 60 + 3 * variant;
    for (int k = 0; k < 8; ++k) record.force[start + k] = sign * 10.0 * std::sin(M_PI * k / 7.0);
    record.force[start + 4] = record.force[start + 3];  // a tie at the peak
    if (variant >= 2) {
      for (int k = 126; k < 126 + variant + 1; ++k) record.force[k] = sign * 12.0;  // flat top
    }
    record.force[400] = sign * 3.0;
    record.force[700] = sign * 3.0;  // the second pulse's tie: the first one counts
    for (int k = 190; k < 194 + variant; ++k) record.response[k] = (k == 192 ? -1.0 : 1.0) * 5.0;
    const HitQualityReport report = assess_hit(record, record.force, record.response, 0.0, options);
    const ReferenceHit ref = reference_hit(record.force, options.pulse_end_fraction);
    EXPECT_EQ(report.peak_index, ref.peak_index) << "variant " << variant;
    EXPECT_EQ(report.second_pulse_ratio, ref.second_ratio) << "variant " << variant;
    EXPECT_EQ(report.second_pulse_delay_s, ref.second_delay_samples / kFs) << "variant " << variant;
    EXPECT_EQ(report.force_clipped_samples,
              reference_flat_top(record.force, options.flat_top_tolerance))
        << "variant " << variant;
    EXPECT_EQ(report.response_clipped_samples,
              reference_flat_top(record.response, options.flat_top_tolerance))
        << "variant " << variant;
  }
}

// The reusing overload (estimate_frf into the caller's FrfResult) against the returning one, bit
// for bit, over successive calls into ONE result whose lengths, bands, hit counts, estimators,
// forms and windows change from call to call, including a call where no hit is accepted: any
// field or element left over from the previous call fails it.
std::uint64_t bits(double value) { return std::bit_cast<std::uint64_t>(value); }

template <class Vector>
void expect_same_bits(const Vector& reused, const Vector& returned, const std::string& what) {
  ASSERT_EQ(reused.size(), returned.size()) << what;
  if (returned.size() == 0) return;
  EXPECT_EQ(
      0, std::memcmp(reused.data(), returned.data(),
                     sizeof(typename Vector::Scalar) * static_cast<std::size_t>(returned.size())))
      << what;
}

void expect_same_result(const FrfResult& reused, const FrfResult& returned,
                        const std::string& call) {
  EXPECT_EQ(reused.accepted, returned.accepted) << call;
  EXPECT_EQ(reused.message, returned.message) << call;
  expect_same_bits(reused.frf.f_hz, returned.frf.f_hz, call + " f_hz");
  expect_same_bits(reused.frf.values, returned.frf.values, call + " values");
  expect_same_bits(reused.frf.coherence, returned.frf.coherence, call + " coherence");
  EXPECT_EQ(reused.frf.form, returned.frf.form) << call;
  EXPECT_EQ(reused.frf.estimator, returned.frf.estimator) << call;
  EXPECT_EQ(reused.frf.excitation_direction, returned.frf.excitation_direction) << call;
  EXPECT_EQ(reused.frf.response_direction, returned.frf.response_direction) << call;
  EXPECT_EQ(bits(reused.frf.windows.force_window_fraction),
            bits(returned.frf.windows.force_window_fraction))
      << call;
  EXPECT_EQ(bits(reused.frf.windows.exp_window_final_value),
            bits(returned.frf.windows.exp_window_final_value))
      << call;
  EXPECT_EQ(bits(reused.frf.windows.exp_window_decay_per_s),
            bits(returned.frf.windows.exp_window_decay_per_s))
      << call;
  EXPECT_EQ(reused.frf.averages, returned.frf.averages) << call;
  ASSERT_EQ(reused.hits.size(), returned.hits.size()) << call;
  for (std::size_t h = 0; h < returned.hits.size(); ++h) {
    const HitQualityReport& a = reused.hits[h];
    const HitQualityReport& b = returned.hits[h];
    const std::string hit = call + " hit " + std::to_string(h);
    EXPECT_EQ(a.assessment.accepted, b.assessment.accepted) << hit;
    EXPECT_EQ(a.assessment.reason, b.assessment.reason) << hit;
    EXPECT_EQ(bits(a.assessment.peak_force_n), bits(b.assessment.peak_force_n)) << hit;
    EXPECT_EQ(a.peak_index, b.peak_index) << hit;
    EXPECT_EQ(a.trigger_index, b.trigger_index) << hit;
    EXPECT_EQ(bits(a.second_pulse_ratio), bits(b.second_pulse_ratio)) << hit;
    EXPECT_EQ(bits(a.second_pulse_delay_s), bits(b.second_pulse_delay_s)) << hit;
    EXPECT_EQ(bits(a.spectral_dip_ratio), bits(b.spectral_dip_ratio)) << hit;
    EXPECT_EQ(a.force_clipped_samples, b.force_clipped_samples) << hit;
    EXPECT_EQ(a.response_clipped_samples, b.response_clipped_samples) << hit;
    EXPECT_EQ(bits(a.force_snr), bits(b.force_snr)) << hit;
    EXPECT_EQ(bits(a.response_tail_ratio), bits(b.response_tail_ratio)) << hit;
  }
}

std::vector<ImpactRecord> hits_of_length(int n, int count, ResponseQuantity quantity) {
  const auto system = testing::two_dof_system();
  std::vector<ImpactRecord> hits;
  std::mt19937 rng(static_cast<unsigned>(n + count));
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int h = 0; h < count; ++h) {
    ImpactRecord r = testing::simulate_hit(system, {{0.010 + 0.001 * h, 0.0040, 100.0 - 10.0 * h}},
                                           kFs, n, quantity);
    r.pretrigger_samples = 50;
    const double force_sd = 1e-3 * r.force.cwiseAbs().maxCoeff();
    const double response_sd = 1e-3 * r.response.cwiseAbs().maxCoeff();
    for (int k = 0; k < n; ++k) {
      r.force[k] += force_sd * noise(rng);
      r.response[k] += response_sd * noise(rng);
    }
    hits.push_back(std::move(r));
  }
  return hits;
}

TEST(FrfReuse, SuccessiveCallsIntoOneResultEqualTheReturningCallBitForBit) {
  struct Call {
    int n;
    int hits;
    ResponseQuantity quantity;
    FrfEstimator estimator;
    FrfForm form;
    double exp_final;
    double force_fraction;
    double max_frequency_hz;
    bool align_trigger;
    double min_peak_force_n;  // above every peak: no hit accepted
  };
  const Call calls[] = {
      {kN, 3, ResponseQuantity::kAcceleration, FrfEstimator::kH1, FrfForm::kReceptance, 0.05, 0.05,
       0.0, false, 0.0},
      {4096, 2, ResponseQuantity::kAcceleration, FrfEstimator::kH2, FrfForm::kMobility, 0.3, 0.2,
       1000.0, true, 0.0},
      {kN, 3, ResponseQuantity::kAcceleration, FrfEstimator::kH1, FrfForm::kReceptance, 0.05, 0.05,
       0.0, false, 1e9},
      {8192, 3, ResponseQuantity::kDisplacement, FrfEstimator::kHv, FrfForm::kAccelerance, 1.0, 0.0,
       0.0, true, 0.0},
      {kN, 1, ResponseQuantity::kAcceleration, FrfEstimator::kH1, FrfForm::kReceptance, 0.1, 0.1,
       0.0, true, 0.0},
      {kN, 3, ResponseQuantity::kAcceleration, FrfEstimator::kH1, FrfForm::kReceptance, 0.05, 0.05,
       0.0, false, 0.0},
  };
  FrfResult reused;
  int with_frf = 0;
  for (std::size_t c = 0; c < std::size(calls); ++c) {
    const Call& call = calls[c];
    const auto hits = hits_of_length(call.n, call.hits, call.quantity);
    FrfOptions options;
    options.estimator = call.estimator;
    options.form = call.form;
    options.exp_window_final_value = call.exp_final;
    options.force_window_fraction = call.force_fraction;
    options.max_frequency_hz = call.max_frequency_hz;
    options.align_trigger = call.align_trigger;
    options.quality.min_peak_force_n = call.min_peak_force_n;
    const auto returned = estimate_frf(hits, options);
    ASSERT_TRUE(returned) << returned.error().message;
    const auto ok = estimate_frf(hits, options, reused);
    ASSERT_TRUE(ok) << ok.error().message;
    expect_same_result(reused, *returned, "call " + std::to_string(c));
    with_frf += returned->ok() ? 1 : 0;
    if (call.min_peak_force_n > 0.0) {
      EXPECT_FALSE(returned->ok());
    }
  }
  EXPECT_EQ(with_frf, 5);  // the sequence really alternates FRFs with a call that has none
  // An error leaves `reused` valid; the next call overwrites it completely.
  const auto hits = hits_of_length(kN, 2, ResponseQuantity::kAcceleration);
  std::vector<ImpactRecord> bad = hits;
  bad[1].response[7] = std::nan("");
  EXPECT_FALSE(estimate_frf(bad, FrfOptions{}, reused));
  const auto returned = estimate_frf(hits, FrfOptions{});
  ASSERT_TRUE(returned);
  ASSERT_TRUE(estimate_frf(hits, FrfOptions{}, reused));
  expect_same_result(reused, *returned, "after an error");
}

}  // namespace
}  // namespace redmill
