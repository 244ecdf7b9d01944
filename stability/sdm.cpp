#include "stability/sdm.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "stability/internal/sdm_grid.hpp"

namespace redmill::stability {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Workspace: the model (modes in scaled first-order form), the grid of the current spindle
// speed, the per-step maps of the current depth, and the Arnoldi buffers.
struct SdmWorkspace::Impl {
  // Cached model identity (the grid and free-flight maps are reused while it does not change).
  MillingJob cached_job;
  bool have_grid = false;
  SdmOptions cached_options;

  // Model: n modes, d flexible directions.
  int n = 0;
  int d = 0;
  MatrixXd shape;           // d x n: p = shape q (the in-plane mode shapes, U^T)
  std::vector<int> dir_of;  // physical direction (0 = x, 1 = y) of each flexible direction
  VectorXd omega, damping2, inv_mass_omega;

  StepGrid grid;
  // Per step: P_i (2n x 2n) and the delay coefficients Qa_i, Qb_i (2n x d) stored side by side.
  MatrixXd p_all, qa_all, qb_all;

  // Matrix exponential scratch (augmented size 2n + 2d).
  MatrixXd aug, expo, term, tmp;

  // Reuse (SdmOptions::reuse_tolerance): the maps and the result of the last call, valid while
  // have_maps; the model they were built from is cached_job.
  bool have_maps = false;
  double maps_depth_m = 0.0;
  SdmResult last_result;
  // Warm start (SdmOptions::warm_start): the last dominant eigenvector (real form), unit length.
  VectorXd warm;

  // Arnoldi.
  MatrixXd basis, hess;
  VectorXd w, cur, next, pos;
  Eigen::EigenSolver<MatrixXd> small_eigen;

  // Dense reference.
  MatrixXd phi, step_map, phi_tmp;
};

SdmWorkspace::SdmWorkspace() : impl_(std::make_unique<Impl>()) {}
SdmWorkspace::~SdmWorkspace() = default;
SdmWorkspace::SdmWorkspace(SdmWorkspace&&) noexcept = default;
SdmWorkspace& SdmWorkspace::operator=(SdmWorkspace&&) noexcept = default;

void SdmWorkspace::restart() {
  impl_->have_maps = false;
  impl_->have_grid = false;
  impl_->warm.resize(0);
}

std::string SdmResult::method() const {
  std::string m = order == SdmOrder::kFirst ? "sdm-first-order" : "sdm-zeroth-order";
  if (eigen_solver == SdmEigenSolver::kDense) m += "-dense";
  return m;
}

Expected<void> check(const SdmOptions& o) {
  if (o.steps != 0 && o.steps < 2) {
    return fail("sdm.steps = " + std::to_string(o.steps) + ": must be >= 2 (or 0 = automatic)");
  }
  if (o.steps > 100000) {
    return fail("sdm.steps = " + std::to_string(o.steps) + ": must be <= 100000");
  }
  if (!(o.steps_per_mode_period >= 1.0) || !std::isfinite(o.steps_per_mode_period)) {
    return fail("sdm.steps_per_mode_period = " + std::to_string(o.steps_per_mode_period) +
                ": must be >= 1");
  }
  if (o.min_cutting_steps < 1) {
    return fail("sdm.min_cutting_steps = " + std::to_string(o.min_cutting_steps) +
                ": must be >= 1");
  }
  if (o.krylov_dimension < 2) {
    return fail("sdm.krylov_dimension = " + std::to_string(o.krylov_dimension) + ": must be >= 2");
  }
  if (!(o.krylov_tolerance > 0.0 && o.krylov_tolerance < 1.0)) {
    return fail("sdm.krylov_tolerance = " + std::to_string(o.krylov_tolerance) +
                ": must lie in (0, 1)");
  }
  if (o.warm_krylov_dimension < 2) {
    return fail("sdm.warm_krylov_dimension = " + std::to_string(o.warm_krylov_dimension) +
                ": must be >= 2");
  }
  if (!(o.reuse_rho_margin >= 0.0 && o.reuse_rho_margin < 1.0)) {
    return fail("sdm.reuse_rho_margin = " + std::to_string(o.reuse_rho_margin) +
                ": must lie in [0, 1)");
  }
  if (!(o.reuse_tolerance >= 0.0 && o.reuse_tolerance < 1.0)) {
    return fail("sdm.reuse_tolerance = " + std::to_string(o.reuse_tolerance) +
                ": must lie in [0, 1)");
  }
  return {};
}

namespace {

// |a - b| <= tolerance |b| (tolerance 0: equal).
bool close(double a, double b, double tolerance) {
  return a == b || std::abs(a - b) <= tolerance * std::abs(b);
}

bool close_mode(const Mode& a, const Mode& b, double tolerance) {
  return close(a.natural_frequency_hz, b.natural_frequency_hz, tolerance) &&
         close(a.damping_ratio, b.damping_ratio, tolerance) &&
         close(a.modal_mass_kg, b.modal_mass_kg, tolerance);
}

bool close_modes(const std::vector<Mode>& p, const std::vector<Mode>& q, double tolerance) {
  if (p.size() != q.size()) return false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!close_mode(p[i], q[i], tolerance)) return false;
  }
  return true;
}

// Shapes: absolute on the components of the unit shapes (the model scales them so).
bool close_oriented(const std::vector<ShapedMode>& p, const std::vector<ShapedMode>& q,
                    double tolerance) {
  if (p.size() != q.size()) return false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!close_mode(p[i].mode, q[i].mode, tolerance)) return false;
    if (tolerance == 0.0) {
      if (p[i].shape != q[i].shape) return false;
      continue;
    }
    const double np = p[i].shape.norm();
    const double nq = q[i].shape.norm();
    if (!(np > 0.0 && nq > 0.0)) return false;
    if ((p[i].shape / np - q[i].shape / nq).cwiseAbs().maxCoeff() > tolerance) return false;
  }
  return true;
}

// The same model within `tolerance` on the modes (0: identical); everything else identical.
bool same_model(const MillingJob& a, const MillingJob& b, double tolerance = 0.0) {
  const bool helix = a.tool.helix_rad != 0.0;
  return a.tool.teeth == b.tool.teeth && a.tool.diameter_m == b.tool.diameter_m &&
         a.tool.helix_rad == b.tool.helix_rad &&
         a.coefficients.kt_n_per_m2 == b.coefficients.kt_n_per_m2 &&
         a.coefficients.kr_n_per_m2 == b.coefficients.kr_n_per_m2 &&
         a.cut.milling == b.cut.milling && a.cut.radial_immersion == b.cut.radial_immersion &&
         a.cut.spindle_rpm == b.cut.spindle_rpm && a.axial_slices == b.axial_slices &&
         (!helix || a.cut.axial_depth_m == b.cut.axial_depth_m) &&
         close_modes(a.modes.x, b.modes.x, tolerance) &&
         close_modes(a.modes.y, b.modes.y, tolerance) &&
         close_oriented(a.modes.oriented, b.modes.oriented, tolerance);
}

// exp(a) into `out` by scaling and squaring with a degree-12 Taylor polynomial (the scaled
// norm is <= 1/4, so the truncation error is below 1e-16 relative). Uses only the buffers given.
template <class Matrix>
void expm(const Matrix& a, Matrix& out, Matrix& term, Matrix& tmp) {
  const double norm = a.cwiseAbs().colwise().sum().maxCoeff();
  int squarings = 0;
  if (norm > 0.25) squarings = int(std::ceil(std::log2(norm / 0.25)));
  const double scale = std::ldexp(1.0, -squarings);
  out.setIdentity();
  term.setIdentity();
  // Small matrices: coefficient-based (lazy) products avoid the blocked GEMM's overhead.
  for (int j = 1; j <= 12; ++j) {
    tmp.noalias() = term.lazyProduct(a);
    term = tmp * (scale / j);
    out += term;
  }
  for (int s = 0; s < squarings; ++s) {
    tmp.noalias() = out.lazyProduct(out);
    out.swap(tmp);
  }
}

void set_model(SdmWorkspace::Impl& w, const MillingJob& job) {
  const PlanarModes planar = planar_modes(job.modes);
  w.dir_of = planar.flexible_directions();
  w.n = int(planar.modes.size());
  w.d = int(w.dir_of.size());
  w.shape.resize(w.d, w.n);
  for (int f = 0; f < w.d; ++f) w.shape.row(f) = planar.shapes.row(w.dir_of[f]);
  w.omega.resize(w.n);
  w.damping2.resize(w.n);
  w.inv_mass_omega.resize(w.n);
  for (int r = 0; r < w.n; ++r) {
    const Mode& m = planar.modes[std::size_t(r)];
    const double om = 2.0 * std::numbers::pi * m.natural_frequency_hz;
    w.omega(r) = om;
    w.damping2(r) = 2.0 * m.damping_ratio * om;
    w.inv_mass_omega(r) = 1.0 / (m.modal_mass_kg * om);
  }
}

// exp(w.aug) into w.expo. The usual sizes (2 n + 2 d = 4 .. 12: one or two modes per direction)
// run on fixed-size matrices, which the compiler unrolls: the exponentials were a third of a
// path node's cost (docs/optimizer.md, "Cheaper nodes along a path").
template <int S>
void expm_fixed(const MatrixXd& a, MatrixXd& out) {
  using Fixed = Eigen::Matrix<double, S, S>;
  const Fixed in = a;
  Fixed result, term, tmp;
  expm(in, result, term, tmp);
  out = result;
}

void expm_of_size(const MatrixXd& a, SdmWorkspace::Impl& w) {
  switch (a.rows()) {
    case 4:
      return expm_fixed<4>(a, w.expo);
    case 6:
      return expm_fixed<6>(a, w.expo);
    case 8:
      return expm_fixed<8>(a, w.expo);
    case 10:
      return expm_fixed<10>(a, w.expo);
    case 12:
      return expm_fixed<12>(a, w.expo);
    default:
      return expm(a, w.expo, w.term, w.tmp);
  }
}

// Per-step maps at depth a_p. State u = [q; q'/omega] (per mode), so that the step matrices are
// well scaled (entries ~ omega dt) for the exponential.
void build_step_maps(SdmWorkspace::Impl& w, double depth_m, SdmOrder order) {
  const int n = w.n;
  const int d = w.d;
  const int s = 2 * n + 2 * d;
  const int m = w.grid.steps();
  w.p_all.resize(2 * n, 2 * n * m);
  w.qa_all.resize(2 * n, d * m);
  w.qb_all.resize(2 * n, d * m);
  w.aug.resize(s, s);
  w.expo.resize(s, s);
  w.term.resize(s, s);
  w.tmp.resize(s, s);
  for (int i = 0; i < m; ++i) {
    const double dt = w.grid.node_s[i + 1] - w.grid.node_s[i];
    const bool cutting = w.grid.cutting[i] && depth_m > 0.0;
    auto& e = w.aug;
    e.setZero();
    for (int r = 0; r < n; ++r) {
      e(r, n + r) = w.omega(r) * dt;
      e(n + r, r) = -w.omega(r) * dt;
      e(n + r, n + r) = -w.damping2(r) * dt;
    }
    if (cutting) {
      // Force on the modes U H U^T: h restricted to the flexible directions, then the shapes.
      Eigen::Matrix2d hd = Eigen::Matrix2d::Zero();
      for (int f = 0; f < d; ++f)
        for (int g = 0; g < d; ++g) hd(f, g) = w.grid.h_mean[i](w.dir_of[f], w.dir_of[g]);
      for (int r = 0; r < n; ++r) {
        const double c = depth_m * w.inv_mass_omega(r) * dt;
        for (int g = 0; g < d; ++g) {
          double uh = 0.0;  // (U^T H)(r, g) over the flexible directions
          for (int f = 0; f < d; ++f) uh += w.shape(f, r) * hd(f, g);
          e(n + r, 2 * n + g) = c * uh;
          for (int q = 0; q < n; ++q) e(n + r, q) -= c * uh * w.shape(g, q);
        }
      }
      for (int f = 0; f < d; ++f) e(2 * n + f, 2 * n + d + f) = 1.0;
    }
    expm_of_size(e, w);
    w.p_all.middleCols(2 * n * i, 2 * n) = w.expo.topLeftCorner(2 * n, 2 * n);
    auto qa = w.qa_all.middleCols(d * i, d);
    auto qb = w.qb_all.middleCols(d * i, d);
    if (!cutting) {
      qa.setZero();
      qb.setZero();
      continue;
    }
    const auto g1 = w.expo.block(0, 2 * n, 2 * n, d);
    const auto g2 = w.expo.block(0, 2 * n + d, 2 * n, d);
    if (order == SdmOrder::kFirst) {
      qa = g1 - g2;  // coefficient of p(t_i - T)
      qb = g2;       // coefficient of p(t_{i+1} - T)
    } else {
      qa = 0.5 * g1;
      qb = 0.5 * g1;
    }
  }
}

// z_out = Phi z_in for z = [u; p(t_0 - T); ...; p(t_{m-1} - T)].
void apply_map(SdmWorkspace::Impl& w, const double* z_in, double* z_out) {
  const int n = w.n;
  const int d = w.d;
  const int m = w.grid.steps();
  Eigen::Map<const VectorXd> u0(z_in, 2 * n);
  w.cur = u0;
  auto positions = [&](const VectorXd& u, double* p) {
    for (int f = 0; f < d; ++f) p[f] = w.shape.row(f).dot(u.head(n));
  };
  // p(t_m - T) = p(t_0) of this period.
  positions(w.cur, w.pos.data());
  for (int i = 0; i < m; ++i) {
    positions(w.cur, z_out + 2 * n + d * i);
    w.next.noalias() = w.p_all.middleCols(2 * n * i, 2 * n) * w.cur;
    if (w.grid.cutting[i]) {
      Eigen::Map<const VectorXd> hi(z_in + 2 * n + d * i, d);
      const double* hn = i + 1 < m ? z_in + 2 * n + d * (i + 1) : w.pos.data();
      Eigen::Map<const VectorXd> hj(hn, d);
      w.next.noalias() += w.qa_all.middleCols(d * i, d) * hi;
      w.next.noalias() += w.qb_all.middleCols(d * i, d) * hj;
    }
    w.cur.swap(w.next);
  }
  Eigen::Map<VectorXd>(z_out, 2 * n) = w.cur;
}

// Dominant eigenvalue of the map by Arnoldi, growing the Krylov space until the dominant Ritz
// pair has a small residual (or the space is the whole state space, where it is exact).
// With options.warm_start, starts from w.warm (the previous call's dominant eigenvector, when of
// this dimension) with fewer vectors, and leaves the new dominant eigenvector there.
std::complex<double> arnoldi_dominant(SdmWorkspace::Impl& w, const SdmOptions& options, int& used,
                                      bool& warm_started) {
  const int dim = 2 * w.n + w.d * w.grid.steps();
  const int k_max = dim;
  warm_started = options.warm_start && w.warm.size() == dim;
  int k_target =
      std::min(warm_started ? options.warm_krylov_dimension : options.krylov_dimension, k_max);
  if (w.basis.rows() != dim || w.basis.cols() < k_target + 1) {
    w.basis.resize(dim, std::max<int>(k_target + 1, int(w.basis.cols())));
  }
  w.hess.setZero(k_target + 1, k_target);
  w.w.resize(dim);
  w.cur.resize(2 * w.n);
  w.next.resize(2 * w.n);
  w.pos.resize(w.d);
  if (warm_started) {
    w.basis.col(0) = w.warm;
  } else {
    // Deterministic, generic start vector.
    for (int i = 0; i < dim; ++i)
      w.basis(i, 0) = std::sin(1.0 + 0.7548776662 * (i + 1) * (i % 7 + 1));
    w.basis.col(0).normalize();
  }
  // The dominant Ritz vector in real form, Re(x) + Im(x) (a complex pair's invariant plane is
  // spanned from it in one step), for the next warm start.
  const auto keep_warm = [&](int k, const Eigen::VectorXcd& y) {
    if (!options.warm_start) return;
    w.warm.noalias() = w.basis.leftCols(k) * (y.real() + y.imag());
    const double norm = w.warm.norm();
    if (norm > 0.0 && std::isfinite(norm)) {
      w.warm /= norm;
    } else {
      w.warm.resize(0);
    }
  };
  int k = 0;  // vectors completed
  std::complex<double> best{0.0, 0.0};
  while (true) {
    for (; k < k_target; ++k) {
      apply_map(w, w.basis.col(k).data(), w.w.data());
      if (!w.w.allFinite()) {
        // The map of a unit vector overflows: |Phi| > 1e308, far beyond any stability limit.
        used = k + 1;
        return {std::numeric_limits<double>::infinity(), 0.0};
      }
      // Modified Gram-Schmidt, twice (re-orthogonalization).
      for (int pass = 0; pass < 2; ++pass) {
        for (int j = 0; j <= k; ++j) {
          const double c = w.basis.col(j).dot(w.w);
          w.hess(j, k) += c;
          w.w.noalias() -= c * w.basis.col(j);
        }
      }
      const double beta = w.w.norm();
      if (!std::isfinite(beta)) {
        used = k + 1;
        return {std::numeric_limits<double>::infinity(), 0.0};
      }
      w.hess(k + 1, k) = beta;
      const double scale = w.hess.topLeftCorner(k + 1, k + 1).cwiseAbs().maxCoeff();
      if (beta <= 1e-14 * std::max(scale, 1e-300)) {
        // Invariant subspace: the Ritz values are exact eigenvalues.
        ++k;
        w.small_eigen.compute(w.hess.topLeftCorner(k, k), options.warm_start);
        const auto& ev = w.small_eigen.eigenvalues();
        int arg = 0;
        ev.cwiseAbs().maxCoeff(&arg);
        used = k;
        best = ev(arg);
        if (options.warm_start) keep_warm(k, w.small_eigen.eigenvectors().col(arg));
        return best.imag() < 0 ? std::conj(best) : best;
      }
      w.basis.col(k + 1) = w.w / beta;
    }
    w.small_eigen.compute(w.hess.topLeftCorner(k, k), true);
    const auto& ev = w.small_eigen.eigenvalues();
    int arg = 0;
    ev.cwiseAbs().maxCoeff(&arg);
    best = ev(arg);
    const Eigen::VectorXcd y = w.small_eigen.eigenvectors().col(arg);
    const double residual = w.hess(k, k - 1) * std::abs(y(k - 1)) / y.norm();
    if (residual <= options.krylov_tolerance * std::max(std::abs(best), 1e-300) || k >= k_max) {
      used = k;
      keep_warm(k, y);
      return best.imag() < 0 ? std::conj(best) : best;
    }
    // Grow the Krylov space.
    const int grown = std::min(k_max, k_target + std::max(8, k_target / 2));
    if (w.basis.cols() < grown + 1) w.basis.conservativeResize(Eigen::NoChange, grown + 1);
    w.hess.conservativeResize(grown + 1, grown);
    w.hess.rightCols(grown - k_target).setZero();
    w.hess.bottomRows(grown + 1 - (k_target + 1)).setZero();
    k_target = grown;
  }
}

// The straightforward reference: state y_i = [u_i; p_{i-1}; ...; p_{i-m}], dense step matrices
// D_i, Phi = D_{m-1} ... D_0 by dense products, all eigenvalues by the dense QR algorithm.
std::complex<double> dense_dominant(SdmWorkspace::Impl& w) {
  const int n = w.n;
  const int d = w.d;
  const int m = w.grid.steps();
  const int dim = 2 * n + d * m;
  w.phi.setIdentity(dim, dim);
  double log_scale = 0.0;
  w.step_map.resize(dim, dim);
  w.phi_tmp.resize(dim, dim);
  for (int i = 0; i < m; ++i) {
    auto& D = w.step_map;
    D.setZero();
    D.topLeftCorner(2 * n, 2 * n) = w.p_all.middleCols(2 * n * i, 2 * n);
    // Coefficient of p_{i-m} (history slot m-1) and p_{i-m+1} (slot m-2, or S u_i when m = 1).
    D.block(0, 2 * n + d * (m - 1), 2 * n, d) += w.qa_all.middleCols(d * i, d);
    if (m >= 2) {
      D.block(0, 2 * n + d * (m - 2), 2 * n, d) += w.qb_all.middleCols(d * i, d);
    } else {
      D.block(0, 0, 2 * n, n) += w.qb_all.middleCols(d * i, d) * w.shape;
    }
    // New p_i = S u_i in slot 0; the other slots shift by one.
    D.block(2 * n, 0, d, n) = w.shape;
    for (int j = 1; j < m; ++j) {
      for (int f = 0; f < d; ++f) D(2 * n + d * j + f, 2 * n + d * (j - 1) + f) = 1.0;
    }
    w.phi_tmp.noalias() = D * w.phi;
    w.phi.swap(w.phi_tmp);
    // Keep the product representable: Phi = exp(log_scale) * phi, and so are its eigenvalues.
    const double largest = w.phi.cwiseAbs().maxCoeff();
    if (!std::isfinite(largest)) return {std::numeric_limits<double>::infinity(), 0.0};
    if (largest > 1e100) {
      w.phi /= largest;
      log_scale += std::log(largest);
    }
  }
  Eigen::EigenSolver<MatrixXd> solver(w.phi, false);
  if (solver.info() != Eigen::Success) return {std::numeric_limits<double>::quiet_NaN(), 0.0};
  const auto& ev = solver.eigenvalues();
  int arg = 0;
  ev.cwiseAbs().maxCoeff(&arg);
  const std::complex<double> mu = ev(arg) * std::exp(log_scale);
  return mu.imag() < 0 ? std::conj(mu) : mu;
}

}  // namespace

SdmResult sdm_stability_unchecked(const MillingJob& job, const SdmOptions& options,
                                  SdmWorkspace& workspace) {
  auto& w = workspace.impl();
  const bool same_grid_options =
      w.cached_options.steps == options.steps &&
      w.cached_options.steps_per_mode_period == options.steps_per_mode_period &&
      w.cached_options.min_cutting_steps == options.min_cutting_steps;
  if (options.reuse_tolerance > 0.0 && w.have_maps && same_grid_options &&
      w.cached_options.order == options.order &&
      w.cached_options.eigen_solver == options.eigen_solver &&
      w.maps_depth_m == job.cut.axial_depth_m &&
      std::abs(w.last_result.spectral_radius - 1.0) > options.reuse_rho_margin &&
      same_model(job, w.cached_job, options.reuse_tolerance)) {
    // The same step matrices give the same Floquet map, hence the same multipliers.
    SdmResult result = w.last_result;
    result.reused = true;
    result.warm_started = false;
    return result;
  }
  const bool reuse = w.have_grid && same_grid_options && same_model(job, w.cached_job);
  if (!reuse) {
    set_model(w, job);
    build_step_grid(job, options, w.grid);
    w.cached_job = job;
    w.cached_options = options;
    w.have_grid = true;
  }
  build_step_maps(w, job.cut.axial_depth_m, options.order);
  w.cached_options.order = options.order;
  w.cached_options.eigen_solver = options.eigen_solver;
  SdmResult result;
  result.order = options.order;
  result.eigen_solver = options.eigen_solver;
  result.steps = w.grid.steps();
  result.cutting_steps = w.grid.cutting_steps();
  result.map_dimension = 2 * w.n + w.d * w.grid.steps();
  if (options.eigen_solver == SdmEigenSolver::kDense) {
    result.critical_multiplier = dense_dominant(w);
  } else {
    result.critical_multiplier =
        arnoldi_dominant(w, options, result.krylov_dimension, result.warm_started);
  }
  result.spectral_radius = std::abs(result.critical_multiplier);
  result.stable = result.spectral_radius < 1.0;
  w.have_maps = true;
  w.maps_depth_m = job.cut.axial_depth_m;
  w.last_result = result;
  return result;
}

Expected<SdmResult> sdm_stability(const MillingJob& job, const SdmOptions& options,
                                  SdmWorkspace& workspace) {
  if (auto ok = check(options); !ok) return tl::unexpected(ok.error());
  auto checked = validated(job);
  if (!checked) return tl::unexpected(checked.error());
  if (planar_modes(checked->modes).modes.empty()) {
    return fail("modes: no mode in x or y (a rigid tool has no stability limit)");
  }
  SdmResult result = sdm_stability_unchecked(*checked, options, workspace);
  if (!std::isfinite(result.spectral_radius)) {
    char cut[160];
    std::snprintf(cut, sizeof cut, "axial_depth_mm = %.6g at spindle_rpm = %.6g",
                  job.cut.axial_depth_m * 1e3, job.cut.spindle_rpm);
    return fail(std::string("sdm: the cut ") + cut +
                (std::isinf(result.spectral_radius)
                     ? ": the stability map overflows (spectral radius beyond 1e308); check the "
                       "units of the stiffness, the cutting coefficients and the depth"
                     : ": the spectral radius is not a number (the model is not finite)"));
  }
  return result;
}

Expected<SdmResult> sdm_stability(const MillingJob& job, const SdmOptions& options) {
  SdmWorkspace workspace;
  return sdm_stability(job, options, workspace);
}

}  // namespace redmill::stability
