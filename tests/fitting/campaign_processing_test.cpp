// fitting::process_campaign on part of the bundled SYNTHETIC campaign (datasets/paper_cell), and
// the FRF estimator's handling of a bin with no force energy (the 0 / 0 at Nyquist).
#include "fitting/campaign_processing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "modal/campaign_io.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::fitting {
namespace {

Campaign two_postures() {
  auto campaign = read_campaign(testing::datasets_dir() / "paper_cell" / "campaign.h5");
  EXPECT_TRUE(campaign.has_value()) << campaign.error().message;
  std::vector<ImpactRecord> kept;
  for (const auto& r : campaign->records) {
    if (r.posture_index <= 1) kept.push_back(r);
  }
  campaign->records = std::move(kept);
  campaign->frfs.clear();
  campaign->modes.clear();
  campaign->hit_assessments.clear();
  return std::move(*campaign);
}

TEST(ProcessCampaign, DefaultOptionsRecoverTheGroundTruthModes) {
  Campaign campaign = two_postures();
  const auto summary = process_campaign(campaign);
  ASSERT_TRUE(summary.has_value()) << summary.error().message;
  ASSERT_TRUE(summary->ok());
  EXPECT_EQ(summary->frfs.frfs, 4);
  ASSERT_EQ(summary->fits.size(), 4u);
  ASSERT_EQ(campaign.modes.size(), 4u);
  EXPECT_EQ(summary->mode_sets, 4u);
  EXPECT_EQ(campaign.hit_assessments.size(), campaign.records.size());
  for (const auto& identified : campaign.modes) {
    const auto& truth = campaign.ground_truth[2 * identified.posture_index +
                                              (identified.direction == Direction::kX ? 0 : 1)];
    ASSERT_EQ(truth.posture_index, identified.posture_index);
    ASSERT_EQ(identified.modes.size(), truth.modes.size());
    for (std::size_t r = 0; r < truth.modes.size(); ++r) {
      EXPECT_NEAR(identified.modes[r].natural_frequency_hz / truth.modes[r].natural_frequency_hz,
                  1.0, 0.01);
      EXPECT_NEAR(identified.modes[r].stiffness_n_per_m / truth.modes[r].stiffness_n_per_m, 1.0,
                  0.05);
    }
  }
}

TEST(ProcessCampaign, FailedFitsAreReportedNotErrors) {
  Campaign campaign = two_postures();
  CampaignProcessOptions options;
  options.fit.band_lo_hz = 1700.0;  // above both modes of every posture: nothing to identify
  options.fit.band_hi_hz = 1720.0;
  const auto summary = process_campaign(campaign, options);
  ASSERT_TRUE(summary.has_value()) << summary.error().message;
  EXPECT_FALSE(summary->ok());
  EXPECT_EQ(summary->failures.size() + summary->mode_sets, 4u);
  EXPECT_FALSE(summary->failures.empty());
  for (const auto& f : summary->failures) EXPECT_FALSE(f.summary.message.empty());
}

TEST(ProcessCampaign, InvalidOptionsNameTheField) {
  Campaign campaign = two_postures();
  CampaignProcessOptions options;
  options.threads = 0;
  const auto summary = process_campaign(campaign, options);
  ASSERT_FALSE(summary.has_value());
  EXPECT_NE(summary.error().message.find("threads 0"), std::string::npos);
}

TEST(FrfEstimation, BinWithoutForceEnergyIsDroppedNotNaN) {
  // A two-sample rectangular force pulse on an even record has exactly zero energy at Nyquist:
  // sum (-1)^n f[n] = 1 - 1. H1 there is 0 / 0.
  ImpactRecord r;
  r.sample_rate_hz = 1000.0;
  r.response_quantity = ResponseQuantity::kDisplacement;
  const int n = 256;
  r.force = Eigen::VectorXd::Zero(n);
  r.force[10] = r.force[11] = 1.0;
  r.response = Eigen::VectorXd::Zero(n);
  for (int k = 12; k < n; ++k)
    r.response[k] = std::exp(-0.05 * (k - 12)) * std::sin(0.7 * (k - 12));
  FrfOptions options;
  options.reject_bad_hits = false;
  options.align_trigger = false;
  const auto frf = estimate_frf({r}, options);
  ASSERT_TRUE(frf.has_value()) << frf.error().message;
  ASSERT_TRUE(frf->ok()) << frf->message;
  ASSERT_EQ(frf->frf.values.size(), n / 2);  // 0 ... Nyquist - 1: the Nyquist bin is dropped
  EXPECT_DOUBLE_EQ(frf->frf.f_hz[frf->frf.f_hz.size() - 1], (n / 2 - 1) * 1000.0 / n);
  for (Eigen::Index k = 0; k < frf->frf.values.size(); ++k) {
    ASSERT_TRUE(std::isfinite(std::abs(frf->frf.values[k]))) << "bin " << k;
  }
}

}  // namespace
}  // namespace redmill::fitting
