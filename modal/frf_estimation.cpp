#include "modal/frf_estimation.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <memory>
#include <string>
#include <tuple>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "modal/constants.hpp"
#include "modal/internal/block_scan.hpp"
#include "modal/internal/real_fft.hpp"
#include "modal/internal/scanned_hit.hpp"

namespace redmill {
namespace {
std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

Expected<void> check_finite(const Eigen::VectorXd& values, const std::string& where) {
  // A NaN or inf makes the (vectorised) sum non-finite; the loop below then names the sample
  // (it also runs, and finds nothing, when finite values overflow the sum).
  if (std::isfinite(values.sum())) return {};
  for (Eigen::Index k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k])) {
      return fail(where + " sample " + std::to_string(k) + " is " + number(values[k]));
    }
  }
  return {};
}

// `out` = `values` moved by `shift` samples (positive: later), filled with zeros; `out` keeps its
// storage between calls.
void shift_into(const Eigen::VectorXd& values, Eigen::Index shift, Eigen::VectorXd& out) {
  const Eigen::Index n = values.size();
  out.resize(n);
  if (shift >= n || -shift >= n) {
    out.setZero();
  } else if (shift >= 0) {
    out.head(shift).setZero();
    out.tail(n - shift) = values.head(n - shift);
  } else {
    out.head(n + shift) = values.tail(n + shift);
    out.tail(-shift).setZero();
  }
}

struct FrfWorkspace {
  Eigen::Index n = -1;
  double fs = 0.0;
  double decay_per_s = -1.0;
  double force_window_fraction = -1.0;
  double force_window_taper_fraction = -1.0;
  Eigen::Index force_window_end = 0;  // the force window is zero from here on
  Eigen::VectorXd exp_window, force_window, response_windowed, force_shifted, response_shifted;
  Eigen::VectorXd gff, gxx, gfx_re, gfx_im;
  Eigen::VectorXcd gfx;
  // The output conversion factor per bin (frf_conversion_factor at each bin's omega), kept for
  // the grid it was made for.
  Eigen::Index factor_begin = -1, factor_count = -1;
  int factor_power = 0;
  Eigen::VectorXd factor_re, factor_im, bin_hz;
  // Block extrema of each record's SI force (made while checking it), of a shifted force, of a
  // raw force in volts and of the raw and shifted responses.
  std::vector<BlockExtrema> force_blocks;
  BlockExtrema shifted_force_blocks, raw_force_blocks, response_blocks, raw_response_blocks;
  std::unique_ptr<RealFft> force_fft, response_fft;  // each transforms in its own buffers
};

FrfWorkspace& workspace() {
  thread_local FrfWorkspace w;
  return w;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t m = values.size() / 2;
  return values.size() % 2 == 1 ? values[m] : 0.5 * (values[m - 1] + values[m]);
}

}  // namespace

Expected<void> FrfOptions::validate() const {
  if (!(force_window_fraction >= 0.0 && force_window_fraction <= 1.0)) {
    return fail("force_window_fraction " + number(force_window_fraction) +
                " must lie in [0, 1] (0: no force window)");
  }
  if (!(force_window_taper_fraction >= 0.0 && force_window_taper_fraction <= 1.0)) {
    return fail("force_window_taper_fraction " + number(force_window_taper_fraction) +
                " must lie in [0, 1]");
  }
  if (!(exp_window_final_value > 0.0 && exp_window_final_value <= 1.0)) {
    return fail("exp_window_final_value " + number(exp_window_final_value) +
                " must lie in (0, 1] (1: no exponential window)");
  }
  if (!(trigger_level_fraction > 0.0 && trigger_level_fraction <= 1.0)) {
    return fail("trigger_level_fraction " + number(trigger_level_fraction) + " must lie in (0, 1]");
  }
  if (pretrigger_samples < -1) {
    return fail("pretrigger_samples " + std::to_string(pretrigger_samples) +
                " must be -1 (the record's own) or >= 0");
  }
  if (!(max_frequency_hz >= 0.0) || !std::isfinite(max_frequency_hz)) {
    return fail("max_frequency_hz " + number(max_frequency_hz) + " must be >= 0 (0: Nyquist)");
  }
  return {};
}

std::complex<double> frf_conversion_factor(ResponseQuantity measured, FrfForm form, double omega,
                                           double sigma) {
  const int power = derivative_order(form) - derivative_order(measured);
  const std::complex<double> i_omega(sigma, omega);
  std::complex<double> factor(1.0, 0.0);
  for (int k = 0; k < std::abs(power); ++k) factor *= i_omega;
  if (power >= 0) return factor;
  // 1 / z = conj(z) / |z|^2 (the library's complex division guards against overflow at many
  // times the cost; |z| here is far from the double range).
  return std::conj(factor) / std::norm(factor);
}

Expected<FrfResult> estimate_frf(const std::vector<ImpactRecord>& records,
                                 const FrfOptions& options) {
  FrfResult result;
  if (auto ok = estimate_frf(records, options, result); !ok) return tl::unexpected(ok.error());
  return result;
}

Expected<void> estimate_frf(const std::vector<ImpactRecord>& records, const FrfOptions& options,
                            FrfResult& result) {
  if (auto valid = options.validate(); !valid) return tl::unexpected(valid.error());
  if (records.empty()) return fail("no records to estimate an FRF from");
  const ImpactRecord& first = records.front();
  const Eigen::Index n = first.force.size();
  const double fs = first.sample_rate_hz;

  // Input checks and conversion to SI.
  std::vector<Eigen::VectorXd> forces(records.size());
  std::vector<Eigen::VectorXd> responses(records.size());
  std::vector<double> peaks(records.size());
  std::vector<const Eigen::VectorXd*> force_si(records.size());
  std::vector<const Eigen::VectorXd*> response_si(records.size());
  FrfWorkspace& w = workspace();
  std::vector<BlockExtrema>& force_blocks = w.force_blocks;
  force_blocks.resize(records.size());
  for (std::size_t h = 0; h < records.size(); ++h) {
    const ImpactRecord& r = records[h];
    const std::string where = "record " + std::to_string(h);
    if (!(r.sample_rate_hz > 0.0) || !std::isfinite(r.sample_rate_hz)) {
      return fail(where + ": sample_rate_hz " + number(r.sample_rate_hz) + " must be positive");
    }
    if (r.force.size() != r.response.size()) {
      return fail(where + ": force has " + std::to_string(r.force.size()) +
                  " samples but response has " + std::to_string(r.response.size()));
    }
    if (r.force.size() < 4) {
      return fail(where + ": " + std::to_string(r.force.size()) + " samples (need at least 4)");
    }
    if (r.force.size() != n || r.sample_rate_hz != fs) {
      return fail(where + ": " + std::to_string(r.force.size()) + " samples at " +
                  number(r.sample_rate_hz) + " Hz, but record 0 has " + std::to_string(n) + " at " +
                  number(fs) + " Hz; hits averaged together must match");
    }
    if (r.response_quantity != first.response_quantity) {
      return fail(where + ": response quantity " + std::string(to_string(r.response_quantity)) +
                  " differs from record 0 (" + std::string(to_string(first.response_quantity)) +
                  ")");
    }
    // The force's finiteness check first (as every check, in the order the errors are named).
    // A force already in SI gets it from its one pass: the block extrema the peak and the hit
    // checks use, and the plain sum, not finite when a sample is not.
    bool scanned = false;
    if (r.force_unit == ChannelUnit::kVolt) {
      if (auto ok = check_finite(r.force, where + ": force"); !ok) {
        return tl::unexpected(ok.error());
      }
    } else {
      scanned = true;
      if (!std::isfinite(scan_blocks(r.force.data(), n, force_blocks[h]))) {
        if (auto ok = check_finite(r.force, where + ": force"); !ok) {
          return tl::unexpected(ok.error());
        }
      }
    }
    if (auto ok = check_finite(r.response, where + ": response"); !ok) {
      return tl::unexpected(ok.error());
    }
    double force_scale = 1.0;
    double response_scale = 1.0;
    if (r.force_unit == ChannelUnit::kVolt) {
      if (!(r.force_sensitivity_v_per_n > 0.0)) {
        return fail(where + ": force is in volts but force_sensitivity_v_per_n is " +
                    number(r.force_sensitivity_v_per_n));
      }
      force_scale = 1.0 / r.force_sensitivity_v_per_n;
    }
    if (r.response_unit == ChannelUnit::kVolt) {
      if (!(r.response_sensitivity_v_per_si > 0.0)) {
        return fail(where + ": response is in volts but response_sensitivity_v_per_si is " +
                    number(r.response_sensitivity_v_per_si));
      }
      response_scale = 1.0 / r.response_sensitivity_v_per_si;
    }
    // Records already in SI are used in place; only channels in volts are copied and scaled.
    force_si[h] = &r.force;
    response_si[h] = &r.response;
    if (force_scale != 1.0) {
      forces[h] = r.force * force_scale;
      force_si[h] = &forces[h];
    }
    if (response_scale != 1.0) {
      responses[h] = r.response * response_scale;
      response_si[h] = &responses[h];
    }
    if (!scanned) scan_blocks(force_si[h]->data(), n, force_blocks[h]);  // the scaled force
    peaks[h] = force_blocks[h].abs_max();
    if (!(peaks[h] > 0.0)) return fail(where + ": force is zero in every sample");
  }
  const double median_peak = median(peaks);

  // Windows.
  const double decay_per_s =
      options.exp_window_final_value < 1.0
          ? -std::log(options.exp_window_final_value) * fs / static_cast<double>(n - 1)
          : 0.0;
  // Buffers, windows and the FFT kept per thread between calls: campaign processing estimates
  // thousands of FRFs of one length, and fresh megabytes per call cost more in page faults than
  // the FFTs themselves.
  if (w.n != n || w.decay_per_s != decay_per_s || w.fs != fs) {
    w.factor_count = -1;  // the conversion factors belong to the old grid or window
    w.exp_window.resize(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      w.exp_window[k] = std::exp(-decay_per_s * static_cast<double>(k) / fs);
    }
  }
  if (w.n != n || w.force_window_fraction != options.force_window_fraction ||
      w.force_window_taper_fraction != options.force_window_taper_fraction) {
    w.force_window = Eigen::VectorXd::Ones(n);
    w.force_window_end = n;
    if (options.force_window_fraction > 0.0 && options.force_window_fraction < 1.0) {
      const auto kept = static_cast<Eigen::Index>(
          std::ceil(options.force_window_fraction * static_cast<double>(n)));
      const auto taper = static_cast<Eigen::Index>(
          std::round(options.force_window_taper_fraction * static_cast<double>(n)));
      for (Eigen::Index k = kept; k < n; ++k) {
        const Eigen::Index j = k - kept + 1;  // 1 ... taper inside the taper
        w.force_window[k] = j <= taper ? 0.5 * (1.0 + std::cos(kPi * static_cast<double>(j) /
                                                               static_cast<double>(taper + 1)))
                                       : 0.0;
      }
      w.force_window_end = std::min(n, kept + taper);
    }
  }
  if (w.n != n) {
    w.force_fft = std::make_unique<RealFft>(static_cast<int>(n));
    w.response_fft = std::make_unique<RealFft>(static_cast<int>(n));
  }
  w.n = n;
  w.fs = fs;
  w.decay_per_s = decay_per_s;
  w.force_window_fraction = options.force_window_fraction;
  w.force_window_taper_fraction = options.force_window_taper_fraction;
  const Eigen::VectorXd& exp_window = w.exp_window;
  const Eigen::VectorXd& force_window = w.force_window;
  RealFft& force_fft = *w.force_fft;
  RealFft& response_fft = *w.response_fft;

  // Every field of `result` is written below (its vectors resized in place: the same size as
  // the last call's keeps their storage).
  result.hits.resize(records.size());
  result.accepted = 0;
  result.message.clear();
  const Eigen::Index bins = n / 2 + 1;
  Eigen::VectorXd& gff = w.gff;
  Eigen::VectorXd& gxx = w.gxx;
  Eigen::VectorXd& gfx_re = w.gfx_re;
  Eigen::VectorXd& gfx_im = w.gfx_im;
  gff.setZero(bins);
  gxx.setZero(bins);
  gfx_re.setZero(bins);
  gfx_im.setZero(bins);
  // The windowed response is written straight into its FFT's input buffer (FFTW's r2c keeps its
  // input), where the hit checks read it too.
  Eigen::Map<Eigen::VectorXd> response_windowed(response_fft.input_buffer(), n);
  Eigen::VectorXd& force_shifted = w.force_shifted;
  Eigen::VectorXd& response_shifted = w.response_shifted;
  for (std::size_t h = 0; h < records.size(); ++h) {
    const ImpactRecord& r = records[h];
    const Eigen::VectorXd* force_in = force_si[h];
    const Eigen::VectorXd* response_in = response_si[h];
    HitScans scans;
    scans.force = &force_blocks[h];
    if (options.align_trigger) {
      const int target =
          options.pretrigger_samples >= 0 ? options.pretrigger_samples : r.pretrigger_samples;
      if (target > 0 || options.pretrigger_samples == 0) {
        Eigen::Index trigger = 0;
        const double level = options.trigger_level_fraction * peaks[h];
        while (trigger < n && std::abs((*force_in)[trigger]) < level) ++trigger;
        const Eigen::Index shift = static_cast<Eigen::Index>(target) - trigger;
        if (shift != 0) {
          shift_into(*force_in, shift, force_shifted);
          shift_into(*response_in, shift, response_shifted);
          force_in = &force_shifted;
          response_in = &response_shifted;
          scan_blocks(force_shifted.data(), n, w.shifted_force_blocks);
          scans.force = &w.shifted_force_blocks;
        }
      }
    }
    const Eigen::VectorXd& force = *force_in;
    const Eigen::VectorXd& response = *response_in;
    // The raw channels' block extrema (the overload checks read the raw records): the ones just
    // made when the record is in SI and not shifted, else a pass of their own.
    scans.raw_force = &force_blocks[h];
    if (force_si[h] != &r.force) {
      scan_blocks(r.force.data(), n, w.raw_force_blocks);
      scans.raw_force = &w.raw_force_blocks;
    }
    // The windowed response, its peak and the block extrema of the response read, in one pass.
    scans.response_abs_max = window_and_scan(response.data(), exp_window.data(), n,
                                             response_windowed.data(), w.response_blocks);
    scans.raw_response = &w.response_blocks;
    if (response_in != &r.response) {
      scan_blocks(r.response.data(), n, w.raw_response_blocks);
      scans.raw_response = &w.raw_response_blocks;
    }
    HitQualityReport report =
        assess_scanned_hit(r, force, response_windowed, records.size() > 1 ? median_peak : 0.0,
                           options.quality, scans);
    if (!options.reject_bad_hits && !report.assessment.accepted) {
      report.assessment.reason += " (averaged anyway)";
    }
    const bool use = report.assessment.accepted || !options.reject_bad_hits;
    result.hits[h] = report;
    if (!use) continue;
    ++result.accepted;
    // The windowed force straight into the FFT's buffer (no temporary of the record's length),
    // computed only where the force window is not zero.
    const Eigen::Index window_end = w.force_window_end;
    Eigen::Map<Eigen::VectorXd> force_buffer(force_fft.input_buffer(), n);
    force_buffer.head(window_end) = force.head(window_end)
                                        .cwiseProduct(force_window.head(window_end))
                                        .cwiseProduct(exp_window.head(window_end));
    force_buffer.tail(n - window_end).setZero();
    // Both spectra read in place from the plans' output buffers, accumulated in one pass over
    // split real / imaginary arrays (G_fx = conj(F) X).
    const double* f = reinterpret_cast<const double*>(force_fft.transform_buffer());
    const double* x = reinterpret_cast<const double*>(response_fft.transform_buffer());
    double* const gff_out = gff.data();
    double* const gxx_out = gxx.data();
    double* const gfx_re_out = gfx_re.data();
    double* const gfx_im_out = gfx_im.data();
    Eigen::Index k = 0;
#if defined(__SSE2__)
    // Two bins at a time (SSE2 is part of x86-64): the interleaved spectra split into real and
    // imaginary lanes, then the same operations in the same order as the scalar loop below.
    for (; k + 1 < bins; k += 2) {
      const __m128d f0 = _mm_loadu_pd(f + 2 * k);
      const __m128d f1 = _mm_loadu_pd(f + 2 * k + 2);
      const __m128d x0 = _mm_loadu_pd(x + 2 * k);
      const __m128d x1 = _mm_loadu_pd(x + 2 * k + 2);
      const __m128d fr = _mm_unpacklo_pd(f0, f1);
      const __m128d fi = _mm_unpackhi_pd(f0, f1);
      const __m128d xr = _mm_unpacklo_pd(x0, x1);
      const __m128d xi = _mm_unpackhi_pd(x0, x1);
      const auto add = [](double* out, __m128d term) {
        _mm_storeu_pd(out, _mm_add_pd(_mm_loadu_pd(out), term));
      };
      add(gff_out + k, _mm_add_pd(_mm_mul_pd(fr, fr), _mm_mul_pd(fi, fi)));
      add(gxx_out + k, _mm_add_pd(_mm_mul_pd(xr, xr), _mm_mul_pd(xi, xi)));
      add(gfx_re_out + k, _mm_add_pd(_mm_mul_pd(fr, xr), _mm_mul_pd(fi, xi)));
      add(gfx_im_out + k, _mm_sub_pd(_mm_mul_pd(fr, xi), _mm_mul_pd(fi, xr)));
    }
#endif
    for (; k < bins; ++k) {
      const double fr = f[2 * k];
      const double fi = f[2 * k + 1];
      const double xr = x[2 * k];
      const double xi = x[2 * k + 1];
      gff_out[k] += fr * fr + fi * fi;
      gxx_out[k] += xr * xr + xi * xi;
      gfx_re_out[k] += fr * xr + fi * xi;
      gfx_im_out[k] += fr * xi - fi * xr;
    }
  }
  Eigen::VectorXcd& gfx = w.gfx;  // complex G_fx for the H2 and Hv estimators only
  if (options.estimator != FrfEstimator::kH1) {
    gfx.resize(bins);
    gfx.real() = gfx_re;
    gfx.imag() = gfx_im;
  }

  Frf& frf = result.frf;
  frf.form = options.form;
  frf.estimator = options.estimator;
  frf.excitation_direction = first.excitation_direction;
  frf.response_direction = first.response_direction;
  frf.windows.force_window_fraction = options.force_window_fraction;
  frf.windows.exp_window_final_value = options.exp_window_final_value;
  frf.windows.exp_window_decay_per_s = decay_per_s;
  frf.averages = result.accepted;
  if (result.accepted == 0) {
    frf.f_hz.resize(0);
    frf.values.resize(0);
    frf.coherence.resize(0);
    result.message = "no hit accepted:";
    for (std::size_t h = 0; h < result.hits.size(); ++h) {
      result.message += " record " + std::to_string(h) + " " + result.hits[h].assessment.reason +
                        (h + 1 < result.hits.size() ? "," : "");
    }
    return {};
  }

  Eigen::Index last = bins - 1;
  if (options.max_frequency_hz > 0.0) {
    last = std::min<Eigen::Index>(
        last, static_cast<Eigen::Index>(
                  std::floor(options.max_frequency_hz * static_cast<double>(n) / fs + 1e-9)));
  }
  const bool divides = derivative_order(options.form) < derivative_order(first.response_quantity);
  const Eigen::Index begin = divides ? 1 : 0;
  const Eigen::Index count = std::max<Eigen::Index>(0, last - begin + 1);
  const int power = derivative_order(options.form) - derivative_order(first.response_quantity);
  // frf_conversion_factor per bin with its power hoisted out of the loop, written out in real
  // arithmetic (the same operations as the std::complex ones, without their NaN-recovery
  // branches); kept in the workspace for the next FRF on the same grid.
  const double sigma = decay_per_s;
  const auto bin_hz = [&](Eigen::Index k) {
    return static_cast<double>(k) * fs / static_cast<double>(n);
  };
  if (w.factor_begin != begin || w.factor_count != count || w.factor_power != power) {
    w.factor_re.resize(count);
    w.factor_im.resize(count);
    w.bin_hz.resize(count);
    for (Eigen::Index j = 0; j < count; ++j) {
      w.bin_hz[j] = bin_hz(begin + j);
      const double omega = 2.0 * kPi * w.bin_hz[j];
      double factor_re = 1.0;
      double factor_im = 0.0;
      for (int p = 0; p < std::abs(power); ++p) {
        const double re = factor_re * sigma - factor_im * omega;
        factor_im = factor_re * omega + factor_im * sigma;
        factor_re = re;
      }
      if (power < 0) {
        const double norm = factor_re * factor_re + factor_im * factor_im;
        factor_re = factor_re / norm;
        factor_im = -factor_im / norm;
      }
      w.factor_re[j] = factor_re;
      w.factor_im[j] = factor_im;
    }
    w.factor_begin = begin;
    w.factor_count = count;
    w.factor_power = power;
  }
  const double* const factor_re = w.factor_re.data();
  const double* const factor_im = w.factor_im.data();
  const double* const g_ff = gff.data() + begin;
  const double* const g_xx = gxx.data() + begin;
  const double* const g_re = gfx_re.data() + begin;
  const double* const g_im = gfx_im.data() + begin;
  // The estimate at output bin j (the operations of the loops below, in the same order).
  const auto value_at = [&](Eigen::Index j) {
    std::complex<double> h;
    if (options.estimator == FrfEstimator::kH1) {
      h = {g_re[j] / g_ff[j], g_im[j] / g_ff[j]};
    } else if (options.estimator == FrfEstimator::kH2) {
      h = gxx[begin + j] / std::conj(gfx[begin + j]);
    } else {
      // Hv, total least squares; the two algebraically equal forms avoid the cancellation in
      // d + root when d < 0.
      const Eigen::Index k = begin + j;
      const double d = gxx[k] - gff[k];
      const double root = std::sqrt(d * d + 4.0 * std::norm(gfx[k]));
      h = d > 0.0 ? (d + root) / (2.0 * std::conj(gfx[k])) : 2.0 * gfx[k] / (root - d);
    }
    return std::complex<double>(h.real() * factor_re[j] - h.imag() * factor_im[j],
                                h.real() * factor_im[j] + h.imag() * factor_re[j]);
  };
  // A bin where the estimator's denominator vanishes (no force energy: G_ff = 0 for H1, G_fx = 0
  // for H2 / Hv; with an even record a band-limited pulse can have none at Nyquist) gives 0 / 0 =
  // NaN. Such bins at the top of the grid are dropped, so the grid stays uniform and every value
  // is finite; an FRF with undefined bins inside its band is left for the fitter to report. They
  // are found before the output is sized, so a caller's storage of the same size is kept.
  Eigen::Index kept = count;
  while (kept > 0 && !std::isfinite(std::abs(value_at(kept - 1)))) --kept;
  frf.f_hz.resize(kept);
  frf.values.resize(kept);
  frf.coherence.resize(kept);
  double* const values = reinterpret_cast<double*>(frf.values.data());
  double* const f_hz = frf.f_hz.data();
  double* const coherence = frf.coherence.data();
  std::copy(w.bin_hz.data(), w.bin_hz.data() + kept, f_hz);
  for (Eigen::Index j = 0; j < kept; ++j) {
    const double denominator = g_ff[j] * g_xx[j];
    const double gfx_norm = g_re[j] * g_re[j] + g_im[j] * g_im[j];
    const double ratio = gfx_norm / denominator;  // min(1, ratio) written as a select
    coherence[j] = denominator > 0.0 ? (ratio < 1.0 ? ratio : 1.0) : 0.0;
  }
  if (options.estimator == FrfEstimator::kH1) {
    // Split arrays in, one straight loop: the compiler vectorises it for the baseline ISA.
    for (Eigen::Index j = 0; j < kept; ++j) {
      const double h_re = g_re[j] / g_ff[j];
      const double h_im = g_im[j] / g_ff[j];
      values[2 * j] = h_re * factor_re[j] - h_im * factor_im[j];
      values[2 * j + 1] = h_re * factor_im[j] + h_im * factor_re[j];
    }
  } else {
    for (Eigen::Index j = 0; j < kept; ++j) {
      const std::complex<double> value = value_at(j);
      values[2 * j] = value.real();
      values[2 * j + 1] = value.imag();
    }
  }
  return {};
}

Expected<FrfResult> estimate_posture_frf(const Campaign& campaign, int posture_index,
                                         Direction direction, const FrfOptions& options) {
  return estimate_posture_frf(campaign, posture_index, direction, direction, options);
}

Expected<FrfResult> estimate_posture_frf(const Campaign& campaign, int posture_index,
                                         Direction excitation, Direction response,
                                         const FrfOptions& options) {
  if (posture_index < 0 || posture_index >= static_cast<int>(campaign.postures.size())) {
    return fail("posture index " + std::to_string(posture_index) +
                " is not a posture (campaign has " + std::to_string(campaign.postures.size()) +
                ")");
  }
  std::vector<ImpactRecord> hits;
  std::vector<std::size_t> indices;
  for (std::size_t k = 0; k < campaign.records.size(); ++k) {
    const ImpactRecord& r = campaign.records[k];
    if (r.posture_index == posture_index && r.excitation_direction == excitation &&
        r.response_direction == response) {
      hits.push_back(r);
      indices.push_back(k);
    }
  }
  if (hits.empty()) {
    return fail("posture index " + std::to_string(posture_index) + " has no records in direction " +
                std::string(to_string(excitation)) +
                (excitation == response ? std::string()
                                        : " with response " + std::string(to_string(response))));
  }
  auto result = estimate_frf(hits, options);
  if (!result) {
    // Name the record by its index in the campaign, not by its position among the hits.
    std::string message = result.error().message;
    if (message.rfind("record ", 0) == 0) {
      const std::size_t space = message.find_first_of(":", 7);
      const std::size_t local = std::stoul(message.substr(7, space - 7));
      message = "record " + std::to_string(indices[local]) + message.substr(space);
    }
    return fail(
        "posture index " + std::to_string(posture_index) + " direction " +
        std::string(to_string(excitation)) +
        (excitation == response ? std::string() : " response " + std::string(to_string(response))) +
        ": " + message);
  }
  return result;
}

Expected<CampaignFrfSummary> estimate_campaign_frfs(Campaign& campaign, const FrfOptions& options,
                                                    const ProgressCallback& progress) {
  CampaignFrfSummary summary;
  std::vector<HitAssessment> assessments(campaign.records.size());
  std::vector<PostureFrf> frfs;
  constexpr Direction kAxes[3] = {Direction::kX, Direction::kY, Direction::kZ};
  // (posture, excitation, hit_index) -> the assessment of the hit's driving-point record.
  std::map<std::tuple<int, int, int>, HitAssessment> hit_verdicts;
  const std::size_t total = campaign.postures.size() * 9;
  std::size_t done = 0;
  for (int p = 0; p < static_cast<int>(campaign.postures.size()); ++p) {
    for (Direction d : kAxes) {
      // The driving point first, then the cross FRFs of the same hits (x -> y, x -> z, ...).
      for (Direction response :
           {d, kAxes[(static_cast<int>(d) + 1) % 3], kAxes[(static_cast<int>(d) + 2) % 3]}) {
        ++done;
        std::vector<std::size_t> indices;
        for (std::size_t k = 0; k < campaign.records.size(); ++k) {
          const ImpactRecord& r = campaign.records[k];
          if (r.posture_index == p && r.excitation_direction == d &&
              r.response_direction == response) {
            indices.push_back(k);
          }
        }
        if (indices.empty()) continue;
        const std::string pair =
            "posture " + std::to_string(p) + " " + std::string(to_string(d)) +
            (response == d ? std::string() : "->" + std::string(to_string(response)));
        if (!report(progress, {pair, done, total})) {
          summary.cancelled = true;
          return summary;
        }
        // A cross channel follows the verdict on its hit's driving-point record (a channel that
        // barely moves cannot show whether the hit was clean: noise never decays); hits without
        // a driving-point record are assessed on their own channel.
        std::vector<std::size_t> averaged;
        bool follows_driving_point = false;
        if (response != d) {
          for (std::size_t k : indices) {
            const auto verdict =
                hit_verdicts.find({p, static_cast<int>(d), campaign.records[k].hit_index});
            if (verdict == hit_verdicts.end()) {
              averaged.clear();
              follows_driving_point = false;
              break;
            }
            follows_driving_point = true;
            assessments[k] = verdict->second;
            summary.hits_rejected += verdict->second.accepted ? 0 : 1;
            if (verdict->second.accepted || !options.reject_bad_hits) averaged.push_back(k);
          }
        }
        Expected<FrfResult> result = fail("");
        if (follows_driving_point) {
          if (averaged.empty()) {
            summary.skipped.push_back(pair + ": every hit rejected at the driving point");
            continue;
          }
          std::vector<ImpactRecord> hits;
          for (std::size_t k : averaged) hits.push_back(campaign.records[k]);
          FrfOptions keep = options;
          keep.reject_bad_hits = false;
          result = estimate_frf(hits, keep);
          if (!result) return fail(pair + ": " + result.error().message);
        } else {
          result = estimate_posture_frf(campaign, p, d, response, options);
          if (!result) return tl::unexpected(result.error());
          for (std::size_t j = 0; j < indices.size(); ++j) {
            assessments[indices[j]] = result->hits[j].assessment;
            summary.hits_rejected += result->hits[j].assessment.accepted ? 0 : 1;
            if (response == d) {
              hit_verdicts[{p, static_cast<int>(d), campaign.records[indices[j]].hit_index}] =
                  result->hits[j].assessment;
            }
          }
        }
        if (!result->ok()) {
          summary.skipped.push_back(pair + ": " + result->message);
          continue;
        }
        frfs.push_back({p, std::move(result->frf)});
      }
    }
  }
  campaign.frfs = std::move(frfs);
  campaign.hit_assessments = std::move(assessments);
  summary.frfs = static_cast<int>(campaign.frfs.size());
  return summary;
}

}  // namespace redmill
