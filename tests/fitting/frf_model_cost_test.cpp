// The analytic Jacobian of the refinement's cost function against ceres::GradientChecker.
#include "fitting/internal/frf_model_cost.hpp"

#include <random>

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

namespace redmill::fitting::internal {
namespace {

TEST(FrfModelCost, AnalyticJacobianMatchesNumericForEveryForm) {
#if defined(__SANITIZE_ADDRESS__)
  // Open bug: under ASan, ceres::GradientChecker's Jacobian buffers are freed through Eigen's
  // hand-made aligned free after a plain malloc (an Eigen alignment mismatch between Debian's
  // libceres and this build). The check itself passes in the Release suite.
  GTEST_SKIP() << "Eigen alignment mismatch with libceres under AddressSanitizer";
#endif
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int power = 0; power <= 2; ++power) {
    for (int modes : {1, 3}) {
      const double window_sigma = modes == 3 ? 4.0 : 0.0;
      std::vector<double> omega, weight;
      std::vector<std::complex<double>> data;
      for (int k = 1; k <= 40; ++k) {
        omega.push_back(60.0 * k);
        weight.push_back(0.5 + 0.5 * std::abs(u(rng)));
        data.emplace_back(u(rng), u(rng));
      }
      FrfModelCost cost(omega, data, weight, power, modes, window_sigma);
      std::vector<double> poles, residues, terms = {u(rng), u(rng)};
      for (int r = 0; r < modes; ++r) {
        poles.push_back(20.0 + 10.0 * std::abs(u(rng)));   // sigma
        poles.push_back(600.0 + 500.0 * r + 50 * u(rng));  // omega_d
        residues.push_back(u(rng));
        residues.push_back(u(rng));
      }
      // Scale so every term is of order one in the residuals.
      const double scale = std::pow(1000.0, -power);
      for (double& v : residues) v *= 30.0 * scale;
      terms[0] *= std::pow(1000.0, 2 - power);
      terms[1] *= scale;
      double const* parameters[] = {poles.data(), residues.data(), terms.data()};
      // Ridders' extrapolation (the checker's method) starts at 1e-2 |x| by default, a step of
      // 10 rad/s on omega_d that straddles the resonance; start at 1e-3 |x|.
      ceres::NumericDiffOptions numeric;
      numeric.ridders_relative_initial_step_size = 1e-3;
      const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
      ceres::GradientChecker checker(&cost, no_manifolds, numeric);
      ceres::GradientChecker::ProbeResults results;
      SCOPED_TRACE("power " + std::to_string(power) + " modes " + std::to_string(modes));
      EXPECT_TRUE(checker.Probe(parameters, 1e-6, &results)) << results.error_log.substr(0, 3000);
      EXPECT_LT(results.maximum_relative_error, 1e-6);
    }
  }
}

}  // namespace
}  // namespace redmill::fitting::internal
