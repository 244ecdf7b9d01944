#include "idw/idw.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "idw/posture_map.hpp"
#include "modal/constants.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::idw {
namespace {
std::vector<JointVector> random_postures(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<JointVector> q(n);
  for (auto& p : q) {
    for (double& v : p) v = 1.5 * u(rng);
  }
  return q;
}

// A sample set with one mode per direction whose parameters are arbitrary positive numbers.
std::vector<ModalSample> modal_samples(const std::vector<JointVector>& q, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> f(250.0, 450.0), z(0.02, 0.06), k(6e6, 2e7);
  std::vector<ModalSample> out;
  for (std::size_t i = 0; i < q.size(); ++i) {
    ModalSample s;
    s.posture_index = static_cast<int>(i);
    s.q_rad = q[i];
    for (int d = 0; d < kDirections; ++d) {
      Mode m;
      m.natural_frequency_hz = f(rng);
      m.damping_ratio = z(rng);
      m.stiffness_n_per_m = k(rng);
      const double w = 2 * kPi * m.natural_frequency_hz;
      m.modal_mass_kg = m.stiffness_n_per_m / (w * w);
      s.modes[d].push_back(m);
    }
    out.push_back(s);
  }
  return out;
}

TEST(JointDistance, WrapsDifferencesToHalfTurn) {
  EXPECT_NEAR(joint_difference(0.1, 0.1 + 2 * kPi, true), 0.0, 1e-15);
  EXPECT_NEAR(joint_difference(3.0, -3.0, true), 6.0 - 2 * kPi, 1e-14);
  EXPECT_NEAR(joint_difference(3.0, -3.0, false), 6.0, 0.0);
  JointVector a{0.1, -0.2, 0.3, 1.0, -0.5, 2.0};
  JointVector b = a;
  b[5] += 2 * kPi;  // 360 degrees on joint 6
  b[3] -= 4 * kPi;
  JointMetric metric;
  EXPECT_NEAR(joint_distance(a, b, metric), 0.0, 1e-14);
  metric.wrap_angles = false;
  EXPECT_NEAR(joint_distance(a, b, metric), std::hypot(2 * kPi, 4 * kPi), 1e-12);
  metric.joint_weights = {0, 0, 0, 1, 0, 0};
  EXPECT_NEAR(joint_distance(a, b, metric), 4 * kPi, 1e-12);
}

TEST(IdwWeights, MatchesThePapersFormula) {
  const auto q = random_postures(7, 3);
  const JointVector query{0.2, 0.1, -0.3, 0.4, 0.0, 0.5};
  IdwOptions options;  // power 1, all samples, wrapped
  const IdwWeights w = idw_weights(q, query, options);
  ASSERT_EQ(w.sample.size(), q.size());
  // alpha_s = (1/d_s) / sum(1/d_s'), d_s the Euclidean 2-norm (all |dq| < pi here, so wrapping
  // changes nothing).
  double sum = 0.0;
  std::vector<double> inv(q.size());
  for (std::size_t s = 0; s < q.size(); ++s) {
    double d2 = 0.0;
    for (int j = 0; j < 6; ++j) d2 += (q[s][j] - query[j]) * (q[s][j] - query[j]);
    inv[s] = 1.0 / std::sqrt(d2);
    sum += inv[s];
  }
  for (std::size_t i = 0; i < w.sample.size(); ++i) {
    EXPECT_NEAR(w.weight[i], inv[w.sample[i]] / sum, 1e-14);
  }
  options.power = 2.0;
  options.neighbours = 3;
  const IdwWeights w2 = idw_weights(q, query, options);
  ASSERT_EQ(w2.sample.size(), 3u);
  double total = 0.0;
  for (double a : w2.weight) total += a;
  EXPECT_NEAR(total, 1.0, 1e-14);
  // The three kept are the three nearest, weighted by d^-2.
  std::vector<int> order(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return inv[a] > inv[b]; });
  double sum2 = 0.0;
  for (int i = 0; i < 3; ++i) sum2 += inv[order[i]] * inv[order[i]];
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(w2.sample[i], order[i]);
    EXPECT_NEAR(w2.weight[i], inv[order[i]] * inv[order[i]] / sum2, 1e-14);
  }
}

TEST(IdwMap, ExactAtSamplesIncludingWrappedCopies) {
  const auto q = random_postures(12, 5);
  const auto samples = modal_samples(q, 6);
  auto map = PostureMap::build(samples, MapSettings{});
  ASSERT_TRUE(map) << map.error().message;
  for (std::size_t s = 0; s < samples.size(); ++s) {
    for (int copy = 0; copy < 2; ++copy) {
      JointVector query = q[s];
      if (copy == 1) query[3] += 2 * kPi;  // the same posture, 360 degrees further on joint 4
      const MapPrediction p = map->predict(query);
      EXPECT_EQ(p.nearest_sample, static_cast<int>(s));
      EXPECT_LT(p.nearest_distance_rad, 1e-12);
      for (int d = 0; d < kDirections; ++d) {
        const Mode& truth = samples[s].modes[d][0];
        const Mode& got = p.modes[d][0].mode;
        EXPECT_NEAR(got.natural_frequency_hz, truth.natural_frequency_hz,
                    1e-12 * truth.natural_frequency_hz);
        EXPECT_NEAR(got.damping_ratio, truth.damping_ratio, 1e-15);
        EXPECT_NEAR(got.stiffness_n_per_m, truth.stiffness_n_per_m,
                    1e-12 * truth.stiffness_n_per_m);
        EXPECT_NEAR(got.modal_mass_kg, truth.modal_mass_kg, 1e-12 * truth.modal_mass_kg);
      }
    }
  }
  // Without wrapping, the +360 degree copy is a different (far) posture.
  MapSettings no_wrap;
  no_wrap.idw.metric.wrap_angles = false;
  auto plain = PostureMap::build(samples, no_wrap);
  ASSERT_TRUE(plain);
  JointVector shifted = q[0];
  shifted[3] += 2 * kPi;
  EXPECT_GT(plain->predict(shifted).nearest_distance_rad, 6.0);
}

TEST(IdwMap, StaysWithinTheSamplesRange) {
  const auto q = random_postures(15, 8);
  const auto samples = modal_samples(q, 9);
  std::mt19937 rng(redmill::testing::test_seed(10));
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (double power : {1.0, 2.0, 0.5}) {
    for (int neighbours : {0, 4}) {
      MapSettings settings;
      settings.idw.power = power;
      settings.idw.neighbours = neighbours;
      auto map = PostureMap::build(samples, settings);
      ASSERT_TRUE(map);
      for (int t = 0; t < redmill::testing::test_count(200); ++t) {
        JointVector query;
        for (double& v : query) v = u(rng);
        const MapPrediction p = map->predict(query);
        for (int d = 0; d < kDirections; ++d) {
          double lo_f = 1e300, hi_f = 0, lo_k = 1e300, hi_k = 0, lo_z = 1, hi_z = 0;
          for (const auto& s : samples) {
            lo_f = std::min(lo_f, s.modes[d][0].natural_frequency_hz);
            hi_f = std::max(hi_f, s.modes[d][0].natural_frequency_hz);
            lo_k = std::min(lo_k, s.modes[d][0].stiffness_n_per_m);
            hi_k = std::max(hi_k, s.modes[d][0].stiffness_n_per_m);
            lo_z = std::min(lo_z, s.modes[d][0].damping_ratio);
            hi_z = std::max(hi_z, s.modes[d][0].damping_ratio);
          }
          const Mode& m = p.modes[d][0].mode;
          EXPECT_GE(m.natural_frequency_hz, lo_f * (1 - 1e-14));
          EXPECT_LE(m.natural_frequency_hz, hi_f * (1 + 1e-14));
          EXPECT_GE(m.stiffness_n_per_m, lo_k * (1 - 1e-14));
          EXPECT_LE(m.stiffness_n_per_m, hi_k * (1 + 1e-14));
          EXPECT_GE(m.damping_ratio, lo_z * (1 - 1e-14));
          EXPECT_LE(m.damping_ratio, hi_z * (1 + 1e-14));
        }
      }
    }
  }
}

TEST(IdwFrf, IsTheWeightedSumOfSampleFrfs) {
  const auto q = random_postures(5, 11);
  // Analytic SDOF receptances on a common grid, one per posture.
  const int lines = 64;
  Eigen::VectorXd f_hz = Eigen::VectorXd::LinSpaced(lines, 100.0, 600.0);
  std::vector<Frf> frfs;
  for (int s = 0; s < 5; ++s) {
    const double fn = 250.0 + 40.0 * s, zeta = 0.03 + 0.005 * s, k = 1e7 * (1 + 0.2 * s);
    const double wn = 2 * kPi * fn, m = k / (wn * wn);
    Frf frf;
    frf.f_hz = f_hz;
    frf.values.resize(lines);
    for (int i = 0; i < lines; ++i) {
      const double w = 2 * kPi * f_hz[i];
      frf.values[i] = 1.0 / std::complex<double>(k - m * w * w, 2 * zeta * wn * m * w);
    }
    frfs.push_back(frf);
  }
  const JointVector query{0.3, -0.2, 0.1, 0.9, -0.4, 0.2};
  IdwOptions options;
  auto h = interpolate_frf(q, frfs, query, options);
  ASSERT_TRUE(h) << h.error().message;
  // Weights written out independently: alpha_s proportional to 1 / ||q_e - q_s||.
  std::vector<double> alpha(5);
  double sum = 0.0;
  for (int s = 0; s < 5; ++s) {
    double d2 = 0.0;
    for (int j = 0; j < 6; ++j) d2 += std::pow(q[s][j] - query[j], 2);
    alpha[s] = 1.0 / std::sqrt(d2);
    sum += alpha[s];
  }
  for (int i = 0; i < lines; ++i) {
    std::complex<double> expected = 0.0;
    for (int s = 0; s < 5; ++s) expected += alpha[s] / sum * frfs[s].values[i];
    EXPECT_NEAR(std::abs(h->values[i] - expected), 0.0, 1e-13 * std::abs(expected)) << i;
  }
  // At a sample: that sample's FRF exactly.
  auto at = interpolate_frf(q, frfs, q[2], options);
  ASSERT_TRUE(at);
  for (int i = 0; i < lines; ++i) EXPECT_EQ(at->values[i], frfs[2].values[i]);
  // Grids must agree; the error names the sample.
  frfs[3].f_hz[10] += 0.5;
  auto bad = interpolate_frf(q, frfs, query, options);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("sample 3"), std::string::npos) << bad.error().message;
}

// Two layers of six samples 0.05 rad apart along joint 1, the layers 1.4 rad apart along joint 6
// (as a campaign of 6 points x 3 gamma): the automatic far distance is the longest edge of the
// samples' minimum spanning tree (1.4), not twice the nearest-neighbour distance (0.1), so a
// posture halfway between the layers is not far and one 1.5 rad beyond a layer is.
TEST(IdwMap, AutomaticFarDistanceSpansTheGapsBetweenLayersOfSamples) {
  std::vector<JointVector> q;
  for (double layer : {-0.7, 0.7}) {
    for (int i = 0; i < 6; ++i) {
      JointVector p = JointVector::Zero();
      p[0] = 0.05 * i;
      p[5] = layer;
      q.push_back(p);
    }
  }
  auto map = PostureMap::build(modal_samples(q, 3), MapSettings{});
  ASSERT_TRUE(map.has_value()) << map.error().message;
  EXPECT_NEAR(map->far_distance_rad(), 1.4, 1e-12);
  JointVector between = JointVector::Zero();
  between[0] = 0.1;
  EXPECT_FALSE(map->predict(between).far);
  JointVector beyond = between;
  beyond[5] = 2.2;
  EXPECT_TRUE(map->predict(beyond).far);
  // Scattered samples: twice the largest nearest-neighbour distance is the larger of the two.
  const auto scattered = random_postures(40, 5);
  auto dense = PostureMap::build(modal_samples(scattered, 6), MapSettings{});
  ASSERT_TRUE(dense.has_value());
  double largest_nearest = 0.0;
  for (std::size_t a = 0; a < scattered.size(); ++a) {
    double nearest = 1e300;
    for (std::size_t b = 0; b < scattered.size(); ++b) {
      if (a != b) nearest = std::min(nearest, joint_distance(scattered[a], scattered[b], {}));
    }
    largest_nearest = std::max(largest_nearest, nearest);
  }
  EXPECT_GE(dense->far_distance_rad(), 2.0 * largest_nearest - 1e-12);
}

TEST(IdwOptions, RejectsBadSettings) {
  IdwOptions o;
  o.power = 0.0;
  EXPECT_FALSE(o.validate());
  o = {};
  o.neighbours = -1;
  EXPECT_FALSE(o.validate());
  o = {};
  o.metric.joint_weights[2] = -1.0;
  auto v = o.validate();
  ASSERT_FALSE(v);
  EXPECT_NE(v.error().message.find("joint_weights[2]"), std::string::npos);
}

}  // namespace
}  // namespace redmill::idw
