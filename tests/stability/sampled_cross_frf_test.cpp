// Sampled tool-tip FRFs with cross terms (H_xy, H_yx): the forced response and the zero-order
// limit use the full 2 x 2 matrix, and agree with the modal (oriented) model they were sampled
// from.
#include <gtest/gtest.h>

#include <cmath>

#include "modal/constants.hpp"
#include "modal/modal_model.hpp"
#include "stability/forced_response.hpp"
#include "stability/lobes.hpp"
#include "tests/stability/stability_fixtures.hpp"

namespace redmill::stability {
namespace {

// The coupled cut 0.3 mm deep on the coupled model (its x axis the feed).
MillingJob coupled_job() {
  return testing::with_model(testing::coupled_cut(0.3e-3), testing::coupled_model());
}

// The model's receptance matrix sampled every 0.05 Hz from 0 to 12 kHz.
SampledToolTipFrf sampled(const MillingJob& job) {
  const PlanarModes planar = planar_modes(job.modes);
  const Eigen::Index n = 240001;
  SampledToolTipFrf frf;
  for (Frf* h : {&frf.xx, &frf.xy, &frf.yx, &frf.yy}) {
    h->f_hz = Eigen::VectorXd::LinSpaced(n, 0.0, 12000.0);
    h->values.resize(n);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Matrix2cd g = planar_receptance(planar, kTwoPi * frf.xx.f_hz[i]);
    frf.xx.values[i] = g(0, 0);
    frf.xy.values[i] = g(0, 1);
    frf.yx.values[i] = g(1, 0);
    frf.yy.values[i] = g(1, 1);
  }
  return frf;
}

ForcedResponseOptions thirty_harmonics() {
  ForcedResponseOptions options;
  options.harmonics = 30;  // up to 11 kHz, inside the sampled band
  return options;
}

TEST(SampledCrossFrf, FullMatrixMatchesTheModalForcedResponse) {
  const MillingJob job = coupled_job();
  const SampledToolTipFrf frf = sampled(job);
  auto modal = forced_response(job, thirty_harmonics());
  auto measured = forced_response(job, frf, thirty_harmonics());
  ASSERT_TRUE(modal && measured);
  EXPECT_EQ(measured->harmonics_dropped, 0);
  const double scale = modal->displacement_m.cwiseAbs().maxCoeff();
  EXPECT_LT((measured->displacement_m - modal->displacement_m).cwiseAbs().maxCoeff(), 1e-4 * scale);
  EXPECT_LT((measured->velocity_m_per_s - modal->velocity_m_per_s).cwiseAbs().maxCoeff(),
            1e-4 * modal->velocity_m_per_s.cwiseAbs().maxCoeff());

  // One cross FRF stands for both (the modal matrix is symmetric): the same bits.
  SampledToolTipFrf one = frf;
  one.yx = {};
  auto reciprocal = forced_response(job, one, thirty_harmonics());
  ASSERT_TRUE(reciprocal);
  EXPECT_EQ((reciprocal->displacement_m - measured->displacement_m).cwiseAbs().maxCoeff(), 0.0);

  // Without the cross terms the answer is another (the diagonal only): the test can fail.
  SampledToolTipFrf diagonal = frf;
  diagonal.xy = {};
  diagonal.yx = {};
  auto uncoupled = forced_response(job, diagonal, thirty_harmonics());
  ASSERT_TRUE(uncoupled);
  EXPECT_GT((uncoupled->displacement_m - modal->displacement_m).cwiseAbs().maxCoeff(),
            0.05 * scale);
}

TEST(SampledCrossFrf, HarmonicsAboveAnyFrfBandAreCounted) {
  const MillingJob job = coupled_job();
  SampledToolTipFrf frf = sampled(job);
  // A cross FRF measured over a narrower band limits the matrix.
  const Eigen::Index keep = 100001;  // 0 .. 5 kHz
  frf.xy.f_hz = frf.xy.f_hz.head(keep).eval();
  frf.xy.values = frf.xy.values.head(keep).eval();
  auto measured = forced_response(job, frf, thirty_harmonics());
  ASSERT_TRUE(measured);
  // Harmonics 14 .. 30 (5.13 .. 11 kHz) lie above 5 kHz.
  EXPECT_EQ(measured->harmonics_dropped, 17);
  frf.yx.values[7] = {std::nan(""), 0.0};
  auto bad = forced_response(job, frf, thirty_harmonics());
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("frf.yx"), std::string::npos) << bad.error().message;
}

TEST(SampledCrossFrf, ZeroOrderLimitUsesTheFullMatrix) {
  const MillingJob job = coupled_job();
  const SampledToolTipFrf frf = sampled(job);
  auto modal = zero_order_depth_limit(job);
  auto measured = zero_order_depth_limit(job, frf);
  ASSERT_TRUE(modal && measured) << (measured ? "" : measured.error().message);
  ASSERT_TRUE(modal->found && measured->found);
  EXPECT_NEAR(measured->depth_limit_m, modal->depth_limit_m, 1e-3 * modal->depth_limit_m);
  SampledToolTipFrf diagonal = frf;
  diagonal.xy = {};
  diagonal.yx = {};
  auto uncoupled = zero_order_depth_limit(job, diagonal);
  ASSERT_TRUE(uncoupled && uncoupled->found);
  EXPECT_GT(std::abs(uncoupled->depth_limit_m - modal->depth_limit_m), 0.02 * modal->depth_limit_m);
  SampledToolTipFrf cross_only;
  cross_only.xx = frf.xx;
  cross_only.xy = frf.xy;
  auto refused = zero_order_depth_limit(job, cross_only);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("frf.xy"), std::string::npos);
}

}  // namespace
}  // namespace redmill::stability
