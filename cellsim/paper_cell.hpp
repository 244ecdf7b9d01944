#pragma once
// The bundled SYNTHETIC paper-like robot cell (datasets/paper_cell, docs/paper-cell.md): an ABB
// IRB 2400 with an off-axis spindle bracket, the 15 test points of Liu et al. 2024 Table 1, and a
// first-principles model of the posture-dependent tool-tip dynamics (the recipe of
// docs/paper-cell.md):
//   C_w(q) = sum_{j=4,5,6} J_j J_j^T / k_j + c_b diag(1, 1, 0)   (J_j: translational Jacobian
//   column of joint j at the TCP), k_x = 1 / C_w[y_b, y_b] (feed x_m = +y_base),
//   k_y = 1 / C_w[x_b, x_b] (normal y_m = -x_base), effective mass and damping ratio per
//   direction, cross term dropped (diagonal 2-DOF model), plus an optional posture-independent
//   spindle/tool mode. SI inside.
// The ORIENTED cell (CellModel::kOriented) keeps the cross term: the wrist modes are the two
// principal axes of the in-plane block of C_w(q) (eigenvectors in the base x-y plane, which turn
// with the posture) with the same effective mass, and the spindle/tool mode is slightly
// anisotropic along the spindle housing's own x and y axes (the TCP frame's, turning with gamma).
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "modal/campaign.hpp"
#include "modal/constants.hpp"
#include "modal/error.hpp"
#include "robot/opw_robot.hpp"

namespace redmill::cellsim {

struct TestPoint {
  int id = 0;                           // the paper's Table 1 number, 1..15
  Eigen::Vector3d position_m{0, 0, 0};  // in the robot base frame (= the workpiece frame here)
};

// The spindle bracket, flange (tool0) -> TCP:
//   R = Rz(psi) Ry(180 deg + beta) Rz(delta),  p = Rz(psi) (s sin beta, 0, a + s cos beta).
struct SpindleBracket {
  double beta_rad = deg_to_rad(35.0);   // spindle tilt from the flange axis
  double a_m = 0.120;                   // along the flange axis
  double s_m = 0.125;                   // along the tilted spindle axis
  double delta_rad = deg_to_rad(85.0);  // where gamma = 0 lies
  double psi_rad = deg_to_rad(165.0);   // keeps q6 small
};
Eigen::Isometry3d bracket_transform(const SpindleBracket& bracket);

// How the tool-point dynamics is modelled (docs/paper-cell.md).
enum class CellModel {
  kDiagonal = 0,  // the recipe: k_x = 1 / C_w[y_b, y_b], k_y = 1 / C_w[x_b, x_b], no cross term
  kOriented = 1,  // the full in-plane compliance: modes along its principal axes (base frame)
};
const char* to_string(CellModel model);  // "diagonal", "oriented"

// The posture-dependent spindle-head mode (wrist compliance) and the posture-independent mode.
struct CellDynamics {
  CellModel model = CellModel::kDiagonal;
  std::array<double, 3> wrist_stiffness_n_m_per_rad{1.2e6, 7.0e5, 2.5e5};  // k4, k5, k6
  double bracket_compliance_m_per_n = 2.5e-8;                              // c_b
  double effective_mass_kg = 2.3;                                          // x and y
  double damping_ratio = 0.04;
  // Spindle/tool mode, the same in x and y at every posture. Defaults in docs/paper-cell.md:
  // 1200 Hz, zeta 0.03, 80 N/um (modal mass 1.41 kg); far enough above the 268-464 Hz wrist modes
  // and stiff enough that it changes the compliance near the wrist mode by only 2-5 %.
  bool spindle_mode = true;
  double spindle_frequency_hz = 1200.0;
  double spindle_damping_ratio = 0.03;
  double spindle_stiffness_n_per_m = 8.0e7;
  // Oriented cell only: the spindle/tool mode along the TCP frame's y axis (same stiffness; the
  // one along its x axis is at spindle_frequency_hz). A real spindle is not exactly isotropic,
  // and a repeated pole could not be told apart by any fit.
  double spindle_frequency_y_hz = 1300.0;
};

struct PaperCell {
  robot::Robot robot;  // IRB 2400 with `bracket` as its tool; workpiece frame = base frame
  SpindleBracket bracket;
  CellDynamics dynamics;
  std::vector<TestPoint> points;  // Table 1: z = 121.2 mm, x in {935..835}, y in {-95, -65, -35}
  double gamma_min_rad = deg_to_rad(-45.0);
  double gamma_max_rad = deg_to_rad(45.0);
};

// The recipe's cell. The robot geometry and limits are those of datasets/robots/abb_irb2400.
PaperCell paper_cell();

// The robot TOML (docs/interface.md) of the cell, with the bracket as [tool] matrix_mm.
std::string robot_toml(const PaperCell& cell);

// TCP pose for a test point and redundant angle: R = Rz(gamma), p = point (base frame).
Eigen::Isometry3d tcp_target(const TestPoint& point, double gamma_rad);

// Joint vectors along gamma for one point on the cell's branch: the one continuous, in-limit,
// non-singular IK branch over [gamma_min, gamma_max] (every solution at gamma_min is tracked in
// 0.5 deg steps, joint steps over 5 deg end a track; of the complete tracks, the one with the
// smallest largest |q_i| is the cell's branch). `gammas_rad` must lie in the range. Fails, naming
// the point, when no branch does.
Expected<std::vector<robot::JointVector>> joint_path(const PaperCell& cell, const TestPoint& point,
                                                     const std::vector<double>& gammas_rad);

// Wrist compliance C_w(q) in the base frame [m/N].
Eigen::Matrix3d wrist_compliance(const PaperCell& cell, const robot::JointVector& q);

// Ground truth at a posture: modes in the milling frame's x (feed) and y (normal), sorted by
// frequency: the wrist mode, then the spindle mode (when enabled).
struct GroundTruthModes {
  std::vector<Mode> x;
  std::vector<Mode> y;
};
// Diagonal cell only (CellModel::kDiagonal): the recipe's per-direction modes.
GroundTruthModes ground_truth_modes(const PaperCell& cell, const robot::JointVector& q);

// Oriented cell: the modes with their unit shapes in the base frame (in the x-y plane, largest
// component positive), by frequency: the two wrist modes (principal axes of the in-plane block
// of C_w(q), stiffness 1 / eigenvalue, the effective mass), then the two spindle modes (when
// enabled) along the TCP frame's x and y axes.
std::vector<ShapedMode> oriented_ground_truth_modes(const PaperCell& cell,
                                                    const robot::JointVector& q);

// The modes of `shaped` as a driving point in base direction `direction` sees them: mass and
// stiffness scaled by 1 / u_d^2 (H_dd = sum u_d^2 / k (...)); a mode with |u_d| <= 1e-9 is not
// seen and left out. `kept` (optional) receives the indices into `shaped` of the modes returned.
std::vector<Mode> driving_point_modes(const std::vector<ShapedMode>& shaped, Direction direction,
                                      std::vector<std::size_t>* kept = nullptr);

}  // namespace redmill::cellsim
