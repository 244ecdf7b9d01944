#include "modal/hit_quality.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "modal/frf_estimation.hpp"
#include "tests/modal/impact_simulation.hpp"

namespace redmill {
namespace {

using testing::Pulse;
using testing::simulate_hit;

constexpr double kFs = 10240.0;
constexpr int kN = 10240;

// A hammer-like pulse: sin^8 over 2 ms (about 0.5 ms at half height).
constexpr Pulse kMain{0.010, 0.002, 100.0};

Pulse later(double delay_s, double fraction) {
  return {kMain.start_s + delay_s, kMain.width_s, kMain.peak_n * fraction};
}

FrfResult estimate(const std::vector<ImpactRecord>& hits, const FrfOptions& options = {}) {
  auto result = estimate_frf(hits, options);
  EXPECT_TRUE(result) << result.error().message;
  return result ? *result : FrfResult{};
}

TEST(HitQuality, CleanHitIsAccepted) {
  const auto hit =
      simulate_hit(testing::sdof_system(), {kMain}, kFs, kN, ResponseQuantity::kAcceleration);
  const auto r = estimate({hit});
  ASSERT_EQ(r.hits.size(), 1u);
  EXPECT_TRUE(r.hits[0].assessment.accepted) << r.hits[0].assessment.reason;
  EXPECT_GT(r.hits[0].spectral_dip_ratio, 0.99);
  EXPECT_LT(r.hits[0].second_pulse_ratio, 0.02);  // the pulse's own tail below the end level
}

TEST(HitQuality, SecondHitEightMillisecondsLaterAtFortyPercentIsRejected) {
  const auto good =
      simulate_hit(testing::sdof_system(), {kMain}, kFs, kN, ResponseQuantity::kAcceleration);
  const auto dbl = simulate_hit(testing::sdof_system(), {kMain, later(0.008, 0.4)}, kFs, kN,
                                ResponseQuantity::kAcceleration);
  const auto r = estimate({good, dbl, good});
  EXPECT_TRUE(r.hits[0].assessment.accepted);
  EXPECT_FALSE(r.hits[1].assessment.accepted);
  EXPECT_EQ(r.hits[1].assessment.reason, "double_hit");
  EXPECT_NEAR(r.hits[1].second_pulse_ratio, 0.4, 0.01);
  EXPECT_NEAR(r.hits[1].second_pulse_delay_s, 0.008, 2.0 / kFs);
  EXPECT_EQ(r.accepted, 2);
  EXPECT_EQ(r.frf.averages, 2);
}

TEST(HitQuality, SecondHitTwoMillisecondsLaterAtTwentyPercentIsRejected) {
  const auto dbl = simulate_hit(testing::sdof_system(), {kMain, later(0.002, 0.2)}, kFs, kN,
                                ResponseQuantity::kAcceleration);
  const auto r = estimate({dbl});
  EXPECT_FALSE(r.hits[0].assessment.accepted);
  EXPECT_EQ(r.hits[0].assessment.reason, "double_hit");
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("double_hit"), std::string::npos);
}

// The spectral test on its own catches both double hits (and a slightly overlapping one the
// time-domain test cannot separate), and passes a single pulse.
TEST(HitQuality, SpectralTestSeesBothDoubleHits) {
  HitQualityOptions spectral_only;
  spectral_only.double_hit_fraction = 2.0;  // time-domain test off
  for (auto [delay, fraction] : {std::pair{0.008, 0.4}, {0.002, 0.2}, {0.0012, 0.3}}) {
    const auto dbl = simulate_hit(testing::sdof_system(), {kMain, later(delay, fraction)}, kFs, kN,
                                  ResponseQuantity::kAcceleration);
    const auto report = assess_hit(dbl, dbl.force, dbl.response, 0.0, spectral_only);
    EXPECT_EQ(report.assessment.reason, "double_hit") << delay << " s, " << fraction;
    // A double pulse of relative amplitude a dips towards (1 - a) / (1 + a) of the envelope
    // (less deep where the pulse spectrum falls fast between a dip and the next peak).
    EXPECT_LT(report.spectral_dip_ratio, 0.8) << delay << " s, " << fraction;
    EXPECT_GT(report.spectral_dip_ratio, (1.0 - fraction) / (1.0 + fraction) - 0.02);
  }
  const auto single =
      simulate_hit(testing::sdof_system(), {kMain}, kFs, kN, ResponseQuantity::kAcceleration);
  EXPECT_TRUE(
      assess_hit(single, single.force, single.response, 0.0, spectral_only).assessment.accepted);
}

TEST(HitQuality, ClippedResponseIsRejected) {
  auto hit =
      simulate_hit(testing::sdof_system(), {kMain}, kFs, kN, ResponseQuantity::kAcceleration);
  // Flat top: the response saturates at 60 % of its true peak (range unknown).
  const double rail = 0.6 * hit.response.cwiseAbs().maxCoeff();
  auto clipped = hit;
  for (auto& v : clipped.response) v = std::clamp(v, -rail, rail);
  auto r = estimate({hit, clipped});
  EXPECT_TRUE(r.hits[0].assessment.accepted);
  EXPECT_EQ(r.hits[1].assessment.reason, "overload");
  EXPECT_GE(r.hits[1].response_clipped_samples, 3);
  // With the ADC range known: several samples at the rail.
  clipped.response_range = rail;
  r = estimate({clipped});
  EXPECT_EQ(r.hits[0].assessment.reason, "overload");
  // A response that only touches the range once is not an overload.
  hit.response_range = hit.response.cwiseAbs().maxCoeff();
  r = estimate({hit});
  EXPECT_TRUE(r.hits[0].assessment.accepted) << r.hits[0].assessment.reason;
}

TEST(HitQuality, ClippedForceIsRejected) {
  auto hit =
      simulate_hit(testing::sdof_system(), {kMain}, kFs, kN, ResponseQuantity::kAcceleration);
  hit.force_range = 0.8 * kMain.peak_n;
  for (auto& v : hit.force) v = std::min(v, hit.force_range);
  const auto r = estimate({hit});
  EXPECT_EQ(r.hits[0].assessment.reason, "overload");
  EXPECT_GE(r.hits[0].force_clipped_samples, 3);
}

TEST(HitQuality, WeakHitIsRejected) {
  const auto system = testing::sdof_system();
  const auto strong = simulate_hit(system, {kMain}, kFs, kN, ResponseQuantity::kAcceleration);
  const auto weak = simulate_hit(system, {{kMain.start_s, kMain.width_s, 10.0}}, kFs, kN,
                                 ResponseQuantity::kAcceleration);
  auto r = estimate({strong, strong, weak});
  EXPECT_EQ(r.hits[2].assessment.reason, "weak_hit");
  EXPECT_NEAR(r.hits[2].assessment.peak_force_n, weak.force.maxCoeff(), 1e-12);
  FrfOptions absolute;
  absolute.quality.min_peak_force_n = 150.0;
  r = estimate({strong}, absolute);
  EXPECT_EQ(r.hits[0].assessment.reason, "weak_hit");
}

TEST(HitQuality, ResponseNotDecayedIsRejectedAndAnExponentialWindowFixesIt) {
  testing::ModalSystem lightly_damped;
  lightly_damped.add_mode(250.0, 0.0005, 1.5);  // decays by e^-0.8 over the record
  const auto hit = simulate_hit(lightly_damped, {kMain}, kFs, kN, ResponseQuantity::kAcceleration);
  auto r = estimate({hit});
  EXPECT_EQ(r.hits[0].assessment.reason, "not_decayed");
  FrfOptions windowed;
  windowed.exp_window_final_value = 1e-3;
  r = estimate({hit}, windowed);
  EXPECT_TRUE(r.hits[0].assessment.accepted) << r.hits[0].assessment.reason;
}

TEST(HitQuality, RejectionCanBeSwitchedOff) {
  const auto dbl = simulate_hit(testing::sdof_system(), {kMain, later(0.008, 0.4)}, kFs, kN,
                                ResponseQuantity::kAcceleration);
  FrfOptions keep;
  keep.reject_bad_hits = false;
  const auto r = estimate({dbl}, keep);
  EXPECT_EQ(r.accepted, 1);
  EXPECT_FALSE(r.hits[0].assessment.accepted);
  EXPECT_EQ(r.hits[0].assessment.reason.rfind("double_hit", 0), 0u);
}

}  // namespace
}  // namespace redmill
