#pragma once
// Pole estimation over a range of model orders: LSCE (least-squares complex exponential) and LSCF
// (least-squares complex frequency, common denominator, z-domain).
//
// Model order n is the degree of the denominator polynomial for both methods.
//  - LSCE works on the band alone: the band's N bins at f0 + k df are shifted to base band and
//    inverse-transformed into a complex impulse response sampled at the band's own interval
//    dt = 1 / (N df); f0 need not be a multiple of df (the shift removes it exactly). The
//    autoregression has complex coefficients, so order n gives up to n in-band poles.
//  - LSCF uses real coefficients and z = exp(-i omega dt), dt = 1 / (2 f_hi), so order n gives up
//    to n / 2 conjugate pairs. Its normal equations are reduced (numerator eliminated) and summed
//    over the FRFs: one common denominator.
// Several FRFs (columns of the band) share the poles in both methods.
#include <complex>
#include <string_view>
#include <vector>

#include "fitting/band.hpp"
#include "modal/error.hpp"

namespace redmill::fitting {

enum class PoleMethod { kLsce = 0, kLscf = 1 };
std::string_view to_string(PoleMethod method);  // "lsce", "lscf"

// A continuous-time pole s = -sigma + i omega_d (rad/s), upper half plane.
struct Pole {
  std::complex<double> s;
  double natural_frequency_hz() const;  // |s| / 2 pi
  double damped_frequency_hz() const;   // Im s / 2 pi
  double damping_ratio() const;         // -Re s / |s|
};

struct PoleSweepOptions {
  PoleMethod method = PoleMethod::kLsce;
  int min_order = 2;   // first model order of the sweep
  int max_order = 40;  // last model order of the sweep
  int order_step = 2;
  // Poles kept: 0 < zeta < max_damping_ratio and damped frequency inside the band.
  double max_damping_ratio = 0.5;
  // Also return every kept pole's residues from the estimator's own model (PoleSweep::residues),
  // which the stabilization diagram compares between orders instead of an LSFD per order.
  // fit_modes() sets it from StabilizationOptions::residue_source (true only for kModel).
  bool model_residues = true;
  // LSCE: solve every order from the Cholesky factor of the Hankel matrix's Gram matrix (built
  // in O(bins x order) from its shift structure). It falls back to the Householder QR of the
  // Hankel matrix itself when the Gram matrix is numerically singular (noise-free data). false:
  // always the QR (the reference, kept for the benchmark).
  bool lsce_gram = true;
  // Each order's polynomial roots (LSCE and LSCF) by Aberth-Ehrlich iteration started from the
  // previous order's roots (O(n^2) per sweep over the roots), falling back to the companion
  // matrix's Schur form where it does not converge. false: the Schur form at every order (the
  // reference, kept for the benchmark and the tests).
  bool warm_started_roots = true;

  Expected<void> validate() const;  // names the field and value at fault
};

struct PoleSweep {
  PoleMethod method = PoleMethod::kLsce;
  std::vector<int> orders;               // model orders, increasing
  std::vector<std::vector<Pole>> poles;  // physical in-band poles per order, by frequency
  // Per order, per pole of `poles`: its receptance residue on every FRF of the band, from the
  // estimator's own model (LSCE: the complex exponentials fitted to the impulse response; LSCF:
  // the numerator at the pole). Approximate (the model is not LSFD's), but cheap and consistent
  // between orders. Empty when PoleSweepOptions::model_residues is false.
  std::vector<std::vector<Eigen::VectorXcd>> residues;
  double dt_s = 0.0;  // sampling interval of the z-domain model
};

// Estimates the poles of every model order in the sweep. Fails if the band has fewer bins than
// the largest order needs.
Expected<PoleSweep> estimate_poles(const FrfBand& band, const PoleSweepOptions& options);

}  // namespace redmill::fitting
