// The oriented synthetic cell (CellModel::kOriented): modes along the principal axes of the
// in-plane wrist compliance, turning with the posture, and a triaxial campaign whose cross FRFs
// are the coupled modes' (docs/paper-cell.md).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "cellsim/paper_campaign.hpp"
#include "cellsim/paper_cell.hpp"
#include "idw/posture_map.hpp"
#include "modal/campaign_io.hpp"
#include "modal/constants.hpp"
#include "modal/frf_estimation.hpp"
#include "modal/modal_model.hpp"
#include "planner/planner_models.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::cellsim {
namespace {

PaperCell oriented_cell() {
  PaperCell cell = paper_cell();
  cell.dynamics.model = CellModel::kOriented;
  return cell;
}

robot::JointVector posture(const PaperCell& cell, int point_index, double gamma_deg) {
  auto path = joint_path(cell, cell.points[point_index], {gamma_deg * kRadPerDeg});
  EXPECT_TRUE(path.has_value());
  return path->front();
}

TEST(OrientedCell, WristModesReproduceTheInPlaneComplianceAndTurnWithGamma) {
  PaperCell cell = oriented_cell();
  cell.dynamics.spindle_mode = false;
  double min_angle_deg = 180.0, max_angle_deg = -180.0, max_cross_ratio = 0.0;
  for (int point : {0, 7, 14}) {
    for (double gamma = -45.0; gamma <= 45.0; gamma += 5.0) {
      const robot::JointVector q = posture(cell, point, gamma);
      const auto modes = oriented_ground_truth_modes(cell, q);
      ASSERT_EQ(modes.size(), 2u);
      // Static compliance of the modes = the in-plane block of C_w (what the model is made of).
      Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
      for (const auto& m : modes) {
        EXPECT_NEAR(m.shape.norm(), 1.0, 1e-12);
        EXPECT_EQ(m.shape.z(), 0.0);
        EXPECT_NEAR(m.mode.modal_mass_kg, cell.dynamics.effective_mass_kg, 1e-9);
        sum += m.shape * m.shape.transpose() / m.mode.stiffness_n_per_m;
      }
      const Eigen::Matrix3d c = wrist_compliance(cell, q);
      const Eigen::Matrix2d plane = c.topLeftCorner<2, 2>();
      const Eigen::Matrix2d modal = sum.topLeftCorner<2, 2>();
      EXPECT_LT((modal - plane).norm(), 1e-12 * plane.norm());
      EXPECT_NEAR(std::abs(modes[0].shape.dot(modes[1].shape)), 0.0, 1e-12);
      EXPECT_LT(modes[0].mode.natural_frequency_hz, modes[1].mode.natural_frequency_hz);
      max_cross_ratio = std::max(max_cross_ratio, std::abs(c(0, 1)) / std::sqrt(c(0, 0) * c(1, 1)));
      const double angle =
          std::atan2(modes[0].shape.y(), modes[0].shape.x()) / kRadPerDeg;  // softest axis
      min_angle_deg = std::min(min_angle_deg, std::fmod(angle + 180.0, 180.0));
      max_angle_deg = std::max(max_angle_deg, std::fmod(angle + 180.0, 180.0));
      // The driving-point views: k_d = k / u_d^2, so sum over modes 1 / k_d = C_dd.
      for (Direction d : {Direction::kX, Direction::kY}) {
        double compliance = 0.0;
        for (const auto& m : driving_point_modes(modes, d)) compliance += 1.0 / m.stiffness_n_per_m;
        const int i = static_cast<int>(d);
        EXPECT_NEAR(compliance / c(i, i), 1.0, 1e-12);
      }
    }
  }
  // The coupling is real (not a diagonal cell in disguise) and the softest axis turns with the
  // posture by tens of degrees.
  EXPECT_GT(max_cross_ratio, 0.2);
  EXPECT_GT(max_angle_deg - min_angle_deg, 20.0);
}

TEST(OrientedCell, SpindleModesFollowTheTcpFrame) {
  const PaperCell cell = oriented_cell();
  for (double gamma : {-30.0, 0.0, 25.0}) {
    const auto modes = oriented_ground_truth_modes(cell, posture(cell, 3, gamma));
    ASSERT_EQ(modes.size(), 4u);
    const ShapedMode& along_x = modes[2];
    const ShapedMode& along_y = modes[3];
    EXPECT_DOUBLE_EQ(along_x.mode.natural_frequency_hz, cell.dynamics.spindle_frequency_hz);
    EXPECT_DOUBLE_EQ(along_y.mode.natural_frequency_hz, cell.dynamics.spindle_frequency_y_hz);
    const double g = gamma * kRadPerDeg;  // TCP frame R = Rz(gamma)
    EXPECT_NEAR(std::abs(along_x.shape.dot(Eigen::Vector3d(std::cos(g), std::sin(g), 0))), 1.0,
                1e-9);
    EXPECT_NEAR(std::abs(along_y.shape.dot(Eigen::Vector3d(-std::sin(g), std::cos(g), 0))), 1.0,
                1e-9);
  }
}

TEST(OrientedCell, TriaxialCampaignHasTheCoupledFrfMatrixAndKeepsItsShapes) {
  const PaperCell cell = oriented_cell();
  PaperCampaignOptions options;
  options.point_ids = {2};
  options.gamma_min_deg = options.gamma_max_deg = 20.0;
  options.good_hits = 3;
  options.bad_hit_every = 0;
  options.triaxial = true;
  auto generated = generate_paper_campaign(cell, options);
  ASSERT_TRUE(generated) << generated.error().message;
  Campaign& c = generated->campaign;
  ASSERT_EQ(c.oriented_ground_truth.size(), 1u);
  const auto& truth = c.oriented_ground_truth[0].modes;
  ASSERT_EQ(truth.size(), 4u);

  // Round trip through the campaign file keeps the shapes.
  const testing::TemporaryFolder folder;
  const auto file = folder / "c.h5";
  ASSERT_TRUE(write_campaign(file, c));
  auto read = read_campaign(file);
  ASSERT_TRUE(read) << read.error().message;
  ASSERT_EQ(read->oriented_ground_truth.size(), 1u);
  for (std::size_t r = 0; r < truth.size(); ++r) {
    EXPECT_EQ(read->oriented_ground_truth[0].modes[r].shape, truth[r].shape);
    EXPECT_EQ(read->oriented_ground_truth[0].modes[r].mode.stiffness_n_per_m,
              truth[r].mode.stiffness_n_per_m);
  }

  auto frfs = estimate_campaign_frfs(c, FrfOptions{});
  ASSERT_TRUE(frfs) << frfs.error().message;
  std::map<std::pair<int, int>, const Frf*> matrix;
  for (const auto& pf : c.frfs) {
    matrix[{static_cast<int>(pf.frf.excitation_direction),
            static_cast<int>(pf.frf.response_direction)}] = &pf.frf;
  }
  ASSERT_EQ(matrix.size(), 6u);
  ModalModel model;
  for (const auto& m : truth) model.modes.push_back(m);
  // Every in-plane entry (cross terms included) against the truth's receptance matrix, RMS over
  // the band of the wrist modes; the cross FRFs are coupled-mode signal, far above the noise of
  // the z channels (the shapes lie in the x-y plane).
  for (int e = 0; e < 2; ++e) {
    for (int d = 0; d < 2; ++d) {
      const Frf& frf = *matrix[{e, d}];
      double error = 0.0, norm = 0.0;
      for (Eigen::Index k = 0; k < frf.f_hz.size(); ++k) {
        if (frf.f_hz[k] < 200.0 || frf.f_hz[k] > 600.0) continue;
        const auto g = receptance_matrix(model, 2.0 * kPi * frf.f_hz[k]);
        error += std::norm(frf.values[k] - g(d, e));
        norm += std::norm(g(d, e));
      }
      EXPECT_LT(std::sqrt(error / norm), 0.03) << "H_" << d << e;
    }
  }
  double cross_peak = 0.0;
  for (Eigen::Index k = 0; k < matrix[{0, 1}]->f_hz.size(); ++k) {
    const double f = matrix[{0, 1}]->f_hz[k];
    if (f < 200.0 || f > 600.0) continue;
    cross_peak = std::max(cross_peak, std::abs(receptance_matrix(model, 2.0 * kPi * f)(0, 1)));
  }
  for (int e = 0; e < 2; ++e) {
    double z_peak = 0.0;
    for (Eigen::Index k = 0; k < matrix[{e, 2}]->f_hz.size(); ++k) {
      if (matrix[{e, 2}]->f_hz[k] < 200.0 || matrix[{e, 2}]->f_hz[k] > 600.0) continue;
      z_peak = std::max(z_peak, std::abs(matrix[{e, 2}]->values[k]));
    }
    EXPECT_LT(z_peak, 0.1 * cross_peak) << "excitation " << e;
  }
}

TEST(OrientedCell, PlannerModesOfAnOrientedMapCarryTheCrossTermsADiagonalMapLacks) {
  const PaperCell cell = oriented_cell();
  PaperCampaignOptions options;
  options.point_ids = {4, 9};
  // Not gamma = 0, where the TCP frame is the base frame: a spindle mode along base y is then
  // not seen by the x driving point at all, and a per-direction map needs equal mode counts.
  options.gamma_min_deg = -35.0;
  options.gamma_max_deg = 35.0;
  options.gamma_step_deg = 10.0;
  options.good_hits = 1;
  auto generated = generate_paper_campaign(cell, options);
  ASSERT_TRUE(generated);
  const Campaign& c = generated->campaign;
  // Oriented map of the truth's shapes; "diagonal" map of the same campaign's driving-point
  // views (what a per-direction identification of the x and y driving points gives).
  auto oriented_samples = idw::samples_from_campaign(c, true);
  ASSERT_TRUE(oriented_samples) << oriented_samples.error().message;
  ASSERT_TRUE(oriented_samples->front().oriented());
  std::vector<idw::ModalSample> diagonal_samples;
  for (std::size_t p = 0; p < c.postures.size(); ++p) {
    idw::ModalSample s;
    s.posture_index = static_cast<int>(p);
    s.q_rad = c.postures[p].q_rad;
    s.modes[0] = c.ground_truth[2 * p].modes;
    s.modes[1] = c.ground_truth[2 * p + 1].modes;
    diagonal_samples.push_back(std::move(s));
  }
  auto oriented_map = idw::PostureMap::build(*oriented_samples, idw::MapSettings{});
  auto diagonal_map = idw::PostureMap::build(diagonal_samples, idw::MapSettings{});
  ASSERT_TRUE(oriented_map) << oriented_map.error().message;
  ASSERT_TRUE(diagonal_map) << diagonal_map.error().message;
  EXPECT_TRUE(oriented_map->tracking_ambiguities().empty())
      << oriented_map->tracking_ambiguities().front();
  const auto oriented_modes = planner::modes_from_map(*oriented_map);
  const auto diagonal_modes = planner::modes_from_map(*diagonal_map);
  double largest_cross = 0.0;
  for (std::size_t p = 0; p < c.postures.size(); ++p) {
    robot::JointVector q;
    for (int j = 0; j < 6; ++j) q[j] = c.postures[p].q_rad[j];
    auto o = oriented_modes(q);
    auto d = diagonal_modes(q);
    ASSERT_TRUE(o && d);
    EXPECT_TRUE(o->x.empty() && o->y.empty());
    ModalModel truth, from_oriented, from_diagonal;
    for (const auto& m : c.oriented_ground_truth[p].modes) truth.modes.push_back(m);
    from_oriented.modes = o->oriented;
    from_diagonal = modal_model_from_directions(d->x, d->y);
    for (double f_hz : {300.0, 400.0, 1250.0}) {
      const double w = 2.0 * kPi * f_hz;
      const Eigen::Matrix3cd g = receptance_matrix(truth, w);
      const Eigen::Matrix3cd go = receptance_matrix(from_oriented, w);
      const Eigen::Matrix3cd gd = receptance_matrix(from_diagonal, w);
      const double scale = g.topLeftCorner<2, 2>().norm();
      // At a sample both maps are exact on the driving points; only the oriented one has the
      // cross terms.
      EXPECT_LT((go - g).norm(), 1e-9 * scale) << "posture " << p;
      EXPECT_LT(std::abs(gd(0, 0) - g(0, 0)), 1e-9 * scale);
      EXPECT_LT(std::abs(gd(1, 1) - g(1, 1)), 1e-9 * scale);
      EXPECT_EQ(gd(0, 1), std::complex<double>(0.0, 0.0));
      largest_cross = std::max(largest_cross, std::abs(g(0, 1)) / scale);
    }
  }
  EXPECT_GT(largest_cross, 0.1);
}

TEST(OrientedCell, DiagonalCellIsUnchangedByTheOption) {
  // The default model is the recipe's diagonal cell: no shapes, per-direction truth only.
  const PaperCell cell = paper_cell();
  EXPECT_EQ(cell.dynamics.model, CellModel::kDiagonal);
  PaperCampaignOptions options;
  options.point_ids = {5};
  options.gamma_min_deg = options.gamma_max_deg = 0.0;
  options.good_hits = 1;
  auto generated = generate_paper_campaign(cell, options);
  ASSERT_TRUE(generated);
  EXPECT_TRUE(generated->campaign.oriented_ground_truth.empty());
  EXPECT_EQ(generated->campaign.ground_truth.size(), 2u);
}

}  // namespace
}  // namespace redmill::cellsim
