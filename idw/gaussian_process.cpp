#include "idw/gaussian_process.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <Eigen/Cholesky>

#include "modal/constants.hpp"

namespace redmill::idw {
namespace {

constexpr double kSqrt5 = 2.23606797749978969641;
using Theta = Eigen::Matrix<double, 8, 1>;

// Per-joint coordinate difference used by the kernel: the chord of the angle difference when
// wrapping (Euclidean distance of (cos q, sin q) points), else the plain difference.
inline double feature_difference(double a, double b, bool wrap) {
  return wrap ? 2.0 * std::sin(0.5 * (a - b)) : a - b;
}

// k(r) and dk/d(r^2) for the unit-variance kernel.
inline void kernel_value(GpKernel kernel, double r2, double* k, double* dk_dr2) {
  if (kernel == GpKernel::kSquaredExponential) {
    *k = std::exp(-0.5 * r2);
    if (dk_dr2) *dk_dr2 = -0.5 * *k;
    return;
  }
  const double r = std::sqrt(r2);
  const double e = std::exp(-kSqrt5 * r);
  *k = (1.0 + kSqrt5 * r + 5.0 / 3.0 * r2) * e;
  if (dk_dr2) *dk_dr2 = -5.0 / 6.0 * (1.0 + kSqrt5 * r) * e;
}

struct Standardised {
  Eigen::VectorXd y;
  double mean = 0.0;
  double scale = 1.0;
};

Standardised standardise(const std::vector<double>& values) {
  Standardised s;
  const int n = static_cast<int>(values.size());
  s.y.resize(n);
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / n;
  double ss = 0.0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  const double sd = n > 1 ? std::sqrt(ss / (n - 1)) : 0.0;
  s.scale = sd > 1e-300 * std::max(1.0, std::abs(s.mean)) && sd > 0.0 ? sd : 1.0;
  for (int i = 0; i < n; ++i) s.y[i] = (values[i] - s.mean) / s.scale;
  return s;
}

Expected<void> check_data(const std::vector<JointVector>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) {
    return fail("Gaussian process: " + std::to_string(x.size()) + " postures for " +
                std::to_string(y.size()) + " values");
  }
  if (static_cast<int>(x.size()) < GaussianProcess::kMinSamples) {
    return fail("Gaussian process: " + std::to_string(x.size()) + " samples; needs at least " +
                std::to_string(GaussianProcess::kMinSamples));
  }
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i])) {
      return fail("Gaussian process: value of sample " + std::to_string(i) + " is not finite");
    }
    for (int j = 0; j < kJoints; ++j) {
      if (!std::isfinite(x[i][j])) {
        return fail("Gaussian process: joint " + std::to_string(j + 1) + " of sample " +
                    std::to_string(i) + " is not finite");
      }
    }
  }
  return {};
}

class NegativeLogPosterior final : public ceres::FirstOrderFunction {
 public:
  NegativeLogPosterior(const std::vector<JointVector>& x, const Eigen::MatrixXd& y,
                       const GpOptions& options, const Theta& prior_mean)
      : x_(x), y_(y), options_(options), prior_mean_(prior_mean) {}

  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    const Theta theta = Eigen::Map<const Theta>(parameters);
    Theta g;
    double value = 0.0;
    if (!gp_negative_log_likelihood(x_, y_, options_.kernel, options_.wrap_angles,
                                    options_.min_noise_std, theta, &value,
                                    gradient ? &g : nullptr)) {
      return false;
    }
    Theta inv_var = Theta::Constant(1.0 / (options_.prior_log_sd * options_.prior_log_sd));
    inv_var[6] = 1.0 / (options_.signal_prior_log_sd * options_.signal_prior_log_sd);
    const Theta delta = theta - prior_mean_;
    *cost = value + 0.5 * (inv_var.array() * delta.array().square()).sum();
    if (gradient) {
      Eigen::Map<Theta> out(gradient);
      out = g + (inv_var.array() * delta.array()).matrix();
    }
    return std::isfinite(*cost);
  }
  int NumParameters() const override { return 8; }

 private:
  const std::vector<JointVector>& x_;
  const Eigen::MatrixXd& y_;  // one column per output, all with the same hyperparameters
  GpOptions options_;
  Theta prior_mean_;
};

GpHyperparameters from_theta(const Theta& theta, double min_noise_std) {
  GpHyperparameters h;
  for (int j = 0; j < kJoints; ++j) h.length_scale[j] = std::exp(theta[j]);
  h.signal_std = std::exp(theta[6]);
  (void)min_noise_std;
  h.noise_std = std::exp(theta[7]);  // free part; min_noise_std is added in condition()
  return h;
}

}  // namespace

const char* to_string(GpKernel kernel) {
  return kernel == GpKernel::kSquaredExponential ? "se" : "matern52";
}

Expected<GpKernel> parse_gp_kernel(const std::string& text) {
  if (text == "se" || text == "squared_exponential") return GpKernel::kSquaredExponential;
  if (text == "matern52") return GpKernel::kMatern52;
  return fail("GP kernel '" + text + "': expected 'se' or 'matern52'");
}

Expected<void> GpOptions::validate() const {
  if (restarts < 1) return fail("GP options: restarts = " + std::to_string(restarts) + ": >= 1");
  if (max_iterations < 1) return fail("GP options: max_iterations must be >= 1");
  if (!(prior_log_sd > 0.0)) return fail("GP options: prior_log_sd must be > 0");
  if (!(signal_prior_log_sd > 0.0)) return fail("GP options: signal_prior_log_sd must be > 0");
  if (!(min_noise_std > 0.0)) return fail("GP options: min_noise_std must be > 0");
  return {};
}

bool gp_negative_log_likelihood(const std::vector<JointVector>& x, const Eigen::MatrixXd& y,
                                GpKernel kernel, bool wrap_angles, double min_noise_std,
                                const Theta& theta, double* value, Theta* gradient) {
  const int n = static_cast<int>(x.size());
  std::array<double, kJoints> inv_l2{};
  for (int j = 0; j < kJoints; ++j) inv_l2[j] = std::exp(-2.0 * theta[j]);
  const double sf2 = std::exp(2.0 * theta[6]);
  const double sn2_free = std::exp(2.0 * theta[7]);
  const double sn2 = sn2_free + min_noise_std * min_noise_std;

  Eigen::MatrixXd k(n, n);
  // Per-pair pieces for the gradient: dk/dr2 and the squared feature differences.
  Eigen::MatrixXd dk(gradient ? n : 0, gradient ? n : 0);
  std::vector<Eigen::MatrixXd> c2(gradient ? kJoints : 0, Eigen::MatrixXd::Zero(n, n));
  for (int a = 0; a < n; ++a) {
    k(a, a) = sf2 + sn2;
    if (gradient) dk(a, a) = 0.0;
    for (int b = 0; b < a; ++b) {
      double r2 = 0.0;
      std::array<double, kJoints> sq{};
      for (int j = 0; j < kJoints; ++j) {
        const double c = feature_difference(x[a][j], x[b][j], wrap_angles);
        sq[j] = c * c;
        r2 += sq[j] * inv_l2[j];
      }
      double kv = 0.0, dkv = 0.0;
      kernel_value(kernel, r2, &kv, gradient ? &dkv : nullptr);
      k(a, b) = k(b, a) = sf2 * kv;
      if (gradient) {
        dk(a, b) = dk(b, a) = sf2 * dkv;
        for (int j = 0; j < kJoints; ++j) c2[j](a, b) = c2[j](b, a) = sq[j] * inv_l2[j];
      }
    }
  }
  Eigen::LLT<Eigen::MatrixXd> llt(k);
  if (llt.info() != Eigen::Success) return false;
  // Outputs sharing K are independent given theta: their NLLs add.
  const double outputs = static_cast<double>(y.cols());
  const Eigen::MatrixXd alpha = llt.solve(y);
  const Eigen::MatrixXd l = llt.matrixL();
  const double log_det = 2.0 * l.diagonal().array().log().sum();
  *value = 0.5 * (y.array() * alpha.array()).sum() +
           outputs * (0.5 * log_det + 0.5 * n * std::log(kTwoPi));
  if (!gradient) return std::isfinite(*value);
  // dNLL/dtheta = 0.5 tr(W dK/dtheta), W = c K^-1 - sum_c alpha_c alpha_c^T.
  const Eigen::MatrixXd w =
      outputs * llt.solve(Eigen::MatrixXd::Identity(n, n)) - alpha * alpha.transpose();
  for (int j = 0; j < kJoints; ++j) {
    // dK/dlog l_j = dk/dr2 * dr2/dlog l_j = dk/dr2 * (-2 c_j^2 / l_j^2)
    (*gradient)[j] = 0.5 * (w.array() * dk.array() * (-2.0) * c2[j].array()).sum();
  }
  Eigen::MatrixXd k_signal = k;
  k_signal.diagonal().array() -= sn2;
  (*gradient)[6] = 0.5 * (w.array() * (2.0 * k_signal).array()).sum();
  (*gradient)[7] = 0.5 * w.trace() * 2.0 * sn2_free;
  return std::isfinite(*value);
}

namespace {

// The hyperparameters maximising the posterior of standardised targets y (one column per output).
Expected<Theta> fit_theta(const std::vector<JointVector>& x, const Eigen::MatrixXd& y,
                          const GpOptions& options, GpFitSummary* summary) {
  const int n = static_cast<int>(x.size());

  // Initial length scales: the spread of each joint's feature over the samples.
  Theta prior_mean;
  for (int j = 0; j < kJoints; ++j) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int i = 0; i < n; ++i) {
      const double c = feature_difference(x[i][j], x[0][j], options.wrap_angles);
      lo = std::min(lo, c);
      hi = std::max(hi, c);
    }
    const double spread = hi - lo;
    prior_mean[j] = std::log(spread > 1e-6 ? spread : 1.0);
  }
  prior_mean[6] = 0.0;             // sf = 1 (targets standardised)
  prior_mean[7] = std::log(1e-2);  // sn = 1 % of the target spread

  ceres::GradientProblemSolver::Options solver;
  solver.line_search_direction_type = ceres::LBFGS;
  solver.max_num_iterations = options.max_iterations;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  solver.function_tolerance = 1e-10;
  solver.gradient_tolerance = 1e-8;

  const double scales[] = {1.0, 0.3, 3.0, 0.1, 10.0};
  double best_cost = std::numeric_limits<double>::infinity();
  Theta best = prior_mean;
  GpFitSummary report;
  for (int run = 0; run < options.restarts; ++run) {
    Theta theta = prior_mean;
    const double scale = scales[run % 5];
    for (int j = 0; j < kJoints; ++j) theta[j] += std::log(scale);
    ceres::GradientProblem problem(new NegativeLogPosterior(x, y, options, prior_mean));
    ceres::GradientProblemSolver::Summary result;
    ceres::Solve(solver, problem, theta.data(), &result);
    if (std::isfinite(result.final_cost) && result.final_cost < best_cost &&
        result.termination_type != ceres::FAILURE) {
      best_cost = result.final_cost;
      best = theta;
      report.converged = result.termination_type == ceres::CONVERGENCE;
      report.message = result.message;
      report.iterations = static_cast<int>(result.iterations.size());
    }
  }
  if (!std::isfinite(best_cost)) {
    return fail(
        "Gaussian process: hyperparameter fit failed from every start (kernel matrix not "
        "positive definite; duplicate postures with different values?)");
  }
  double nll = 0.0;
  gp_negative_log_likelihood(x, y, options.kernel, options.wrap_angles, options.min_noise_std, best,
                             &nll, nullptr);
  report.negative_log_likelihood = nll;
  if (summary) *summary = report;
  return best;
}

}  // namespace

Expected<GaussianProcess> GaussianProcess::fit(const std::vector<JointVector>& x,
                                               const std::vector<double>& y,
                                               const GpOptions& options, GpFitSummary* summary) {
  if (auto valid = options.validate(); !valid) return tl::unexpected(valid.error());
  if (auto ok = check_data(x, y); !ok) return tl::unexpected(ok.error());
  const Standardised data = standardise(y);
  REDMILL_TRY(theta, fit_theta(x, data.y, options, summary));
  return condition(x, y, from_theta(theta, options.min_noise_std), options);
}

Expected<GpHyperparameters> GaussianProcess::fit_shared(
    const std::vector<JointVector>& x, const std::vector<std::vector<double>>& outputs,
    const GpOptions& options, GpFitSummary* summary) {
  if (auto valid = options.validate(); !valid) return tl::unexpected(valid.error());
  if (outputs.empty()) return fail("Gaussian process: a shared fit needs at least one output");
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd y(n, static_cast<Eigen::Index>(outputs.size()));
  double pooled_variance = 0.0;
  for (std::size_t c = 0; c < outputs.size(); ++c) {
    if (auto ok = check_data(x, outputs[c]); !ok) return tl::unexpected(ok.error());
    const Standardised own = standardise(outputs[c]);
    // Centred on its own mean, in the output's units for now: the pooled scale divides below.
    y.col(static_cast<Eigen::Index>(c)) = own.y * own.scale;
    pooled_variance += y.col(static_cast<Eigen::Index>(c)).squaredNorm();
  }
  pooled_variance /= static_cast<double>(outputs.size()) * std::max(n - 1, 1);
  const double pooled = std::sqrt(pooled_variance);
  if (pooled > 0.0 && std::isfinite(pooled)) y /= pooled;
  REDMILL_TRY(theta, fit_theta(x, y, options, summary));
  return from_theta(theta, options.min_noise_std);
}

Expected<GaussianProcess> GaussianProcess::condition(const std::vector<JointVector>& x,
                                                     const std::vector<double>& y,
                                                     const GpHyperparameters& hyper,
                                                     const GpOptions& options) {
  if (auto ok = check_data(x, y); !ok) return tl::unexpected(ok.error());
  for (int j = 0; j < kJoints; ++j) {
    if (!(hyper.length_scale[j] > 0.0) || !std::isfinite(hyper.length_scale[j])) {
      return fail("Gaussian process: length_scale[" + std::to_string(j) +
                  "] = " + std::to_string(hyper.length_scale[j]) + ": must be > 0");
    }
  }
  if (!(hyper.signal_std > 0.0) || !(hyper.noise_std >= 0.0)) {
    return fail("Gaussian process: signal_std must be > 0 and noise_std >= 0");
  }
  GaussianProcess gp;
  gp.kernel_ = options.kernel;
  gp.wrap_ = options.wrap_angles;
  gp.hyper_ = hyper;
  const Standardised data = standardise(y);
  gp.mean_ = data.mean;
  gp.scale_ = data.scale;
  const int n = static_cast<int>(x.size());
  gp.x_.resize(n, kJoints);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < kJoints; ++j) gp.x_(i, j) = x[i][j];
  }
  for (int j = 0; j < kJoints; ++j) gp.inv_length_[j] = 1.0 / hyper.length_scale[j];
  const double sf2 = hyper.signal_std * hyper.signal_std;
  const double sn2 =
      hyper.noise_std * hyper.noise_std + options.min_noise_std * options.min_noise_std;
  gp.noise_variance_ = sn2;
  Eigen::MatrixXd k(n, n);
  for (int a = 0; a < n; ++a) {
    k(a, a) = sf2 + sn2;
    for (int b = 0; b < a; ++b) {
      double r2 = 0.0;
      for (int j = 0; j < kJoints; ++j) {
        const double c = feature_difference(x[a][j], x[b][j], gp.wrap_) * gp.inv_length_[j];
        r2 += c * c;
      }
      double kv = 0.0;
      kernel_value(gp.kernel_, r2, &kv, nullptr);
      k(a, b) = k(b, a) = sf2 * kv;
    }
  }
  Eigen::LLT<Eigen::MatrixXd> llt(k);
  if (llt.info() != Eigen::Success) {
    return fail("Gaussian process: kernel matrix is not positive definite");
  }
  gp.alpha_ = llt.solve(data.y);
  gp.cholesky_ = llt.matrixL();
  return gp;
}

GpPrediction GaussianProcess::predict(const JointVector& q) const {
  const int n = static_cast<int>(x_.rows());
  const double sf2 = hyper_.signal_std * hyper_.signal_std;
  Eigen::VectorXd ks(n);
  for (int i = 0; i < n; ++i) {
    double r2 = 0.0;
    for (int j = 0; j < kJoints; ++j) {
      const double c = feature_difference(q[j], x_(i, j), wrap_) * inv_length_[j];
      r2 += c * c;
    }
    double kv = 0.0;
    kernel_value(kernel_, r2, &kv, nullptr);
    ks[i] = sf2 * kv;
  }
  GpPrediction p;
  p.mean = mean_ + scale_ * ks.dot(alpha_);
  // var = sf^2 - |L^-1 k*|^2: the triangular solve is better conditioned than an explicit K^-1.
  cholesky_.triangularView<Eigen::Lower>().solveInPlace(ks);
  const double var = sf2 - ks.squaredNorm();
  p.std = scale_ * std::sqrt(std::max(var, 0.0));
  return p;
}

Eigen::MatrixXd GaussianProcess::posterior_covariance(const std::vector<JointVector>& q) const {
  const int n = static_cast<int>(x_.rows());
  const int m = static_cast<int>(q.size());
  const double sf2 = hyper_.signal_std * hyper_.signal_std;
  auto kernel = [&](const auto& a, const auto& b) {
    double r2 = 0.0;
    for (int j = 0; j < kJoints; ++j) {
      const double c = feature_difference(a[j], b[j], wrap_) * inv_length_[j];
      r2 += c * c;
    }
    double kv = 0.0;
    kernel_value(kernel_, r2, &kv, nullptr);
    return sf2 * kv;
  };
  Eigen::MatrixXd cross(n, m);  // k(X, q), then L^-1 k(X, q)
  for (int b = 0; b < m; ++b) {
    for (int i = 0; i < n; ++i) cross(i, b) = kernel(x_.row(i), q[static_cast<std::size_t>(b)]);
  }
  cholesky_.triangularView<Eigen::Lower>().solveInPlace(cross);
  Eigen::MatrixXd out(m, m);
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b <= a; ++b) {
      out(a, b) = out(b, a) =
          kernel(q[static_cast<std::size_t>(a)], q[static_cast<std::size_t>(b)]) -
          cross.col(a).dot(cross.col(b));
    }
  }
  return scale_ * scale_ * out;
}

std::vector<double> GaussianProcess::leave_one_out_means() const {
  const int n = static_cast<int>(x_.rows());
  // The standardised targets are K alpha = L (L^T alpha).
  const Eigen::VectorXd y = cholesky_ * (cholesky_.transpose() * alpha_);
  // diag(K^-1) = squared column norms of L^-1.
  Eigen::MatrixXd inverse_factor = Eigen::MatrixXd::Identity(n, n);
  cholesky_.triangularView<Eigen::Lower>().solveInPlace(inverse_factor);
  std::vector<double> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double inverse_diagonal = inverse_factor.col(i).squaredNorm();
    out[static_cast<std::size_t>(i)] = mean_ + scale_ * (y[i] - alpha_[i] / inverse_diagonal);
  }
  return out;
}

std::vector<double> GaussianProcess::leave_one_out_stds() const {
  const int n = static_cast<int>(x_.rows());
  Eigen::MatrixXd inverse_factor = Eigen::MatrixXd::Identity(n, n);
  cholesky_.triangularView<Eigen::Lower>().solveInPlace(inverse_factor);
  std::vector<double> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    out[static_cast<std::size_t>(i)] = scale_ / std::sqrt(inverse_factor.col(i).squaredNorm());
  }
  return out;
}

}  // namespace redmill::idw
