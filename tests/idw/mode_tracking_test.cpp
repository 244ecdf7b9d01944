// Modes with shapes tracked across postures (idw/mode_tracking.hpp) and the oriented posture map.
#include "idw/mode_tracking.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "idw/map_file.hpp"
#include "idw/posture_map.hpp"
#include "modal/constants.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::idw {
namespace {

// Two modes along a line of postures (joint 4 from 0 to 1 rad): mode A at 300 -> 400 Hz with its
// shape turning from 0 to 60 deg, mode B at 400 -> 300 Hz orthogonal to it, so the frequencies
// cross at t = 0.5. A third mode along z at 900 Hz stays put.
struct Truth {
  double f_a, f_b, angle;
};
Truth truth_at(double t) { return {300.0 + 100.0 * t, 400.0 - 100.0 * t, t * kPi / 3.0}; }

std::vector<ShapedMode> measured_at(double t, std::mt19937& rng) {
  const Truth w = truth_at(t);
  std::vector<ShapedMode> modes = {
      {mode_from_stiffness(w.f_a, 0.03, 1e7),
       Eigen::Vector3d(std::cos(w.angle), std::sin(w.angle), 0.0)},
      {mode_from_stiffness(w.f_b, 0.04, 2e7),
       Eigen::Vector3d(-std::sin(w.angle), std::cos(w.angle), 0.0)},
      {mode_from_stiffness(900.0, 0.02, 5e7), Eigen::Vector3d(0.0, 0.0, 1.0)}};
  // As an identification lists them: by frequency, with arbitrary signs.
  std::sort(modes.begin(), modes.end(), [](const ShapedMode& a, const ShapedMode& b) {
    return a.mode.natural_frequency_hz < b.mode.natural_frequency_hz;
  });
  for (auto& m : modes) {
    if (rng() % 2) m.shape = -m.shape;
  }
  return modes;
}

JointVector posture_at(double t) {
  JointVector q = JointVector::Zero();
  q[3] = t;
  q[4] = 0.2;
  return q;
}

TEST(ModeTracking, CrossingModesAndSignFlipsAreFollowed) {
  std::mt19937 rng(7);
  std::vector<JointVector> q;
  std::vector<std::vector<ShapedMode>> sets;
  std::vector<std::string> names;
  const int n = 21;
  for (int i = 0; i < n; ++i) {
    // Visited out of order: the spanning tree, not the list order, decides the neighbours.
    const double t = static_cast<double>((i * 8) % n) / (n - 1);
    q.push_back(posture_at(t));
    sets.push_back(measured_at(t, rng));
    names.push_back("posture " + std::to_string(i));
  }
  auto tracked = track_modes(q, sets, names);
  ASSERT_TRUE(tracked) << tracked.error().message;
  EXPECT_TRUE(tracked->ambiguities.empty()) << tracked->ambiguities.front();
  EXPECT_GT(tracked->worst_mac, 0.98);
  // Sample 0 (t = 0) lists A (300 Hz) first: mode 0 must be A in every sample, mode 1 B, with
  // shapes continuous (the sign of sample 0's at t = 0, turned by the posture's angle).
  for (int i = 0; i < n; ++i) {
    const double t = q[i][3];
    const Truth w = truth_at(t);
    const auto& set = tracked->sets[i];
    ASSERT_EQ(set.size(), 3u);
    EXPECT_NEAR(set[0].mode.natural_frequency_hz, w.f_a, 1e-9) << "t = " << t;
    EXPECT_NEAR(set[1].mode.natural_frequency_hz, w.f_b, 1e-9) << "t = " << t;
    const double sign_a = tracked->sets[0][0].shape.x();  // +-1 at t = 0
    const double sign_b = tracked->sets[0][1].shape.y();
    EXPECT_NEAR(set[0].shape.dot(sign_a * Eigen::Vector3d(std::cos(w.angle), std::sin(w.angle), 0)),
                1.0, 1e-12);
    EXPECT_NEAR(
        set[1].shape.dot(sign_b * Eigen::Vector3d(-std::sin(w.angle), std::cos(w.angle), 0)), 1.0,
        1e-12);
    EXPECT_NEAR(set[2].shape.dot(tracked->sets[0][2].shape), 1.0, 1e-12);
  }
}

TEST(ModeTracking, ShapesTurningTooFastBetweenNeighboursAreReportedAmbiguous) {
  // Two postures whose equal-frequency modes turn by 45 deg: either assignment is as good.
  std::vector<JointVector> q = {posture_at(0.0), posture_at(0.1)};
  const double a = kPi / 4.0;
  std::vector<std::vector<ShapedMode>> sets = {
      {{mode_from_stiffness(300.0, 0.03, 1e7), Eigen::Vector3d::UnitX()},
       {mode_from_stiffness(300.0, 0.03, 1e7), Eigen::Vector3d::UnitY()}},
      {{mode_from_stiffness(300.0, 0.03, 1e7), Eigen::Vector3d(std::cos(a), std::sin(a), 0)},
       {mode_from_stiffness(300.0, 0.03, 1e7), Eigen::Vector3d(-std::sin(a), std::cos(a), 0)}}};
  auto tracked = track_modes(q, sets, {"posture 0", "posture 1"});
  ASSERT_TRUE(tracked);
  ASSERT_EQ(tracked->ambiguities.size(), 1u);
  EXPECT_NE(tracked->ambiguities[0].find("posture 1 vs posture 0: mode tracking is ambiguous"),
            std::string::npos)
      << tracked->ambiguities[0];
  EXPECT_NEAR(tracked->worst_mac, 0.5, 1e-12);
}

TEST(ModeTracking, UnequalCountsAndZeroShapesAreNamed) {
  std::vector<JointVector> q = {posture_at(0.0), posture_at(0.1)};
  const ShapedMode m{mode_from_stiffness(300.0, 0.03, 1e7), Eigen::Vector3d::UnitX()};
  auto unequal = track_modes(q, {{m, m}, {m}}, {"posture 0", "posture 1"});
  ASSERT_FALSE(unequal);
  EXPECT_NE(unequal.error().message.find("posture 1: 1 oriented modes, posture 0 has 2"),
            std::string::npos)
      << unequal.error().message;
  ShapedMode zero = m;
  zero.shape.setZero();
  auto zero_shape = track_modes(q, {{m}, {zero}}, {"posture 0", "posture 1"});
  ASSERT_FALSE(zero_shape);
  EXPECT_NE(zero_shape.error().message.find("posture 1, mode 0: shape (0, 0, 0)"),
            std::string::npos)
      << zero_shape.error().message;
}

// An oriented mode is named by its mean frequency and mean (sign-aligned) shape, not by a
// direction.
TEST(OrientedPostureMap, ModesAreNamedByFrequencyAndShape) {
  std::vector<ModalSample> samples;
  for (int i = 0; i < 2; ++i) {
    ModalSample s;
    s.q_rad = posture_at(0.1 * i);
    s.modes[0] = {mode_from_stiffness(400.0 + 20.0 * i, 0.03, 1e7)};
    const double a = (i == 0 ? 0.1 : -0.1);
    // The second sample's shape has the opposite sign: the mean still points along x.
    s.shapes = {(i == 0 ? 1.0 : -1.0) * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0)};
    samples.push_back(s);
  }
  EXPECT_EQ(mode_label(samples, 0, 0), "mode 0 (410 Hz, shape (1.00, 0.00, 0.00))");
  EXPECT_LT((mean_shape(samples, 0) - Eigen::Vector3d::UnitX()).norm(), 1e-15);
  // One posture with a bad stiffness: the error names its own frequency and shape.
  samples[1].modes[0][0].stiffness_n_per_m = -1.0;
  auto map = PostureMap::build(samples, MapSettings{});
  ASSERT_FALSE(map);
  EXPECT_NE(map.error().message.find("sample 1, mode 0 (420 Hz, shape (-0.995, 0.0998, -0)): "
                                     "stiffness_n_per_m = -1"),
            std::string::npos)
      << map.error().message;
  EXPECT_EQ(map.error().message.find("direction"), std::string::npos) << map.error().message;
  // Per-direction samples keep their names.
  ModalSample plain;
  plain.modes[1] = {mode_from_stiffness(300.0, 0.03, 1e7)};
  EXPECT_EQ(mode_label({plain}, 1, 0), "direction y, mode 0");
}

TEST(OrientedPostureMap, InterpolatesTrackedModesAcrossTheCrossingAndKeepsShapesInItsFile) {
  std::mt19937 rng(11);
  std::vector<ModalSample> samples;
  for (int i = 0; i <= 10; ++i) {
    const double t = 0.1 * i;
    ModalSample s;
    s.posture_index = i;
    s.q_rad = posture_at(t);
    for (const auto& m : measured_at(t, rng)) {
      s.modes[0].push_back(m.mode);
      s.shapes.push_back(m.shape);
    }
    samples.push_back(std::move(s));
  }
  MapSettings settings;
  settings.idw.neighbours = 2;  // the two bracketing samples
  auto map = PostureMap::build(samples, settings);
  ASSERT_TRUE(map) << map.error().message;
  ASSERT_TRUE(map->oriented());
  EXPECT_TRUE(map->tracking_ambiguities().empty());
  // Halfway between t = 0.4 and 0.6 samples is not a sample; 0.45 lies between 0.4 and 0.5,
  // where the sorted lists swap order at 0.5: the prediction must still be A and B, not a blend
  // of A at one sample with B at the other.
  for (double t : {0.45, 0.55, 0.05}) {
    const MapPrediction p = map->predict(posture_at(t));
    ASSERT_EQ(p.shapes.size(), 3u);
    const Truth w = truth_at(t);
    const Eigen::Vector3d a_dir(std::cos(w.angle), std::sin(w.angle), 0);
    // IDW of linear quantities: exact for f, and the shape within the chord of a 6 deg arc.
    EXPECT_NEAR(p.modes[0][0].mode.natural_frequency_hz, w.f_a, 1e-6) << t;
    EXPECT_NEAR(p.modes[0][1].mode.natural_frequency_hz, w.f_b, 1e-6) << t;
    EXPECT_GT(std::abs(p.shapes[0].dot(a_dir)), std::cos(0.5 * kRadPerDeg)) << t;
    EXPECT_NEAR(p.shapes[0].norm(), 1.0, 1e-12);
    EXPECT_TRUE(p.warnings.empty());
  }
  const testing::TemporaryFolder folder;
  ASSERT_TRUE(write_map(folder / "m.h5", *map));
  auto read = read_map(folder / "m.h5");
  ASSERT_TRUE(read) << read.error().message;
  ASSERT_TRUE(read->oriented());
  const MapPrediction before = map->predict(posture_at(0.33));
  const MapPrediction after = read->predict(posture_at(0.33));
  ASSERT_EQ(after.shapes.size(), before.shapes.size());
  for (std::size_t r = 0; r < before.shapes.size(); ++r) {
    EXPECT_LT((after.shapes[r] - before.shapes[r]).norm(), 1e-14);
    EXPECT_EQ(after.modes[0][r].mode.natural_frequency_hz,
              before.modes[0][r].mode.natural_frequency_hz);
  }
}

// A GP oriented map takes its shapes from GPs of the shape components: between samples 15 deg of
// turn apart it follows the turning shape, where IDW of all samples with the paper's power 1
// averages far-away shapes into a wrong direction.
TEST(OrientedPostureMap, GpShapesFollowAShapeThatTurnsBetweenSamples) {
  auto shaped_at = [](double t) {
    const double angle = t * kPi / 3.0;  // 0 -> 60 deg
    return std::vector<ShapedMode>{
        {mode_from_stiffness(300.0 + 50.0 * t, 0.03, 1e7 * (1.0 + t)),
         Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0)},
        {mode_from_stiffness(500.0 - 50.0 * t, 0.04, 2e7 * (1.0 - 0.4 * t)),
         Eigen::Vector3d(-std::sin(angle), std::cos(angle), 0.0)}};
  };
  std::vector<ModalSample> samples;
  for (int i = 0; i <= 4; ++i) {
    const double t = 0.25 * i;
    ModalSample s;
    s.posture_index = i;
    s.q_rad = posture_at(t);
    for (const auto& m : shaped_at(t)) {
      s.modes[0].push_back(m.mode);
      s.shapes.push_back(m.shape);
    }
    samples.push_back(std::move(s));
  }
  MapSettings gp;
  gp.method = MapMethod::kGaussianProcess;
  auto map = PostureMap::build(samples, gp);
  ASSERT_TRUE(map) << map.error().message;
  auto idw_map = PostureMap::build(samples, MapSettings{});
  ASSERT_TRUE(idw_map);
  double worst_gp_deg = 0.0, worst_idw_deg = 0.0;
  for (double t : {0.125, 0.375, 0.625, 0.875}) {
    const Eigen::Vector3d truth = shaped_at(t)[0].shape;
    const auto angle_deg = [&truth](const Eigen::Vector3d& u) {
      return std::acos(std::min(1.0, std::abs(u.dot(truth)))) / kRadPerDeg;
    };
    const MapPrediction p = map->predict(posture_at(t));
    ASSERT_EQ(p.shapes.size(), 2u);
    EXPECT_NEAR(p.shapes[0].norm(), 1.0, 1e-12);
    worst_gp_deg = std::max(worst_gp_deg, angle_deg(p.shapes[0]));
    worst_idw_deg = std::max(worst_idw_deg, angle_deg(idw_map->predict(posture_at(t)).shapes[0]));
  }
  EXPECT_LT(worst_gp_deg, 1.0);
  EXPECT_GT(worst_idw_deg, 3.0);
  // A map file's GP map rebuilds the same shapes.
  const testing::TemporaryFolder folder;
  ASSERT_TRUE(write_map(folder / "gp.h5", *map));
  auto read = read_map(folder / "gp.h5");
  ASSERT_TRUE(read) << read.error().message;
  const MapPrediction before = map->predict(posture_at(0.3));
  const MapPrediction after = read->predict(posture_at(0.3));
  ASSERT_EQ(after.shapes.size(), 2u);
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_LT((after.shapes[r] - before.shapes[r]).norm(), 1e-9);
  }
}

// The bundled cell's spindle pair: k, f and zeta constant up to identification noise while the
// shapes turn with the posture. A GP of that noise-only k has long length scales and a large noise
// share; conditioning the shapes with them (what maps did before shapes had hyperparameters of
// their own, and what a map file without them still does) smooths the turn away. The shapes'
// own fit follows it.
TEST(OrientedPostureMap, ShapesGetTheirOwnHyperparametersWhereKIsConstant) {
  const auto angle_at = [](const JointVector& q) {
    return 0.7 * std::sin(2.0 * q[3]) + 0.3 * q[0];
  };
  const auto q_at = [](double a, double b) {
    JointVector q = JointVector::Zero();
    q[0] = a;
    q[3] = b;
    q[4] = 0.2;
    return q;
  };
  std::mt19937 rng(17);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<ModalSample> samples;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 6; ++j) {
      ModalSample s;
      s.posture_index = static_cast<int>(samples.size());
      s.q_rad = q_at(-0.6 + 0.3 * i, -0.9 + 0.36 * j);
      const double a = angle_at(s.q_rad);
      const double e = 1e-3;  // relative identification noise
      s.modes[0] = {mode_from_stiffness(1200.0 * (1 + e * noise(rng)), 0.03 * (1 + e * noise(rng)),
                                        8e7 * (1 + e * noise(rng))),
                    mode_from_stiffness(1300.0 * (1 + e * noise(rng)), 0.03 * (1 + e * noise(rng)),
                                        8e7 * (1 + e * noise(rng)))};
      s.shapes = {Eigen::Vector3d(std::cos(a), std::sin(a), 0.0),
                  Eigen::Vector3d(-std::sin(a), std::cos(a), 0.0)};
      samples.push_back(std::move(s));
    }
  }
  MapSettings gp;
  gp.method = MapMethod::kGaussianProcess;
  auto map = PostureMap::build(samples, gp);
  ASSERT_TRUE(map) << map.error().message;
  ASSERT_EQ(map->shape_hyperparameters().size(), 2u);
  std::vector<GpHyperparameters> hyper;
  for (const auto& m : map->gp_models()) hyper.push_back(m.gp.hyperparameters());
  auto stiffness_shapes = PostureMap::with_hyperparameters(samples, gp, hyper);
  ASSERT_TRUE(stiffness_shapes) << stiffness_shapes.error().message;
  double worst_deg = 0.0, worst_stiffness_deg = 0.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 5; ++j) {
      const JointVector q = q_at(-0.45 + 0.3 * i, -0.72 + 0.36 * j);  // between the samples
      const double a = angle_at(q);
      const Eigen::Vector3d truth(std::cos(a), std::sin(a), 0.0);
      const auto off_deg = [&truth](const Eigen::Vector3d& u) {
        return std::acos(std::min(1.0, std::abs(u.dot(truth)))) / kRadPerDeg;
      };
      worst_deg = std::max(worst_deg, off_deg(map->predict(q).shapes[0]));
      worst_stiffness_deg =
          std::max(worst_stiffness_deg, off_deg(stiffness_shapes->predict(q).shapes[0]));
    }
  }
  std::printf(
      "worst shape error between samples: own hyperparameters %.3f deg, the stiffness "
      "GP's %.3f deg\n",
      worst_deg, worst_stiffness_deg);
  EXPECT_LT(worst_deg, 1.0);
  EXPECT_GT(worst_stiffness_deg, 3.0);
  // The map file keeps the shape hyperparameters: its map predicts the same shapes.
  const testing::TemporaryFolder folder;
  ASSERT_TRUE(write_map(folder / "gp.h5", *map));
  auto read = read_map(folder / "gp.h5");
  ASSERT_TRUE(read) << read.error().message;
  ASSERT_EQ(read->shape_hyperparameters().size(), 2u);
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_EQ(read->shape_hyperparameters()[r].length_scale,
              map->shape_hyperparameters()[r].length_scale);
    EXPECT_EQ(read->shape_hyperparameters()[r].signal_std,
              map->shape_hyperparameters()[r].signal_std);
    EXPECT_EQ(read->shape_hyperparameters()[r].noise_std,
              map->shape_hyperparameters()[r].noise_std);
  }
  const JointVector q = q_at(0.1, 0.35);
  const MapPrediction before = map->predict(q), after = read->predict(q);
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_LT((after.shapes[r] - before.shapes[r]).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace redmill::idw
