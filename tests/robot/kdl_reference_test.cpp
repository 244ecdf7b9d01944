// FK and Jacobian against Orocos KDL itself, with KDL chains built here from the bundled URDFs
// (urdfdom parses them; no redmill code is involved in building the reference).
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "robot/opw_robot.hpp"
#include "robot/robot_io.hpp"
#include "tests/robot/robot_test_support.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::robot {
namespace {

const std::map<std::string, std::string>& urdf_files() {
  static const std::map<std::string, std::string> files{
      {"abb_irb2400", "irb2400_kinematics.urdf"},
      {"abb_irb6640_185_280", "irb6640_185_280_kinematics.urdf"},
      {"kuka_kr6r700sixx", "kr6r700sixx_kinematics.urdf"}};
  return files;
}

std::string urdf_path(const std::string& name) {
  return testing::robot_dir(name) + "/" + urdf_files().at(name);
}

// base_link -> tool0 as a KDL chain.
KDL::Chain kdl_chain(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text.str());
  EXPECT_TRUE(model) << path;
  std::vector<urdf::JointConstSharedPtr> joints;
  for (auto link = model->getLink("tool0"); link && link->parent_joint; link = link->getParent()) {
    joints.insert(joints.begin(), link->parent_joint);
  }
  KDL::Chain chain;
  for (const auto& j : joints) {
    const urdf::Pose& o = j->parent_to_joint_origin_transform;
    double x, y, z, w;
    o.rotation.getQuaternion(x, y, z, w);
    const KDL::Frame origin(KDL::Rotation::Quaternion(x, y, z, w),
                            KDL::Vector(o.position.x, o.position.y, o.position.z));
    if (j->type == urdf::Joint::FIXED) {
      chain.addSegment(KDL::Segment(j->child_link_name, KDL::Joint(KDL::Joint::None), origin));
    } else {
      const KDL::Vector axis(j->axis.x, j->axis.y, j->axis.z);
      chain.addSegment(KDL::Segment(
          j->child_link_name, KDL::Joint(j->name, origin.p, origin.M * axis, KDL::Joint::RotAxis),
          origin));
    }
  }
  EXPECT_EQ(chain.getNrOfJoints(), 6u);
  return chain;
}

TEST(KdlReference, ForwardKinematicsAndJacobianAgreeWithKdl) {
  const unsigned seed = redmill::testing::test_seed(5);
  const int count = redmill::testing::test_count(300);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-3.2, 3.2);
  for (const std::string& name : testing::bundled_robots()) {
    const Robot robot = testing::load_bundled(name);
    KDL::Chain chain = kdl_chain(urdf_path(name));
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::ChainJntToJacSolver jac(chain);
    double worst_pose = 0.0;
    double worst_jac = 0.0;
    for (int n = 0; n < count; ++n) {
      JointVector q;
      for (int i = 0; i < 6; ++i) q[i] = angle(rng);
      KDL::JntArray kq(6);
      for (int i = 0; i < 6; ++i) kq(static_cast<unsigned>(i)) = q[i];
      KDL::Frame frame;
      ASSERT_GE(fk.JntToCart(kq, frame), 0);
      const Eigen::Isometry3d pose = forward_kinematics(robot, q);
      for (int r = 0; r < 3; ++r) {
        worst_pose = std::max(worst_pose, std::abs(pose(r, 3) - frame.p(r)));
        for (int c = 0; c < 3; ++c) {
          worst_pose = std::max(worst_pose, std::abs(pose(r, c) - frame.M(r, c)));
        }
      }
      KDL::Jacobian kj(6);
      ASSERT_GE(jac.JntToJac(kq, kj), 0);
      const Jacobian j = geometric_jacobian(robot, q, /*at_flange=*/true);
      worst_jac = std::max(worst_jac, (j - kj.data).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst_pose, 1e-9) << name << " seed " << seed;
    EXPECT_LT(worst_jac, 1e-9) << name << " seed " << seed;
    RecordProperty(name + "_kdl_fk_max_abs_error", testing::sci(worst_pose));
    RecordProperty(name + "_kdl_jacobian_max_abs_error", testing::sci(worst_jac));
  }
}

TEST(KdlReference, IkBranchesRoundTripThroughKdl) {
  std::mt19937 rng(redmill::testing::test_seed(9));
  for (const std::string& name : testing::bundled_robots()) {
    const Robot robot = testing::load_bundled(name);
    KDL::Chain chain = kdl_chain(urdf_path(name));
    KDL::ChainFkSolverPos_recursive fk(chain);
    for (int n = 0; n < 50; ++n) {
      JointVector q;
      for (int i = 0; i < 6; ++i) {
        q[i] = std::uniform_real_distribution<double>(std::max(robot.lower[i], -3.0),
                                                      std::min(robot.upper[i], 3.0))(rng);
      }
      const Eigen::Isometry3d pose = forward_kinematics(robot, q);
      const IkResult ik = inverse_kinematics(robot, pose);
      ASSERT_TRUE(ik.feasible()) << ik.reason;
      for (const IkSolution& s : ik.solutions) {
        KDL::JntArray kq(6);
        for (int i = 0; i < 6; ++i) kq(static_cast<unsigned>(i)) = s.q[i];
        KDL::Frame frame;
        fk.JntToCart(kq, frame);
        for (int r = 0; r < 3; ++r) {
          EXPECT_NEAR(frame.p(r), pose(r, 3), 1e-9) << name;
          for (int c = 0; c < 3; ++c) EXPECT_NEAR(frame.M(r, c), pose(r, c), 1e-9) << name;
        }
      }
    }
  }
}

TEST(UrdfRobot, DerivedOpwParametersMatchThePublishedOnes) {
  for (const std::string& name : testing::bundled_robots()) {
    const Robot toml = testing::load_bundled(name);
    auto urdf = read_robot(urdf_path(name));
    ASSERT_TRUE(urdf) << urdf.error().message;
    // The parameters may differ by an equivalent choice of signs / offsets; the kinematics may
    // not: FK, and for these robots the parameters themselves.
    EXPECT_NEAR(urdf->opw.a1, toml.opw.a1, 1e-12) << name;
    EXPECT_NEAR(urdf->opw.a2, toml.opw.a2, 1e-12) << name;
    EXPECT_NEAR(urdf->opw.b, toml.opw.b, 1e-12) << name;
    EXPECT_NEAR(urdf->opw.c1, toml.opw.c1, 1e-12) << name;
    EXPECT_NEAR(urdf->opw.c2, toml.opw.c2, 1e-12) << name;
    EXPECT_NEAR(urdf->opw.c3, toml.opw.c3, 1e-12) << name;
    EXPECT_NEAR(urdf->opw.c4, toml.opw.c4, 1e-12) << name;
    for (std::size_t i = 0; i < 6; ++i) {
      EXPECT_EQ(urdf->opw.signs[i], toml.opw.signs[i]) << name << " joint " << i + 1;
      EXPECT_NEAR(wrap_angle(urdf->opw.offsets[i] - toml.opw.offsets[i]), 0.0, 1e-12)
          << name << " joint " << i + 1;
    }
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(urdf->lower[i], toml.lower[i], 1e-9) << name;
      EXPECT_NEAR(urdf->upper[i], toml.upper[i], 1e-9) << name;
    }
    // The reference poses.
    for (const auto& row : testing::read_reference(name)) {
      JointVector q;
      for (int i = 0; i < 6; ++i) q[i] = row[static_cast<std::size_t>(i)];
      const Eigen::Isometry3d pose = forward_kinematics(*urdf, q);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 4; ++c) {
          EXPECT_NEAR(pose(r, c), row[static_cast<std::size_t>(6 + 4 * r + c)], 1e-9) << name;
        }
      }
    }
  }
}

std::string irb2400_with(const std::string& from, const std::string& to) {
  std::ifstream in(urdf_path("abb_irb2400"));
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const auto at = xml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  xml.replace(at, from.size(), to);
  return xml;
}

TEST(UrdfRobot, NonOrthoParallelChainsAreRejectedWithTheReason) {
  // Wrist axes 4 and 5 no longer meet: joint_5 moved 20 mm sideways.
  auto offset_wrist = parse_robot_urdf(irb2400_with(R"(<origin rpy="0 0 0" xyz="0.497 0 0" />)",
                                                    R"(<origin rpy="0 0 0" xyz="0.497 0.02 0" />)"),
                                       "offset.urdf");
  ASSERT_FALSE(offset_wrist);
  EXPECT_NE(offset_wrist.error().message.find("not an ortho-parallel"), std::string::npos);
  EXPECT_NE(offset_wrist.error().message.find("do not intersect"), std::string::npos)
      << offset_wrist.error().message;
  EXPECT_NE(offset_wrist.error().message.find("offset.urdf"), std::string::npos);
  // Axis 3 tilted: no longer parallel to axis 2.
  auto tilted = parse_robot_urdf(irb2400_with(R"(<origin rpy="0 0 0" xyz="0 0 0.705" />)",
                                              R"(<origin rpy="0.05 0 0" xyz="0 0 0.705" />)"),
                                 "tilted.urdf");
  ASSERT_FALSE(tilted);
  EXPECT_NE(tilted.error().message.find("not parallel"), std::string::npos)
      << tilted.error().message;
  // Not a URDF at all.
  auto garbage = parse_robot_urdf("<robot name=\"x\"><link name=", "garbage.urdf");
  ASSERT_FALSE(garbage);
  EXPECT_NE(garbage.error().message.find("garbage.urdf"), std::string::npos);
}

TEST(UrdfRobot, ToolFrameRotatedAboutTheFlangeGoesIntoTheTool) {
  // tool0 turned 30 deg about its own z and shifted along it: still OPW, with the residual in
  // `tool`, and FK equal to the chain.
  auto robot = parse_robot_urdf(
      irb2400_with(R"(<origin rpy="0 1.57079632679 0" xyz="0 0 0" />)",
                   R"(<origin rpy="0.5235987756 1.57079632679 0" xyz="0.02 0 0" />)"),
      "turned.urdf");
  ASSERT_TRUE(robot) << robot.error().message;
  EXPECT_NEAR(robot->opw.c4, 0.085 + 0.02, 1e-12);
}

}  // namespace
}  // namespace redmill::robot
