// The map's reach in the planner: a map records its robot and `optimize` refuses another arm's
// (planner/posture_map_source.hpp); nodes far from every sample are refused or flagged
// (GammaSearchOptions::extrapolation, planner_models.hpp reach_from_map).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "cellsim/paper_cell.hpp"
#include "idw/map_file.hpp"
#include "modal/constants.hpp"
#include "planner/gamma_planner.hpp"
#include "planner/plan_io.hpp"
#include "planner/planner_models.hpp"
#include "planner/posture_map_source.hpp"
#include "planner/sample_hull.hpp"
#include "robot/robot_io.hpp"
#include "robot/robot_record.hpp"
#include "stability/forced_response.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::planner {
namespace {

using testing::datasets_dir;

std::vector<idw::ModalSample> samples_at(const cellsim::PaperCell& cell,
                                         const std::vector<robot::JointVector>& postures) {
  std::vector<idw::ModalSample> samples;
  for (const auto& q : postures) {
    idw::ModalSample s;
    s.posture_index = static_cast<int>(samples.size());
    s.q_rad = q;
    const auto truth = cellsim::ground_truth_modes(cell, q);
    s.modes = {truth.x, truth.y};
    samples.push_back(s);
  }
  return samples;
}

TEST(MapRobot, AMapOfAnotherArmIsRefusedNamingBothRobots) {
  auto irb = robot::read_robot((datasets_dir() / "robots" / "abb_irb2400" / "robot.toml").string());
  auto kr6 =
      robot::read_robot((datasets_dir() / "robots" / "kuka_kr6r700sixx" / "robot.toml").string());
  ASSERT_TRUE(irb && kr6);
  const auto cell = cellsim::paper_cell();
  auto q = cellsim::joint_path(cell, cell.points[0], {0.0, deg_to_rad(20.0), deg_to_rad(40.0)});
  ASSERT_TRUE(q.has_value());
  CampaignMapOptions paper;
  paper.method = {false, idw::MapMethod::kIdw};
  auto map = build_campaign_map(samples_at(cell, *q), paper, map_robot(*irb));
  ASSERT_TRUE(map.has_value()) << map.error().message;
  // The record survives the map file.
  testing::TemporaryFolder tmp;
  ASSERT_TRUE(idw::write_map(tmp / "irb.h5", *map).has_value());
  auto read = idw::read_map(tmp / "irb.h5");
  ASSERT_TRUE(read.has_value()) << read.error().message;
  EXPECT_EQ(read->record().robot.fingerprint, robot::arm_fingerprint(*irb));
  EXPECT_EQ(read->record().robot.name, irb->name);

  EXPECT_TRUE(check_map_robot(*read, *irb, "irb.h5").has_value());
  // The tool and the workpiece frame are not the arm: the bracket cell is the same IRB 2400.
  EXPECT_TRUE(check_map_robot(*read, cell.robot, "irb.h5").has_value());
  auto refused = check_map_robot(*read, *kr6, "irb.h5");
  ASSERT_FALSE(refused.has_value());
  const std::string& message = refused.error().message;
  EXPECT_EQ(message.rfind("irb.h5: ", 0), 0u) << message;
  EXPECT_NE(message.find(irb->name), std::string::npos) << message;
  EXPECT_NE(message.find(kr6->name), std::string::npos) << message;
  EXPECT_NE(message.find(robot::arm_fingerprint(*kr6)), std::string::npos) << message;
  EXPECT_NE(irb->name, kr6->name);

  // A map without a record (as written before maps recorded their robot) passes.
  idw::PostureMap old = *read;
  old.set_record({});
  EXPECT_TRUE(check_map_robot(old, *kr6, "old.h5").has_value());
}

// Samples at the postures of point 1 for gamma in [-40, 40] deg with joint 6 turned by +60 deg:
// the node at gamma = -40 deg is about 60 deg (map metric) from every sample; one more sample at
// the node gamma = 40 deg keeps that node near.
TEST(MapReach, ANodeSixtyDegreesFromEverySampleIsRefusedOrFlagged) {
  const auto cell = cellsim::paper_cell();
  std::vector<double> gammas;
  for (int g = -40; g <= 40; g += 10) gammas.push_back(deg_to_rad(g));
  auto q = cellsim::joint_path(cell, cell.points[0], gammas);
  ASSERT_TRUE(q.has_value());
  std::vector<robot::JointVector> shifted = *q;
  for (auto& s : shifted) s[5] += deg_to_rad(60.0);
  shifted.push_back(q->back());  // and one at the node gamma = 40 deg itself
  idw::MapSettings settings;
  settings.far_distance_rad = deg_to_rad(30.0);
  auto map = idw::PostureMap::build(samples_at(cell, shifted), settings);
  ASSERT_TRUE(map.has_value()) << map.error().message;

  PlannerInputs inputs;
  inputs.robot = &cell.robot;
  ClPoint point;
  point.id = 1;
  point.position_m = cell.points[0].position_m;
  point.axis = Eigen::Vector3d::UnitZ();
  inputs.path = {point};
  inputs.job.tool.teeth = 3;
  inputs.job.tool.diameter_m = 6e-3;
  inputs.job.coefficients.kt_n_per_m2 = 1661.8e6;
  inputs.job.coefficients.kr_n_per_m2 = 1240.8e6;
  inputs.job.cut.milling = stability::MillingKind::kSlot;
  inputs.job.cut.radial_immersion = 1.0;
  inputs.job.cut.spindle_rpm = 5000.0;
  inputs.job.cut.axial_depth_m = 0.2e-3;
  inputs.job.cut.feed_per_tooth_m = 8e-6;
  inputs.modes = modes_from_map(*map);
  inputs.reach = reach_from_map(*map);
  inputs.response = [] {
    return [](const stability::MillingJob&) -> Expected<ResponseMetrics> {
      ResponseMetrics metrics;
      metrics.dri = metrics.dri_um = 1.0;
      return metrics;
    };
  };
  GammaSearchOptions options;
  options.gamma_min_rad = deg_to_rad(-40.0);
  options.gamma_max_rad = deg_to_rad(40.0);
  options.gamma_step_rad = deg_to_rad(10.0);
  options.smooth = false;
  options.threads = 1;

  for (Extrapolation mode : {Extrapolation::kRefuse, Extrapolation::kFlag}) {
    options.extrapolation = mode;
    auto plan = plan_gamma(inputs, options);
    ASSERT_TRUE(plan.has_value()) << plan.error().message;
    int far = 0, near = 0, uncovered = 0;
    for (const auto& c : plan->candidates[0]) {
      ASSERT_TRUE(c.has_q) << c.gamma_rad;
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& s : shifted) {
        nearest = std::min(nearest, idw::joint_distance(c.q, s, settings.idw.metric));
      }
      EXPECT_NEAR(c.map_nearest_sample_distance_rad, nearest, 1e-12);
      EXPECT_TRUE(std::isnan(c.map_relative_sd));  // IDW: no variance
      // Uncovered: farther from the samples' hull than the far distance, hence extrapolated.
      const double hull = distance_to_sample_hull(shifted, c.q, settings.idw.metric).distance_rad;
      EXPECT_NEAR(c.sample_hull_distance_rad, hull, 1e-12);
      EXPECT_EQ(c.uncovered, hull > deg_to_rad(30.0)) << rad_to_deg(c.gamma_rad);
      if (c.uncovered) {
        EXPECT_TRUE(c.extrapolated);
      }
      uncovered += c.uncovered ? 1 : 0;
      if (nearest >= deg_to_rad(55.0)) {
        ++far;
        EXPECT_TRUE(c.extrapolated) << rad_to_deg(c.gamma_rad);
        EXPECT_EQ(c.reason == Constraint::kExtrapolated, mode == Extrapolation::kRefuse);
      } else if (nearest < deg_to_rad(30.0)) {
        ++near;
        EXPECT_FALSE(c.extrapolated) << rad_to_deg(c.gamma_rad);
        EXPECT_NE(c.reason, Constraint::kExtrapolated);
      }
    }
    EXPECT_GE(far, 1);
    EXPECT_GE(near, 1);
    EXPECT_GE(uncovered, 1);  // gamma -40 deg: 60 deg from the shifted samples
    EXPECT_EQ(plan->points[0].uncovered_nodes, uncovered);
    EXPECT_TRUE(plan->points[0].low_confidence());
    EXPECT_EQ(plan->low_confidence_points, 1);
    EXPECT_GE(plan->extrapolated_nodes, far);
    EXPECT_EQ(plan->points[0].removed[static_cast<int>(Constraint::kExtrapolated)],
              mode == Extrapolation::kRefuse ? plan->extrapolated_nodes : 0);
    // The columns at the end of gamma_sweep.csv and the count in summary.json.
    const std::string csv = gamma_sweep_csv(*plan, inputs.path);
    const std::string header = csv.substr(0, csv.find('\n'));
    EXPECT_NE(
        header.find(",feed_mm_per_s,nearest_sample_distance_deg,map_relative_sd,extrapolated"),
        std::string::npos)
        << header;
    EXPECT_NE(header.find(",extrapolated,spectral_radius_mean,stability_probability,"
                          "objective_mean,objective_sd"),
              std::string::npos);
    const std::string summary = summary_json(*plan, inputs.path, options);
    EXPECT_NE(summary.find("\"extrapolated_nodes\": " + std::to_string(plan->extrapolated_nodes)),
              std::string::npos);
  }
}

// An oriented map whose postures lost a mode (idw posture_map.hpp ModalSample::present): the
// nodes whose nearest sample lacks one are counted (summary.json missing_mode_nodes) and a note
// says so; the mode is still in their model (interpolated from the samples that have it).
TEST(MapReach, NodesWhoseNearestSampleLostAModeAreCounted) {
  const auto cell = cellsim::paper_cell();
  std::vector<double> gammas;
  for (int g = -40; g <= 40; g += 10) gammas.push_back(deg_to_rad(g));
  auto q = cellsim::joint_path(cell, cell.points[0], gammas);
  ASSERT_TRUE(q.has_value());
  std::vector<idw::ModalSample> samples;
  for (std::size_t i = 0; i < q->size(); ++i) {
    idw::ModalSample s;
    s.posture_index = static_cast<int>(i);
    s.q_rad = (*q)[i];
    auto modes = cellsim::oriented_ground_truth_modes(cell, (*q)[i]);
    // The stiffest mode not identified at gamma = 0 and 10 deg.
    const bool lost = i == 4 || i == 5;
    const auto stiffest =
        std::max_element(modes.begin(), modes.end(), [](const auto& a, const auto& b) {
          return a.mode.stiffness_n_per_m < b.mode.stiffness_n_per_m;
        });
    if (lost) modes.erase(stiffest);
    for (const auto& m : modes) {
      s.modes[0].push_back(m.mode);
      s.shapes.push_back(m.shape);
    }
    samples.push_back(s);
  }
  const std::size_t modes_per_posture = samples[0].modes[0].size();
  auto map = idw::PostureMap::build(samples, idw::MapSettings{});
  ASSERT_TRUE(map.has_value()) << map.error().message;
  ASSERT_EQ(map->modes_in(0), static_cast<int>(modes_per_posture));

  PlannerInputs inputs;
  inputs.robot = &cell.robot;
  ClPoint point;
  point.id = 1;
  point.position_m = cell.points[0].position_m;
  point.axis = Eigen::Vector3d::UnitZ();
  inputs.path = {point};
  inputs.job.tool.teeth = 3;
  inputs.job.tool.diameter_m = 6e-3;
  inputs.job.coefficients.kt_n_per_m2 = 1661.8e6;
  inputs.job.coefficients.kr_n_per_m2 = 1240.8e6;
  inputs.job.cut.milling = stability::MillingKind::kSlot;
  inputs.job.cut.radial_immersion = 1.0;
  inputs.job.cut.spindle_rpm = 5000.0;
  inputs.job.cut.axial_depth_m = 0.2e-3;
  inputs.job.cut.feed_per_tooth_m = 8e-6;
  std::size_t fewest_modes = 99;
  const ModesAtPosture modes = modes_from_map(*map);
  inputs.modes = [&](const robot::JointVector& at) {
    auto m = modes(at);
    if (m) fewest_modes = std::min(fewest_modes, m->oriented.size());
    return m;
  };
  inputs.reach = reach_from_map(*map);
  inputs.response = [] {
    return [](const stability::MillingJob&) -> Expected<ResponseMetrics> {
      ResponseMetrics metrics;
      metrics.dri = metrics.dri_um = 1.0;
      return metrics;
    };
  };
  GammaSearchOptions options;
  options.gamma_min_rad = deg_to_rad(-40.0);
  options.gamma_max_rad = deg_to_rad(40.0);
  options.gamma_step_rad = deg_to_rad(10.0);
  options.smooth = false;
  options.threads = 1;
  auto plan = plan_gamma(inputs, options);
  ASSERT_TRUE(plan.has_value()) << plan.error().message;
  for (const auto& c : plan->candidates[0]) {
    const int g = static_cast<int>(std::lround(rad_to_deg(c.gamma_rad)));
    EXPECT_EQ(c.map_modes_missing, g == 0 || g == 10 ? 1 : 0) << g;
  }
  EXPECT_EQ(plan->missing_mode_nodes, 2);
  EXPECT_EQ(fewest_modes, modes_per_posture);  // no node lost the mode
  const std::string summary = summary_json(*plan, inputs.path, options);
  EXPECT_NE(summary.find("\"missing_mode_nodes\": 2"), std::string::npos);
  EXPECT_NE(summary.find("2 nodes: a mode of the map is missing at their nearest sample"),
            std::string::npos);
}

TEST(MapReach, ExtrapolationKeyValues) {
  EXPECT_EQ(*parse_extrapolation("refuse"), Extrapolation::kRefuse);
  EXPECT_EQ(*parse_extrapolation("flag"), Extrapolation::kFlag);
  auto bad = parse_extrapolation("warn");
  ASSERT_FALSE(bad.has_value());
  EXPECT_EQ(bad.error().message, "gamma.extrapolation = \"warn\": must be \"refuse\" or \"flag\"");
  GammaSearchOptions options;
  options.max_map_relative_sd = 0.0;
  EXPECT_FALSE(options.check().has_value());
}

}  // namespace
}  // namespace redmill::planner
