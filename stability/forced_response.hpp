#pragma once
// Periodic steady-state forced response x_d(t) of the tool tip to the stationary cutting force
// f0(t) (Liu et al. 2024, Eqs. 31-33): M x_d'' + C x_d' + K x_d = f0(t).
//
// On a periodic steady state of the regenerative equation the delayed term a_p H(t) [x(t) -
// x(t - T)] vanishes (x has the tooth period T), so x_d is the stable cut's motion: each harmonic
// of f0 at k omega_T (omega_T = 2 pi / T) is multiplied by the tool-tip receptance at k omega_T,
//   X_k = H(k omega_T) F_k,   f0(t) = sum_k F_k exp(i k omega_T t),  x_d(t) = sum_k X_k exp(...).
// The receptance comes either from the job's modes (modal superposition, driving point, unit mode
// shapes: H_d(w) = sum_r 1 / (k_r - m_r w^2 + i c_r w), c_r = 2 zeta_r sqrt(k_r m_r)) or directly
// from sampled FRFs (measured or IDW-predicted), interpolated on their frequency grid.
//
// Force harmonics. Without runout they are exact: a straight flute's force is a trigonometric
// polynomial on the engagement arc, whose Fourier integrals have a closed form; a helical flute is
// the average of its axial slices, each a phase-shifted copy. With runout (per-tooth radius
// offsets) the chip of tooth j is min over m = 1..N of (m f_z sin(phi) + dR_j - dR_{j-m}), at
// least 0; the force then has the spindle period N T and its harmonics come from an FFT of the
// sampled force. The regenerative coupling of the tooth-to-tooth differences that runout causes is
// neglected, as in the paper's Eq. 31.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "modal/campaign.hpp"
#include "modal/error.hpp"
#include "stability/milling_model.hpp"

namespace redmill::stability {

// Tool runout: tooth j (0-based) cuts at radius R + dR_j with
//   dR_j = radius_offsets_m[j] + eccentricity_m cos(2 pi j / N - phase_rad)
// (missing offsets count as 0). An eccentricity e at angle `phase_rad` from tooth 0 (in the tool's
// rotating frame) is a parallel offset of the tool axis from the spindle axis.
struct Runout {
  std::vector<double> radius_offsets_m;
  double eccentricity_m = 0.0;
  double phase_rad = 0.0;
};

// dR_j for j = 0..teeth-1.
std::vector<double> tooth_radius_offsets(const Runout& runout, int teeth);
bool has_runout(const Runout& runout, int teeth);

// Stationary force with runout (N): the sum over teeth (and axial slices) of the force on the
// chip above; equals stationary_force() of milling_model.hpp without runout.
Eigen::Vector2d stationary_force_with_runout(const MillingJob& job,
                                             const std::vector<double>& radius_offsets_m,
                                             double t_s);

// Tool-tip receptance FRFs (m/N) sampled on a frequency grid; an empty f_hz is a rigid direction.
// Between grid points the real and imaginary parts are interpolated linearly; below the first
// grid frequency the first value is used (a receptance is flat well below its first mode); above
// the last grid frequency the harmonic is dropped (counted in SteadyState::harmonics_dropped).
// Cross FRFs (xy: x response to a y force; yx: y response to an x force) make the receptance a
// full 2 x 2 matrix, X_k = H(k omega_T) F_k; one of them alone stands for both (reciprocity,
// H_xy = H_yx). Without them the directions are uncoupled.
struct SampledToolTipFrf {
  Frf xx;
  Frf yy;
  Frf xy{};
  Frf yx{};
  bool has_cross_terms() const { return xy.f_hz.size() > 0 || yx.f_hz.size() > 0; }
};

struct ForcedResponseOptions {
  // Samples of x_d per tooth period (the FFT length is this times the periods in the steady
  // state: 1 without runout, N with runout). Must be >= 8.
  int samples_per_tooth_period = 256;
  // Highest harmonic of the tooth-passing frequency kept (0 = samples_per_tooth_period / 2 - 1).
  int harmonics = 0;
  Runout runout;
  // false: take the force harmonics from an FFT of the sampled force even without runout (a
  // cross-check of the closed form; the sampled force has kinks, so it aliases slightly).
  bool exact_force_harmonics = true;
  // Sampled force: it is sampled this many times finer than x_d and transformed at that length,
  // of which only the kept harmonics are used (less aliasing). Must be >= 1.
  int force_oversampling = 4;
};

Expected<void> check(const ForcedResponseOptions& options);

// The periodic steady state over one period (T, or the spindle period N T with runout).
struct SteadyState {
  double period_s = 0.0;        // period of the steady state
  double tooth_period_s = 0.0;  // T = 60 / (N Omega)
  int tooth_periods = 1;        // period_s / tooth_period_s: 1, or N with runout
  double base_omega = 0.0;      // 2 pi / period_s (rad/s); harmonic k is at k base_omega
  // Samples at t_i = i period_s / samples(), i = 0..samples()-1 (columns: x feed, y normal).
  Eigen::Matrix2Xd displacement_m;
  Eigen::Matrix2Xd velocity_m_per_s;
  // Complex amplitudes for k = 0..harmonics: f(t) = F_0 + 2 Re sum_{k>=1} F_k exp(i k w t).
  Eigen::Matrix2Xcd force_harmonics_n;
  Eigen::Matrix2Xcd displacement_harmonics_m;
  int harmonics_dropped = 0;  // sampled FRF: harmonics above the FRF's band (set to 0)

  int samples() const { return static_cast<int>(displacement_m.cols()); }
  Eigen::Vector2d mean_force_n() const;
  Eigen::Vector2d mean_displacement_m() const;
  // x_d(t) for any t (periodic), cubic Hermite between samples (error ~ (w dt)^4 / 384).
  Eigen::Vector2d displacement_at(double t_s) const;
  // x_d and x_d' at t (same interpolation, derivative of the Hermite cubic).
  void state_at(double t_s, Eigen::Vector2d& x, Eigen::Vector2d& v) const;
  // Exact Fourier sum at t (slow; for checks).
  Eigen::Vector2d displacement_from_harmonics(double t_s) const;
};

// FFT plans and buffers for one size, reused across calls (one per thread).
class ForcedResponseWorkspace {
 public:
  ForcedResponseWorkspace();
  ~ForcedResponseWorkspace();
  ForcedResponseWorkspace(ForcedResponseWorkspace&&) noexcept;
  ForcedResponseWorkspace& operator=(ForcedResponseWorkspace&&) noexcept;
  ForcedResponseWorkspace(const ForcedResponseWorkspace&) = delete;
  ForcedResponseWorkspace& operator=(const ForcedResponseWorkspace&) = delete;

  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// Exact Fourier coefficients F_k (k = 0..harmonics) of the stationary force over one tooth period
// (no runout), in the convention of SteadyState::force_harmonics_n. `job` must be validated.
Eigen::Matrix2Xcd stationary_force_harmonics(const MillingJob& job, int harmonics);

// Tool-tip receptance of the job's modes in one direction at omega (rad/s); 0 for a rigid one.
std::complex<double> modal_receptance(const std::vector<Mode>& modes, double omega);

// Steady state from the job's modes. The job is validated (errors name the key).
Expected<SteadyState> forced_response(const MillingJob& job,
                                      const ForcedResponseOptions& options = {});
// The same into `out`, reusing `workspace` and out's storage (no allocation once sized).
Expected<void> forced_response(const MillingJob& job, const ForcedResponseOptions& options,
                               ForcedResponseWorkspace& workspace, SteadyState& out);

// Steady state from sampled FRFs (the job's modes are ignored); with cross FRFs, the full matrix.
Expected<SteadyState> forced_response(const MillingJob& job, const SampledToolTipFrf& frf,
                                      const ForcedResponseOptions& options = {});
Expected<void> forced_response(const MillingJob& job, const SampledToolTipFrf& frf,
                               const ForcedResponseOptions& options,
                               ForcedResponseWorkspace& workspace, SteadyState& out);

// The FRF as a receptance, bin by bin: a mobility divided by i omega, an accelerance by
// -omega^2 (a 0 Hz bin of those is dropped: it has no receptance); a receptance as it is.
Frf receptance_of(const Frf& frf);

// Receptance interpolated on a sampled FRF (rules above); `inside` tells whether f was in band.
std::complex<double> interpolate_receptance(const Frf& frf, double f_hz, bool* inside = nullptr);

}  // namespace redmill::stability
