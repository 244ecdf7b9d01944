// The variance design of `campaign design --map --job` (planner/campaign_design.hpp) on the
// synthetic cell: a GP map of the cell's ground truth at 8 maximin postures, the paper's cut.
#include <gtest/gtest.h>

#include <algorithm>

#include "cellsim/paper_cell.hpp"
#include "modal/constants.hpp"
#include "planner/campaign_design.hpp"
#include "tests/planner/paper_cut.hpp"

namespace redmill::planner {
namespace {

struct Cell {
  cellsim::PaperCell cell = cellsim::paper_cell();
  std::vector<ClPoint> path;
  CampaignDesignOptions options;
  idw::PostureMap map;
  std::vector<DesignedPosture> nodes;  // every reachable node

  Cell() {
    for (const auto& p : cell.points) {
      ClPoint point;
      point.id = p.id;
      point.position_m = p.position_m;
      path.push_back(point);
    }
    options.gamma.gamma_min_rad = deg_to_rad(-40.0);
    options.gamma.gamma_max_rad = deg_to_rad(40.0);
    options.gamma.gamma_step_rad = deg_to_rad(10.0);
    options.gamma.threads = 2;
    options.budget = 8;
    const auto first = design_campaign(cell.robot, path, options);
    EXPECT_TRUE(first.has_value());
    std::vector<idw::ModalSample> samples;
    for (const auto& p : first->postures) {
      idw::ModalSample s;
      s.posture_index = static_cast<int>(samples.size());
      s.q_rad = p.q;
      const auto truth = cellsim::ground_truth_modes(cell, p.q);
      s.modes = {truth.x, truth.y};
      samples.push_back(s);
    }
    idw::MapSettings gp;
    gp.method = idw::MapMethod::kGaussianProcess;
    auto built = idw::PostureMap::build(std::move(samples), gp);
    EXPECT_TRUE(built.has_value()) << built.error().message;
    map = std::move(*built);
    CampaignDesignOptions all = options;
    all.budget = first->candidate_nodes;
    nodes = design_campaign(cell.robot, path, all)->postures;
  }
};

const Cell& cell() {
  static const Cell c;
  return c;
}

TEST(VarianceDesign, PicksReachableNodesAndLowerTheDecisionSdMoreThanMaximin) {
  const Cell& c = cell();
  CampaignDesignOptions options = c.options;
  options.budget = 6;
  const auto design = design_campaign(c.cell.robot, c.path, c.map, testing::paper_cut(), options);
  ASSERT_TRUE(design) << design.error().message;
  EXPECT_EQ(design->method, DesignMethod::kVariance);
  ASSERT_EQ(design->postures.size(), 6u);
  EXPECT_EQ(design->candidate_nodes, static_cast<int>(c.nodes.size()));
  EXPECT_GT(design->rho_decision_nodes + design->objective_decision_nodes, 5);
  // Every pick is a reachable node of the path (the maximin design's node list), none twice, none
  // a posture already measured.
  std::vector<robot::JointVector> picks;
  for (const auto& p : design->postures) {
    const auto node = std::find_if(c.nodes.begin(), c.nodes.end(), [&](const DesignedPosture& n) {
      return n.point_id == p.point_id && std::abs(n.gamma_rad - p.gamma_rad) < 1e-12;
    });
    ASSERT_NE(node, c.nodes.end()) << "point " << p.point_id << " gamma " << p.gamma_rad;
    EXPECT_LT((node->q - p.q).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_GT(p.nearest_rad, 0.0);
    for (const auto& q : picks) EXPECT_GT((q - p.q).norm(), 1e-9);
    picks.push_back(p.q);
  }
  // Each pick lowers the decision sd.
  double previous = design->decision_before.total();
  for (const auto& p : design->postures) {
    EXPECT_LT(p.decision_after.total(), previous);
    previous = p.decision_after.total();
  }
  EXPECT_DOUBLE_EQ(design->decision_after.total(), previous);
  // The same sd from conditioning on the picks as arbitrary postures.
  const auto again =
      decision_sd_change(c.cell.robot, c.path, c.map, testing::paper_cut(), options, picks);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_NEAR(again->before.total(), design->decision_before.total(),
              1e-9 * design->decision_before.total());
  EXPECT_NEAR(again->after.total(), design->decision_after.total(),
              1e-9 * design->decision_before.total());
  // Maximin's 6 picks around the same samples lower it less.
  CampaignDesignOptions maximin = options;
  for (const auto& s : c.map.samples()) maximin.measured.push_back(s.q_rad);
  const auto spread = design_campaign(c.cell.robot, c.path, maximin);
  ASSERT_TRUE(spread);
  std::vector<robot::JointVector> spread_picks;
  for (const auto& p : spread->postures) spread_picks.push_back(p.q);
  const auto by_maximin =
      decision_sd_change(c.cell.robot, c.path, c.map, testing::paper_cut(), options, spread_picks);
  ASSERT_TRUE(by_maximin);
  std::printf("decision sd: before %.4f, after 6 variance picks %.4f, after 6 maximin picks %.4f\n",
              design->decision_before.total(), design->decision_after.total(),
              by_maximin->after.total());
  EXPECT_LT(design->decision_after.total(), by_maximin->after.total());
  const double variance_drop = design->decision_before.total() - design->decision_after.total();
  const double maximin_drop = by_maximin->before.total() - by_maximin->after.total();
  EXPECT_GT(variance_drop, 1.2 * maximin_drop);
}

TEST(VarianceDesign, IsDeterministicAndAnIdwMapGetsMaximinWithANote) {
  const Cell& c = cell();
  CampaignDesignOptions options = c.options;
  options.budget = 3;
  const auto a = design_campaign(c.cell.robot, c.path, c.map, testing::paper_cut(), options);
  options.gamma.threads = 1;
  const auto b = design_campaign(c.cell.robot, c.path, c.map, testing::paper_cut(), options);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(postures_csv(*a), postures_csv(*b));
  EXPECT_NE(postures_csv(*a).find(",decision_sd,decision_sd_reduction\n"), std::string::npos);

  auto idw_map = idw::PostureMap::build(c.map.samples(), idw::MapSettings{});
  ASSERT_TRUE(idw_map);
  const auto fallback =
      design_campaign(c.cell.robot, c.path, *idw_map, testing::paper_cut(), options);
  ASSERT_TRUE(fallback) << fallback.error().message;
  EXPECT_EQ(fallback->method, DesignMethod::kMaximin);
  ASSERT_EQ(fallback->notes.size(), 1u);
  EXPECT_NE(fallback->notes[0].find("no predictive variance"), std::string::npos);
  // It is the maximin design around the map's samples.
  CampaignDesignOptions maximin = options;
  for (const auto& s : c.map.samples()) maximin.measured.push_back(s.q_rad);
  EXPECT_EQ(postures_csv(*fallback), postures_csv(*design_campaign(c.cell.robot, c.path, maximin)));
  const auto none =
      decision_sd_change(c.cell.robot, c.path, *idw_map, testing::paper_cut(), options, {});
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("no predictive variance"), std::string::npos);
  options.budget = 0;
  const auto zero = design_campaign(c.cell.robot, c.path, c.map, testing::paper_cut(), options);
  ASSERT_FALSE(zero);
  EXPECT_NE(zero.error().message.find("budget = 0"), std::string::npos);
}

}  // namespace
}  // namespace redmill::planner
