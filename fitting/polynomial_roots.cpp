#include "fitting/internal/polynomial_roots.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

namespace redmill::fitting::internal {
namespace {

using Complex = std::complex<double>;
constexpr double kEps = std::numeric_limits<double>::epsilon();

struct NewtonStep {
  Complex ratio;          // p(z) / p'(z)
  bool at_noise = false;  // |p(z)| within the rounding error of its evaluation
};

// p / p' at z by Horner's rule; for |z| > 1 on the reversed polynomial q(y) = y^n p(1 / y),
// y = 1 / z, so that no power of z overflows: p / p' = z q / (n q - y q').
NewtonStep newton_ratio(const Eigen::VectorXcd& c, Complex z) {
  const Eigen::Index n = c.size();
  NewtonStep step;
  if (std::abs(z) <= 1.0) {
    Complex p(1.0, 0.0), dp(0.0, 0.0);
    double bound = 1.0;  // sum |a_k| |z|^k, Horner-accumulated (the error bound's scale)
    const double r = std::abs(z);
    for (Eigen::Index k = n - 1; k >= 0; --k) {
      dp = dp * z + p;
      p = p * z + c(k);
      bound = bound * r + std::abs(c(k));
    }
    step.ratio = p / dp;
    step.at_noise = std::abs(p) <= 4.0 * static_cast<double>(n) * kEps * bound;
    return step;
  }
  const Complex y = 1.0 / z;
  const double r = std::abs(y);
  // q(y) = 1 + c(n-1) y + ... + c(0) y^n: Horner from c(0).
  Complex q = c(0), dq(0.0, 0.0);
  double bound = std::abs(c(0));
  for (Eigen::Index k = 1; k <= n; ++k) {
    const Complex a = k < n ? c(k) : Complex(1.0, 0.0);
    dq = dq * y + q;
    q = q * y + a;
    bound = bound * r + std::abs(a);
  }
  step.ratio = z * q / (static_cast<double>(n) * q - y * dq);
  step.at_noise = std::abs(q) <= 4.0 * static_cast<double>(n) * kEps * bound;
  return step;
}

}  // namespace

bool aberth_roots(const Eigen::VectorXcd& c, const Eigen::VectorXcd& start, Eigen::VectorXcd& roots,
                  int max_sweeps) {
  const Eigen::Index n = c.size();
  roots.resize(n);
  if (n == 0) return true;
  if (!c.allFinite()) return false;
  const Eigen::Index given = std::min<Eigen::Index>(start.size(), n);
  double radius = 0.0;
  for (Eigen::Index i = 0; i < given; ++i) {
    roots(i) = start(i);
    radius = std::max(radius, std::abs(start(i)));
  }
  if (!(radius > 0.0) || !std::isfinite(radius)) radius = 1.0;
  // New starts on a circle, turned off the real axis so that they meet no given root exactly.
  const Eigen::Index added = n - given;
  for (Eigen::Index k = 0; k < added; ++k) {
    const double angle = 2.0 * 3.14159265358979323846 * (static_cast<double>(k) + 0.25) /
                             static_cast<double>(added) +
                         0.4;
    roots(given + k) = std::polar(radius, angle);
  }
  std::vector<bool> done(static_cast<std::size_t>(n), false);
  Eigen::Index remaining = n;
  for (int sweep = 0; sweep < max_sweeps && remaining > 0; ++sweep) {
    for (Eigen::Index i = 0; i < n; ++i) {
      if (done[static_cast<std::size_t>(i)]) continue;
      const NewtonStep step = newton_ratio(c, roots(i));
      if (step.at_noise || !std::isfinite(std::abs(step.ratio))) {
        if (!step.at_noise) return false;
        done[static_cast<std::size_t>(i)] = true;
        --remaining;
        continue;
      }
      Complex repulsion(0.0, 0.0);
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j != i) repulsion += 1.0 / (roots(i) - roots(j));
      }
      const Complex correction = step.ratio / (1.0 - step.ratio * repulsion);
      if (!std::isfinite(correction.real()) || !std::isfinite(correction.imag())) return false;
      roots(i) -= correction;  // in place (Gauss-Seidel): later roots see the new value
      if (std::abs(correction) <= 2.0 * kEps * std::abs(roots(i))) {
        done[static_cast<std::size_t>(i)] = true;
        --remaining;
      }
    }
  }
  return remaining == 0;
}

}  // namespace redmill::fitting::internal
