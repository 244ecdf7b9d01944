// Processing the DIAGONAL SYNTHETIC campaign (`campaign generate --cell-model diagonal`, the
// recipe's one mode per direction; the bundled datasets/paper_cell is the oriented cell, see
// oriented_recovery_slow_test.cpp) records -> FRFs -> modes recovers its ground truth per
// direction and rejects exactly the planted bad hits. Generated here, written and read back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "cellsim/paper_campaign.hpp"
#include "fitting/modal_fit.hpp"
#include "modal/campaign_io.hpp"
#include "modal/frf_estimation.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::cellsim {
namespace {

TEST(PaperCampaignRecovery, ProcessingRecoversGroundTruthAndRejectsExactlyThePlantedHits) {
  const auto generated = generate_paper_campaign(paper_cell(), PaperCampaignOptions{});
  ASSERT_TRUE(generated.has_value()) << generated.error().message;
  ASSERT_EQ(paper_cell().dynamics.model, CellModel::kDiagonal);
  testing::TemporaryFolder folder;
  ASSERT_TRUE(write_campaign(folder / "diagonal.h5", generated->campaign).has_value());
  const auto campaign = read_campaign(folder / "diagonal.h5");
  ASSERT_TRUE(campaign.has_value()) << campaign.error().message;
  std::set<std::size_t> planted;
  for (const auto& b : generated->planted) planted.insert(b.record_index);

  double worst_f = 0, worst_zeta = 0, worst_k = 0;
  int wrong_rejections = 0;
  for (std::size_t p = 0; p < campaign->postures.size(); ++p) {
    for (Direction dir : {Direction::kX, Direction::kY}) {
      FrfOptions frf_options;
      frf_options.form = FrfForm::kReceptance;
      const auto frf = estimate_posture_frf(*campaign, static_cast<int>(p), dir, frf_options);
      ASSERT_TRUE(frf.has_value()) << frf.error().message;
      ASSERT_TRUE(frf->ok()) << frf->message;
      // The hits of this pair, in record order.
      std::size_t h = 0;
      for (std::size_t k = 0; k < campaign->records.size(); ++k) {
        const auto& r = campaign->records[k];
        if (r.posture_index != static_cast<int>(p) || r.excitation_direction != dir) continue;
        const bool rejected = !frf->hits.at(h).assessment.accepted;
        if (rejected != (planted.count(k) == 1)) {
          ++wrong_rejections;
          ADD_FAILURE() << "record " << k << " (posture " << p << " " << to_string(dir)
                        << "): rejected = " << rejected << " reason '"
                        << frf->hits[h].assessment.reason << "'";
        }
        ++h;
      }
      const auto& truth = campaign->ground_truth[2 * p + (dir == Direction::kX ? 0 : 1)].modes;
      fitting::FitOptions fit_options;
      fit_options.band_lo_hz = 150.0;
      fit_options.band_hi_hz = 1600.0;
      // Automatic pole selection from the stabilization diagram: no hint from the ground truth.
      const auto fit = fitting::fit_modes(frf->frf, fit_options);
      ASSERT_TRUE(fit.summary.success) << "posture " << p << ": " << fit.summary.message;
      ASSERT_EQ(fit.modes.size(), 1u);
      EXPECT_EQ(fit.modes[0].size(), truth.size()) << "posture " << p << " " << to_string(dir);
      for (const auto& t : truth) {
        const Mode* best = nullptr;
        for (const auto& m : fit.modes[0]) {
          if (!best || std::abs(m.natural_frequency_hz - t.natural_frequency_hz) <
                           std::abs(best->natural_frequency_hz - t.natural_frequency_hz)) {
            best = &m;
          }
        }
        ASSERT_NE(best, nullptr);
        const double ef = std::abs(best->natural_frequency_hz / t.natural_frequency_hz - 1);
        const double ez = std::abs(best->damping_ratio / t.damping_ratio - 1);
        const double ek = std::abs(best->stiffness_n_per_m / t.stiffness_n_per_m - 1);
        worst_f = std::max(worst_f, ef);
        worst_zeta = std::max(worst_zeta, ez);
        worst_k = std::max(worst_k, ek);
        EXPECT_LT(ef, 0.01) << "posture " << p << " " << to_string(dir) << " f "
                            << t.natural_frequency_hz;
        EXPECT_LT(ez, 0.10) << "posture " << p << " " << to_string(dir) << " f "
                            << t.natural_frequency_hz;
        EXPECT_LT(ek, 0.05) << "posture " << p << " " << to_string(dir) << " f "
                            << t.natural_frequency_hz;
      }
    }
  }
  std::printf("worst relative errors: f %.4g, zeta %.4g, k %.4g; wrong rejections %d\n", worst_f,
              worst_zeta, worst_k, wrong_rejections);
}

}  // namespace
}  // namespace redmill::cellsim
