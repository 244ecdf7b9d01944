#include "modal/hit_quality.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "modal/internal/real_fft.hpp"
#include "modal/internal/scanned_hit.hpp"

namespace redmill {
namespace {

// Samples within `tolerance` (relative) of the rail `range`.
int samples_at_rail(const Eigen::VectorXd& values, double range, double tolerance) {
  if (!(range > 0.0)) return 0;
  int count = 0;
  const double level = range * (1.0 - tolerance);
  for (double v : values) count += std::abs(v) >= level ? 1 : 0;
  return count;
}

// Longest run of consecutive samples at the channel's extreme value (a flat top). Only blocks
// whose largest |value| reaches the level (nearly none) are scanned sample by sample.
int flat_top_run(const Eigen::VectorXd& values, const BlockExtrema& extrema, double tolerance) {
  const Eigen::Index n = values.size();
  if (n == 0) return 0;
  const double extreme = extrema.abs_max();
  if (!(extreme > 0.0)) return 0;
  const double level = extreme * (1.0 - tolerance);
  int best = 0;
  int run = 0;
  double run_sign = 0.0;
  for (std::size_t b = 0; b < extrema.blocks(); ++b) {
    if (extrema.abs_max(b) < level) {
      run = 0;
      continue;
    }
    const auto start = static_cast<Eigen::Index>(b) * kScanBlock;
    for (Eigen::Index k = start; k < std::min(start + kScanBlock, n); ++k) {
      const double v = values[k];
      if (std::abs(v) < level) {
        run = 0;
        continue;
      }
      const double sign = v >= 0.0 ? 1.0 : -1.0;
      run = run == 0 || sign == run_sign ? run + 1 : 1;
      run_sign = sign;
      best = std::max(best, run);
    }
  }
  return best;
}

double tail_rms(const Eigen::Ref<const Eigen::VectorXd>& values, double fraction) {
  const Eigen::Index n = values.size();
  const Eigen::Index count = std::clamp<Eigen::Index>(
      static_cast<Eigen::Index>(std::ceil(fraction * static_cast<double>(n))), 1, n);
  return std::sqrt(values.tail(count).squaredNorm() / static_cast<double>(count));
}

}  // namespace

double force_spectrum_dip_ratio(const Eigen::VectorXd& force_n, double band_db, int padding) {
  if (force_n.size() < 8) return 1.0;
  padding = std::max(1, padding);
  // The padded FFT and its buffers are kept per thread (one per hit would be fresh memory each).
  const auto length = static_cast<int>(force_n.size() * padding);
  thread_local std::unique_ptr<RealFft> fft;
  thread_local Eigen::VectorXd magnitude;
  if (!fft || fft->size() != length) fft = std::make_unique<RealFft>(length);
  Eigen::Map<Eigen::VectorXd> padded(fft->input_buffer(), length);
  padded.head(force_n.size()) = force_n;
  padded.tail(length - force_n.size()).setZero();
  const std::complex<double>* spectrum = fft->transform_buffer();
  // Bins below the first unpadded bin are left out: a DC offset would dominate them.
  magnitude.resize(fft->bins() - padding);
  // |X_k| as sqrt(re^2 + im^2) (within an ulp of hypot), two bins at a time where SSE2 (part of
  // x86-64) is there: the same correctly rounded operations as the scalar loop.
  const double* bins_in = reinterpret_cast<const double*>(spectrum + padding);
  double* const out = magnitude.data();
  Eigen::Index k = 0;
#if defined(__SSE2__)
  for (; k + 1 < magnitude.size(); k += 2) {
    const __m128d a = _mm_loadu_pd(bins_in + 2 * k);
    const __m128d b = _mm_loadu_pd(bins_in + 2 * k + 2);
    const __m128d re = _mm_unpacklo_pd(a, b);
    const __m128d im = _mm_unpackhi_pd(a, b);
    _mm_storeu_pd(out + k, _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(re, re), _mm_mul_pd(im, im))));
  }
#endif
  for (; k < magnitude.size(); ++k) {
    const double re = bins_in[2 * k];
    const double im = bins_in[2 * k + 1];
    out[k] = std::sqrt(re * re + im * im);
  }
  const Eigen::Index bins = magnitude.size();
  const double reference = magnitude.head(std::min<Eigen::Index>(bins, 4)).maxCoeff();
  if (!(reference > 0.0)) return 1.0;
  const double floor = reference * std::pow(10.0, -band_db / 20.0);
  Eigen::Index last = 0;  // last bin still within the band
  for (Eigen::Index k = 0; k < bins; ++k) {
    if (magnitude[k] >= floor) last = k;
  }
  double dip = 1.0;
  double envelope = 0.0;  // max of |F| from k to `last`: the upper envelope seen from the right
  for (Eigen::Index k = last; k >= 0; --k) {
    envelope = std::max(envelope, magnitude[k]);
    dip = std::min(dip, magnitude[k] / envelope);
  }
  return dip;
}

HitQualityReport assess_hit(const ImpactRecord& record, const Eigen::VectorXd& force_n,
                            const Eigen::Ref<const Eigen::VectorXd>& response, double median_peak_n,
                            const HitQualityOptions& options) {
  thread_local BlockExtrema force, raw_force, raw_response;
  HitScans scans;
  scan_blocks(force_n.data(), force_n.size(), force);
  scans.force = &force;
  scans.raw_force = &force;
  if (&record.force != &force_n) {
    scan_blocks(record.force.data(), record.force.size(), raw_force);
    scans.raw_force = &raw_force;
  }
  scan_blocks(record.response.data(), record.response.size(), raw_response);
  scans.raw_response = &raw_response;
  scans.response_abs_max = response.size() > 0 ? response.cwiseAbs().maxCoeff() : 0.0;
  return assess_scanned_hit(record, force_n, response, median_peak_n, options, scans);
}

HitQualityReport assess_scanned_hit(const ImpactRecord& record, const Eigen::VectorXd& force_n,
                                    const Eigen::Ref<const Eigen::VectorXd>& response,
                                    double median_peak_n, const HitQualityOptions& options,
                                    const HitScans& scans) {
  HitQualityReport report;
  const Eigen::Index n = force_n.size();
  if (n == 0) {
    report.assessment = {false, "empty", 0.0};
    return report;
  }
  // The largest |force| from the block extrema, then the first sample attaining it (what a scan
  // keeping the first strict maximum finds).
  const double abs_max = scans.force->abs_max();
  const Eigen::Index peak_index =
      std::min(n - 1, first_abs_equal(force_n.data(), n, *scans.force, abs_max));
  const double sign = force_n[peak_index] >= 0.0 ? 1.0 : -1.0;
  const double peak = std::abs(force_n[peak_index]);
  report.peak_index = static_cast<int>(peak_index);
  report.assessment.peak_force_n = peak;
  const double fs = record.sample_rate_hz;

  // Trigger: first sample reaching 5 % of the peak (for the report).
  for (Eigen::Index k = 0; k < n; ++k) {
    if (std::abs(force_n[k]) >= 0.05 * peak) {
      report.trigger_index = static_cast<int>(k);
      break;
    }
  }

  // Time-domain second pulse: same sign as the main pulse, after the main pulse has ended.
  Eigen::Index end = peak_index;
  while (end < n && sign * force_n[end] >= options.pulse_end_fraction * peak) ++end;
  double second = 0.0;
  Eigen::Index second_index = end;
  if (end < n) {
    const SignedMax largest = signed_max_from(force_n.data(), n, *scans.force, sign, end);
    if (largest.value > 0.0) {
      second = largest.value;
      second_index = largest.index;
    }
  }
  report.second_pulse_ratio = peak > 0.0 ? second / peak : 0.0;
  report.second_pulse_delay_s =
      fs > 0.0 ? static_cast<double>(second_index - peak_index) / fs : 0.0;
  {
    const Eigen::Index begin = report.trigger_index;
    const Eigen::Index length = std::clamp<Eigen::Index>(
        static_cast<Eigen::Index>(std::ceil(options.spectral_window_s * fs)), 8, n - begin);
    thread_local Eigen::VectorXd segment;  // kept: a fresh one per hit is an allocation
    segment = force_n.segment(begin, length);
    if (begin > 0) segment.array() -= force_n.head(begin).mean();
    report.spectral_dip_ratio = force_spectrum_dip_ratio(segment, options.spectral_band_db, 8);
  }

  // Overload on the raw channels (the ranges are in channel units).
  report.force_clipped_samples =
      std::max(samples_at_rail(record.force, record.force_range, options.rail_tolerance),
               flat_top_run(record.force, *scans.raw_force, options.flat_top_tolerance));
  report.response_clipped_samples =
      std::max(samples_at_rail(record.response, record.response_range, options.rail_tolerance),
               flat_top_run(record.response, *scans.raw_response, options.flat_top_tolerance));

  const double force_tail = tail_rms(force_n, options.tail_fraction);
  report.force_snr = force_tail > 0.0 ? peak / force_tail : std::numeric_limits<double>::infinity();
  const double response_peak = scans.response_abs_max;
  report.response_tail_ratio =
      response_peak > 0.0 ? tail_rms(response, options.tail_fraction) / response_peak : 0.0;

  auto reject = [&report](const char* reason) {
    report.assessment.accepted = false;
    report.assessment.reason = reason;
  };
  if (report.force_clipped_samples >= options.min_clipped_samples ||
      report.response_clipped_samples >= options.min_clipped_samples) {
    reject("overload");
  } else if (report.second_pulse_ratio > options.double_hit_fraction ||
             report.spectral_dip_ratio < options.spectral_dip_ratio) {
    reject("double_hit");
  } else if ((options.min_peak_force_n > 0.0 && peak < options.min_peak_force_n) ||
             (median_peak_n > 0.0 && peak < options.min_fraction_of_median * median_peak_n) ||
             report.force_snr < options.min_force_snr) {
    reject("weak_hit");
  } else if (!(response_peak > 0.0)) {
    reject("no_response");
  } else if (report.response_tail_ratio > options.max_tail_ratio) {
    reject("not_decayed");
  }
  return report;
}

}  // namespace redmill
