#include "fitting/poles.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <unsupported/Eigen/FFT>

#include "fitting/internal/polynomial_roots.hpp"
#include "modal/constants.hpp"

namespace redmill::fitting {
namespace {

// Roots of the monic polynomial x^n + c(n-1) x^(n-1) + ... + c(0), as eigenvalues of its
// companion matrix, which is already upper Hessenberg (no reduction needed).
Eigen::VectorXcd monic_roots(const Eigen::VectorXcd& c) {
  const Eigen::Index n = c.size();
  Eigen::MatrixXcd companion = Eigen::MatrixXcd::Zero(n, n);
  for (Eigen::Index i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  companion.col(n - 1) = -c;
  Eigen::ComplexSchur<Eigen::MatrixXcd> schur(n);
  schur.computeFromHessenberg(companion, Eigen::MatrixXcd::Identity(n, n), false);
  if (schur.info() != Eigen::Success) {
    Eigen::ComplexEigenSolver<Eigen::MatrixXcd> solver(companion, false);
    return solver.eigenvalues();
  }
  return schur.matrixT().diagonal();
}

// Roots of the real monic polynomial x^n + c(n-1) x^(n-1) + ... + c(0), from the real Schur
// form of its (Hessenberg) companion matrix: 2 x 2 diagonal blocks hold the conjugate pairs.
Eigen::VectorXcd real_monic_roots(const Eigen::VectorXd& c) {
  const Eigen::Index n = c.size();
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  companion.col(n - 1) = -c;
  Eigen::RealSchur<Eigen::MatrixXd> schur(n);
  schur.computeFromHessenberg(companion, Eigen::MatrixXd::Identity(n, n), false);
  if (schur.info() != Eigen::Success) return monic_roots(c.cast<std::complex<double>>());
  const Eigen::MatrixXd& t = schur.matrixT();
  Eigen::VectorXcd roots(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (i + 1 < n && t(i + 1, i) != 0.0) {
      const double mean = 0.5 * (t(i, i) + t(i + 1, i + 1));
      const double half = 0.5 * (t(i, i) - t(i + 1, i + 1));
      const std::complex<double> root =
          std::sqrt(std::complex<double>(half * half + t(i, i + 1) * t(i + 1, i), 0.0));
      roots(i) = mean + root;
      roots(i + 1) = mean - root;
      ++i;
    } else {
      roots(i) = t(i, i);
    }
  }
  return roots;
}

bool physical(const Pole& pole, double lo_hz, double hi_hz, double max_zeta) {
  const std::complex<double> s = pole.s;
  if (!std::isfinite(s.real()) || !std::isfinite(s.imag())) return false;
  if (!(s.imag() > 0.0) || !(s.real() < 0.0)) return false;
  const double fd = pole.damped_frequency_hz();
  if (fd < lo_hz || fd > hi_hz) return false;
  return pole.damping_ratio() < max_zeta;
}

// Keeps the physical poles of `all` (and their residue rows), by frequency.
void keep_physical(PoleSweep& sweep, int order, const std::vector<Pole>& all,
                   const Eigen::MatrixXcd& residues, double lo_hz, double hi_hz, double max_zeta) {
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (physical(all[i], lo_hz, hi_hz, max_zeta)) kept.push_back(i);
  }
  std::sort(kept.begin(), kept.end(), [&](std::size_t a, std::size_t b) {
    return all[a].damped_frequency_hz() < all[b].damped_frequency_hz();
  });
  std::vector<Pole> poles;
  std::vector<Eigen::VectorXcd> rows;
  for (const std::size_t i : kept) {
    poles.push_back(all[i]);
    if (residues.size() > 0) rows.push_back(residues.row(static_cast<Eigen::Index>(i)).transpose());
  }
  sweep.orders.push_back(order);
  sweep.poles.push_back(std::move(poles));
  if (residues.size() > 0) sweep.residues.push_back(std::move(rows));
}

// (x)^p with x = sigma_window + s: turns a residue of the FRF's own form into a receptance one.
std::complex<double> form_factor(const FrfBand& band, std::complex<double> s) {
  std::complex<double> f(1.0, 0.0);
  for (int q = 0; q < derivative_order(band.form); ++q) f *= band.exp_window_decay_per_s + s;
  return f;
}

// sum_{k<n} q^k given q and q^n, accurate near q = 1.
std::complex<double> geometric_sum(std::complex<double> q, std::complex<double> q_n,
                                   Eigen::Index n) {
  const auto nn = static_cast<double>(n);
  const std::complex<double> d = q - 1.0;
  if (std::abs(d) * nn < 1e-3) {
    return nn + d * (nn * (nn - 1.0) / 2.0) + d * d * (nn * (nn - 1.0) * (nn - 2.0) / 6.0);
  }
  return (1.0 - q_n) / (1.0 - q);
}

// LSCE: complex amplitudes c of h(k) = sum_a c_a z_a^k (k < n) fitted to every FRF's impulse
// response (columns of `impulse`), least squares over all samples. The roots outside the unit
// circle (growing exponentials, never a physical pole) are left out of the fit and get c = 0.
// The Gram matrix of decaying exponentials is a geometric sum, so the cost is one pass over the
// samples per root.
Eigen::MatrixXcd exponential_amplitudes(const Eigen::VectorXcd& z,
                                        const Eigen::MatrixXcd& impulse) {
  const Eigen::Index n = impulse.rows();
  std::vector<Eigen::Index> inside;
  for (Eigen::Index a = 0; a < z.size(); ++a) {
    if (std::abs(z(a)) < 1.0) inside.push_back(a);
  }
  const auto roots = static_cast<Eigen::Index>(inside.size());
  Eigen::MatrixXcd out = Eigen::MatrixXcd::Zero(z.size(), impulse.cols());
  if (roots == 0) return out;
  Eigen::VectorXcd zi(roots), zi_n(roots);
  for (Eigen::Index a = 0; a < roots; ++a) {
    zi(a) = z(inside[static_cast<std::size_t>(a)]);
    zi_n(a) = std::exp(static_cast<double>(n) * std::log(zi(a)));
  }
  Eigen::MatrixXcd gram(roots, roots);
  for (Eigen::Index a = 0; a < roots; ++a) {
    for (Eigen::Index b = a; b < roots; ++b) {
      const std::complex<double> g =
          geometric_sum(std::conj(zi(a)) * zi(b), std::conj(zi_n(a)) * zi_n(b), n);
      gram(a, b) = g;
      gram(b, a) = std::conj(g);
    }
  }
  Eigen::MatrixXcd rhs(roots, impulse.cols());
  for (Eigen::Index j = 0; j < impulse.cols(); ++j) {
    const std::complex<double>* h = impulse.col(j).data();
    for (Eigen::Index a = 0; a < roots; ++a) {
      const std::complex<double> step = std::conj(zi(a));
      std::complex<double> v(1.0, 0.0), acc(0.0, 0.0);
      for (Eigen::Index k = 0; k < n; ++k) {
        acc += v * h[k];
        v *= step;
      }
      rhs(a, j) = acc;
    }
  }
  const Eigen::MatrixXcd c = gram.ldlt().solve(rhs);
  for (Eigen::Index a = 0; a < roots; ++a) out.row(inside[static_cast<std::size_t>(a)]) = c.row(a);
  return out;
}

Expected<PoleSweep> lsce(const FrfBand& band, const PoleSweepOptions& options) {
  const Eigen::Index n_bins = band.bins();
  const Eigen::Index m = band.frfs();
  const int n_max = options.max_order;
  const Eigen::Index rows_per_frf = n_bins - n_max;
  if (rows_per_frf <= 0 || rows_per_frf * m < 2 * (n_max + 1)) {
    return fail(fmt::format("fit: LSCE order {} needs more than {} bins in the band (it has {})",
                            n_max, n_max + 2 * (n_max + 1) / m, n_bins));
  }
  // Complex base-band impulse response at the band's own interval dt = 1 / (N df).
  const double dt = 1.0 / (static_cast<double>(n_bins) * band.df_hz);
  Eigen::FFT<double> fft;
  Eigen::MatrixXcd impulse(n_bins, m);
  Eigen::VectorXd scale(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    std::vector<std::complex<double>> spectrum(band.values.col(j).data(),
                                               band.values.col(j).data() + n_bins);
    const double peak = band.values.col(j).cwiseAbs().maxCoeff();
    scale(j) = peak > 0.0 ? peak : 1.0;
    for (auto& v : spectrum) v /= scale(j);
    std::vector<std::complex<double>> h;
    fft.inv(h, spectrum);
    impulse.col(j) = Eigen::Map<const Eigen::VectorXcd>(h.data(), n_bins);
  }
  // Every order's LS problem uses the leading columns 0..n of the block Hankel matrix
  // [h(r + c)], so one triangular factor R serves them all. R^H R is the Gram matrix, whose
  // entries follow from the shift structure: G(a+1, b+1) = G(a, b) - conj(h(a)) h(b)
  // + conj(h(rows + a)) h(rows + b), per FRF.
  Eigen::MatrixXcd r_factor;
  if (options.lsce_gram) {
    const int size = n_max + 1;
    Eigen::MatrixXcd gram = Eigen::MatrixXcd::Zero(size, size);
    for (Eigen::Index j = 0; j < m; ++j) {
      const auto h = impulse.col(j);
      for (int b = 0; b < size; ++b) {
        gram(0, b) += h.segment(0, rows_per_frf).dot(h.segment(b, rows_per_frf));
      }
    }
    for (int a = 0; a + 1 < size; ++a) {
      for (int b = a; b + 1 < size; ++b) {
        std::complex<double> g = gram(a, b);
        for (Eigen::Index j = 0; j < m; ++j) {
          const auto h = impulse.col(j);
          g += -std::conj(h(a)) * h(b) + std::conj(h(rows_per_frf + a)) * h(rows_per_frf + b);
        }
        gram(a + 1, b + 1) = g;
      }
    }
    for (int a = 0; a < size; ++a) {
      gram(a, a) = gram(a, a).real();
      for (int b = 0; b < a; ++b) gram(a, b) = std::conj(gram(b, a));
    }
    Eigen::LLT<Eigen::MatrixXcd> llt(gram);
    if (llt.info() == Eigen::Success) {
      const Eigen::VectorXd d = llt.matrixLLT().diagonal().real();
      // Squaring the condition number costs accuracy: only a well-conditioned factor is used.
      if (d.minCoeff() > 1e-6 * d.maxCoeff()) r_factor = llt.matrixU();
    }
  }
  if (r_factor.size() == 0) {
    Eigen::MatrixXcd hankel(rows_per_frf * m, n_max + 1);
    for (Eigen::Index j = 0; j < m; ++j) {
      for (Eigen::Index r = 0; r < rows_per_frf; ++r) {
        for (int c = 0; c <= n_max; ++c) hankel(j * rows_per_frf + r, c) = impulse(r + c, j);
      }
    }
    Eigen::HouseholderQR<Eigen::MatrixXcd> qr(hankel);
    r_factor = qr.matrixQR().topRows(n_max + 1).triangularView<Eigen::Upper>();
  }
  const double f0 = band.f_hz(0);
  const double lo = band.f_hz(0), hi = band.f_hz(n_bins - 1);
  PoleSweep sweep;
  sweep.method = PoleMethod::kLsce;
  sweep.dt_s = dt;
  Eigen::VectorXcd z;
  for (int n = options.min_order; n <= n_max; n += options.order_step) {
    const Eigen::VectorXcd a =
        r_factor.topLeftCorner(n, n).triangularView<Eigen::Upper>().solve(-r_factor.col(n).head(n));
    const Eigen::VectorXcd previous = z;
    if (!options.warm_started_roots || previous.size() == 0 ||
        !internal::aberth_roots(a, previous, z)) {
      z = monic_roots(a);
    }
    std::vector<Pole> all;
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      std::complex<double> s = std::log(z(i)) / dt;
      if (s.imag() < 0.0) s += std::complex<double>(0.0, kTwoPi / dt);
      s += std::complex<double>(0.0, kTwoPi * f0);
      all.push_back(Pole{s});
    }
    Eigen::MatrixXcd residues;
    if (options.model_residues) {
      // h(k) ~ dt A z^k / (1 - z^N) for a mode A / (iw - s) sampled on the band's N bins.
      residues = exponential_amplitudes(z, impulse);
      for (Eigen::Index i = 0; i < z.size(); ++i) {
        const std::complex<double> factor =
            (1.0 - std::exp(static_cast<double>(n_bins) * std::log(z(i)))) / dt /
            form_factor(band, all[static_cast<std::size_t>(i)].s);
        for (Eigen::Index j = 0; j < m; ++j) residues(i, j) *= factor * scale(j);
      }
    }
    keep_physical(sweep, n, all, residues, lo, hi, options.max_damping_ratio);
  }
  return sweep;
}

Expected<PoleSweep> lscf(const FrfBand& band, const PoleSweepOptions& options) {
  const Eigen::Index n_bins = band.bins();
  const Eigen::Index m = band.frfs();
  const int n_max = options.max_order;
  if (n_bins < n_max + 2) {
    return fail(fmt::format("fit: LSCF order {} needs at least {} bins in the band (it has {})",
                            n_max, n_max + 2, n_bins));
  }
  const double hi = band.f_hz(n_bins - 1);
  const double lo = band.f_hz(0);
  const double dt = 1.0 / (2.0 * hi);
  // Toeplitz generators: r(d) = sum cos(w dt d); per FRF s(d) = -Re sum H exp(-i w dt d) for
  // d in [-n_max, n_max]; t(d) = sum |H|^2 cos(w dt d).
  Eigen::VectorXd r = Eigen::VectorXd::Zero(n_max + 1);
  Eigen::MatrixXd s_pos = Eigen::MatrixXd::Zero(n_max + 1, m), s_neg = s_pos;
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(n_max + 1, m);
  Eigen::VectorXd scale(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    const double peak = band.values.col(j).cwiseAbs().maxCoeff();
    scale(j) = peak > 0.0 ? 1.0 / peak : 1.0;
  }
  for (Eigen::Index k = 0; k < n_bins; ++k) {
    const double wdt = kTwoPi * band.f_hz(k) * dt;
    const std::complex<double> step = std::polar(1.0, -wdt);
    std::complex<double> e(1.0, 0.0);  // exp(-i w dt d)
    for (int d = 0; d <= n_max; ++d) {
      r(d) += e.real();
      for (Eigen::Index j = 0; j < m; ++j) {
        const std::complex<double> h = band.values(k, j) * scale(j);
        s_pos(d, j) -= (h * e).real();
        s_neg(d, j) -= (h * std::conj(e)).real();
        t(d, j) += std::norm(h) * e.real();
      }
      e *= step;
    }
  }
  PoleSweep sweep;
  sweep.method = PoleMethod::kLscf;
  sweep.dt_s = dt;
  std::vector<Eigen::MatrixXd> sn(static_cast<std::size_t>(m));
  Eigen::VectorXcd x;
  for (int n = options.min_order; n <= n_max; n += options.order_step) {
    const int size = n + 1;
    Eigen::MatrixXd rn(size, size);
    for (int i = 0; i < size; ++i)
      for (int jj = 0; jj < size; ++jj) rn(i, jj) = r(std::abs(i - jj));
    const Eigen::LDLT<Eigen::MatrixXd> r_inv(rn);
    Eigen::MatrixXd reduced = Eigen::MatrixXd::Zero(size, size);
    for (Eigen::Index o = 0; o < m; ++o) {
      Eigen::MatrixXd& s_o = sn[static_cast<std::size_t>(o)];
      s_o.resize(size, size);
      Eigen::MatrixXd tn(size, size);
      for (int i = 0; i < size; ++i) {
        for (int jj = 0; jj < size; ++jj) {
          const int d = jj - i;
          s_o(i, jj) = d >= 0 ? s_pos(d, o) : s_neg(-d, o);
          tn(i, jj) = t(std::abs(d), o);
        }
      }
      reduced += tn - s_o.transpose() * r_inv.solve(s_o);
    }
    const Eigen::VectorXd a = reduced.topLeftCorner(n, n).ldlt().solve(-reduced.col(n).head(n));
    const Eigen::VectorXcd previous = x;
    if (!options.warm_started_roots || previous.size() == 0 ||
        !internal::aberth_roots(a.cast<std::complex<double>>(), previous, x)) {
      x = real_monic_roots(a);
    }
    std::vector<Pole> all;
    for (Eigen::Index i = 0; i < x.size(); ++i) all.push_back(Pole{-std::log(x(i)) / dt});
    Eigen::MatrixXcd residues;
    if (options.model_residues) {
      // Numerator b = -R^-1 S a of each FRF; near a pole x_r = exp(-s dt),
      // H ~ B(x_r) / (A'(x_r) (-dt x_r) (iw - s)).
      Eigen::VectorXd a_full(size);
      a_full.head(n) = a;
      a_full(n) = 1.0;
      residues.resize(x.size(), m);
      std::vector<Eigen::VectorXd> b(static_cast<std::size_t>(m));
      for (Eigen::Index o = 0; o < m; ++o) {
        b[static_cast<std::size_t>(o)] = -r_inv.solve(sn[static_cast<std::size_t>(o)] * a_full);
      }
      for (Eigen::Index i = 0; i < x.size(); ++i) {
        std::complex<double> derivative(0.0, 0.0), power(1.0, 0.0);
        for (int d = 1; d <= n; ++d) {
          derivative += static_cast<double>(d) * a_full(d) * power;
          power *= x(i);
        }
        const std::complex<double> denominator =
            derivative * (-dt * x(i)) * form_factor(band, all[static_cast<std::size_t>(i)].s);
        for (Eigen::Index o = 0; o < m; ++o) {
          const Eigen::VectorXd& bo = b[static_cast<std::size_t>(o)];
          std::complex<double> numerator(0.0, 0.0);
          for (int d = n; d >= 0; --d) numerator = numerator * x(i) + bo(d);
          residues(i, o) = numerator / denominator / scale(o);
        }
      }
    }
    keep_physical(sweep, n, all, residues, lo, hi, options.max_damping_ratio);
  }
  return sweep;
}

}  // namespace

std::string_view to_string(PoleMethod method) {
  return method == PoleMethod::kLsce ? "lsce" : "lscf";
}

double Pole::natural_frequency_hz() const { return std::abs(s) / kTwoPi; }
double Pole::damped_frequency_hz() const { return s.imag() / kTwoPi; }
double Pole::damping_ratio() const { return -s.real() / std::abs(s); }

Expected<void> PoleSweepOptions::validate() const {
  if (min_order < 1) return fail(fmt::format("fit: min_order = {} must be >= 1", min_order));
  if (max_order < min_order) {
    return fail(fmt::format("fit: max_order = {} must be >= min_order = {}", max_order, min_order));
  }
  if (max_order > 400) return fail(fmt::format("fit: max_order = {} must be <= 400", max_order));
  if (order_step < 1) return fail(fmt::format("fit: order_step = {} must be >= 1", order_step));
  if (!(max_damping_ratio > 0.0 && max_damping_ratio <= 1.0)) {
    return fail(fmt::format("fit: max_damping_ratio = {} must be in (0, 1]", max_damping_ratio));
  }
  return {};
}

Expected<PoleSweep> estimate_poles(const FrfBand& band, const PoleSweepOptions& options) {
  if (auto valid = options.validate(); !valid) return tl::unexpected(valid.error());
  if (band.bins() < 2 || band.frfs() < 1) return fail("fit: empty band");
  return options.method == PoleMethod::kLsce ? lsce(band, options) : lscf(band, options);
}

}  // namespace redmill::fitting
