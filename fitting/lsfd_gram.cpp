#include "fitting/internal/lsfd_gram.hpp"

#include <cmath>
#include <complex>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "modal/constants.hpp"

namespace redmill::fitting::internal {

std::optional<std::vector<ResidueModel>> estimate_residues_gram(const FrfBand& band,
                                                                const std::vector<Pole>& poles,
                                                                const LsfdOptions& options,
                                                                double min_pivot) {
  using Complex = std::complex<double>;
  if (derivative_order(band.form) != 0 || options.coherence_weighting || poles.empty()) {
    return std::nullopt;
  }
  const auto n_modes = static_cast<Eigen::Index>(poles.size());
  const Eigen::Index n_cauchy = 2 * n_modes;  // s_r and conj(s_r)
  const Eigen::Index n_cols =
      2 * n_modes + (options.lower_residual ? 1 : 0) + (options.upper_residual ? 1 : 0);
  std::vector<Eigen::Index> bins;
  bins.reserve(static_cast<std::size_t>(band.bins()));
  for (Eigen::Index k = 0; k < band.bins(); ++k) {
    if (usable_bin(band.f_hz(k), band.form, options.lower_residual)) bins.push_back(k);
  }
  const auto n_bins = static_cast<Eigen::Index>(bins.size());
  if (2 * n_bins < n_cols) return std::nullopt;
  for (const Pole& p : poles) {
    if (!(p.s.real() < 0.0) || !std::isfinite(p.s.imag())) return std::nullopt;
  }
  Eigen::VectorXcd c(n_cauchy);
  for (Eigen::Index r = 0; r < n_modes; ++r) {
    c(2 * r) = poles[static_cast<std::size_t>(r)].s;
    c(2 * r + 1) = std::conj(poles[static_cast<std::size_t>(r)].s);
  }
  // Cauchy basis e_c(u_k) = 1 / (u_k - c), split into real and imaginary parts, one bin at a
  // time as arrays over the poles (the compiler vectorises them), never stored: each bin adds
  // its terms to T = sum_k e(u_k) and to the products E^H Z with Z = [L, Y] (L = x^-2, the lower
  // residual's basis): (e_re - i e_im)(z_re + i z_im).
  const Eigen::ArrayXd c_dr = -c.real().array();
  const Eigen::ArrayXd c_dr2 = c_dr.square();
  const Eigen::ArrayXd c_im = c.imag().array();
  const Eigen::Index n_z = 1 + band.frfs();
  Eigen::ArrayXd di(n_cauchy), inverse(n_cauchy), e_re(n_cauchy), e_im(n_cauchy);
  Eigen::ArrayXd t_re = Eigen::ArrayXd::Zero(n_cauchy), t_im = Eigen::ArrayXd::Zero(n_cauchy);
  Eigen::ArrayXXd ez_re = Eigen::ArrayXXd::Zero(n_cauchy, n_z);
  Eigen::ArrayXXd ez_im = Eigen::ArrayXXd::Zero(n_cauchy, n_z);
  Eigen::VectorXcd lower(n_bins);
  Eigen::MatrixXcd y(n_bins, band.frfs());
  for (Eigen::Index b = 0; b < n_bins; ++b) {
    const Eigen::Index k = bins[static_cast<std::size_t>(b)];
    const double omega = kTwoPi * band.f_hz(k);
    di = omega - c_im;
    inverse = (c_dr2 + di.square()).inverse();
    e_re = c_dr * inverse;
    e_im = -di * inverse;
    t_re += e_re;
    t_im += e_im;
    // 1 / x^2 = conj(x)^2 / |x|^4 (|x| >= 2 pi f > 0 on usable bins).
    const Complex x(band.exp_window_decay_per_s, omega);
    const double x_norm = std::norm(x);
    lower(b) = std::conj(x) * std::conj(x) / (x_norm * x_norm);
    y.row(b) = band.values.row(k);
    for (Eigen::Index q = 0; q < n_z; ++q) {
      const Complex z = q == 0 ? lower(b) : y(b, q - 1);
      ez_re.col(q) += e_re * z.real() + e_im * z.imag();
      ez_im.col(q) += e_re * z.imag() - e_im * z.real();
    }
  }
  Eigen::VectorXcd t(n_cauchy);
  t.real() = t_re.matrix();
  t.imag() = t_im.matrix();
  // M = E^H E by partial fractions.
  Eigen::MatrixXcd m(n_cauchy, n_cauchy);
  for (Eigen::Index a = 0; a < n_cauchy; ++a) {
    m(a, a) = t(a).real() / (-c(a).real());
    for (Eigen::Index b = a + 1; b < n_cauchy; ++b) {
      const Complex denominator = c(b) + std::conj(c(a));  // Re < 0: never zero
      m(a, b) = -(t(b) + std::conj(t(a))) * std::conj(denominator) / std::norm(denominator);
      m(b, a) = std::conj(m(a, b));
    }
  }
  // Products with the residual columns and the right-hand sides, summed directly.
  Eigen::MatrixXcd e_lower_y(n_cauchy, n_z);
  e_lower_y.real() = ez_re.matrix();
  e_lower_y.imag() = ez_im.matrix();
  const Eigen::VectorXcd e_lower = e_lower_y.col(0);
  const auto e_y = e_lower_y.rightCols(band.frfs());
  // Real normal equations of the stacked [Re; Im] system: G = Re(B^H B), rhs = Re(B^H Y), with
  // the modal columns B(2r) = e(s_r) + e(conj s_r), B(2r+1) = i e(s_r) - i e(conj s_r).
  // tau(col, u): the weight of Cauchy column 2 (col / 2) + u in modal column col.
  const Complex i(0.0, 1.0);
  const auto tau = [&i](Eigen::Index col, int u) -> Complex {
    if (col % 2 == 0) return Complex(1.0, 0.0);
    return u == 0 ? i : -i;
  };
  const Eigen::Index n_modal = 2 * n_modes;
  Eigen::MatrixXd g(n_cols, n_cols);
  for (Eigen::Index a = 0; a < n_modal; ++a) {
    const Eigen::Index ja = 2 * (a / 2);
    for (Eigen::Index b = a; b < n_modal; ++b) {
      const Eigen::Index jb = 2 * (b / 2);
      // sum over u, v of conj(tau(a, u)) M(ja + u, jb + v) tau(b, v), real part, written out.
      const Complex m11 = m(ja, jb), m12 = m(ja, jb + 1), m21 = m(ja + 1, jb),
                    m22 = m(ja + 1, jb + 1);
      double value = 0.0;
      if (a % 2 == 0 && b % 2 == 0) {
        value = (m11 + m12 + m21 + m22).real();
      } else if (a % 2 == 0) {
        value = -(m11 - m12 + m21 - m22).imag();
      } else if (b % 2 == 0) {
        value = (m11 + m12 - m21 - m22).imag();
      } else {
        value = (m11 - m12 - m21 + m22).real();
      }
      g(a, b) = value;
      g(b, a) = value;
    }
  }
  Eigen::MatrixXd rhs(n_cols, band.frfs());
  for (Eigen::Index a = 0; a < n_modal; ++a) {
    const Eigen::Index j = 2 * (a / 2);
    for (Eigen::Index o = 0; o < band.frfs(); ++o) {
      rhs(a, o) = (std::conj(tau(a, 0)) * e_y(j, o) + std::conj(tau(a, 1)) * e_y(j + 1, o)).real();
    }
  }
  Eigen::Index col = n_modal;
  const auto residual_column = [&](const Eigen::VectorXcd& e_r, Complex self_r,
                                   const Eigen::RowVectorXcd& r_y, const Complex* other,
                                   Eigen::Index other_col) {
    // G(a, col) = Re(B_a^H R) = Re(sum_j conj(tau_ja) (E^H R)_j)
    for (Eigen::Index a = 0; a < n_modal; ++a) {
      const Eigen::Index j = 2 * (a / 2);
      const double value =
          (std::conj(tau(a, 0)) * e_r(j) + std::conj(tau(a, 1)) * e_r(j + 1)).real();
      g(a, col) = value;
      g(col, a) = value;
    }
    g(col, col) = self_r.real();
    if (other != nullptr) {
      g(col, other_col) = other->real();
      g(other_col, col) = other->real();
    }
    rhs.row(col) = r_y.real();
    ++col;
  };
  const Eigen::Index lower_col = col;
  if (options.lower_residual) {
    residual_column(e_lower, lower.squaredNorm(), lower.adjoint() * y, nullptr, 0);
  }
  if (options.upper_residual) {
    // U = 1: E^H U = conj(T), |U|^2 = bins, L^H U = sum conj(L).
    const Complex lower_upper = std::conj(lower.sum());
    residual_column(t.conjugate(), Complex(static_cast<double>(n_bins), 0.0), y.colwise().sum(),
                    options.lower_residual ? &lower_upper : nullptr, lower_col);
  }
  // Unit-diagonal scaling, Cholesky, pivots checked.
  const Eigen::VectorXd d = g.diagonal().cwiseSqrt();
  if (!(d.minCoeff() > 0.0) || !d.allFinite()) return std::nullopt;
  const Eigen::VectorXd d_inv = d.cwiseInverse();
  const Eigen::MatrixXd scaled = d_inv.asDiagonal() * g * d_inv.asDiagonal();
  const Eigen::LLT<Eigen::MatrixXd> llt(scaled);
  if (llt.info() != Eigen::Success) return std::nullopt;
  const Eigen::VectorXd pivots = llt.matrixLLT().diagonal();
  if (!(pivots.cwiseAbs2().minCoeff() > min_pivot)) return std::nullopt;
  const Eigen::MatrixXd solution = d_inv.asDiagonal() * llt.solve(d_inv.asDiagonal() * rhs);
  if (!solution.allFinite()) return std::nullopt;
  std::vector<ResidueModel> models;
  for (Eigen::Index o = 0; o < band.frfs(); ++o) {
    const auto x = solution.col(o);
    ResidueModel model;
    for (Eigen::Index r = 0; r < n_modes; ++r) model.residues.emplace_back(x(2 * r), x(2 * r + 1));
    Eigen::Index k = n_modal;
    if (options.lower_residual) model.lower_residual = x(k++);
    if (options.upper_residual) model.upper_residual = x(k++);
    models.push_back(std::move(model));
  }
  return models;
}

}  // namespace redmill::fitting::internal
