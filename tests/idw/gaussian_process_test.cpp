#include "idw/gaussian_process.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "idw/posture_map.hpp"
#include "modal/constants.hpp"

namespace redmill::idw {
namespace {

// A smooth, known dependence of the modal parameters on the joints (wrist joints dominate, as in
// the bundled cell).
Mode smooth_mode(const JointVector& q, int direction) {
  Mode m;
  const double s = direction == 0 ? 1.0 : -0.7;
  m.natural_frequency_hz =
      350.0 + 60.0 * std::sin(q[3]) + 25.0 * s * std::cos(q[4] + 0.3) + 15.0 * q[2];
  m.damping_ratio = 0.04 + 0.008 * std::sin(q[3] + 0.5 * q[4]);
  m.stiffness_n_per_m = 1e7 * (1.0 + 0.3 * s * std::sin(q[3]) * std::cos(q[4]) + 0.1 * q[2]);
  const double w = 2 * kPi * m.natural_frequency_hz;
  m.modal_mass_kg = m.stiffness_n_per_m / (w * w);
  return m;
}

std::vector<ModalSample> smooth_samples(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<ModalSample> out;
  for (int i = 0; i < n; ++i) {
    ModalSample s;
    s.posture_index = i;
    s.q_rad = {0.05 * u(rng), 0.3 + 0.1 * u(rng), 0.3 * u(rng),
               1.5 * u(rng),  0.6 * u(rng),       0.2 * u(rng)};
    for (int d = 0; d < kDirections; ++d) s.modes[d].push_back(smooth_mode(s.q_rad, d));
    out.push_back(s);
  }
  return out;
}

// The analytic gradient of gp_negative_log_likelihood at theta against central differences.
void expect_gradient_matches_finite_differences(const std::vector<JointVector>& x,
                                                const Eigen::MatrixXd& y, GpKernel kernel,
                                                bool wrap,
                                                const Eigen::Matrix<double, 8, 1>& theta) {
  double value = 0.0;
  Eigen::Matrix<double, 8, 1> gradient;
  ASSERT_TRUE(gp_negative_log_likelihood(x, y, kernel, wrap, 1e-4, theta, &value, &gradient));
  for (int p = 0; p < 8; ++p) {
    const double h = 1e-6;
    Eigen::Matrix<double, 8, 1> tp = theta, tm = theta;
    tp[p] += h;
    tm[p] -= h;
    double vp = 0, vm = 0;
    ASSERT_TRUE(gp_negative_log_likelihood(x, y, kernel, wrap, 1e-4, tp, &vp, nullptr));
    ASSERT_TRUE(gp_negative_log_likelihood(x, y, kernel, wrap, 1e-4, tm, &vm, nullptr));
    const double numeric = (vp - vm) / (2 * h);
    EXPECT_NEAR(gradient[p], numeric, 1e-5 * std::max(1.0, std::abs(numeric)))
        << to_string(kernel) << " wrap " << wrap << " outputs " << y.cols() << " parameter " << p;
  }
}

TEST(GpLikelihood, AnalyticGradientMatchesFiniteDifferences) {
  const auto samples = smooth_samples(12, 2);
  std::vector<JointVector> x;
  Eigen::VectorXd y(12);
  for (int i = 0; i < 12; ++i) {
    x.push_back(samples[i].q_rad);
    y[i] = (samples[i].modes[0][0].natural_frequency_hz - 350.0) / 40.0;
  }
  for (GpKernel kernel : {GpKernel::kSquaredExponential, GpKernel::kMatern52}) {
    for (bool wrap : {true, false}) {
      Eigen::Matrix<double, 8, 1> theta;
      theta << -1.0, 0.2, -0.3, 0.4, -0.2, 0.1, 0.3, -2.0;
      expect_gradient_matches_finite_differences(x, y, kernel, wrap, theta);
    }
  }
}

// Outputs sharing the kernel (a mode shape's components): the value is the sum of the columns'
// values, and its analytic gradient still matches finite differences.
TEST(GpLikelihood, SeveralOutputsAddAndKeepAnExactGradient) {
  const auto samples = smooth_samples(12, 3);
  std::vector<JointVector> x;
  Eigen::MatrixXd y(12, 2);
  for (int i = 0; i < 12; ++i) {
    x.push_back(samples[i].q_rad);
    y(i, 0) = (samples[i].modes[0][0].natural_frequency_hz - 350.0) / 40.0;
    y(i, 1) = std::sin(2.0 * samples[i].q_rad[3]);
  }
  Eigen::Matrix<double, 8, 1> theta;
  theta << -0.5, 0.2, -0.3, 0.4, -0.2, 0.1, 0.1, -2.5;
  double both = 0.0, first = 0.0, second = 0.0;
  Eigen::Matrix<double, 8, 1> gradient, g0, g1;
  const GpKernel kernel = GpKernel::kMatern52;
  ASSERT_TRUE(gp_negative_log_likelihood(x, y, kernel, true, 1e-4, theta, &both, &gradient));
  ASSERT_TRUE(gp_negative_log_likelihood(x, y.col(0), kernel, true, 1e-4, theta, &first, &g0));
  ASSERT_TRUE(gp_negative_log_likelihood(x, y.col(1), kernel, true, 1e-4, theta, &second, &g1));
  EXPECT_NEAR(both, first + second, 1e-10 * std::abs(both));
  for (int p = 0; p < 8; ++p) {
    EXPECT_NEAR(gradient[p], g0[p] + g1[p], 1e-9 * std::max(1.0, std::abs(gradient[p])));
  }
  expect_gradient_matches_finite_differences(x, y, kernel, true, theta);
}

// A shared fit of one output is the single-output fit; outputs of different scale share it.
TEST(GaussianProcess, SharedFitOfOneOutputIsTheSingleFitAndScaleDoesNotMatter) {
  std::vector<JointVector> x;
  std::vector<double> a, b;
  for (int i = 0; i < 15; ++i) {
    JointVector q = JointVector::Zero();
    q[3] = -1.5 + 3.0 * i / 14.0;
    q[0] = 0.1 * std::cos(3.0 * i);
    x.push_back(q);
    a.push_back(std::sin(q[3]));
    b.push_back(1e-3 * std::cos(q[3]));
  }
  GpOptions options;
  options.log_targets = false;
  auto single = GaussianProcess::fit(x, a, options);
  ASSERT_TRUE(single) << single.error().message;
  auto shared = GaussianProcess::fit_shared(x, {a}, options);
  ASSERT_TRUE(shared) << shared.error().message;
  for (int j = 0; j < kJoints; ++j) {
    EXPECT_NEAR(shared->length_scale[j], single->hyperparameters().length_scale[j],
                1e-9 * single->hyperparameters().length_scale[j]);
  }
  // The pooled scale: outputs in other units (all scaled alike) give the same hyperparameters.
  std::vector<double> a_scaled = a, b_scaled = b;
  for (double& v : a_scaled) v *= 1e4;
  for (double& v : b_scaled) v *= 1e4;
  auto pair = GaussianProcess::fit_shared(x, {a, b}, options);
  auto pair_scaled = GaussianProcess::fit_shared(x, {a_scaled, b_scaled}, options);
  ASSERT_TRUE(pair && pair_scaled);
  // (Compared through predictions: the joints that never move leave flat directions in which
  // round-off moves the optimum's length scales without changing any prediction.)
  auto gp = GaussianProcess::condition(x, a, *pair, options);
  auto gp_scaled = GaussianProcess::condition(x, a, *pair_scaled, options);
  ASSERT_TRUE(gp && gp_scaled);
  for (double t : {-1.2, -0.35, 0.4, 1.3}) {
    JointVector q = JointVector::Zero();
    q[3] = t;
    EXPECT_NEAR(gp->predict(q).mean, gp_scaled->predict(q).mean, 1e-6) << t;
    EXPECT_NEAR(gp->predict(q).mean, std::sin(t), 1e-3) << t;
  }
  EXPECT_FALSE(GaussianProcess::fit_shared(x, {}, options));
}

TEST(GaussianProcess, RecoversASmoothFunctionAndItsUncertainty) {
  // 1-D in joint 4: y = sin(q4), 15 samples on [-1.5, 1.5].
  std::vector<JointVector> x;
  std::vector<double> y;
  for (int i = 0; i < 15; ++i) {
    JointVector q = JointVector::Zero();
    q[3] = -1.5 + 3.0 * i / 14.0;
    x.push_back(q);
    y.push_back(std::sin(q[3]));
  }
  GpOptions options;
  options.log_targets = false;
  GpFitSummary summary;
  auto gp = GaussianProcess::fit(x, y, options, &summary);
  ASSERT_TRUE(gp) << gp.error().message;
  double worst = 0.0;
  for (int t = 0; t <= 100; ++t) {
    JointVector q = JointVector::Zero();
    q[3] = -1.4 + 2.8 * t / 100.0;
    const GpPrediction p = gp->predict(q);
    worst = std::max(worst, std::abs(p.mean - std::sin(q[3])));
    EXPECT_LT(p.std, 0.01);
  }
  EXPECT_LT(worst, 1e-3) << "interpolation error of sin on a 0.21 rad grid";
  // Far from the data the latent std returns to the prior signal std (in target units).
  JointVector far = JointVector::Zero();
  far[3] = 3.0;
  far[4] = 2.5;
  const GpPrediction pf = gp->predict(far);
  EXPECT_GT(pf.std, 0.3);
  // Wrapping: q4 + 360 degrees predicts the same.
  JointVector a = JointVector::Zero(), b = JointVector::Zero();
  a[3] = 0.37;
  b[3] = 0.37 + 2 * kPi;
  EXPECT_NEAR(gp->predict(a).mean, gp->predict(b).mean, 1e-12);
  EXPECT_NEAR(gp->predict(a).std, gp->predict(b).std, 1e-9);  // ill-conditioned K: round-off
}

TEST(GaussianProcess, PosteriorCovarianceUpdatedOnAnInputIsTheGpConditionedThere) {
  // 6 samples of a smooth function of joints 4 and 5; the covariance over 5 queries, updated on
  // a new input (rank one with the noise variance), against a GP conditioned on that input too
  // with the same hyperparameters (its targets are re-standardised: the new one is the old mean,
  // so the sample sd scales by sqrt((n - 1) / n) and the covariance in target units with it).
  std::vector<JointVector> x;
  std::vector<double> y;
  for (int i = 0; i < 6; ++i) {
    JointVector q = JointVector::Zero();
    q[3] = -1.0 + 0.4 * i;
    q[4] = 0.3 * std::sin(1.7 * i);
    x.push_back(q);
    y.push_back(std::sin(q[3]) + 0.5 * q[4]);
  }
  GpOptions options;
  options.log_targets = false;
  GpHyperparameters hyper;
  hyper.length_scale = {1, 1, 1, 0.8, 0.6, 1};
  hyper.signal_std = 1.2;
  hyper.noise_std = 0.05;
  auto gp = GaussianProcess::condition(x, y, hyper, options);
  ASSERT_TRUE(gp);
  std::vector<JointVector> queries;
  for (int i = 0; i < 5; ++i) {
    JointVector q = JointVector::Zero();
    q[3] = -0.9 + 0.45 * i;
    q[4] = 0.2 - 0.1 * i;
    queries.push_back(q);
  }
  JointVector added = JointVector::Zero();
  added[3] = 0.5;
  added[4] = -0.25;
  queries.push_back(added);
  Eigen::MatrixXd s = gp->posterior_covariance(queries);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(std::sqrt(s(i, i)), gp->predict(queries[static_cast<std::size_t>(i)]).std, 1e-9);
  }
  const Eigen::VectorXd column = s.col(5);
  const Eigen::MatrixXd updated =
      s - column * column.transpose() / (s(5, 5) + gp->noise_variance());
  double mean = 0.0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  x.push_back(added);
  y.push_back(mean);
  auto more = GaussianProcess::condition(x, y, hyper, options);
  ASSERT_TRUE(more);
  const double ratio = 6.0 / 5.0;  // (old sd / new sd)^2
  const Eigen::MatrixXd expected = ratio * more->posterior_covariance(queries);
  EXPECT_LT((updated - expected).cwiseAbs().maxCoeff(), 1e-10 * s.cwiseAbs().maxCoeff());
  EXPECT_NEAR(ratio * more->noise_variance(), gp->noise_variance(), 1e-15);
  // The update is a real change: the added input's own variance drops to below the noise.
  EXPECT_LT(updated(5, 5), gp->noise_variance());
  EXPECT_GT(s(5, 5), 10.0 * updated(5, 5));
}

TEST(PostureMapCrossValidation, GpBeatsIdwOnASmoothFunction) {
  const auto samples = smooth_samples(30, 4);
  MapSettings idw;
  MapSettings gp;
  gp.method = MapMethod::kGaussianProcess;
  CrossValidationOptions loo;
  loo.refit_hyperparameters = false;  // keeps the unit suite fast; the slow suite refits
  auto cv_idw = cross_validate(samples, idw, loo);
  auto cv_gp = cross_validate(samples, gp, loo);
  ASSERT_TRUE(cv_idw) << cv_idw.error().message;
  ASSERT_TRUE(cv_gp) << cv_gp.error().message;
  ASSERT_EQ(cv_idw->errors.size(), 8u);  // 2 directions x 1 mode x (f, zeta, k, m)
  ASSERT_EQ(cv_gp->errors.size(), 8u);
  EXPECT_EQ(cv_gp->folds, 30);
  for (std::size_t i = 0; i < 8; ++i) {
    const auto& a = cv_idw->errors[i];
    const auto& b = cv_gp->errors[i];
    std::cout << "LOO " << (a.direction ? "y " : "x ") << to_string(a.parameter) << ": IDW rms "
              << a.rms_relative << " max " << a.max_relative << " | GP rms " << b.rms_relative
              << " max " << b.max_relative << "\n";
    EXPECT_LT(b.rms_relative, 0.5 * a.rms_relative) << to_string(a.parameter);
  }
  // Frequency: IDW (power 1, all samples) is off by several percent, the GP well under 1 %.
  EXPECT_GT(cv_idw->errors[0].rms_relative, 0.02);
  EXPECT_LT(cv_gp->errors[0].rms_relative, 0.01);
}

TEST(PostureMapCrossValidation, KFoldCoversEverySampleOnce) {
  const auto samples = smooth_samples(20, 7);
  CrossValidationOptions options;
  options.folds = 5;
  auto cv = cross_validate(samples, MapSettings{}, options);
  ASSERT_TRUE(cv) << cv.error().message;
  EXPECT_EQ(cv->folds, 5);
  ASSERT_EQ(cv->predictions.size(), 20u);
  for (const auto& p : cv->predictions) {
    ASSERT_EQ(p[0].size(), 1u);
    EXPECT_GT(p[0][0].natural_frequency_hz, 0.0);
  }
  options.folds = 1;
  EXPECT_FALSE(cross_validate(samples, MapSettings{}, options));
}

TEST(PostureMapGp, PredictsMeanAndStdAndWarnsFarAway) {
  const auto samples = smooth_samples(25, 12);
  MapSettings settings;
  settings.method = MapMethod::kGaussianProcess;
  auto map = PostureMap::build(samples, settings);
  ASSERT_TRUE(map) << map.error().message;
  ASSERT_EQ(map->gp_models().size(), 6u);
  const JointVector inside{0.0, 0.3, 0.05, 0.4, -0.1, 0.0};
  const MapPrediction p = map->predict(inside);
  EXPECT_FALSE(p.far);
  EXPECT_TRUE(p.warnings.empty());
  for (int d = 0; d < kDirections; ++d) {
    const Mode truth = smooth_mode(inside, d);
    const PredictedMode& pm = p.modes[d][0];
    EXPECT_NEAR(pm.mode.natural_frequency_hz, truth.natural_frequency_hz,
                0.01 * truth.natural_frequency_hz);
    EXPECT_NEAR(pm.mode.stiffness_n_per_m, truth.stiffness_n_per_m, 0.02 * truth.stiffness_n_per_m);
    EXPECT_GT(pm.natural_frequency_std_hz, 0.0);
    // The error is within a few predictive standard deviations.
    EXPECT_LT(std::abs(pm.mode.natural_frequency_hz - truth.natural_frequency_hz),
              5 * pm.natural_frequency_std_hz + 0.5);
    const double w = 2 * kPi * pm.mode.natural_frequency_hz;
    EXPECT_NEAR(pm.mode.modal_mass_kg, pm.mode.stiffness_n_per_m / (w * w), 1e-12);
  }
  const JointVector far{0.0, 1.8, 1.5, 3.0, 1.6, 1.5};
  const MapPrediction q = map->predict(far);
  EXPECT_TRUE(q.far);
  ASSERT_EQ(q.warnings.size(), 1u);
  EXPECT_NE(q.warnings[0].find("rad"), std::string::npos);
  EXPECT_NE(q.warnings[0].find("GP relative std"), std::string::npos);
  EXPECT_GT(q.max_relative_std, 5 * p.max_relative_std);
}

TEST(PostureMapBadInput, TooFewSamplesAndMismatchedModes) {
  auto samples = smooth_samples(4, 1);
  MapSettings gp;
  gp.method = MapMethod::kGaussianProcess;
  auto few = PostureMap::build(samples, gp);
  ASSERT_FALSE(few);
  EXPECT_NE(few.error().message.find("needs at least 5"), std::string::npos) << few.error().message;
  EXPECT_FALSE(PostureMap::build({}, MapSettings{}));
  auto cv = cross_validate({samples[0]}, MapSettings{});
  ASSERT_FALSE(cv);
  EXPECT_NE(cv.error().message.find("needs at least 2"), std::string::npos) << cv.error().message;
  samples[2].modes[1].push_back(samples[2].modes[1][0]);
  auto mismatched = PostureMap::build(samples, MapSettings{});
  ASSERT_FALSE(mismatched);
  EXPECT_NE(mismatched.error().message.find("sample 2"), std::string::npos);
  EXPECT_NE(mismatched.error().message.find("direction y"), std::string::npos);
  samples = smooth_samples(6, 1);
  samples[3].modes[0][0].stiffness_n_per_m = -1.0;
  auto negative = PostureMap::build(samples, MapSettings{});
  ASSERT_FALSE(negative);
  EXPECT_NE(negative.error().message.find("stiffness_n_per_m"), std::string::npos);
}

TEST(PostureMapIdw, FarPostureWarnsWithTheDistance) {
  const auto samples = smooth_samples(10, 3);
  auto automatic = PostureMap::build(samples, MapSettings{});
  ASSERT_TRUE(automatic);
  EXPECT_GT(automatic->far_distance_rad(), 0.0);
  EXPECT_TRUE(std::isfinite(automatic->far_distance_rad()));
  MapSettings settings;
  settings.far_distance_rad = 1.0;
  auto map = PostureMap::build(samples, settings);
  ASSERT_TRUE(map);
  // Joint 4 at 180 deg is >= 1.64 rad from every sample (|q4| <= 1.5), joint 5 >= 1.4 rad.
  const JointVector far{0.0, 0.3, 0.0, kPi, 2.0, 0.0};
  const MapPrediction p = map->predict(far);
  EXPECT_GT(p.nearest_distance_rad, 2.0);
  EXPECT_TRUE(p.far);
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_GT(p.nearest_distance_rad, map->far_distance_rad());
  EXPECT_FALSE(map->predict(samples[4].q_rad).far);
}

}  // namespace
}  // namespace redmill::idw
