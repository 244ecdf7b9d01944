#pragma once
// Semi-discretization (SDM) of the milling delay equation (Liu et al. 2024, Eqs. 17-30) and the
// spectral radius of its Floquet map.
//
// Model. Modal coordinates q (one per mode, unit mode shape in its direction), physical tool-tip
// displacement p = S q (sum of the modes of each flexible direction; a direction without modes is
// rigid and drops out). Per mode r: q_r'' + 2 zeta_r w_r q_r' + w_r^2 q_r = (1/m_r) S^T F with
// F = -a_p H(t) [p(t) - p(t - T)], H the directional matrix of milling_model.hpp.
//
// Discretization. One tooth period T is cut into steps whose nodes include every tooth (and axial
// slice) entry and exit, so H is smooth inside each step. A step without cutting is integrated
// exactly as one step (free vibration). Cutting steps average H over the step (3-point Gauss) and
// integrate u' = A_i u + B_i p(t - T) exactly for the delayed term interpolated
//   zeroth order (the paper): p(t - T) ~ (p(t_i - T) + p(t_{i+1} - T)) / 2, constant on the step;
//   first order (Insperger):  p(t - T) linear between p(t_i - T) and p(t_{i+1} - T).
// Because the grid repeats every period, t_i - T is again a node: the delayed positions are the
// positions at the same nodes one period earlier, with no fractional weights.
//
// Reduced map state z = [q; q'; p(t_0 - T); ...; p(t_{m-1} - T)], of dimension 2 n_modes + d m
// (d = number of flexible directions, m = steps per period): only positions are delayed. The
// Floquet map Phi (z at t = 0 -> z at t = T) is never formed: it is applied step by step
// (2n x 2n and 2n x d blocks only), and its dominant multipliers come from an Arnoldi (Krylov)
// iteration on that operator. stable <=> spectral radius rho(Phi) < 1.
#include <complex>
#include <memory>
#include <string>

#include "modal/error.hpp"
#include "stability/milling_model.hpp"

namespace redmill::stability {

enum class SdmOrder { kZeroth = 0, kFirst = 1 };

// How the spectral radius is found.
enum class SdmEigenSolver {
  kKrylov,  // matrix-free Arnoldi on the product of step maps (default)
  kDense,   // straightforward reference: Phi formed by dense products of the full step matrices,
            // all eigenvalues by a dense QR algorithm (slow; for checks and the benchmark)
};

struct SdmOptions {
  SdmOrder order = SdmOrder::kFirst;
  // Steps per tooth period. 0 (default) = automatic: the solver places nodes on tooth entry and
  // exit, one exact step per free-flight interval, and spends cutting steps in proportion to the
  // highest mode frequency times the cutting time (see below), so that the depth limit is within
  // 1 % of the converged value. A value >= 2 gives that many steps, still aligned with entry and
  // exit and distributed over the cutting arc.
  int steps = 0;
  // Automatic mode: cutting steps per vibration period of the highest mode ...
  // The defaults are the density of one evaluation (`redmill stability`, `redmill dri`, every
  // node of the gamma optimizer: the same cut gives the same spectral radius everywhere), about
  // 1e-3 relative on the critical multiplier for the benchmarks. The lobe search starts coarser
  // (LobeOptions::search_density) and refines.
  double steps_per_mode_period = 48.0;
  // ... and at least this many cutting steps per tooth period.
  int min_cutting_steps = 64;
  SdmEigenSolver eigen_solver = SdmEigenSolver::kKrylov;
  // Arnoldi: initial Krylov dimension, grown until the dominant Ritz value has converged.
  int krylov_dimension = 24;
  // Relative residual at which the dominant Ritz value counts as converged.
  double krylov_tolerance = 1e-9;
  // Path sweeps (one workspace per gamma along consecutive points). Warm start: the Arnoldi
  // iteration starts from the dominant eigenvector of the previous Krylov call on the same
  // workspace (when the map dimension matches) with warm_krylov_dimension vectors, grown as
  // usual until the same residual test passes; the converged value is the same to
  // krylov_tolerance.
  bool warm_start = false;
  int warm_krylov_dimension = 8;
  // Step-matrix reuse: when the cut, the options and the depth are the same and every mode
  // differs from the model the workspace's step matrices were built with by at most this
  // (relative on frequency, damping ratio and modal mass; absolute on each in-plane shape
  // component of a unit shape), the matrices, hence the Floquet map and its spectral radius, are
  // reused (SdmResult::reused). 0 = rebuilt for any change (no reuse). Never near the stability
  // limit: a result whose spectral radius is within reuse_rho_margin of 1 is not reused.
  double reuse_tolerance = 0.0;
  double reuse_rho_margin = 0.05;
};

// Checks the options; the error names the key ("sdm.steps = 1: must be >= 2 (or 0 = automatic)").
Expected<void> check(const SdmOptions& options);

struct SdmResult {
  double spectral_radius = 0.0;
  bool stable = false;
  // Floquet multiplier of largest modulus (the critical one at the stability limit).
  std::complex<double> critical_multiplier{0.0, 0.0};
  SdmOrder order = SdmOrder::kFirst;
  SdmEigenSolver eigen_solver = SdmEigenSolver::kKrylov;
  int steps = 0;               // steps per tooth period
  int cutting_steps = 0;       // of which with the tool in the cut
  int map_dimension = 0;       // 2 n_modes + d * steps
  int krylov_dimension = 0;    // Krylov vectors used (0 for the dense solver)
  bool warm_started = false;   // the Arnoldi start vector was the previous call's eigenvector
  bool reused = false;         // the step matrices (and result) of a previous call were reused
  std::string method() const;  // "sdm-first-order" | "sdm-zeroth-order" (+ "-dense")
};

// Pre-allocated buffers for one model size (Pinocchio's Data): sized on first use for the job's
// modes and steps, then reused for every (spindle speed, depth) so that sweeps do not allocate.
// One workspace per thread.
class SdmWorkspace {
 public:
  SdmWorkspace();
  ~SdmWorkspace();
  SdmWorkspace(SdmWorkspace&&) noexcept;
  SdmWorkspace& operator=(SdmWorkspace&&) noexcept;
  SdmWorkspace(const SdmWorkspace&) = delete;
  SdmWorkspace& operator=(const SdmWorkspace&) = delete;

  // Forgets the warm-start vector and the step matrices kept for reuse: the next call computes
  // as on a fresh workspace (the gamma optimizer calls it at the first point of every chunk).
  void restart();

  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// Spectral radius of the Floquet map at the job's cut (spindle_rpm, axial_depth_m). The job is
// validated first (errors name the key); a job with no mode in either direction is an error.
Expected<SdmResult> sdm_stability(const MillingJob& job, const SdmOptions& options,
                                  SdmWorkspace& workspace);
Expected<SdmResult> sdm_stability(const MillingJob& job, const SdmOptions& options = {});

// The same for a job that has already passed validated() and check(options): no copies, no
// allocation once the workspace has grown. For sweeps over (spindle speed, depth).
SdmResult sdm_stability_unchecked(const MillingJob& job, const SdmOptions& options,
                                  SdmWorkspace& workspace);

}  // namespace redmill::stability
