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
  campaign->oriented_modes.clear();
  campaign->hit_assessments.clear();
  return std::move(*campaign);
}

// The bundled campaign is the oriented cell with triaxial hits: per posture 6 FRFs (x -> x, y, z;
// y -> y, z, x), a fit of each driving point and one poly-reference fit of the x-y FRF matrix.
TEST(ProcessCampaign, DefaultOptionsRecoverTheGroundTruthModes) {
  Campaign campaign = two_postures();
  ASSERT_EQ(campaign.oriented_ground_truth.size(), campaign.postures.size());
  const auto summary = process_campaign(campaign);
  ASSERT_TRUE(summary.has_value()) << summary.error().message;
  ASSERT_TRUE(summary->ok());
  EXPECT_EQ(summary->frfs.frfs, 12);
  ASSERT_EQ(summary->fits.size(), 4u);
  ASSERT_EQ(campaign.modes.size(), 4u);
  EXPECT_EQ(summary->mode_sets, 4u);
  EXPECT_EQ(campaign.hit_assessments.size(), campaign.records.size());
  // Driving points: every identified mode is a true one as that driving point sees it (f within
  // 1 %; k within 5 % where the true mode carries at least 20 % of the driving point's static
  // compliance: the wrist modes), and every such mode is found. A mode whose shape is nearly
  // normal to the direction is seen 1 / u_d^2 stiffer, down in the noise, and the spindle pair
  // (1200 / 1300 Hz, 80 N/um, a few % of the compliance) is hard to split from one driving point:
  // their k from one FRF is loose (27 % seen), the FRF matrix's below is not (5 %).
  for (const auto& identified : campaign.modes) {
    const auto& truth = campaign.ground_truth[2 * identified.posture_index +
                                              (identified.direction == Direction::kX ? 0 : 1)];
    ASSERT_EQ(truth.posture_index, identified.posture_index);
    double compliance = 0.0;
    for (const auto& t : truth.modes) compliance += 1.0 / t.stiffness_n_per_m;
    const auto nearest = [](const std::vector<Mode>& set, double f_hz) {
      const Mode* best = nullptr;
      for (const auto& m : set) {
        if (!best ||
            std::abs(m.natural_frequency_hz - f_hz) < std::abs(best->natural_frequency_hz - f_hz)) {
          best = &m;
        }
      }
      return best;
    };
    for (const auto& m : identified.modes) {
      const Mode* t = nearest(truth.modes, m.natural_frequency_hz);
      ASSERT_NE(t, nullptr);
      EXPECT_NEAR(m.natural_frequency_hz / t->natural_frequency_hz, 1.0, 0.01);
      if (1.0 / t->stiffness_n_per_m < 0.2 * compliance) continue;
      EXPECT_NEAR(m.stiffness_n_per_m / t->stiffness_n_per_m, 1.0, 0.05)
          << "posture " << identified.posture_index << " f " << t->natural_frequency_hz;
    }
    for (const auto& t : truth.modes) {
      if (1.0 / t.stiffness_n_per_m < 0.2 * compliance) continue;
      const Mode* m = nearest(identified.modes, t.natural_frequency_hz);
      ASSERT_NE(m, nullptr);
      EXPECT_NEAR(m->natural_frequency_hz / t.natural_frequency_hz, 1.0, 0.01)
          << "posture " << identified.posture_index << ": the mode at " << t.natural_frequency_hz
          << " Hz is not found";
    }
  }
  // The x-y FRF matrix: the four coupled modes with their shapes.
  ASSERT_EQ(campaign.oriented_modes.size(), 2u);
  for (const auto& identified : campaign.oriented_modes) {
    const auto& truth = campaign.oriented_ground_truth.at(identified.posture_index).modes;
    ASSERT_EQ(identified.modes.size(), truth.size()) << "posture " << identified.posture_index;
    for (std::size_t r = 0; r < truth.size(); ++r) {
      const ShapedMode& m = identified.modes[r];
      EXPECT_NEAR(m.mode.natural_frequency_hz / truth[r].mode.natural_frequency_hz, 1.0, 0.01);
      EXPECT_NEAR(m.mode.stiffness_n_per_m / truth[r].mode.stiffness_n_per_m, 1.0, 0.05);
      EXPECT_GT(std::abs(m.shape.dot(truth[r].shape)), 0.99) << "mode " << r;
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
