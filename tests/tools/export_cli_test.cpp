// `redmill export` as a user runs it: a plan folder in, RAPID / KRL / CSV out; bad input gives one
// line on stderr, exit code 2, and no output file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/robotprog/program_reader.hpp"
#include "tests/support/test_support.hpp"
#include "tests/tools/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using redmill::testing::datasets_dir;
using redmill::testing::ProgramRun;
using redmill::testing::run_redmill;
using redmill::testing::slurp;
using redmill::testing::TemporaryFolder;
using redmill::testing::write_file;

std::string robot_toml(const std::string& name) {
  return (datasets_dir() / "robots" / name / "robot.toml").string();
}

// A plan.csv as `redmill optimize` writes it, for the IRB 2400.
const char* kPlan =
    "point_id,gamma_deg,dri_um,spectral_radius,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg,"
    "objective,joint_jump_deg,per_point_best_gamma_deg\n"
    "1,0,,,-5,20,10,30,40,50,0,0,0\n"
    "2,0,,,5,21,9,31,41,52,0,2,0\n"
    "3,0,,,95,22,8,-92,-42,-265,0,2,0\n";

void expect_one_line_error(const ProgramRun& r, const std::string& word) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(word), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(ExportCli, WritesEveryFormat) {
  TemporaryFolder tmp;
  fs::create_directory(tmp / "plan");
  write_file(tmp / "plan" / "plan.csv", kPlan);
  const std::string robot = robot_toml("abb_irb2400");
  ProgramRun r =
      run_redmill(tmp.path(), {"export", "--plan", "plan", "--format", "rapid", "--out", "cut.mod",
                               "--robot", robot, "--feed-mm-per-s", "20", "--zone", "z1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("3 points"), std::string::npos) << r.out;
  const auto rapid = redmill::testing::read_rapid(slurp(tmp / "cut.mod"));
  EXPECT_EQ(rapid.name, "cut");
  ASSERT_EQ(rapid.moves.size(), 3u);
  EXPECT_EQ(rapid.moves[0].kind, "MoveAbsJ");
  EXPECT_EQ(rapid.moves[1].kind, "MoveL");
  EXPECT_EQ(rapid.moves[1].speed, "v20");
  EXPECT_EQ(rapid.moves[1].zone, "z1");
  EXPECT_EQ(rapid.moves[2].zone, "fine");  // the last move stops
  // Point 3: axes 1, 4, 6 in quadrants 1, -2, -3 and axis 5 negative (cfx bit 0).
  EXPECT_EQ(rapid.targets.at("p3").configuration, (std::vector<int>{1, -2, -3, 1}));

  r = run_redmill(tmp.path(), {"export", "--plan", "plan", "--format", "krl", "--out", "cut.src",
                               "--robot", robot, "--feed-mm-per-s", "20"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto krl = redmill::testing::read_krl(slurp(tmp / "cut.src"), slurp(tmp / "cut.dat"));
  ASSERT_EQ(krl.moves.size(), 3u);
  EXPECT_EQ(krl.moves[0].kind, "PTP");
  EXPECT_EQ(krl.moves[1].velocity_m_per_s, 0.02);
  // Point 3: A4, A5, A6 negative (T bits 3, 4, 5); wrist in front of the arm, A5 < 0 (S 2 + 4).
  EXPECT_EQ(krl.targets.at("XP3").configuration, (std::vector<int>{6, 8 + 16 + 32}));

  r = run_redmill(tmp.path(), {"export", "--plan", "plan/plan.csv", "--format", "csv", "--out",
                               "cut.csv", "--robot", robot, "--feed-mm-per-s", "20"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = slurp(tmp / "cut.csv");
  EXPECT_EQ(csv.rfind("point_id,gamma_deg,move,x_mm,y_mm,z_mm,i,j,k,qw,qx,qy,qz,q1_deg", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
}

TEST(ExportCli, BadInputIsOneLineExitTwoAndNothingWritten) {
  TemporaryFolder tmp;
  fs::create_directory(tmp / "plan");
  write_file(tmp / "plan" / "plan.csv", kPlan);
  const std::string robot = robot_toml("abb_irb2400");
  const std::vector<std::string> base{
      "export", "--plan", "plan", "--out", "x.mod", "--robot", robot, "--feed-mm-per-s", "20"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  expect_one_line_error(run_redmill(tmp.path(), with({"--format", "gcode"})), "--format");
  expect_one_line_error(run_redmill(tmp.path(), with({"--format", "rapid", "--zone", "z3"})), "z3");
  expect_one_line_error(run_redmill(tmp.path(), {"export", "--plan", "nowhere", "--format", "rapid",
                                                 "--out", "x.mod"}),
                        "nowhere");
  expect_one_line_error(
      run_redmill(tmp.path(), {"export", "--plan", "plan", "--format", "rapid", "--out",
                               "missing/x.mod", "--robot", robot, "--feed-mm-per-s", "20"}),
      "missing/x.mod");
  // A non-finite value and an infeasible point, each named.
  fs::create_directory(tmp / "nan");
  std::string text = kPlan;
  text.replace(text.find("95,22"), 2, "nan");
  write_file(tmp / "nan" / "plan.csv", text);
  expect_one_line_error(run_redmill(tmp.path(), {"export", "--plan", "nan", "--format", "rapid",
                                                 "--out", "x.mod", "--robot", robot}),
                        "point 3");
  fs::create_directory(tmp / "gap");
  text = kPlan;
  text.replace(text.find("21,9"), 2, "");
  write_file(tmp / "gap" / "plan.csv", text);
  expect_one_line_error(run_redmill(tmp.path(), {"export", "--plan", "gap", "--format", "krl",
                                                 "--out", "x.src", "--robot", robot}),
                        "point 2");
  // A plan that records another robot.
  write_file(tmp / "plan" / "summary.json",
             R"({"robot": {"name": "KUKA KR 6 R700 sixx", "fingerprint": "0123456789abcdef"}})");
  expect_one_line_error(run_redmill(tmp.path(), with({"--format", "rapid"})), "not the robot");
  for (const char* name : {"x.mod", "x.src", "x.dat", "missing"}) {
    EXPECT_FALSE(fs::exists(tmp / name)) << name << " written";
  }
}

// A kinematics-only job ([gamma] dynamics = false) needs no map or campaign; its plan records
// the robot, so the export needs no --robot.
TEST(ExportCli, KinematicsOnlyPlanOfTheKukaExportsToKrl) {
  TemporaryFolder tmp;
  std::string path = "x_mm,y_mm,z_mm,i,j,k\n";
  for (int k = 0; k < 8; ++k) {
    const double phi = (-30.0 + 12.0 * k) * 3.14159265358979323846 / 180.0;
    path += std::to_string(450.0 * std::cos(phi)) + "," + std::to_string(450.0 * std::sin(phi)) +
            ",150,0,0,-1\n";
  }
  write_file(tmp / "path.csv", path);
  write_file(tmp / "job.toml", "robot = \"" + robot_toml("kuka_kr6r700sixx") + "\"\n" + R"(
[tool]
teeth = 2
diameter_mm = 6.0
[material]
kt_n_per_mm2 = 1661.8
kr_n_per_mm2 = 1240.8
[cut]
milling = "slot"
radial_depth_mm = 6.0
spindle_rpm = 6000
axial_depth_mm = 1.0
feed_per_tooth_mm = 0.05
[path]
cl_file = "path.csv"
[gamma]
min_deg = -30
max_deg = 30
step_deg = 15
dynamics = false
)");
  ProgramRun r = run_redmill(tmp.path(), {"optimize", "--job", "job.toml", "--out", "out"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  r = run_redmill(tmp.path(), {"export", "--plan", "out", "--format", "krl", "--out", "kin.src"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // the KR 6's Status and Turn single out every planned solution
  const auto krl = redmill::testing::read_krl(slurp(tmp / "kin.src"), slurp(tmp / "kin.dat"));
  ASSERT_EQ(krl.moves.size(), 8u);
  EXPECT_EQ(krl.targets.size(), 8u);
  EXPECT_DOUBLE_EQ(krl.moves[1].velocity_m_per_s, 0.01);  // 2 x 0.05 mm x 6000 rpm / 60
  // The same job with dynamics on and no map is refused.
  std::string job = slurp(tmp / "job.toml");
  job.replace(job.find("dynamics = false"), 16, "dynamics = true");
  write_file(tmp / "job2.toml", job);
  expect_one_line_error(
      run_redmill(tmp.path(), {"optimize", "--job", "job2.toml", "--out", "out2"}),
      "map / campaign");
}

}  // namespace
