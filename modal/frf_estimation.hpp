#pragma once
// FRF estimation from impact-hammer records (docs/frf.md).
//
// Per hit: channels to SI (volts / sensitivity), trigger alignment, force window, exponential
// window, hit-quality checks, FFT (FFTW, FFTW_ESTIMATE plans: reproducible). Over the accepted
// hits: auto- and cross-spectra summed, the H1, H2 or Hv estimate and the coherence, then the
// conversion from the measured response quantity to the requested form.
//
// Windows. The force window keeps the force over the first `force_window_fraction` of the record
// (optionally with a half-cosine taper after it) and zeroes the rest. The exponential window
// w[n] = final^(n / (N - 1)) = exp(-sigma t_n), sigma = -ln(final) fs / (N - 1), multiplies BOTH
// channels (the force pulse is short, so for the force it is nearly 1). The windowed FRF is the
// plain ratio of the windowed spectra, with no renormalisation by the window sum. Because
// x[n] w[n] = sum_k (h[k] w[k]) (f[n-k] w[n-k]), the windowed FRF is exactly the FRF of the
// impulse response h(t) exp(-sigma t): every pole s_r moves to s_r - sigma (the damping ratio
// rises), the residues are unchanged. sigma is stored in Frf::windows.exp_window_decay_per_s so
// the fitting can add it back to each pole's real part.
#include <string>
#include <vector>

#include "modal/campaign.hpp"
#include "modal/error.hpp"
#include "modal/hit_quality.hpp"
#include "modal/progress.hpp"

namespace redmill {

struct FrfOptions {
  FrfEstimator estimator = FrfEstimator::kH1;
  FrfForm form = FrfForm::kReceptance;  // output form

  // Force window: 0 = none; else keep the first fraction of the record, in (0, 1].
  double force_window_fraction = 0.0;
  // Half-cosine taper after the kept part, as a fraction of the record (0: rectangular).
  double force_window_taper_fraction = 0.0;
  // Exponential window: value at the last sample, in (0, 1]; 1 = none.
  double exp_window_final_value = 1.0;

  // Trigger alignment: the first sample where |force| reaches `trigger_level_fraction` of its
  // peak is moved to sample `pretrigger_samples` (-1: the record's own pretrigger_samples; when
  // that is 0 as well the record is not shifted). Samples shifted in are zeros.
  bool align_trigger = true;
  double trigger_level_fraction = 0.05;
  int pretrigger_samples = -1;

  // Hit-quality checks; with `reject_bad_hits` false every hit is averaged (and still assessed).
  HitQualityOptions quality;
  bool reject_bad_hits = true;

  // Upper end of the output band (0: Nyquist).
  double max_frequency_hz = 0.0;

  // Explains the first invalid field ("force_window_fraction 1.5 must lie in [0, 1]").
  Expected<void> validate() const;
};

struct FrfResult {
  // The averaged FRF on f_k = k fs / N, k = 0 ... (Nyquist or max_frequency_hz). The 0 Hz bin is
  // left out when the conversion divides by i omega (e.g. acceleration to receptance).
  Frf frf;
  std::vector<HitQualityReport> hits;  // one per input record, in input order
  int accepted = 0;
  std::string message;  // "" on success; why there is no FRF ("no hit accepted: ...")
  bool ok() const { return accepted > 0; }
};

// Estimates one FRF from the hits of one excitation / response pair. Fails (Expected) on invalid
// input: no records, different lengths or sampling rates, NaN or infinite samples, zero force,
// missing sensitivities. Every error names the record by its position.
Expected<FrfResult> estimate_frf(const std::vector<ImpactRecord>& records,
                                 const FrfOptions& options = {});
// The same estimate written into `out`, for repeated estimation: every field of `out` is
// overwritten (nothing of a previous result survives), and its vectors are resized in place, so
// an `out` reused for FRFs of the same length and band keeps its storage instead of allocating
// about 16 bytes per bin (400 kB for a 25 600-sample record) per call. Gives bit for bit what
// the returning overload gives (that one calls this). On error `out` is left in an unspecified
// but valid state.
Expected<void> estimate_frf(const std::vector<ImpactRecord>& records, const FrfOptions& options,
                            FrfResult& out);

// Conversion factor from a measured response quantity to an FRF form at omega (rad/s):
// (sigma + i omega)^(p_form - p_quantity) with p = 0 for displacement / receptance, 1 for
// velocity / mobility, 2 for acceleration / accelerance. sigma is the exponential window's decay
// rate (0 without one): the windowed spectra sample the Laplace transforms at s = sigma + i omega,
// so this is the factor that keeps "poles shift by -sigma, residues unchanged" exact in every
// form (with i omega alone the residues would be off by about p sigma / omega).
std::complex<double> frf_conversion_factor(ResponseQuantity measured, FrfForm form, double omega,
                                           double sigma = 0.0);

// Campaign processing (what `redmill campaign process` calls). Estimates the FRF of one posture
// and excitation direction from the campaign's records (response direction = excitation
// direction: driving point), leaving the campaign unchanged.
Expected<FrfResult> estimate_posture_frf(const Campaign& campaign, int posture_index,
                                         Direction direction, const FrfOptions& options = {});
// The FRF from excitation to response direction (a cross FRF when they differ) of one posture,
// from the records with that excitation and response direction (the response channels of
// multi-channel hits).
Expected<FrfResult> estimate_posture_frf(const Campaign& campaign, int posture_index,
                                         Direction excitation, Direction response,
                                         const FrfOptions& options = {});

struct CampaignFrfSummary {
  int frfs = 0;  // FRFs written into campaign.frfs
  int hits_rejected = 0;
  std::vector<std::string> skipped;  // "posture 3 y: no hit accepted: ..."
  bool cancelled = false;
};

// Estimates the FRF of every (posture, excitation, response direction) that has records: the
// driving point of each excitation direction, followed by its cross FRFs (in the order x, y, z
// after it). Replaces campaign.frfs with them and sets campaign.hit_assessments (one per record).
// A cross FRF's hits take the assessment of their hit's driving-point record (same posture,
// excitation and hit_index) when there is one. A triple whose hits are all rejected gets no FRF
// and is listed in `skipped`.
Expected<CampaignFrfSummary> estimate_campaign_frfs(Campaign& campaign,
                                                    const FrfOptions& options = {},
                                                    const ProgressCallback& progress = {});

}  // namespace redmill
