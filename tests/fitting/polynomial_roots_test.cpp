// The warm-started polynomial roots of the pole sweeps (fitting/internal/polynomial_roots.hpp)
// against the companion matrix's Schur form: known roots, the fallback, and every order of LSCE
// and LSCF sweeps (single FRF, windowed, coupled 2x2) giving the same poles, diagram and modes.
#include <gtest/gtest.h>

#include <algorithm>
#include <complex>
#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>

#include "fitting/internal/polynomial_roots.hpp"
#include "fitting/modal_fit.hpp"
#include "fitting/poles.hpp"
#include "tests/fitting/synthetic.hpp"

namespace redmill::fitting {
namespace {

using Complex = std::complex<double>;

// Monic coefficients c(0..n-1) of prod (x - r_i).
Eigen::VectorXcd coefficients_of(const std::vector<Complex>& roots) {
  std::vector<Complex> p = {Complex(1.0, 0.0)};  // highest power first
  for (const Complex& r : roots) {
    std::vector<Complex> next(p.size() + 1, Complex(0.0, 0.0));
    for (std::size_t k = 0; k < p.size(); ++k) {
      next[k] += p[k];
      next[k + 1] -= r * p[k];
    }
    p = next;
  }
  const Eigen::Index n = static_cast<Eigen::Index>(roots.size());
  Eigen::VectorXcd c(n);
  for (Eigen::Index k = 0; k < n; ++k) c(k) = p[static_cast<std::size_t>(n - k)];
  return c;
}

// Largest distance from each expected root to the nearest found one, relative to its size.
double worst_relative_miss(const std::vector<Complex>& expected, const Eigen::VectorXcd& found) {
  double worst = 0.0;
  for (const Complex& r : expected) {
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < found.size(); ++i) best = std::min(best, std::abs(found(i) - r));
    worst = std::max(worst, best / std::max(std::abs(r), 1e-300));
  }
  return worst;
}

TEST(PolynomialRoots, AberthFindsKnownRootsFromColdAndWarmStarts) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> radius(0.6, 1.0), angle(-3.1, 3.1);
  // Like an LSCE polynomial: roots z = exp(s dt) inside the unit circle, 40 of them.
  std::vector<Complex> roots;
  for (int i = 0; i < 40; ++i) roots.push_back(std::polar(radius(rng), angle(rng)));
  const Eigen::VectorXcd c = coefficients_of(roots);
  Eigen::VectorXcd found;
  ASSERT_TRUE(internal::aberth_roots(c, Eigen::VectorXcd(), found));  // cold: all on a circle
  EXPECT_LT(worst_relative_miss(roots, found), 1e-8);
  // Warm: 36 of the roots perturbed, 4 topped up by the solver.
  Eigen::VectorXcd start(36);
  for (int i = 0; i < 36; ++i) start(i) = roots[static_cast<std::size_t>(i)] * Complex(1.01, 0.01);
  ASSERT_TRUE(internal::aberth_roots(c, start, found));
  EXPECT_LT(worst_relative_miss(roots, found), 1e-8);
  // Magnitudes from 1e-2 to 1e2 (the reversed evaluation outside the unit circle).
  const std::vector<Complex> wide = {
      {1e-2, 0.0}, {0.0, 0.5}, {3.0, -1.0}, {-40.0, 7.0}, {1e2, 0.0}};
  ASSERT_TRUE(internal::aberth_roots(coefficients_of(wide), Eigen::VectorXcd(), found));
  EXPECT_LT(worst_relative_miss(wide, found), 1e-10);
}

TEST(PolynomialRoots, AberthReportsWhatItCannotSolve) {
  Eigen::VectorXcd found;
  Eigen::VectorXcd bad(3);
  bad << Complex(1.0, 0.0), Complex(std::numeric_limits<double>::quiet_NaN(), 0.0),
      Complex(0.0, 0.0);
  EXPECT_FALSE(internal::aberth_roots(bad, Eigen::VectorXcd(), found));
  // A triple root converges only linearly: with 3 sweeps it is not done, and says so.
  const std::vector<Complex> triple = {{0.5, 0.5}, {0.5, 0.5}, {0.5, 0.5}, {-0.3, 0.1}};
  EXPECT_FALSE(internal::aberth_roots(coefficients_of(triple), Eigen::VectorXcd(), found, 3));
}

using Case = testing::SweepCase;

PoleSweepOptions thirty_orders(PoleMethod method, bool warm) {
  PoleSweepOptions o;
  o.method = method;
  o.max_order = 60;
  o.warm_started_roots = warm;
  return o;
}

TEST(PolynomialRoots, WarmStartedSweepsGiveTheSchurFormsPolesOnEveryOrder) {
  for (const Case& c : testing::sweep_cases(2000)) {
    auto band = select_band(c.frfs, 0.0, 0.0);
    ASSERT_TRUE(band) << band.error().message;
    band->exp_window_decay_per_s = c.window_sigma;
    for (PoleMethod method : {PoleMethod::kLsce, PoleMethod::kLscf}) {
      const auto warm = estimate_poles(*band, thirty_orders(method, true));
      const auto schur = estimate_poles(*band, thirty_orders(method, false));
      ASSERT_TRUE(warm && schur);
      ASSERT_EQ(warm->orders, schur->orders);
      std::size_t poles = 0;
      for (std::size_t i = 0; i < warm->orders.size(); ++i) {
        const std::string where = std::string(c.name) + " " + std::string(to_string(method)) +
                                  " order " + std::to_string(warm->orders[i]);
        ASSERT_EQ(warm->poles[i].size(), schur->poles[i].size()) << where;
        for (std::size_t j = 0; j < warm->poles[i].size(); ++j) {
          const Complex a = warm->poles[i][j].s, b = schur->poles[i][j].s;
          EXPECT_LE(std::abs(a - b), 1e-9 * std::abs(b))
              << where << " pole " << schur->poles[i][j].natural_frequency_hz() << " Hz";
          ++poles;
        }
        for (std::size_t j = 0; j < warm->residues[i].size(); ++j) {
          const Eigen::VectorXcd& ra = warm->residues[i][j];
          const Eigen::VectorXcd& rb = schur->residues[i][j];
          EXPECT_LE((ra - rb).norm(), 1e-7 * rb.norm()) << where << " residues of pole " << j;
        }
      }
      EXPECT_GE(poles, 50u) << c.name;  // the sweeps compare many poles, not a few

      // The whole fit: the same stable poles and the same selected modes.
      FitOptions warm_fit, schur_fit;
      warm_fit.sweep = thirty_orders(method, true);
      schur_fit.sweep = thirty_orders(method, false);
      warm_fit.exp_window_decay_per_s = schur_fit.exp_window_decay_per_s = c.window_sigma;
      const FitResult a = fit_modes(c.frfs, warm_fit);
      const FitResult b = fit_modes(c.frfs, schur_fit);
      EXPECT_EQ(a.summary.success, b.summary.success) << c.name;
      EXPECT_EQ(a.summary.stable_poles, b.summary.stable_poles) << c.name;
      ASSERT_EQ(a.poles.size(), b.poles.size()) << c.name;
      for (std::size_t r = 0; r < a.poles.size(); ++r) {
        EXPECT_NEAR(a.poles[r].natural_frequency_hz(), b.poles[r].natural_frequency_hz(),
                    1e-9 * b.poles[r].natural_frequency_hz())
            << c.name;
        EXPECT_NEAR(a.poles[r].damping_ratio(), b.poles[r].damping_ratio(),
                    1e-7 * b.poles[r].damping_ratio())
            << c.name;
      }
    }
  }
}

}  // namespace
}  // namespace redmill::fitting
