// An oriented map whose postures do not all have every mode (a weak mode not identified at some
// postures, idw/posture_map.hpp ModalSample::present): each tracked mode is interpolated from the
// samples that have it, the map file keeps the holes, and a mode in too few samples is dropped
// with a note naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "idw/map_file.hpp"
#include "idw/map_selection.hpp"
#include "idw/posture_map.hpp"
#include "modal/constants.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::idw {
namespace {

// A synthetic campaign over joints 2 and 4: three modes whose frequency, stiffness and shape
// vary smoothly with the posture; mode 2 (the stiffest, the one an identification misses first)
// is weak. Each posture lists its modes by frequency with arbitrary shape signs.
std::vector<ShapedMode> truth_at(const JointVector& q) {
  const double a = q[1], b = q[3];
  const double angle = 0.4 + 0.5 * a + 0.3 * b;
  return {{mode_from_stiffness(250.0 + 40.0 * a + 25.0 * b, 0.03, 1.2e7 * (1.0 + 0.3 * a)),
           Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0)},
          {mode_from_stiffness(420.0 - 30.0 * a + 20.0 * b, 0.04, 2.5e7 * (1.0 + 0.2 * b)),
           Eigen::Vector3d(-std::sin(angle), std::cos(angle), 0.0)},
          {mode_from_stiffness(900.0 + 60.0 * a * b, 0.02, 9e7 * (1.0 + 0.1 * a)),
           Eigen::Vector3d(0.3 * std::cos(angle), 0.3 * std::sin(angle), 1.0).normalized()}};
}

JointVector posture(double a, double b) {
  JointVector q = JointVector::Zero();
  q[1] = a;
  q[3] = b;
  q[4] = 0.3;
  return q;
}

// 6 x 6 postures over a, b in [0, 1].
std::vector<ModalSample> campaign(std::mt19937& rng) {
  std::vector<ModalSample> samples;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      ModalSample s;
      s.posture_index = static_cast<int>(samples.size());
      s.q_rad = posture(0.2 * i, 0.2 * j);
      for (const auto& m : truth_at(s.q_rad)) {
        s.modes[0].push_back(m.mode);
        s.shapes.push_back(rng() % 2 ? Eigen::Vector3d(-m.shape) : m.shape);
      }
      samples.push_back(std::move(s));
    }
  }
  return samples;
}

// The postures that lost the weak mode: inner ones, so that IDW and GP interpolate (the map's
// accuracy at the border is an extrapolation for both maps alike).
const std::set<int> kLost = {7, 9, 14, 16, 21, 22, 26, 28};

std::vector<ModalSample> without_weak_mode(std::vector<ModalSample> samples) {
  for (int s : kLost) {
    auto& sample = samples[static_cast<std::size_t>(s)];
    sample.modes[0].erase(sample.modes[0].begin() + 2);
    sample.shapes.erase(sample.shapes.begin() + 2);
  }
  return samples;
}

double relative(double a, double b) { return std::abs(a - b) / std::abs(b); }

// Slot of the weak mode (900 Hz) in a map.
int weak_slot(const PostureMap& map) {
  for (int r = 0; r < map.modes_in(0); ++r) {
    if (std::abs(map.samples()[0].modes[0][static_cast<std::size_t>(r)].natural_frequency_hz -
                 900.0) < 1.0) {
      return r;
    }
  }
  return -1;
}

class ModeTrackingHoles : public ::testing::TestWithParam<MapMethod> {};

// At a posture that lost the weak mode, the holey map predicts it as accurately as the map of
// every posture predicts it there with that posture left out entirely (leave-one-out: the full
// map's accuracy between samples); the modes the posture has are the full map's at the sample.
TEST_P(ModeTrackingHoles, APostureThatLostAModeGetsItFromTheSamplesThatHaveIt) {
  std::mt19937 rng(5);
  const std::vector<ModalSample> full_samples = campaign(rng);
  MapSettings settings;
  settings.method = GetParam();
  settings.gp.restarts = 2;
  auto full = PostureMap::build(full_samples, settings);
  ASSERT_TRUE(full) << full.error().message;
  auto holey = PostureMap::build(without_weak_mode(full_samples), settings);
  ASSERT_TRUE(holey) << holey.error().message;
  ASSERT_EQ(holey->modes_in(0), 3);
  EXPECT_TRUE(holey->tracking_ambiguities().empty()) << holey->tracking_ambiguities().front();
  EXPECT_TRUE(holey->notes().empty());
  const int weak = weak_slot(*holey);
  ASSERT_GE(weak, 0);
  EXPECT_EQ(holey->samples_with_mode(0, weak).size(), full_samples.size() - kLost.size());
  EXPECT_EQ(holey->samples_with_mode(0, (weak + 1) % 3).size(), full_samples.size());

  double worst_holey = 0.0, worst_full = 0.0;
  for (int s : kLost) {
    const JointVector& q = full_samples[static_cast<std::size_t>(s)].q_rad;
    const ShapedMode truth = truth_at(q)[2];
    std::vector<ModalSample> others = full_samples;
    others.erase(others.begin() + s);
    auto left_out = PostureMap::build(others, settings);
    ASSERT_TRUE(left_out) << left_out.error().message;
    const MapPrediction p = holey->predict(q);
    const MapPrediction loo = left_out->predict(q);
    // The nearest sample is the posture itself, which lacks the mode: the prediction says so.
    EXPECT_EQ(p.missing_at_nearest, std::vector<int>{weak}) << "posture " << s;
    ASSERT_FALSE(p.warnings.empty());
    EXPECT_NE(p.warnings.back().find("is not in the nearest sample"), std::string::npos);
    const int loo_weak = weak_slot(*left_out);
    for (const auto& [prediction, slot, worst] :
         {std::tuple{&p, weak, &worst_holey}, std::tuple{&loo, loo_weak, &worst_full}}) {
      const Mode& m = prediction->modes[0][static_cast<std::size_t>(slot)].mode;
      *worst = std::max(
          {*worst, relative(m.natural_frequency_hz, truth.mode.natural_frequency_hz),
           relative(m.stiffness_n_per_m, truth.mode.stiffness_n_per_m),
           1.0 - std::abs(prediction->shapes[static_cast<std::size_t>(slot)].dot(truth.shape))});
    }
    // The modes the posture has: as the full map has them there.
    const MapPrediction at_full = full->predict(q);
    for (int r = 0; r < 3; ++r) {
      if (r == weak) continue;
      EXPECT_NEAR(
          p.modes[0][r].mode.natural_frequency_hz / at_full.modes[0][r].mode.natural_frequency_hz,
          1.0, 1e-9)
          << "posture " << s << ", mode " << r;
      EXPECT_NEAR(p.modes[0][r].mode.stiffness_n_per_m / at_full.modes[0][r].mode.stiffness_n_per_m,
                  1.0, 1e-9);
    }
  }
  // The full map's own accuracy between samples, with a margin for the holey map's sparser
  // neighbourhood (measured: IDW 1.7 % against the full map's 1.9 %; GP 3.1e-5 against 1.2e-5).
  EXPECT_LT(worst_full, GetParam() == MapMethod::kIdw ? 0.05 : 0.01);
  EXPECT_LT(worst_holey, 1.5 * worst_full + 1e-4) << worst_holey << " vs " << worst_full;

  // The map file keeps the holes: the same predictions after reading it back.
  const testing::TemporaryFolder folder;
  ASSERT_TRUE(write_map(folder / "holes.h5", *holey));
  auto read = read_map(folder / "holes.h5");
  ASSERT_TRUE(read) << read.error().message;
  ASSERT_EQ(read->samples_with_mode(0, weak).size(), full_samples.size() - kLost.size());
  for (int s : {7, 8, 22}) {
    const JointVector q =
        full_samples[static_cast<std::size_t>(s)].q_rad + JointVector::Constant(0.01);
    const MapPrediction before = holey->predict(q), after = read->predict(q);
    ASSERT_EQ(after.modes[0].size(), 3u);
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(after.modes[0][r].mode.natural_frequency_hz /
                      before.modes[0][r].mode.natural_frequency_hz,
                  1.0, 1e-12);
      EXPECT_LT((after.shapes[r] - before.shapes[r]).norm(), 1e-12);
    }
    EXPECT_EQ(after.missing_at_nearest, before.missing_at_nearest);
  }
  // Cross-validation compares each held-out posture's modes only with the modes it has.
  auto cv = cross_validate(holey->samples(), settings);
  ASSERT_TRUE(cv) << cv.error().message;
  for (const auto& e : cv->errors) {
    EXPECT_TRUE(std::isfinite(e.rms_relative));
    EXPECT_LT(e.rms_relative, 0.1) << mode_label(holey->samples(), 0, e.mode);
    if (e.mode == weak) {
      EXPECT_EQ(kLost.count(e.worst_sample), 0u);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, ModeTrackingHoles,
                         ::testing::Values(MapMethod::kIdw, MapMethod::kGaussianProcess),
                         [](const auto& info) { return std::string(to_string(info.param)); });

// The method choice (`auto`) cross-validates every candidate on the holey campaign: each is
// evaluated, over the modes the held-out postures have, and the chosen map keeps the holes.
TEST(ModeTrackingDrops, TheMethodChoiceCrossValidatesAHoleyCampaign) {
  std::mt19937 rng(5);
  MapSettings base;
  base.gp.restarts = 1;
  MapSelectionOptions options;
  options.idw_powers = {1.0, 2.0};
  options.idw_neighbours = {0, 6};
  auto selected = select_map(without_weak_mode(campaign(rng)), base, options);
  ASSERT_TRUE(selected) << selected.error().message;
  ASSERT_EQ(selected->selection.candidates.size(), 3u);
  for (const auto& c : selected->selection.candidates) {
    EXPECT_TRUE(c.evaluated()) << c.name << ": " << c.note;
    EXPECT_TRUE(std::isfinite(c.cv_error) && c.cv_error > 0.0 && c.cv_error < 0.1)
        << c.name << " " << c.cv_error;
  }
  const int weak = weak_slot(selected->map);
  ASSERT_GE(weak, 0);
  EXPECT_EQ(selected->map.samples_with_mode(0, weak).size(), 36u - kLost.size());
}

// A mode found at too few postures cannot be interpolated: it is dropped, with a note naming it;
// min_mode_samples raises the bar.
TEST(ModeTrackingDrops, AModeInTooFewSamplesIsDroppedWithANote) {
  std::mt19937 rng(9);
  std::vector<ModalSample> samples = campaign(rng);
  for (std::size_t s = 2; s < samples.size(); ++s) {  // the weak mode only at postures 0 and 1
    samples[s].modes[0].erase(samples[s].modes[0].begin() + 2);
    samples[s].shapes.erase(samples[s].shapes.begin() + 2);
  }
  for (MapMethod method : {MapMethod::kIdw, MapMethod::kGaussianProcess}) {
    MapSettings settings;
    settings.method = method;
    settings.gp.restarts = 1;
    auto map = PostureMap::build(samples, settings);
    ASSERT_TRUE(map) << map.error().message;
    EXPECT_EQ(map->modes_in(0), 2);
    EXPECT_EQ(map->kept_modes(), (std::vector<int>{0, 1}));
    ASSERT_EQ(map->notes().size(), 1u);
    EXPECT_NE(map->notes()[0].find("mode 2 (900 Hz"), std::string::npos) << map->notes()[0];
    EXPECT_NE(map->notes()[0].find("is in 2 of 36 samples, fewer than 3"), std::string::npos)
        << map->notes()[0];
    // Nothing is missing any more: no mask, no warning.
    EXPECT_TRUE(map->samples()[5].present.empty());
    EXPECT_TRUE(map->predict(samples[5].q_rad).missing_at_nearest.empty());
  }
  // Eight postures lost the weak mode (28 have it): kept by default, dropped at 30.
  std::mt19937 rng2(9);
  MapSettings settings;
  settings.min_mode_samples = 30;
  auto strict = PostureMap::build(without_weak_mode(campaign(rng2)), settings);
  ASSERT_TRUE(strict) << strict.error().message;
  EXPECT_EQ(strict->modes_in(0), 2);
  ASSERT_EQ(strict->notes().size(), 1u);
  EXPECT_NE(strict->notes()[0].find("is in 28 of 36 samples, fewer than 30 (min_mode_samples 30"),
            std::string::npos)
      << strict->notes()[0];
  settings.min_mode_samples = -1;
  EXPECT_FALSE(PostureMap::build(campaign(rng2), settings));
}

}  // namespace
}  // namespace redmill::idw
