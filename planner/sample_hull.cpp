#include "planner/sample_hull.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace redmill::planner {
namespace {

using Point = Eigen::Matrix<double, kJoints, 1>;

// The point of the affine hull of `points[set]` nearest the origin: weights summing to 1.
Eigen::VectorXd affine_min_norm(const std::vector<Point>& points, const std::vector<int>& set) {
  const int n = static_cast<int>(set.size());
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + 1, n + 1);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) kkt(a, b) = points[set[a]].dot(points[set[b]]);
    kkt(a, n) = 1.0;
    kkt(n, a) = 1.0;
  }
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 1);
  rhs(n) = 1.0;
  return kkt.completeOrthogonalDecomposition().solve(rhs).head(n);
}

double sum_of(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum;
}

}  // namespace

HullDistance distance_to_sample_hull(const std::vector<robot::JointVector>& samples,
                                     const robot::JointVector& q, const idw::JointMetric& metric) {
  if (samples.empty()) return {std::numeric_limits<double>::infinity(), q, 0, true};
  std::vector<Point> points(samples.size());
  double scale = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    for (int j = 0; j < kJoints; ++j) {
      points[i][j] =
          metric.joint_weights[j] * idw::joint_difference(samples[i][j], q[j], metric.wrap_angles);
    }
    scale = std::max(scale, points[i].squaredNorm());
  }
  const double tolerance = 1e-12 * std::max(scale, 1e-300);
  // Start at the sample nearest q.
  int first = 0;
  for (int i = 1; i < static_cast<int>(points.size()); ++i) {
    if (points[i].squaredNorm() < points[first].squaredNorm()) first = i;
  }
  std::vector<int> set{first};
  std::vector<double> weight{1.0};
  Point x = points[first];
  HullDistance out;
  constexpr int kMaxIterations = 1000;
  int iterations = 0;
  for (;; ++iterations) {
    if (iterations == kMaxIterations || x.squaredNorm() <= tolerance) {
      out.converged = iterations < kMaxIterations;
      break;
    }
    // The sample that most decreases |x| along the way from x to it.
    int entering = -1;
    double lowest = x.squaredNorm() - 1e-10 * scale;
    for (int i = 0; i < static_cast<int>(points.size()); ++i) {
      const double v = x.dot(points[i]);
      if (v < lowest && std::find(set.begin(), set.end(), i) == set.end()) {
        lowest = v;
        entering = i;
      }
    }
    if (entering < 0) break;  // x is the nearest point of the hull
    set.push_back(entering);
    weight.push_back(0.0);
    // Minor cycle: move to the affine minimum, or as far towards it as the weights stay >= 0.
    for (int minor = 0; minor <= kJoints + 2; ++minor) {
      const Eigen::VectorXd alpha = affine_min_norm(points, set);
      bool interior = true;
      for (int k = 0; k < alpha.size(); ++k) interior = interior && alpha[k] > 1e-12;
      if (interior) {
        for (int k = 0; k < alpha.size(); ++k) weight[k] = alpha[k];
        break;
      }
      double step = 1.0;
      for (int k = 0; k < alpha.size(); ++k) {
        if (alpha[k] <= 1e-12 && weight[k] - alpha[k] > 0.0) {
          step = std::min(step, weight[k] / (weight[k] - alpha[k]));
        }
      }
      std::vector<int> kept_set;
      std::vector<double> kept_weight;
      for (int k = 0; k < alpha.size(); ++k) {
        const double w = (1.0 - step) * weight[k] + step * alpha[k];
        if (w > 1e-12) {
          kept_set.push_back(set[k]);
          kept_weight.push_back(w);
        }
      }
      set = std::move(kept_set);
      weight = std::move(kept_weight);
      if (set.size() <= 1) break;
    }
    const double sum = sum_of(weight);
    x.setZero();
    for (std::size_t k = 0; k < set.size(); ++k) x += (weight[k] / sum) * points[set[k]];
  }
  out.distance_rad = x.norm();
  out.nearest_q = q;
  const double total = sum_of(weight);
  for (std::size_t k = 0; k < set.size(); ++k) {
    for (int j = 0; j < kJoints; ++j) {
      if (metric.joint_weights[j] > 0.0) {
        out.nearest_q[j] += weight[k] / total * points[set[k]][j] / metric.joint_weights[j];
      }
    }
  }
  out.support = static_cast<int>(set.size());
  return out;
}

}  // namespace redmill::planner
