// End to end on the bundled SYNTHETIC campaign (datasets/paper_cell/campaign.h5, the oriented
// triaxial cell): records -> FRFs -> modes with shapes (fitting::process_campaign, default options)
// -> IDW map (power 1, all samples, as the paper) -> gamma plan over the 15 points of Table 1,
// gamma -45..45 by 5 deg, Table 2's cut.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "cellsim/paper_cell.hpp"
#include "fitting/campaign_processing.hpp"
#include "idw/posture_map.hpp"
#include "modal/campaign_io.hpp"
#include "modal/constants.hpp"
#include "planner/gamma_planner.hpp"
#include "planner/planner_models.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::planner {
namespace {
TEST(BundledCampaignPlan, ProcessedCampaignMapGivesStableLowestObjectivePlans) {
  auto campaign = read_campaign(testing::datasets_dir() / "paper_cell" / "campaign.h5");
  ASSERT_TRUE(campaign.has_value()) << campaign.error().message;
  const auto processed = fitting::process_campaign(*campaign, fitting::CampaignProcessOptions{});
  ASSERT_TRUE(processed.has_value()) << processed.error().message;
  ASSERT_TRUE(processed->ok()) << processed->failures.size() << " fits failed; first: "
                               << (processed->failures.empty()
                                       ? std::string()
                                       : processed->failures.front().summary.message);
  EXPECT_EQ(processed->mode_sets, 2 * campaign->postures.size());

  // The identified first modes (with shapes: the bundled campaign is the oriented triaxial cell)
  // agree with the campaign's ground truth.
  ASSERT_EQ(campaign->oriented_modes.size(), campaign->postures.size());
  double worst_f = 0.0, worst_k = 0.0;
  for (const auto& identified : campaign->oriented_modes) {
    const auto& truth = campaign->oriented_ground_truth.at(identified.posture_index).modes;
    ASSERT_FALSE(identified.modes.empty());
    ASSERT_FALSE(truth.empty());
    const Mode& t = truth.front().mode;
    const Mode* best = &identified.modes.front().mode;
    for (const auto& m : identified.modes) {
      if (std::abs(m.mode.natural_frequency_hz - t.natural_frequency_hz) <
          std::abs(best->natural_frequency_hz - t.natural_frequency_hz)) {
        best = &m.mode;
      }
    }
    worst_f = std::max(worst_f, std::abs(best->natural_frequency_hz / t.natural_frequency_hz - 1));
    worst_k = std::max(worst_k, std::abs(best->stiffness_n_per_m / t.stiffness_n_per_m - 1));
  }
  EXPECT_LT(worst_f, 0.01);
  EXPECT_LT(worst_k, 0.05);

  auto samples = idw::samples_from_campaign(*campaign, false);
  ASSERT_TRUE(samples.has_value()) << samples.error().message;
  ASSERT_EQ(samples->size(), campaign->postures.size());
  idw::MapSettings settings;
  settings.idw.power = 1.0;
  settings.idw.neighbours = 0;
  const auto map = idw::PostureMap::build(std::move(*samples), settings);
  ASSERT_TRUE(map.has_value()) << map.error().message;

  const auto cell = cellsim::paper_cell();
  PlannerInputs inputs;
  inputs.robot = &cell.robot;
  for (const auto& point : cell.points) {
    ClPoint cl;
    cl.id = point.id;
    cl.position_m = point.position_m;
    cl.axis = Eigen::Vector3d::UnitZ();
    inputs.path.push_back(cl);
  }
  ASSERT_EQ(inputs.path.size(), 15u);
  // Table 2's cut: 3-tooth 6 mm slot at 5000 rpm, 1 mm deep, 120 mm/min.
  inputs.job.tool.teeth = 3;
  inputs.job.tool.diameter_m = 6e-3;
  inputs.job.coefficients.kt_n_per_m2 = 1661.8e6;
  inputs.job.coefficients.kr_n_per_m2 = 1240.8e6;
  inputs.job.cut.milling = stability::MillingKind::kSlot;
  inputs.job.cut.radial_immersion = 1.0;
  inputs.job.cut.spindle_rpm = 5000.0;
  inputs.job.cut.axial_depth_m = 1e-3;
  inputs.job.cut.feed_per_tooth_m = 120e-3 / (5000.0 * 3.0);
  inputs.modes = modes_from_map(*map);
  inputs.response = dynamic_response_evaluator();

  GammaSearchOptions options;
  options.gamma_min_rad = -45.0 * kPi / 180.0;
  options.gamma_max_rad = 45.0 * kPi / 180.0;
  options.gamma_step_rad = 5.0 * kPi / 180.0;
  options.threads = 2;
  options.smooth = false;
  const auto plan = plan_gamma(inputs, options);
  ASSERT_TRUE(plan.has_value()) << plan.error().message;
  ASSERT_TRUE(plan->success) << plan->message;
  ASSERT_EQ(plan->gammas_rad.size(), 19u);
  ASSERT_EQ(plan->points.size(), 15u);
  int stable_nodes = 0, unstable_nodes = 0;
  for (const auto& point : plan->points) {
    const auto& sweep = plan->candidates[point.point];
    int best = -1;
    for (std::size_t g = 0; g < sweep.size(); ++g) {
      const auto& c = sweep[g];
      if (c.stable) {
        ++stable_nodes;
        EXPECT_LT(c.spectral_radius, 1.0) << "point " << point.point << " gamma " << c.gamma_rad;
      } else if (c.reason == Constraint::kUnstable) {
        ++unstable_nodes;
        EXPECT_GE(c.spectral_radius, 1.0);
      }
      if (c.feasible()) {
        EXPECT_TRUE(c.stable);
        ASSERT_TRUE(std::isfinite(c.objective));
        if (best < 0 || c.objective < sweep[best].objective) best = static_cast<int>(g);
      }
    }
    ASSERT_GE(best, 0) << "point " << point.point << ": no stable feasible gamma";
    ASSERT_GE(point.chosen, 0);
    EXPECT_TRUE(sweep[point.chosen].feasible());
    EXPECT_DOUBLE_EQ(sweep[point.chosen].objective, sweep[best].objective)
        << "point " << point.point << ": chosen gamma " << sweep[point.chosen].gamma_rad * 180 / kPi
        << " deg, lowest-objective stable gamma " << sweep[best].gamma_rad * 180 / kPi << " deg";
    EXPECT_EQ(point.per_point_best, best);
  }
  EXPECT_GT(stable_nodes, 0);

  options.smooth = true;
  const auto smooth = plan_gamma(inputs, options);
  ASSERT_TRUE(smooth.has_value()) << smooth.error().message;
  ASSERT_TRUE(smooth->success) << smooth->message;
  double worst_jump = 0.0;
  for (std::size_t p = 0; p < smooth->points.size(); ++p) {
    const auto& point = smooth->points[p];
    ASSERT_GE(point.chosen, 0);
    const auto& c = smooth->candidates[p][point.chosen];
    EXPECT_TRUE(c.feasible() && c.stable && c.spectral_radius < 1.0);
    if (p == 0) continue;
    const auto& prev = smooth->candidates[p - 1][smooth->points[p - 1].chosen];
    const double jump = (c.q - prev.q).cwiseAbs().maxCoeff();
    worst_jump = std::max(worst_jump, jump);
    EXPECT_LE(jump, options.max_joint_jump_rad + 1e-9) << "point " << p;
    EXPECT_NEAR(point.joint_jump_rad, jump, 1e-9);
  }
  std::printf(
      "process %.1f s, %d hits rejected; worst first-mode error f %.3g k %.3g; %d stable, %d "
      "unstable nodes; smoothed worst joint jump %.2f deg (bound %.1f)\n",
      processed->seconds, processed->frfs.hits_rejected, worst_f, worst_k, stable_nodes,
      unstable_nodes, worst_jump * 180 / kPi, options.max_joint_jump_rad * 180 / kPi);
}

}  // namespace
}  // namespace redmill::planner
