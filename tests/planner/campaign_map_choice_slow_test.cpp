// The map `redmill optimize` builds from a SYNTHETIC campaign (map_method = "auto"): chosen by
// cross-validation, and against the cell's dense ground truth (cellsim) smooth between the 10 deg
// gamma samples, where the paper's IDW (power 1, all samples) makes a sawtooth. On the DIAGONAL
// cell's campaign (`campaign generate --cell-model diagonal`, the bundled one's seed and grid,
// generated here): its per-direction k_y has a dense truth to compare with.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cellsim/paper_campaign.hpp"
#include "cellsim/paper_cell.hpp"
#include "fitting/campaign_processing.hpp"
#include "modal/campaign_io.hpp"
#include "modal/constants.hpp"
#include "planner/posture_map_source.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::planner {
namespace {

struct CurveError {
  double at_midpoints = 0.0;  // largest |k_pred / k_true - 1| at gamma = -35, -25, ..., 35 deg
  double roughness = 0.0;     // largest |second difference| of k_pred / k_true over 1 deg steps
};

// The y (wall-normal) first-mode stiffness along gamma at the first three points of Table 1.
CurveError curve_error(const idw::PostureMap& map, const cellsim::PaperCell& cell) {
  CurveError e;
  std::vector<double> gammas;
  for (int g = -40; g <= 40; ++g) gammas.push_back(g * kRadPerDeg);
  for (int p = 0; p < 3; ++p) {
    auto q = cellsim::joint_path(cell, cell.points[p], gammas);
    EXPECT_TRUE(q.has_value());
    if (!q) return e;
    std::vector<double> ratio;
    for (std::size_t g = 0; g < gammas.size(); ++g) {
      const double truth = cellsim::ground_truth_modes(cell, (*q)[g]).y.front().stiffness_n_per_m;
      const double pred = map.predict((*q)[g]).modes[1].front().mode.stiffness_n_per_m;
      ratio.push_back(pred / truth);
      if ((static_cast<int>(g) - 40) % 10 != 0 && (static_cast<int>(g) + 5) % 10 == 0) {
        e.at_midpoints = std::max(e.at_midpoints, std::abs(ratio.back() - 1.0));
      }
    }
    for (std::size_t g = 1; g + 1 < ratio.size(); ++g) {
      e.roughness = std::max(e.roughness, std::abs(ratio[g + 1] - 2.0 * ratio[g] + ratio[g - 1]));
    }
  }
  return e;
}

TEST(CampaignMapChoice, BundledCampaignMapIsChosenByCvAndSmoothBetweenSamples) {
  const auto generated =
      cellsim::generate_paper_campaign(cellsim::paper_cell(), cellsim::PaperCampaignOptions{});
  ASSERT_TRUE(generated.has_value()) << generated.error().message;
  testing::TemporaryFolder folder;
  const auto file = folder / "diagonal.h5";
  ASSERT_TRUE(write_campaign(file, generated->campaign).has_value());
  auto campaign = read_campaign(file);
  ASSERT_TRUE(campaign.has_value()) << campaign.error().message;
  auto processed = fitting::process_campaign(*campaign, fitting::CampaignProcessOptions{});
  ASSERT_TRUE(processed.has_value()) << processed.error().message;
  auto samples = idw::samples_from_campaign(*campaign, false);
  ASSERT_TRUE(samples.has_value()) << samples.error().message;
  auto robot = campaign_map_robot(*campaign, file.string());
  ASSERT_TRUE(robot.has_value()) << robot.error().message;
  const auto cell = cellsim::paper_cell();
  EXPECT_EQ(robot->fingerprint, map_robot(cell.robot).fingerprint);

  auto chosen = build_campaign_map(*samples, CampaignMapOptions{}, *robot);
  ASSERT_TRUE(chosen.has_value()) << chosen.error().message;
  const idw::MapSelection& selection = chosen->record().selection;
  ASSERT_EQ(selection.candidates.size(), 3u);
  EXPECT_EQ(selection.scheme, "leave-one-out");
  const auto& best = selection.candidates[selection.chosen];
  const auto& paper = selection.candidates[0];
  EXPECT_NE(best.name, "idw_paper");
  // Leave-one-out error on k (identified modes, so it includes the identification noise).
  EXPECT_LT(best.cv_error_stiffness, 0.01);
  EXPECT_GT(paper.cv_error_stiffness, 10.0 * best.cv_error_stiffness);

  CampaignMapOptions paper_options;
  paper_options.method = {false, idw::MapMethod::kIdw};
  auto paper_map = build_campaign_map(*samples, paper_options, *robot);
  ASSERT_TRUE(paper_map.has_value());

  const CurveError e_best = curve_error(*chosen, cell);
  const CurveError e_paper = curve_error(*paper_map, cell);
  std::printf(
      "LOO rms error on k: %s %.3g %%, idw_paper %.3g %%; k_y vs ground truth at the midpoints "
      "between samples: %.3g %% (idw_paper %.3g %%); largest second difference of k_pred/k_true "
      "over 1 deg: %.3g (idw_paper %.3g)\n",
      best.name.c_str(), 100 * best.cv_error_stiffness, 100 * paper.cv_error_stiffness,
      100 * e_best.at_midpoints, 100 * e_paper.at_midpoints, e_best.roughness, e_paper.roughness);
  // Within 1 % of the truth halfway between samples, where the paper's IDW is off by several %.
  EXPECT_LT(e_best.at_midpoints, 0.01);
  EXPECT_GT(e_paper.at_midpoints, 0.03);
  // No sawtooth: the ratio to the truth has no kinks at the samples.
  EXPECT_LT(e_best.roughness, 1e-3);
  EXPECT_GT(e_paper.roughness, 10.0 * e_best.roughness);
}

}  // namespace
}  // namespace redmill::planner
