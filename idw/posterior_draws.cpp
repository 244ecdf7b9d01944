#include "idw/posterior_draws.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <Eigen/Cholesky>

#include "modal/constants.hpp"

namespace redmill::idw {
namespace {

// Standard normals from the 64-bit Mersenne twister (its output sequence is fixed by the C++
// standard) by Box-Muller, so the draws are the same on every platform and library.
Eigen::MatrixXd standard_normals(int rows, int cols, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  auto uniform = [&engine] {  // in (0, 1)
    return (static_cast<double>(engine() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  };
  Eigen::MatrixXd z(rows, cols);
  for (int c = 0; c < cols; ++c) {
    for (int r = 0; r < rows; r += 2) {
      const double radius = std::sqrt(-2.0 * std::log(uniform()));
      const double angle = 2.0 * kPi * uniform();
      z(r, c) = radius * std::cos(angle);
      if (r + 1 < rows) z(r + 1, c) = radius * std::sin(angle);
    }
  }
  return z;
}

double parameter_value(const Mode& mode, int parameter) {
  switch (parameter) {
    case 0:
      return mode.natural_frequency_hz;
    case 1:
      return mode.damping_ratio;
    default:
      return mode.stiffness_n_per_m;
  }
}

}  // namespace

Expected<PosteriorSampler> PosteriorSampler::make(const PostureMap& map, int draws,
                                                  std::uint64_t seed) {
  if (map.settings().method != MapMethod::kGaussianProcess || map.gp_models().empty()) {
    return fail(std::string("map method ") + to_string(map.settings().method) +
                ": no predictive variance to draw from (only a GP map has one)");
  }
  if (draws < 2) return fail("draws = " + std::to_string(draws) + ": must be >= 2");
  const auto& models = map.gp_models();
  const auto& samples = map.samples();
  const int m = static_cast<int>(models.size());
  const int n = static_cast<int>(samples.size());
  const bool logs = map.settings().gp.log_targets;
  // Standardised targets, one column per GP.
  // A sample without the mode (a hole of an oriented map) sits at the column's mean: it adds
  // nothing to the correlations.
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(n, m);
  for (int j = 0; j < m; ++j) {
    const auto& model = models[static_cast<std::size_t>(j)];
    const auto& with = map.samples_with_mode(model.direction, model.mode);
    double mean = 0.0;
    for (int i : with) {
      const double v =
          parameter_value(samples[static_cast<std::size_t>(i)].modes[model.direction][model.mode],
                          static_cast<int>(model.parameter));
      y(i, j) = logs ? std::log(v) : v;
      mean += y(i, j) / static_cast<double>(with.size());
    }
    for (int i : with) y(i, j) -= mean;
    const double norm = y.col(j).norm();
    // A parameter that never changes is uncorrelated with the others.
    if (norm > 1e-12 * (1.0 + std::abs(mean))) {
      y.col(j) /= norm;
    } else {
      y.col(j).setZero();
    }
  }
  Eigen::MatrixXd correlation = y.transpose() * y;
  for (int j = 0; j < m; ++j) correlation(j, j) = 1.0;
  correlation = (1.0 - kCorrelationShrinkage) * correlation +
                kCorrelationShrinkage * Eigen::MatrixXd::Identity(m, m);
  const Eigen::LLT<Eigen::MatrixXd> factor(correlation);
  if (factor.info() != Eigen::Success) {
    return fail("map: the correlation of its modal parameters is not positive definite");
  }
  PosteriorSampler sampler;
  sampler.sd_factor_ = Eigen::VectorXd::Ones(m);
  for (int j = 0; j < m; ++j) {
    const auto& model = models[static_cast<std::size_t>(j)];
    const std::vector<double> mean = model.gp.leave_one_out_means(),
                              sd = model.gp.leave_one_out_stds();
    // The GP's training samples are the samples that have the mode, in order.
    const auto& with = map.samples_with_mode(model.direction, model.mode);
    double squares = 0.0;
    int count = 0;
    for (std::size_t i = 0; i < with.size() && i < mean.size(); ++i) {
      if (!(sd[i] > 0.0)) continue;
      const double v = parameter_value(
          samples[static_cast<std::size_t>(with[i])].modes[model.direction][model.mode],
          static_cast<int>(model.parameter));
      const double z = ((logs ? std::log(v) : v) - mean[i]) / sd[i];
      squares += z * z;
      ++count;
    }
    if (count > 0) sampler.sd_factor_[j] = std::max(1.0, std::sqrt(squares / count));
  }
  sampler.map_ = &map;
  sampler.correlation_ = correlation;
  sampler.normals_ = factor.matrixL() * standard_normals(m, draws, seed);
  return sampler;
}

std::vector<ModeDraw> PosteriorSampler::draw(const JointVector& q) const {
  const auto& models = map_->gp_models();
  const bool logs = map_->settings().gp.log_targets;
  const int m = static_cast<int>(models.size());
  Eigen::VectorXd mean(m), sd(m);
  for (int j = 0; j < m; ++j) {
    const GpPrediction g = models[static_cast<std::size_t>(j)].gp.predict(q);
    mean[j] = g.mean;
    sd[j] = g.std * sd_factor_[j];
  }
  std::vector<ModeDraw> out(static_cast<std::size_t>(draws()));
  for (int s = 0; s < draws(); ++s) {
    ModeDraw& draw = out[static_cast<std::size_t>(s)];
    for (int d = 0; d < kDirections; ++d) draw[d].resize(map_->modes_in(d));
    // gp_models() holds f, zeta, k of each (direction, mode) in turn.
    for (int j = 0; j + 2 < m; j += 3) {
      double value[3];
      for (int p = 0; p < 3; ++p) {
        const double x = mean[j + p] + sd[j + p] * normals_(j + p, s);
        value[static_cast<int>(models[static_cast<std::size_t>(j + p)].parameter)] =
            logs ? std::exp(x) : x;
      }
      const auto& model = models[static_cast<std::size_t>(j)];
      draw[model.direction][model.mode] = mode_from_stiffness(value[0], value[1], value[2]);
    }
  }
  return out;
}

}  // namespace redmill::idw
