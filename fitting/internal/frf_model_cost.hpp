#pragma once
// Internal (not installed): the Ceres cost function of the modal model on one complex FRF, with
// analytic derivatives. Included by refine.cpp and by the GradientChecker test only.
#include <complex>
#include <numbers>
#include <vector>

#include <ceres/cost_function.h>

namespace redmill::fitting::internal {

// Residuals 2 per bin: w_k [Re, Im](model(w_k) - H_k) with
//   model = x^p sum_r [A_r/(iw - s_r) + conj(A_r)/(iw - conj(s_r))] + L x^(p-2) + U x^p,
//   s_r = -sigma_r + i omega_dr, x = window_sigma + iw (window_sigma: exponential window decay).
// Parameter blocks: [0] poles (sigma_0, omega_d0, sigma_1, ...), 2M values;
//                   [1] residues (Re A_0, Im A_0, ...), 2M values; [2] residual terms (L, U).
class FrfModelCost final : public ceres::CostFunction {
 public:
  FrfModelCost(std::vector<double> omega, std::vector<std::complex<double>> data,
               std::vector<double> weight, int power, int modes, double window_sigma = 0.0)
      : omega_(std::move(omega)),
        data_(std::move(data)),
        weight_(std::move(weight)),
        power_(power),
        modes_(modes),
        window_sigma_(window_sigma) {
    set_num_residuals(static_cast<int>(2 * omega_.size()));
    mutable_parameter_block_sizes()->push_back(2 * modes);
    mutable_parameter_block_sizes()->push_back(2 * modes);
    mutable_parameter_block_sizes()->push_back(2);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* poles = parameters[0];
    const double* res = parameters[1];
    const double lower = parameters[2][0], upper = parameters[2][1];
    const std::complex<double> i(0.0, 1.0);
    const int m = modes_;
    for (std::size_t k = 0; k < omega_.size(); ++k) {
      const std::complex<double> iw = i * omega_[k];
      const std::complex<double> x = iw + window_sigma_;
      std::complex<double> factor(1.0, 0.0), low(1.0, 0.0);
      for (int q = 0; q < power_; ++q) factor *= x;
      for (int q = 0; q < power_ - 2; ++q) low *= x;
      for (int q = power_ - 2; q < 0; ++q) low /= x;
      std::complex<double> sum(0.0, 0.0);
      const double w = weight_[k];
      const auto row = static_cast<int>(2 * k);
      for (int r = 0; r < m; ++r) {
        const std::complex<double> s(-poles[2 * r], poles[2 * r + 1]);
        const std::complex<double> a(res[2 * r], res[2 * r + 1]);
        const std::complex<double> g1 = 1.0 / (iw - s), g2 = 1.0 / (iw - std::conj(s));
        sum += a * g1 + std::conj(a) * g2;
        if (jacobians && jacobians[0]) {
          // d/dsigma: ds = -1 for s and conj(s); d/domega_d: ds = i, dconj(s) = -i.
          const std::complex<double> d_sigma = factor * (-a * g1 * g1 - std::conj(a) * g2 * g2);
          const std::complex<double> d_omega =
              factor * (i * a * g1 * g1 - i * std::conj(a) * g2 * g2);
          jacobians[0][row * 2 * m + 2 * r] = w * d_sigma.real();
          jacobians[0][(row + 1) * 2 * m + 2 * r] = w * d_sigma.imag();
          jacobians[0][row * 2 * m + 2 * r + 1] = w * d_omega.real();
          jacobians[0][(row + 1) * 2 * m + 2 * r + 1] = w * d_omega.imag();
        }
        if (jacobians && jacobians[1]) {
          const std::complex<double> d_re = factor * (g1 + g2);
          const std::complex<double> d_im = factor * (i * g1 - i * g2);
          jacobians[1][row * 2 * m + 2 * r] = w * d_re.real();
          jacobians[1][(row + 1) * 2 * m + 2 * r] = w * d_re.imag();
          jacobians[1][row * 2 * m + 2 * r + 1] = w * d_im.real();
          jacobians[1][(row + 1) * 2 * m + 2 * r + 1] = w * d_im.imag();
        }
      }
      if (jacobians && jacobians[2]) {
        jacobians[2][row * 2] = w * low.real();
        jacobians[2][(row + 1) * 2] = w * low.imag();
        jacobians[2][row * 2 + 1] = w * factor.real();
        jacobians[2][(row + 1) * 2 + 1] = w * factor.imag();
      }
      const std::complex<double> e = factor * sum + lower * low + upper * factor - data_[k];
      residuals[row] = w * e.real();
      residuals[row + 1] = w * e.imag();
    }
    return true;
  }

 private:
  std::vector<double> omega_;
  std::vector<std::complex<double>> data_;
  std::vector<double> weight_;
  int power_;
  int modes_;
  double window_sigma_;
};

}  // namespace redmill::fitting::internal
