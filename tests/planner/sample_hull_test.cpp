// The distance from a posture to the convex hull of a map's samples (planner/sample_hull.hpp),
// against closed forms: a box (the hull of its 64 corners), a segment, a simplex's interior, and
// a projected-gradient minimisation over the weights on random clouds.
#include "planner/sample_hull.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "modal/constants.hpp"

namespace redmill::planner {
namespace {

using robot::JointVector;

JointVector random_vector(std::mt19937_64& rng, double low, double high) {
  std::uniform_real_distribution<double> u(low, high);
  JointVector v;
  for (int j = 0; j < kJoints; ++j) v[j] = u(rng);
  return v;
}

TEST(SampleHull, TheBoxOfItsCornersIsTheHull) {
  const JointVector low = (JointVector() << -0.3, 0.1, -0.2, 0.0, 0.4, -1.0).finished();
  const JointVector high = (JointVector() << 0.2, 0.5, 0.3, 0.6, 0.9, 0.5).finished();
  std::vector<JointVector> corners;
  for (int mask = 0; mask < 64; ++mask) {
    JointVector c;
    for (int j = 0; j < kJoints; ++j) c[j] = (mask >> j) & 1 ? high[j] : low[j];
    corners.push_back(c);
  }
  std::mt19937_64 rng(7);
  int outside = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const JointVector q = random_vector(rng, -1.5, 1.5);
    const JointVector excess = (low - q).cwiseMax(q - high).cwiseMax(0.0);
    const HullDistance d = distance_to_sample_hull(corners, q, idw::JointMetric{});
    ASSERT_TRUE(d.converged);
    EXPECT_NEAR(d.distance_rad, excess.norm(), 1e-9) << "trial " << trial;
    // The nearest point of a box is q clamped to it.
    EXPECT_LT((d.nearest_q - q.cwiseMax(low).cwiseMin(high)).norm(), 1e-9) << "trial " << trial;
    outside += excess.norm() > 0.0 ? 1 : 0;
  }
  EXPECT_GT(outside, 250);
  // Inside: zero.
  const HullDistance inside = distance_to_sample_hull(corners, 0.5 * (low + high), {});
  EXPECT_NEAR(inside.distance_rad, 0.0, 1e-9);
}

TEST(SampleHull, ASegmentAndTheJointWeights) {
  const JointVector a = JointVector::Zero();
  const JointVector b = (JointVector() << 1.0, 0, 0, 0, 0, 0).finished();
  // Beside the segment's middle, beyond its end, and weighted.
  JointVector q = (JointVector() << 0.4, 0.3, 0, 0, 0, 0).finished();
  EXPECT_NEAR(distance_to_sample_hull({a, b}, q, {}).distance_rad, 0.3, 1e-12);
  q = (JointVector() << 1.5, 0, 0, 0.4, 0, 0).finished();
  EXPECT_NEAR(distance_to_sample_hull({a, b}, q, {}).distance_rad, std::hypot(0.5, 0.4), 1e-12);
  idw::JointMetric metric;
  metric.joint_weights = {1.0, 1.0, 1.0, 2.0, 1.0, 1.0};
  EXPECT_NEAR(distance_to_sample_hull({a, b}, q, metric).distance_rad, std::hypot(0.5, 0.8), 1e-12);
  // One sample: the distance to it.
  EXPECT_NEAR(distance_to_sample_hull({b}, q, {}).distance_rad, (q - b).norm(), 1e-12);
  EXPECT_TRUE(std::isinf(distance_to_sample_hull({}, q, {}).distance_rad));
}

TEST(SampleHull, AnglesWrapAsTheMetricSays) {
  // Samples at joint 6 = 170 and 179 deg; a query at -178 deg is 3 deg beyond the second one when
  // angles wrap, 348 deg away when they do not.
  JointVector s1 = JointVector::Zero(), s2 = JointVector::Zero(), q = JointVector::Zero();
  s1[5] = deg_to_rad(170.0);
  s2[5] = deg_to_rad(179.0);
  q[5] = deg_to_rad(-178.0);
  const HullDistance wrapped = distance_to_sample_hull({s1, s2}, q, {});
  EXPECT_NEAR(wrapped.distance_rad, deg_to_rad(3.0), 1e-12);
  EXPECT_NEAR(wrapped.nearest_q[5], deg_to_rad(-181.0), 1e-12);  // 179 deg, next to q's turn
  idw::JointMetric plain;
  plain.wrap_angles = false;
  EXPECT_NEAR(distance_to_sample_hull({s1, s2}, q, plain).distance_rad, deg_to_rad(348.0), 1e-12);
}

// Accelerated projected gradient (FISTA) over the weights, simplex projection by sorting: slow,
// independent.
Eigen::VectorXd onto_simplex(const Eigen::VectorXd& v) {
  std::vector<double> u(v.data(), v.data() + v.size());
  std::sort(u.begin(), u.end(), std::greater<>());
  double sum = 0.0, theta = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    sum += u[k];
    if (u[k] - (sum - 1.0) / static_cast<double>(k + 1) > 0.0) {
      theta = (sum - 1.0) / static_cast<double>(k + 1);
    }
  }
  return (v.array() - theta).cwiseMax(0.0);
}

double reference_distance(const std::vector<JointVector>& s, const JointVector& q) {
  const int n = static_cast<int>(s.size());
  Eigen::MatrixXd p(kJoints, n);
  for (int i = 0; i < n; ++i) p.col(i) = s[i] - q;
  const Eigen::MatrixXd gram = p.transpose() * p;
  const double step =
      1.0 / Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(gram).eigenvalues().maxCoeff();
  Eigen::VectorXd w = Eigen::VectorXd::Constant(n, 1.0 / n), y = w;
  double t = 1.0;
  for (int it = 0; it < 50000; ++it) {
    const Eigen::VectorXd next = onto_simplex(y - step * (gram * y));
    const double t_next = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * t * t));
    y = next + ((t - 1.0) / t_next) * (next - w);
    w = next;
    t = t_next;
  }
  return (p * w).norm();
}

TEST(SampleHull, RandomCloudsAgreeWithProjectedGradient) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 3 + trial * 3;  // 3 .. 36 samples: fewer and more than the 7 of a 6-D simplex
    std::vector<JointVector> s;
    for (int i = 0; i < n; ++i) s.push_back(random_vector(rng, -0.5, 0.5));
    const JointVector q = random_vector(rng, -0.9, 0.9);
    const HullDistance d = distance_to_sample_hull(s, q, {});
    ASSERT_TRUE(d.converged);
    const double reference = reference_distance(s, q);
    EXPECT_NEAR(d.distance_rad, reference, 1e-6) << n << " samples";
    EXPECT_LE(d.support, kJoints + 1);
    double nearest = 1e300;
    for (const auto& x : s) nearest = std::min(nearest, (x - q).norm());
    EXPECT_LE(d.distance_rad, nearest + 1e-12);
  }
}

}  // namespace
}  // namespace redmill::planner
