#include "cellsim/paper_campaign.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "modal/campaign_io.hpp"
#include "modal/constants.hpp"
#include "modal/frf_estimation.hpp"
#include "robot/cl_path.hpp"
#include "robot/robot_io.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::cellsim {
namespace {

using redmill::testing::slurp;
std::filesystem::path shipped() { return testing::datasets_dir() / "paper_cell" / "campaign.h5"; }

PaperCampaignOptions small_options() {
  PaperCampaignOptions o;
  o.point_ids = {2, 14};
  o.gamma_min_deg = -20;
  o.gamma_max_deg = 20;
  o.gamma_step_deg = 20;
  o.good_hits = 2;
  o.bad_hit_every = 2;
  return o;
}

TEST(PaperCampaign, GeneratesPosturesHitsGroundTruthAndPlantedBadHits) {
  const PaperCell cell = paper_cell();
  const auto generated = generate_paper_campaign(cell, small_options());
  ASSERT_TRUE(generated.has_value()) << generated.error().message;
  const Campaign& c = generated->campaign;
  EXPECT_TRUE(c.info.synthetic);
  EXPECT_NE(c.info.title.find("SYNTHETIC"), std::string::npos);
  EXPECT_NE(c.info.description.find("SYNTHETIC"), std::string::npos);
  ASSERT_EQ(c.postures.size(), 6u);  // 2 points x 3 gammas
  EXPECT_EQ(c.postures[0].point_id, 2);
  EXPECT_NEAR(c.postures[4].gamma_rad, 0.0, 1e-15);
  ASSERT_EQ(c.ground_truth.size(), 12u);
  // 12 (posture, direction) pairs x 2 good hits, plus one bad hit in every 2nd pair.
  ASSERT_EQ(generated->planted.size(), 6u);
  EXPECT_EQ(c.records.size(), 12u * 2u + 6u);
  ASSERT_TRUE(validate_campaign(c).has_value());
  int doubles = 0, overloads = 0;
  for (const auto& b : generated->planted) {
    const ImpactRecord& r = c.records[b.record_index];
    EXPECT_EQ(r.posture_index, b.posture_index);
    EXPECT_EQ(r.hit_index, b.hit_index);
    EXPECT_EQ(r.excitation_direction, b.direction);
    if (b.defect == HitDefect::kOverload) {
      ++overloads;
      EXPECT_DOUBLE_EQ(r.force.maxCoeff(), r.force_range);
    } else {
      ++doubles;
      EXPECT_LT(r.force.maxCoeff(), r.force_range);
    }
  }
  EXPECT_EQ(doubles, 3);
  EXPECT_EQ(overloads, 3);
  for (std::size_t i = 0; i < c.postures.size(); ++i) {
    robot::JointVector q;
    for (int j = 0; j < 6; ++j) q[j] = c.postures[i].q_rad[j];
    const auto truth = ground_truth_modes(cell, q);
    EXPECT_EQ(c.ground_truth[2 * i].direction, Direction::kX);
    EXPECT_EQ(c.ground_truth[2 * i].modes[0].stiffness_n_per_m, truth.x[0].stiffness_n_per_m);
    EXPECT_EQ(c.ground_truth[2 * i + 1].modes[0].stiffness_n_per_m, truth.y[0].stiffness_n_per_m);
    const Eigen::Vector3d tcp(c.postures[i].tcp_position_m[0], c.postures[i].tcp_position_m[1],
                              c.postures[i].tcp_position_m[2]);
    EXPECT_LT(
        (tcp - Eigen::Vector3d(i < 3 ? 0.910 : 0.860, i < 3 ? -0.095 : -0.035, 0.1212)).norm(),
        1e-9);
  }
  // Same seed: the same data; another seed: other noise and scatter, the same ground truth.
  const auto again = generate_paper_campaign(cell, small_options());
  ASSERT_TRUE(again.has_value());
  for (std::size_t k = 0; k < c.records.size(); ++k) {
    ASSERT_EQ(again->campaign.records[k].response, c.records[k].response);
  }
  auto other_options = small_options();
  other_options.seed = 7;
  const auto other = generate_paper_campaign(cell, other_options);
  ASSERT_TRUE(other.has_value());
  EXPECT_NE(other->campaign.records[0].response, c.records[0].response);
  EXPECT_EQ(other->campaign.ground_truth[3].modes[0].stiffness_n_per_m,
            c.ground_truth[3].modes[0].stiffness_n_per_m);
}

TEST(PaperCampaign, TriaxialHitsGiveTheFrfMatrixWithTheCellsCrossTruth) {
  const PaperCell cell = paper_cell();
  PaperCampaignOptions options = small_options();
  options.point_ids = {2};
  options.gamma_min_deg = options.gamma_max_deg = 0;
  options.bad_hit_every = 0;
  auto uniaxial = generate_paper_campaign(cell, options);
  options.triaxial = true;
  auto triaxial = generate_paper_campaign(cell, options);
  ASSERT_TRUE(uniaxial && triaxial);
  Campaign& c = triaxial->campaign;
  ASSERT_EQ(c.records.size(), 3 * uniaxial->campaign.records.size());
  FrfOptions frf;
  auto one = estimate_campaign_frfs(uniaxial->campaign, frf);
  auto three = estimate_campaign_frfs(c, frf);
  ASSERT_TRUE(one && three) << (one ? three.error().message : one.error().message);
  // Per posture: x -> x, y, z and y -> y, z, x: the 2 x 2 matrix of the x-y plane plus z.
  ASSERT_EQ(c.frfs.size(), 6u) << (three->skipped.empty() ? "" : three->skipped.front());
  std::map<std::pair<int, int>, const Frf*> matrix;
  for (const auto& pf : c.frfs) {
    matrix[{static_cast<int>(pf.frf.excitation_direction),
            static_cast<int>(pf.frf.response_direction)}] = &pf.frf;
  }
  ASSERT_EQ(matrix.size(), 6u);
  // Driving points: the same hits as the uniaxial campaign, so the same FRFs bit for bit.
  const Frf* xx = matrix[std::make_pair(0, 0)];
  const Frf* yy = matrix[std::make_pair(1, 1)];
  EXPECT_EQ(xx->values, uniaxial->campaign.frfs[0].frf.values);
  EXPECT_EQ(yy->values, uniaxial->campaign.frfs[1].frf.values);
  // Cross: the cell's x and y mode sets are uncoupled, truth H_xy = H_yx = 0; what is measured is
  // the sensor noise, far below the driving points in the modes' band.
  for (int e = 0; e < 2; ++e) {
    const Frf& driving = *matrix[{e, e}];
    const Frf& cross = *matrix[{e, 1 - e}];
    double driving_peak = 0.0, cross_peak = 0.0;
    for (Eigen::Index k = 0; k < driving.f_hz.size(); ++k) {
      if (driving.f_hz[k] < 150.0 || driving.f_hz[k] > 1600.0) continue;
      driving_peak = std::max(driving_peak, std::abs(driving.values[k]));
      cross_peak = std::max(cross_peak, std::abs(cross.values[k]));
    }
    EXPECT_GT(cross_peak, 0.0);
    EXPECT_LT(cross_peak, 0.01 * driving_peak) << "excitation " << e;
  }
}

TEST(PaperCampaign, BadOptionsAreNamed) {
  auto o = small_options();
  o.point_ids = {16};
  const auto bad_point = generate_paper_campaign(paper_cell(), o);
  ASSERT_FALSE(bad_point.has_value());
  EXPECT_NE(bad_point.error().message.find("16"), std::string::npos);
  o = small_options();
  o.gamma_max_deg = 50;
  const auto bad_gamma = generate_paper_campaign(paper_cell(), o);
  ASSERT_FALSE(bad_gamma.has_value());
  EXPECT_NE(bad_gamma.error().message.find("gamma"), std::string::npos);
}

// The shipped file: SYNTHETIC, under 6 MB, int16 counts, every posture of the default grid with
// triaxial hits, ground truth equal to the ORIENTED cell model at the stored joint angles (the
// shapes, and the driving points' view of them per direction).
TEST(PaperCampaign, ShippedCampaignIsTheDocumentedSyntheticCampaign) {
  ASSERT_TRUE(std::filesystem::exists(shipped())) << shipped();
  EXPECT_LT(std::filesystem::file_size(shipped()), 6u * 1000u * 1000u);
  const auto read = read_campaign(shipped());
  ASSERT_TRUE(read.has_value()) << read.error().message;
  const Campaign& c = *read;
  EXPECT_TRUE(c.info.synthetic);
  EXPECT_NE(c.info.title.find("SYNTHETIC"), std::string::npos);
  EXPECT_EQ(c.postures.size(), 15u * 9u);
  // 3 good hits per posture and direction, 54 planted bad ones, 3 channels each.
  EXPECT_EQ(c.records.size(), 3u * (2u * 3u * 135u + 54u));
  EXPECT_EQ(c.ground_truth.size(), 2 * c.postures.size());
  ASSERT_EQ(c.oriented_ground_truth.size(), c.postures.size());
  const PaperCell cell = bundled_paper_cell();
  ASSERT_EQ(cell.dynamics.model, CellModel::kOriented);
  double smallest_angle_deg = 90.0, largest_angle_deg = 0.0;
  for (std::size_t i = 0; i < c.postures.size(); ++i) {
    EXPECT_NEAR(c.postures[i].gamma_rad, (-40.0 + 10.0 * static_cast<double>(i % 9)) * kRadPerDeg,
                1e-12);
    robot::JointVector q;
    for (int j = 0; j < 6; ++j) q[j] = c.postures[i].q_rad[j];
    const auto truth = oriented_ground_truth_modes(cell, q);
    const auto& stored = c.oriented_ground_truth[i].modes;
    ASSERT_EQ(stored.size(), truth.size());
    ASSERT_EQ(truth.size(), 4u);  // two wrist modes, two spindle modes
    for (std::size_t m = 0; m < stored.size(); ++m) {
      EXPECT_NEAR(stored[m].mode.stiffness_n_per_m / truth[m].mode.stiffness_n_per_m, 1.0, 1e-9);
      EXPECT_NEAR(stored[m].mode.natural_frequency_hz / truth[m].mode.natural_frequency_hz, 1.0,
                  1e-9);
      EXPECT_LT((stored[m].shape - truth[m].shape).norm(), 1e-9);
    }
    // The wrist modes are coupled: their axes are not the base axes.
    const double angle_deg =
        std::atan2(std::abs(truth[0].shape.y()), std::abs(truth[0].shape.x())) / kRadPerDeg;
    const double off_axis_deg = std::min(angle_deg, 90.0 - angle_deg);
    smallest_angle_deg = std::min(smallest_angle_deg, off_axis_deg);
    largest_angle_deg = std::max(largest_angle_deg, off_axis_deg);
    for (Direction d : {Direction::kX, Direction::kY}) {
      const auto seen = driving_point_modes(truth, d);
      const auto& per_direction = c.ground_truth[2 * i + (d == Direction::kX ? 0 : 1)].modes;
      ASSERT_EQ(per_direction.size(), seen.size());
      for (std::size_t m = 0; m < seen.size(); ++m) {
        EXPECT_NEAR(per_direction[m].stiffness_n_per_m / seen[m].stiffness_n_per_m, 1.0, 1e-9);
      }
    }
  }
  EXPECT_GT(largest_angle_deg, 10.0) << "the principal axes never leave the base axes";
  std::printf("wrist mode axis off the base axes: %.1f .. %.1f deg\n", smallest_angle_deg,
              largest_angle_deg);
  for (const auto& r : c.records) {
    ASSERT_EQ(r.force_unit, ChannelUnit::kVolt);
    ASSERT_GT(r.force_step, 0.0);
    ASSERT_GT(r.response_step, 0.0);
  }
  const auto robot = robot::parse_robot_toml(c.robot.text, "campaign robot");
  ASSERT_TRUE(robot.has_value()) << robot.error().message;
}

TEST(PaperCampaign, ShippedToolPathAndRobotFilesAreTheGeneratorsOutput) {
  const PaperCell cell = paper_cell();
  const auto folder = testing::datasets_dir() / "paper_cell";
  EXPECT_EQ(slurp(folder / "slots.csv"), paper_toolpath_csv(cell));
  EXPECT_EQ(slurp(folder / "robot.toml"), robot_toml(cell));
  EXPECT_EQ(slurp(folder / "slots.apt"), paper_toolpath_apt(cell));
  const std::string csv = paper_toolpath_csv(cell);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "x_mm,y_mm,z_mm,i,j,k");
  EXPECT_NE(csv.find("935,-95,121.2,0,0,1\n935,-65,121.2,0,0,1\n"), std::string::npos);
}

// The APT path: the CSV's 15 slot points, each a cutting GOTO reached by a feed move along
// +y_base at the FEDRAT given; every other point is a RAPID move (approach, retract), reachable on
// the cell's branch over the whole gamma range like the test points.
TEST(PaperCampaign, AptPathCutsOnlyTheSlotsAtItsFeedWithRapidMovesBetween) {
  const PaperCell cell = paper_cell();
  const auto csv = robot::parse_cl_csv(paper_toolpath_csv(cell), "slots.csv");
  const std::string apt_text = paper_toolpath_apt(cell, 90.0);
  auto apt = robot::parse_apt(apt_text, "slots.apt");
  ASSERT_TRUE(csv && apt) << (csv ? apt.error().message : csv.error().message);
  ASSERT_TRUE(robot::assign_feed_directions(apt->points, "slots.apt").has_value());
  std::vector<robot::ClPoint> cutting;
  std::istringstream lines(apt_text);
  std::vector<std::string> line_text(1);
  for (std::string l; std::getline(lines, l);) line_text.push_back(l);
  std::vector<double> gammas;
  for (double g = -45.0; g <= 45.0 + 1e-9; g += 5.0) gammas.push_back(g * kRadPerDeg);
  for (const auto& p : apt->points) {
    if (p.cutting()) {
      cutting.push_back(p);
      EXPECT_NEAR(p.feed_m_per_s, 90e-3 / 60.0, 1e-15);
      EXPECT_LT((p.feed_direction - Eigen::Vector3d::UnitY()).norm(), 1e-12) << "line " << p.line;
    } else {
      EXPECT_TRUE(p.feed_direction.isZero(0.0));
      TestPoint move{0, p.position_m};
      const auto branch = joint_path(cell, move, gammas);
      EXPECT_TRUE(branch.has_value()) << "line " << p.line << ": " << branch.error().message;
    }
    EXPECT_EQ(p.axis, Eigen::Vector3d::UnitZ());
  }
  ASSERT_EQ(cutting.size(), csv->points.size());
  EXPECT_EQ(apt->points.size(), 2 * csv->points.size());  // 3 RAPID moves per slot of 3 points
  for (std::size_t i = 0; i < cutting.size(); ++i) {
    EXPECT_LT((cutting[i].position_m - csv->points[i].position_m).norm(), 1e-12) << i;
    // The line names the test point of Table 1 it cuts through.
    const auto at = std::find_if(cell.points.begin(), cell.points.end(), [&](const TestPoint& t) {
      return (t.position_m - cutting[i].position_m).norm() < 1e-9;
    });
    ASSERT_NE(at, cell.points.end());
    EXPECT_NE(line_text[cutting[i].line].find("$$ point " + std::to_string(at->id)),
              std::string::npos)
        << line_text[cutting[i].line];
  }
  EXPECT_NE(apt_text.find("FEDRAT/90,MMPM\n"), std::string::npos);
}

}  // namespace
}  // namespace redmill::cellsim
