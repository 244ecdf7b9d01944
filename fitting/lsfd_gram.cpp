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
  // its terms to T = sum_k e(u_k) and to E^H Y = sum_k (e_re - i e_im)(y_re + i y_im).
  const Eigen::ArrayXd c_dr = -c.real().array();
  const Eigen::ArrayXd c_dr2 = c_dr.square();
  const Eigen::ArrayXd c_im = c.imag().array();
  const Eigen::Index n_frfs = band.frfs();
  Eigen::ArrayXd e_re(n_cauchy), e_im(n_cauchy);
  Eigen::ArrayXd t_re = Eigen::ArrayXd::Zero(n_cauchy), t_im = Eigen::ArrayXd::Zero(n_cauchy);
  Eigen::ArrayXXd ey_re = Eigen::ArrayXXd::Zero(n_cauchy, n_frfs);
  Eigen::ArrayXXd ey_im = Eigen::ArrayXXd::Zero(n_cauchy, n_frfs);
  // The lower residual's basis L = x^-2, x = sigma_w + u, and the sums S1 = sum 1 / x,
  // S2 = sum 1 / x^2 its products with the Cauchy columns follow from.
  Eigen::VectorXcd lower(n_bins);
  Complex s1(0.0, 0.0), s2(0.0, 0.0);
  Eigen::MatrixXcd y(n_bins, n_frfs);
  for (Eigen::Index b = 0; b < n_bins; ++b) {
    const Eigen::Index k = bins[static_cast<std::size_t>(b)];
    const double omega = kTwoPi * band.f_hz(k);
    {
      // One fused loop over the poles (plain arrays: the compiler vectorises it).
      const double* const dr = c_dr.data();
      const double* const dr2 = c_dr2.data();
      const double* const im = c_im.data();
      double* const out_re = e_re.data();
      double* const out_im = e_im.data();
      double* const sum_re = t_re.data();
      double* const sum_im = t_im.data();
      for (Eigen::Index j = 0; j < n_cauchy; ++j) {
        const double d_im = omega - im[j];
        const double inv = 1.0 / (dr2[j] + d_im * d_im);
        out_re[j] = dr[j] * inv;
        out_im[j] = -d_im * inv;
        sum_re[j] += out_re[j];
        sum_im[j] += out_im[j];
      }
    }
    y.row(b) = band.values.row(k);
    for (Eigen::Index q = 0; q < n_frfs; ++q) {
      const Complex z = y(b, q);
      ey_re.col(q) += e_re * z.real() + e_im * z.imag();
      ey_im.col(q) += e_re * z.imag() - e_im * z.real();
    }
    // 1 / x = conj(x) / |x|^2 (|x| >= 2 pi f > 0 on usable bins).
    const Complex x(band.exp_window_decay_per_s, omega);
    const Complex inverse_x = std::conj(x) / std::norm(x);
    lower(b) = inverse_x * inverse_x;
    s1 += inverse_x;
    s2 += lower(b);
  }
  Eigen::VectorXcd t(n_cauchy);
  t.real() = t_re.matrix();
  t.imag() = t_im.matrix();
  Eigen::MatrixXcd e_y(n_cauchy, n_frfs);
  e_y.real() = ey_re.matrix();
  e_y.imag() = ey_im.matrix();
  // E^H L: sum_k conj(e_c) / x^2 = -sum_k 1 / ((u + conj c)(u + sigma_w)^2), by partial fractions
  // A / (u + conj c) - A / (u + sigma_w) + C / (u + sigma_w)^2 with A = 1 / (sigma_w - conj c)^2,
  // C = 1 / (conj c - sigma_w) (|conj c - sigma_w| >= -Re c > 0), and
  // sum_k 1 / (u_k + conj c) = -conj(T(c)).
  Eigen::VectorXcd e_lower(n_cauchy);
  for (Eigen::Index a = 0; a < n_cauchy; ++a) {
    const Complex d = std::conj(c(a)) - band.exp_window_decay_per_s;
    const Complex inverse_d = std::conj(d) / std::norm(d);
    const Complex coefficient_a = inverse_d * inverse_d;
    e_lower(a) = -(coefficient_a * (-std::conj(t(a)) - s1) + inverse_d * s2);
  }
  // M = E^H E by partial fractions, entry by entry (never stored).
  const auto m = [&c, &t](Eigen::Index a, Eigen::Index b) -> Complex {
    if (a == b) return Complex(t(a).real() / (-c(a).real()), 0.0);
    const Complex denominator = c(b) + std::conj(c(a));  // Re < 0: never zero
    return -(t(b) + std::conj(t(a))) * std::conj(denominator) / std::norm(denominator);
  };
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
  for (Eigen::Index r = 0; r < n_modes; ++r) {
    for (Eigen::Index q = r; q < n_modes; ++q) {
      // sum over u, v of conj(tau(a, u)) M(2r + u, 2q + v) tau(b, v), real part, written out
      // for the four columns a = 2r, 2r + 1 and b = 2q, 2q + 1.
      const Complex m11 = m(2 * r, 2 * q), m12 = m(2 * r, 2 * q + 1), m21 = m(2 * r + 1, 2 * q),
                    m22 = m(2 * r + 1, 2 * q + 1);
      const double block[2][2] = {{(m11 + m12 + m21 + m22).real(), -(m11 - m12 + m21 - m22).imag()},
                                  {(m11 + m12 - m21 - m22).imag(), (m11 - m12 - m21 + m22).real()}};
      for (int u = 0; u < 2; ++u) {
        for (int v = 0; v < 2; ++v) {
          g(2 * r + u, 2 * q + v) = block[u][v];
          g(2 * q + v, 2 * r + u) = block[u][v];
        }
      }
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
  g = d_inv.asDiagonal() * g * d_inv.asDiagonal();       // coefficient-wise: no temporary
  const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(g);  // in place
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
