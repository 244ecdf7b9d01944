#pragma once
// Gaussian-process (Kriging) regression of one scalar over the six joint angles.
//
// Model: y = mu + s * g(q), g ~ GP(0, sf^2 k(r)) + white noise sn^2, with mu and s the sample mean
// and standard deviation of y (targets are standardised; sf and sn are in those units). k is an
// ARD kernel of r^2 = sum_j (c_j / l_j)^2 with c_j the chord 2 sin(dq_j / 2) when angles wrap (a
// periodic embedding that keeps the kernel positive definite and makes q and q + 360 deg the same
// input) or the plain difference dq_j otherwise.
// Hyperparameters theta = (log l_1..l_6, log sf, log sn) maximise the log marginal likelihood
// (Ceres L-BFGS, analytic gradient), with a weak log-normal prior (sd `prior_log_sd`) that keeps
// them finite when the data cannot decide (a joint that never moves, very few samples).
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "idw/idw.hpp"
#include "modal/error.hpp"

namespace redmill::idw {

enum class GpKernel { kSquaredExponential = 0, kMatern52 = 1 };
const char* to_string(GpKernel kernel);  // "se", "matern52"
Expected<GpKernel> parse_gp_kernel(const std::string& text);

struct GpHyperparameters {
  std::array<double, kJoints> length_scale{1, 1, 1, 1, 1, 1};  // rad (of the chord when wrapping)
  double signal_std = 1.0;                                     // sf, standardised target units
  double noise_std = 1e-2;  // sn, standardised units (GpOptions::min_noise_std is added to it)
};

struct GpOptions {
  GpKernel kernel = GpKernel::kMatern52;
  bool wrap_angles = true;
  // Fit log(parameter) instead of the parameter (modal frequency, damping and stiffness are
  // positive and vary by factors; the map's predictions then stay positive).
  bool log_targets = true;
  int restarts = 3;           // L-BFGS runs from scaled initial length scales; best kept
  int max_iterations = 200;   // per run
  double prior_log_sd = 3.0;  // sd of the log-normal prior on length scales and noise
  // sd of the log-normal prior on the signal std around 1 (targets are standardised, so sf ~ 1);
  // it stops the "huge length scale, huge signal variance" drift of near-polynomial data, which
  // would leave the predictive variance to round-off.
  double signal_prior_log_sd = 1.0;
  double min_noise_std = 1e-3;  // floor on sn (standardised units) for a well-posed Cholesky

  Expected<void> validate() const;
};

struct GpFitSummary {
  bool converged = false;
  std::string message;
  double negative_log_likelihood = 0.0;  // at the optimum, without the prior
  int iterations = 0;
};

struct GpPrediction {
  double mean = 0.0;
  double std = 0.0;  // of the latent function (without observation noise), target units
};

// -log p(y | X, theta) for standardised targets y (no prior), and its gradient with respect to
// theta = (log l_1..6, log sf, log sn). Each column of y is one output with the same kernel (the
// sum of the columns' values; a vector is one output). Returns false when K is not positive
// definite.
bool gp_negative_log_likelihood(const std::vector<JointVector>& x, const Eigen::MatrixXd& y,
                                GpKernel kernel, bool wrap_angles, double min_noise_std,
                                const Eigen::Matrix<double, 8, 1>& theta, double* value,
                                Eigen::Matrix<double, 8, 1>* gradient);

class GaussianProcess {
 public:
  GaussianProcess() = default;

  // Fits the hyperparameters; needs at least kMinSamples samples.
  static Expected<GaussianProcess> fit(const std::vector<JointVector>& x,
                                       const std::vector<double>& y, const GpOptions& options,
                                       GpFitSummary* summary = nullptr);
  // One set of hyperparameters for several outputs over the same inputs (the components of one
  // vector quantity, e.g. a mode shape): each output is centred on its mean, all are divided by
  // their pooled standard deviation, and the sum of their log marginal likelihoods (with the same
  // prior as fit) is maximised. Conditioning each output on them (condition) gives the means of
  // the shared model: a GP mean depends on sf / sn only, not on the output's own scale (up to the
  // floor min_noise_std).
  static Expected<GpHyperparameters> fit_shared(const std::vector<JointVector>& x,
                                                const std::vector<std::vector<double>>& outputs,
                                                const GpOptions& options,
                                                GpFitSummary* summary = nullptr);
  // Conditions on the data with given hyperparameters (what reading a map file does).
  static Expected<GaussianProcess> condition(const std::vector<JointVector>& x,
                                             const std::vector<double>& y,
                                             const GpHyperparameters& hyperparameters,
                                             const GpOptions& options);

  // Mean and standard deviation of y (in the units of y as given to fit: the log when the caller
  // passes logs). O(n^2) with the precomputed Cholesky factor; thread-safe.
  GpPrediction predict(const JointVector& q) const;

  // Leave-one-out predictive means at the conditioning samples with these hyperparameters, in the
  // units of y as given (Rasmussen & Williams 2006, Eq. 5.12: mu_-i = y_i - [K^-1 y]_i /
  // [K^-1]_ii): the exact held-out prediction of each sample, from one factorisation.
  std::vector<double> leave_one_out_means() const;
  // Their predictive standard deviations (observation noise included), units of y: s sqrt(1 /
  // [K^-1]_ii) (same reference).
  std::vector<double> leave_one_out_stds() const;

  // The posterior covariance of the latent function between the queries, units of y squared:
  // s^2 (sf^2 k(a, b) - k_a^T K^-1 k_b); its diagonal is predict()'s std squared. It does not
  // depend on the observed values, so conditioning it on a further input (a rank-one update with
  // noise_variance()) gives exactly the covariance that measuring there would leave.
  Eigen::MatrixXd posterior_covariance(const std::vector<JointVector>& q) const;
  // The variance of one observation's noise, units of y squared: s^2 (sn^2 + min_noise_std^2).
  double noise_variance() const { return scale_ * scale_ * noise_variance_; }

  const GpHyperparameters& hyperparameters() const { return hyper_; }
  int samples() const { return static_cast<int>(x_.rows()); }

  static constexpr int kMinSamples = 3;

 private:
  GpKernel kernel_ = GpKernel::kMatern52;
  bool wrap_ = true;
  GpHyperparameters hyper_;
  double mean_ = 0.0, scale_ = 1.0;
  double noise_variance_ = 0.0;                       // sn^2 + min_noise_std^2, standardised units
  Eigen::Matrix<double, Eigen::Dynamic, kJoints> x_;  // inputs (chord embedding handled in k)
  std::array<double, kJoints> inv_length_{};
  Eigen::VectorXd alpha_;     // K^-1 (y - mu) / s
  Eigen::MatrixXd cholesky_;  // lower factor L of K
};

}  // namespace redmill::idw
