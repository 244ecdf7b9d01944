#pragma once
// Shared helpers of the export tests: bundled robots, plans written to disk, exported programs read
// back, and the round-trip checks (FK pose, configuration-selected IK).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "robot/opw_robot.hpp"
#include "robot/robot_io.hpp"
#include "robot/robot_record.hpp"
#include "robotprog/configuration.hpp"
#include "robotprog/program_export.hpp"
#include "robotprog/stored_plan.hpp"
#include "tests/robotprog/program_reader.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::robotprog::testing {

inline constexpr double kDeg = std::numbers::pi / 180.0;

using redmill::testing::slurp;
using redmill::testing::write_file;

inline const std::vector<std::string>& bundled_robots() {
  static const std::vector<std::string> names{"abb_irb2400", "abb_irb6640_185_280",
                                              "kuka_kr6r700sixx"};
  return names;
}

inline std::string robot_file(const std::string& name) {
  return (redmill::testing::datasets_dir() / "robots" / name / "robot.toml").string();
}

inline robot::Robot load_robot(const std::string& name) {
  auto robot = robot::read_robot_toml(robot_file(name));
  if (!robot) ADD_FAILURE() << robot.error().message;
  return robot ? *robot : robot::Robot{};
}

inline std::string g10(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// plan.csv as planner/plan_io.hpp writes it today (joint values with 10 significant digits).
inline std::string plan_csv_text(const std::vector<robot::JointVector>& q) {
  std::string text =
      "point_id,gamma_deg,dri_um,spectral_radius,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg,"
      "objective,joint_jump_deg,per_point_best_gamma_deg\n";
  for (std::size_t p = 0; p < q.size(); ++p) {
    text += std::to_string(p + 1) + ",0,,";
    for (int j = 0; j < 6; ++j) text += "," + g10(q[p][j] / kDeg);
    text += ",0,0,0\n";
  }
  return text;
}

// What one round trip measured, for RecordProperty and the assertions.
struct RoundTrip {
  double max_position_error_mm = 0.0;
  double max_quaternion_error = 0.0;
  double max_joint_error_deg = 0.0;
  double max_joint_target_error_deg = 0.0;
  int targets = 0;
  int ambiguous = 0;  // KRL points whose Turn cannot tell q from q +- 360 deg
};

// Independent of the exporter: some axis of q has another representative q +- 360 deg with the
// same sign inside the limits.
inline bool ambiguous_turn(const robot::Robot& robot, const robot::JointVector& q) {
  for (int j = 0; j < 6; ++j) {
    for (double shifted : {q[j] + 2 * std::numbers::pi, q[j] - 2 * std::numbers::pi}) {
      if (shifted >= robot.lower[j] && shifted <= robot.upper[j] && (shifted < 0) == (q[j] < 0)) {
        return true;
      }
    }
  }
  return false;
}

inline double quaternion_distance(Eigen::Quaterniond a, Eigen::Quaterniond b) {
  if (a.coeffs().dot(b.coeffs()) < 0) b.coeffs() = -b.coeffs();
  return (a.coeffs() - b.coeffs()).cwiseAbs().maxCoeff();
}

// The read-back program against the plan: one target per point, in plan order, with the pose of
// the FK of the planned joints, and the configuration fields selecting exactly the planned IK
// solution among all in-limit solutions of that pose.
inline RoundTrip check_round_trip(const redmill::testing::ReadProgram& program,
                                  const StoredPlan& plan, const robot::Robot& robot,
                                  ProgramFormat format) {
  RoundTrip r;
  const bool krl = format == ProgramFormat::kKrl;
  const std::string pose_prefix = krl ? "XP" : "p";
  const std::string joint_prefix = krl ? "XJ" : "j";
  // Tool and workpiece frames as the controller reads them.
  const Eigen::Isometry3d tool = program.tool.isometry_m();
  const Eigen::Isometry3d workpiece = program.workpiece.isometry_m();
  EXPECT_LT((tool.translation() - robot.tool.translation()).norm() * 1e3, 1e-6);
  EXPECT_LT(quaternion_distance(Eigen::Quaterniond(tool.linear()),
                                Eigen::Quaterniond(robot.tool.linear())),
            1e-9);
  EXPECT_LT((workpiece.translation() - robot.workpiece.translation()).norm() * 1e3, 1e-6);
  EXPECT_LT(quaternion_distance(Eigen::Quaterniond(workpiece.linear()),
                                Eigen::Quaterniond(robot.workpiece.linear())),
            1e-9);
  EXPECT_EQ(program.moves.size(), plan.points.size());
  for (std::size_t i = 0; i < plan.points.size() && i < program.moves.size(); ++i) {
    const PlannedPoint& point = plan.points[i];
    const std::string id = std::to_string(point.id);
    const auto& move = program.moves[i];
    const bool joint_move = move.kind == "MoveAbsJ" || move.kind == "PTP";
    EXPECT_EQ(move.target, (joint_move ? joint_prefix : pose_prefix) + id);
    if (i == 0) {
      EXPECT_TRUE(joint_move) << "the first move must be a joint move";
    }
    if (joint_move) {
      const auto it = program.joint_targets_deg.find(joint_prefix + id);
      EXPECT_NE(it, program.joint_targets_deg.end()) << "no joint target " << id;
      if (it != program.joint_targets_deg.end()) {
        for (int j = 0; j < 6; ++j) {
          r.max_joint_target_error_deg = std::max(r.max_joint_target_error_deg,
                                                  std::abs(it->second[j] - point.q_rad[j] / kDeg));
        }
      }
    }
    const auto it = program.targets.find(pose_prefix + id);
    EXPECT_NE(it, program.targets.end()) << "no pose target for point " << id;
    if (it == program.targets.end()) continue;
    ++r.targets;
    const auto& target = it->second;
    // The pose: FK of the planned joints.
    const Eigen::Isometry3d fk = robot::forward_kinematics(robot, point.q_rad);
    const Eigen::Isometry3d pose = workpiece * target.pose.isometry_m();
    r.max_position_error_mm =
        std::max(r.max_position_error_mm, (pose.translation() - fk.translation()).norm() * 1e3);
    Eigen::Quaterniond written = target.pose.orientation;
    if (!krl) {
      EXPECT_NEAR(target.quaternion_norm, 1.0, 1e-9) << "point " << id;
      EXPECT_GE(written.w(), 0.0) << "point " << id;
    }
    r.max_quaternion_error =
        std::max(r.max_quaternion_error,
                 quaternion_distance(Eigen::Quaterniond(workpiece.linear()) * written,
                                     Eigen::Quaterniond(fk.linear())));
    // The configuration fields as exported must be the ones of the planned joints...
    std::vector<int> planned_fields;
    if (krl) {
      const auto c = kuka_status_turn(robot, point.q_rad);
      planned_fields = {c.status, c.turn};
    } else {
      const auto c = abb_confdata(robot, point.q_rad);
      planned_fields = {c.cf1, c.cf4, c.cf6, c.cfx};
    }
    EXPECT_EQ(target.configuration, planned_fields) << "point " << id;
    // ... and select exactly the planned joints among every in-limit IK solution of the pose.
    const auto ik = robot::inverse_kinematics(robot, pose);
    int matches = 0;
    bool planned_found = false;
    for (const auto& solution : ik.solutions) {
      if (!solution.in_limits) continue;
      std::vector<int> fields;
      if (krl) {
        const auto c = kuka_status_turn(robot, solution.q);
        fields = {c.status, c.turn};
      } else {
        const auto c = abb_confdata(robot, solution.q);
        fields = {c.cf1, c.cf4, c.cf6, c.cfx};
      }
      if (fields != target.configuration) continue;
      ++matches;
      const double error = (solution.q - point.q_rad).cwiseAbs().maxCoeff() / kDeg;
      if (error < 1e-3) {
        planned_found = true;
        r.max_joint_error_deg = std::max(r.max_joint_error_deg, error);
      }
    }
    // KUKA's Turn holds signs only: where an axis range holds q and q +- 360 deg with the same
    // sign, the exporter reports the point as ambiguous, and the planned joints are among them.
    const bool ambiguous = krl && ambiguous_turn(robot, point.q_rad);
    if (ambiguous) {
      ++r.ambiguous;
      EXPECT_EQ(matches, 2) << "point " << id;
      EXPECT_TRUE(planned_found) << "point " << id;
    } else {
      EXPECT_EQ(matches, 1) << "point " << id << ": " << matches
                            << " in-limit IK solutions carry the exported configuration";
      EXPECT_TRUE(planned_found) << "point " << id << ": the matching solution is not the plan's";
    }
  }
  return r;
}

inline redmill::testing::ReadProgram read_back(const ExportedProgram& program,
                                               ProgramFormat format) {
  if (format == ProgramFormat::kKrl) {
    return redmill::testing::read_krl(slurp(program.files.at(0).path),
                                      slurp(program.files.at(1).path));
  }
  return redmill::testing::read_rapid(slurp(program.files.at(0).path));
}

}  // namespace redmill::robotprog::testing
