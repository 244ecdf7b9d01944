#include "planner/campaign_design.hpp"

#include <algorithm>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "cellsim/paper_campaign.hpp"
#include "cellsim/paper_cell.hpp"
#include "modal/constants.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::planner {
namespace {

struct Cell {
  cellsim::PaperCell cell = cellsim::paper_cell();
  std::vector<ClPoint> path;
  CampaignDesignOptions options;

  Cell() {
    for (const auto& p : cell.points) {
      ClPoint point;
      point.id = p.id;
      point.position_m = p.position_m;
      point.axis = Eigen::Vector3d::UnitZ();
      path.push_back(point);
    }
    options.gamma.gamma_min_rad = deg_to_rad(-40.0);
    options.gamma.gamma_max_rad = deg_to_rad(40.0);
    options.gamma.gamma_step_rad = deg_to_rad(5.0);
    options.budget = 18;
  }

  // Every reachable node's joints (the design with the whole budget).
  std::vector<robot::JointVector> nodes() {
    CampaignDesignOptions all = options;
    all.budget = 1;
    const int count = design_campaign(cell.robot, path, all)->candidate_nodes;
    all.budget = count;
    const auto design = design_campaign(cell.robot, path, all);
    std::vector<robot::JointVector> q;
    for (const auto& p : design->postures) q.push_back(p.q);
    return q;
  }
};

double covering_radius(const std::vector<robot::JointVector>& nodes,
                       const std::vector<robot::JointVector>& chosen) {
  double radius = 0.0;
  for (const auto& n : nodes) {
    double nearest = 1e300;
    for (const auto& c : chosen) nearest = std::min(nearest, idw::joint_distance(n, c, {}));
    radius = std::max(radius, nearest);
  }
  return radius;
}

TEST(CampaignDesign, GreedyMaximinPicksFarthestFirstAndCoversBetterThanRandomPicks) {
  Cell c;
  const auto design = design_campaign(c.cell.robot, c.path, c.options);
  ASSERT_TRUE(design) << design.error().message;
  // 15 points x 17 gamma values, every one reachable on the bundled cell.
  EXPECT_EQ(design->candidate_nodes, 255);
  ASSERT_EQ(design->postures.size(), 18u);
  EXPECT_TRUE(std::isinf(design->postures.front().nearest_rad));
  for (std::size_t k = 2; k < design->postures.size(); ++k) {
    EXPECT_LE(design->postures[k].nearest_rad, design->postures[k - 1].nearest_rad + 1e-12);
  }
  EXPECT_LE(design->covering_radius_after_rad, design->postures.back().nearest_rad + 1e-12);

  const auto nodes = c.nodes();
  ASSERT_EQ(nodes.size(), 255u);
  std::vector<robot::JointVector> chosen;
  for (const auto& p : design->postures) chosen.push_back(p.q);
  EXPECT_NEAR(covering_radius(nodes, chosen), design->covering_radius_after_rad, 1e-12);
  // Twenty random 18-posture campaigns of the same nodes: the design covers better than most.
  std::mt19937 rng(7);
  std::vector<double> random_radius;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<robot::JointVector> pick = nodes;
    std::shuffle(pick.begin(), pick.end(), rng);
    pick.resize(18);
    random_radius.push_back(covering_radius(nodes, pick));
  }
  std::sort(random_radius.begin(), random_radius.end());
  EXPECT_LT(design->covering_radius_after_rad, random_radius[10]);
  // The whole budget leaves no node uncovered.
  Cell all;
  all.options.budget = 255;
  const auto whole = design_campaign(all.cell.robot, all.path, all.options);
  ASSERT_TRUE(whole);
  EXPECT_EQ(whole->covering_radius_after_rad, 0.0);
}

TEST(CampaignDesign, AroundMeasuredPosturesNewPicksFillTheGaps) {
  Cell c;
  const auto first = design_campaign(c.cell.robot, c.path, c.options);
  ASSERT_TRUE(first);
  for (const auto& p : first->postures) c.options.measured.push_back(p.q);
  c.options.budget = 8;
  const auto next = design_campaign(c.cell.robot, c.path, c.options);
  ASSERT_TRUE(next) << next.error().message;
  EXPECT_NEAR(next->covering_radius_before_rad, first->covering_radius_after_rad, 1e-12);
  EXPECT_LT(next->covering_radius_after_rad, next->covering_radius_before_rad);
  for (const auto& p : next->postures) {
    EXPECT_GT(p.nearest_rad, 0.0);  // never a posture already measured
    EXPECT_LE(p.nearest_rad, next->covering_radius_before_rad + 1e-12);
  }
  EXPECT_NEAR(next->postures.front().nearest_rad, next->covering_radius_before_rad, 1e-12);
}

TEST(CampaignDesign, BadBudgetIsAnErrorNamingIt) {
  Cell c;
  c.options.budget = 0;
  auto design = design_campaign(c.cell.robot, c.path, c.options);
  ASSERT_FALSE(design);
  EXPECT_NE(design.error().message.find("budget = 0"), std::string::npos);
  c.options.budget = 256;
  design = design_campaign(c.cell.robot, c.path, c.options);
  ASSERT_FALSE(design);
  EXPECT_NE(design.error().message.find("exceeds the 255 reachable"), std::string::npos);
}

TEST(CampaignDesign, PosturesCsvReadsBackAndTheGeneratorSimulatesExactlyThosePostures) {
  Cell c;
  c.options.budget = 5;
  const auto design = design_campaign(c.cell.robot, c.path, c.options);
  ASSERT_TRUE(design);
  testing::TemporaryFolder tmp;
  const auto file = tmp / "postures.csv";
  std::ofstream(file) << postures_csv(*design);
  const auto read = read_postures_csv(file);
  ASSERT_TRUE(read) << read.error().message;
  ASSERT_EQ(read->size(), 5u);
  cellsim::PaperCampaignOptions generate;
  for (std::size_t i = 0; i < read->size(); ++i) {
    EXPECT_EQ((*read)[i].point_id, design->postures[i].point_id);
    // 10 significant digits of degrees.
    EXPECT_LT(((*read)[i].q - design->postures[i].q).cwiseAbs().maxCoeff(), 1e-8);
    generate.postures.push_back({(*read)[i].point_id, (*read)[i].gamma_rad, (*read)[i].q});
  }
  generate.bad_hit_every = 0;
  generate.good_hits = 1;
  const auto campaign = cellsim::generate_paper_campaign(c.cell, generate);
  ASSERT_TRUE(campaign) << campaign.error().message;
  ASSERT_EQ(campaign->campaign.postures.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    const auto& posture = campaign->campaign.postures[i];
    EXPECT_EQ(posture.point_id, (*read)[i].point_id);
    for (int j = 0; j < 6; ++j) EXPECT_EQ(posture.q_rad[j], (*read)[i].q[j]);
    const auto truth = cellsim::ground_truth_modes(c.cell, (*read)[i].q);
    EXPECT_EQ(campaign->campaign.ground_truth[2 * i].modes[0].stiffness_n_per_m,
              truth.x[0].stiffness_n_per_m);
  }
  EXPECT_EQ(campaign->campaign.records.size(), 10u);  // one x and one y hit per posture
  // A posture outside the robot's limits is refused, naming the row and the joint.
  generate.postures[3].q_rad[4] = deg_to_rad(170.0);
  const auto refused = cellsim::generate_paper_campaign(c.cell, generate);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("postures row 4: q5_deg = 170"), std::string::npos)
      << refused.error().message;
}

TEST(CampaignDesign, PosturesCsvErrorsNameTheLineAndColumn) {
  testing::TemporaryFolder tmp;
  const auto file = tmp / "p.csv";
  std::ofstream(file) << "point_id,gamma_deg,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg\n1,0,0,0,0,0,0\n";
  auto read = read_postures_csv(file);
  ASSERT_FALSE(read);
  EXPECT_NE(read.error().message.find("line 1: the header has no column q6_deg"), std::string::npos)
      << read.error().message;
  std::ofstream(file) << "point_id,gamma_deg,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg\n"
                         "1,0,0,0,0,0,0,0\n2,5,0,x,0,0,0,0\n";
  read = read_postures_csv(file);
  ASSERT_FALSE(read);
  EXPECT_NE(read.error().message.find("line 3, column q2_deg: 'x'"), std::string::npos)
      << read.error().message;
}

}  // namespace
}  // namespace redmill::planner
