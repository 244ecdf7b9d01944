#include "planner/gamma_planner.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "cellsim/paper_cell.hpp"
#include "modal/constants.hpp"
#include "planner/plan_io.hpp"
#include "stability/forced_response.hpp"
#include "tests/planner/paper_cut.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::planner {
namespace {
double rad(double deg) { return deg * kPi / 180.0; }

using redmill::testing::paper_cut;

std::vector<ClPoint> cell_path(const cellsim::PaperCell& cell, int count) {
  std::vector<ClPoint> path;
  for (int i = 0; i < count && i < static_cast<int>(cell.points.size()); ++i) {
    ClPoint point;
    point.id = cell.points[i].id;
    point.position_m = cell.points[i].position_m;
    point.axis = Eigen::Vector3d::UnitZ();
    path.push_back(point);
  }
  return path;
}

// A test objective independent of the DRI module: the peak-to-valley of the steady forced
// response in the surface-normal direction (µm), stored as dri_um and as the selected index dri.
ResponseEvaluatorFactory peak_to_valley_response() {
  return [] {
    return [](const stability::MillingJob& job) -> Expected<ResponseMetrics> {
      auto steady = stability::forced_response(job);
      if (!steady) return tl::unexpected(steady.error());
      const auto y = steady->displacement_m.row(1);
      ResponseMetrics metrics;
      metrics.dri_um = (y.maxCoeff() - y.minCoeff()) * 1e6;
      metrics.dri = metrics.dri_um;
      metrics.ra_um = metrics.dri_um / 4.0;
      return metrics;
    };
  };
}

PlannerInputs cell_inputs(const cellsim::PaperCell& cell, int points, double depth_mm = 1.0) {
  PlannerInputs inputs;
  inputs.robot = &cell.robot;
  inputs.path = cell_path(cell, points);
  inputs.job = paper_cut(depth_mm);
  inputs.modes = [&cell](const robot::JointVector& q) -> Expected<stability::ToolTipModes> {
    const auto truth = cellsim::ground_truth_modes(cell, q);
    return stability::ToolTipModes{truth.x, truth.y};
  };
  inputs.response = peak_to_valley_response();
  return inputs;
}

TEST(ToolFrame, AxisIsThirdColumnAndGammaTurnsAboutIt) {
  ClPoint point;
  point.position_m = {0.9, -0.1, 0.12};
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.2, 0.9).normalized();
  point.axis = axis;
  for (double gamma : {-0.7, 0.0, 0.4}) {
    const auto frame = robot::tool_frame(point, gamma);
    EXPECT_LT((frame.linear().col(2) - axis).norm(), 1e-14);
    EXPECT_LT((frame.translation() - point.position_m).norm(), 1e-15);
    EXPECT_LT((frame.linear().transpose() * frame.linear() - Eigen::Matrix3d::Identity()).norm(),
              1e-14);
    // Gamma is the rotation about the tool axis relative to gamma = 0.
    const Eigen::Matrix3d relative =
        robot::tool_frame(point, 0.0).linear().transpose() * frame.linear();
    const Eigen::AngleAxisd turn(relative);
    EXPECT_NEAR(std::abs(turn.angle()), std::abs(gamma), 1e-12);
  }
  // Vertical axis: R = Rz(gamma), as the paper cell's targets.
  point.axis = Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LT((robot::tool_frame(point, 0.3).linear() - rz).norm(), 1e-15);
}

TEST(GammaSearchOptions, GridAndValidation) {
  GammaSearchOptions options;
  const auto grid = options.gamma_grid();
  ASSERT_EQ(grid.size(), 19u);
  EXPECT_DOUBLE_EQ(grid.front(), rad(-45));
  EXPECT_EQ(grid[9], 0.0);
  EXPECT_NEAR(grid.back(), rad(45), 1e-12);
  EXPECT_TRUE(options.check());
  options.gamma_step_rad = 0.0;
  const auto bad = options.check();
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("gamma.step_deg"), std::string::npos);
  options = {};
  options.gamma_max_rad = rad(-50);
  EXPECT_NE(options.check().error().message.find("gamma.max_deg"), std::string::npos);
}

// Kinematics only (dynamics ignored): every gamma of the paper's range is feasible on the cell's
// branch, the branch tracking agrees with the cell's own continuous branch, and the smoothed plan
// never jumps a joint by more than the bound.
TEST(GammaPlanner, KinematicsOnlyPlanRespectsTheJumpBound) {
  const auto cell = cellsim::paper_cell();
  PlannerInputs inputs = cell_inputs(cell, 15);
  GammaSearchOptions options;
  options.dynamics = false;
  options.max_joint_jump_rad = rad(12.0);
  const auto plan = plan_gamma(inputs, options);
  ASSERT_TRUE(plan) << plan.error().message;
  ASSERT_TRUE(plan->success) << plan->message;
  for (std::size_t p = 0; p < plan->candidates.size(); ++p) {
    const auto expected = cellsim::joint_path(cell, cell.points[p], plan->gammas_rad);
    ASSERT_TRUE(expected) << expected.error().message;
    for (std::size_t g = 0; g < plan->gammas_rad.size(); ++g) {
      const auto& c = plan->candidates[p][g];
      ASSERT_TRUE(c.feasible()) << "point " << p << " gamma " << g << " " << to_string(c.reason);
      EXPECT_LT((c.q - (*expected)[g]).cwiseAbs().maxCoeff(), 1e-9) << p << " " << g;
      // The solution reaches the target.
      const auto pose = robot::forward_kinematics(cell.robot, c.q);
      const auto target = robot::tool_frame(inputs.path[p], c.gamma_rad);
      EXPECT_LT((pose.matrix() - target.matrix()).norm(), 1e-9);
    }
  }
  double largest = 0.0;
  for (std::size_t p = 1; p < plan->points.size(); ++p) {
    const auto& a = plan->candidates[p - 1][plan->points[p - 1].chosen].q;
    const auto& b = plan->candidates[p][plan->points[p].chosen].q;
    const double jump = (a - b).cwiseAbs().maxCoeff();
    EXPECT_DOUBLE_EQ(jump, plan->points[p].joint_jump_rad);
    EXPECT_LE(jump, options.max_joint_jump_rad);
    largest = std::max(largest, jump);
  }
  EXPECT_GT(largest, 0.0);
  // A bound below the smallest possible jump between points 5 and 6 (100 mm apart) blocks it.
  double smallest = 1e9;
  for (const auto& a : plan->candidates[4]) {
    for (const auto& b : plan->candidates[5]) {
      smallest = std::min(smallest, (a.q - b.q).cwiseAbs().maxCoeff());
    }
  }
  options.max_joint_jump_rad = 0.9 * smallest;
  const auto blocked = plan_gamma(inputs, options);
  ASSERT_TRUE(blocked);
  EXPECT_FALSE(blocked->success);
  EXPECT_NE(blocked->message.find("between point 5 and point 6"), std::string::npos)
      << blocked->message;
}

TEST(GammaPlanner, NodeChunksCoverThePathInOrder) {
  for (int points : {0, 1, 5, 16, 17, 100}) {
    for (int size : {1, 3, 16, 200}) {
      const auto chunks = node_chunks(points, size);
      int next = 0;
      for (const auto& chunk : chunks) {
        EXPECT_EQ(chunk.begin, next);
        EXPECT_GT(chunk.end, chunk.begin);
        EXPECT_LE(chunk.end - chunk.begin, size);
        next = chunk.end;
      }
      EXPECT_EQ(next, points) << points << " points, chunks of " << size;
    }
  }
}

// The sweep's results do not depend on the thread count or on how the points are chunked.
TEST(GammaPlanner, SweepIsIndependentOfThreadsAndChunks) {
  const auto cell = cellsim::paper_cell();
  PlannerInputs inputs = cell_inputs(cell, 3);
  GammaSearchOptions options;
  options.gamma_step_rad = rad(15.0);
  options.threads = 1;
  options.chunk_points = 1;
  const auto serial = plan_gamma(inputs, options);
  options.threads = 2;
  options.chunk_points = 2;
  const auto parallel = plan_gamma(inputs, options);
  ASSERT_TRUE(serial && parallel);
  ASSERT_TRUE(serial->success && parallel->success);
  for (std::size_t p = 0; p < serial->candidates.size(); ++p) {
    EXPECT_EQ(serial->points[p].chosen, parallel->points[p].chosen);
    for (std::size_t g = 0; g < serial->candidates[p].size(); ++g) {
      const auto& a = serial->candidates[p][g];
      const auto& b = parallel->candidates[p][g];
      EXPECT_EQ(a.reason, b.reason);
      if (std::isfinite(a.spectral_radius)) {
        EXPECT_EQ(a.spectral_radius, b.spectral_radius);
      }
      if (std::isfinite(a.objective)) {
        EXPECT_EQ(a.objective, b.objective);
      }
    }
  }
}

// End to end on the synthetic cell's ground-truth dynamics at the paper's cut: per-point plan =
// argmin of the objective over the stable, feasible gamma of the sweep; stable <=> rho < 1; the
// spectral radius agrees with an independent SDM run; the smoothed plan keeps the bound.
TEST(GammaPlanner, PerPointPlanIsTheSweepOptimumAmongStableGammas) {
  const auto cell = cellsim::paper_cell();
  PlannerInputs inputs = cell_inputs(cell, 3);
  GammaSearchOptions options;
  options.smooth = false;
  options.gamma_step_rad = rad(10.0);
  options.threads = 2;
  int calls = 0;
  const auto plan = plan_gamma(inputs, options, [&](const Progress& progress) {
    ++calls;
    EXPECT_LE(progress.done, progress.total);
    return true;
  });
  ASSERT_TRUE(plan) << plan.error().message;
  ASSERT_TRUE(plan->success) << plan->message;
  EXPECT_GT(calls, 0);
  int stable = 0, unstable = 0;
  for (std::size_t p = 0; p < plan->candidates.size(); ++p) {
    const auto& row = plan->candidates[p];
    int best = -1;
    for (std::size_t g = 0; g < row.size(); ++g) {
      const auto& c = row[g];
      ASSERT_TRUE(std::isfinite(c.spectral_radius));
      EXPECT_EQ(c.stable, c.spectral_radius < 1.0);
      if (c.stable) {
        ++stable;
        EXPECT_TRUE(c.feasible());
        EXPECT_GT(c.objective, 0.0);
      } else {
        ++unstable;
        EXPECT_EQ(c.reason, Constraint::kUnstable);
      }
      if (c.feasible() && (best < 0 || c.objective < row[best].objective)) best = g;
    }
    ASSERT_GE(best, 0);
    EXPECT_EQ(plan->points[p].chosen, best) << "point " << p;
  }
  // The recipe's cell: at the paper's cut, some gamma are stable and some are not.
  EXPECT_GT(stable, 0);
  EXPECT_GT(unstable, 0);
  // Independent check of a few spectral radii with the dense reference eigen solver.
  stability::SdmOptions dense;
  dense.eigen_solver = stability::SdmEigenSolver::kDense;
  dense.steps = 60;
  for (int g : {0, 4, 8}) {
    const auto& c = plan->candidates[1][g];
    stability::MillingJob job = inputs.job;
    const auto truth = cellsim::ground_truth_modes(cell, c.q);
    job.modes = {truth.x, truth.y};
    const auto reference = stability::sdm_stability(job, dense);
    ASSERT_TRUE(reference);
    EXPECT_NEAR(reference->spectral_radius, c.spectral_radius, 0.02 * c.spectral_radius);
  }
}

TEST(GammaPlanner, InfeasibleRangeNamesTheConstraintOfEveryGamma) {
  auto cell = cellsim::paper_cell();
  // Joint 4 confined to a narrow band: only some gamma keep it; a deep cut makes those unstable.
  PlannerInputs inputs = cell_inputs(cell, 1, 8.0);
  GammaSearchOptions options;
  options.gamma_step_rad = rad(15.0);
  options.dynamics = false;
  const auto free_plan = plan_gamma(inputs, options);
  ASSERT_TRUE(free_plan && free_plan->success);
  const double q4_mid = free_plan->candidates[0][3].q[3];  // gamma = 0
  robot::Robot narrow = cell.robot;
  narrow.lower[3] = q4_mid - rad(20.0);
  narrow.upper[3] = q4_mid + rad(20.0);
  inputs.robot = &narrow;
  options.dynamics = true;
  const auto plan = plan_gamma(inputs, options);
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_FALSE(plan->success);
  const std::string& message = plan->message;
  EXPECT_NE(message.find("point 1: no feasible gamma"), std::string::npos) << message;
  int limits = 0, unstable = 0;
  for (const auto& c : plan->candidates[0]) {
    std::ostringstream entry;
    entry << std::round(c.gamma_rad * 180.0 / kPi) << " deg " << to_string(c.reason);
    EXPECT_NE(message.find(entry.str()), std::string::npos) << entry.str() << " in " << message;
    limits += c.reason == Constraint::kJointLimits;
    unstable += c.reason == Constraint::kUnstable;
  }
  EXPECT_GT(limits, 0);
  EXPECT_GT(unstable, 0);
  EXPECT_EQ(limits + unstable, static_cast<int>(plan->candidates[0].size()));
  EXPECT_EQ(plan->points[0].removed[static_cast<int>(Constraint::kJointLimits)], limits);

  // A point out of reach: every gamma "unreachable".
  inputs.robot = &cell.robot;
  inputs.path[0].position_m = {5.0, 0.0, 0.1};
  const auto far = plan_gamma(inputs, options);
  ASSERT_TRUE(far);
  EXPECT_FALSE(far->success);
  for (const auto& c : far->candidates[0]) EXPECT_EQ(c.reason, Constraint::kUnreachable);
  EXPECT_NE(far->message.find("0 deg unreachable"), std::string::npos) << far->message;
}

TEST(PlanIo, WritesTheContractColumns) {
  const auto cell = cellsim::paper_cell();
  PlannerInputs inputs = cell_inputs(cell, 2);
  GammaSearchOptions options;
  options.gamma_step_rad = rad(15.0);
  options.threads = 1;
  const auto plan = plan_gamma(inputs, options);
  ASSERT_TRUE(plan && plan->success) << (plan ? plan->message : plan.error().message);
  testing::TemporaryFolder folder;
  ASSERT_TRUE(write_plan_outputs(folder.path(), *plan, inputs.path, options));
  auto read = [&](const std::string& name) {
    std::ifstream in(folder / name);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  const std::string sweep = read("gamma_sweep.csv");
  EXPECT_EQ(sweep.rfind("point_id,gamma_deg,feasible,reason,spectral_radius,stable,dri_um,q1_deg,"
                        "q2_deg,q3_deg,q4_deg,q5_deg,q6_deg",
                        0),
            0u);
  EXPECT_EQ(std::count(sweep.begin(), sweep.end(), '\n'), 1 + 2 * 7);
  const std::string plan_text = read("plan.csv");
  EXPECT_EQ(plan_text.rfind("point_id,gamma_deg,dri_um,spectral_radius,q1_deg,q2_deg,q3_deg,"
                            "q4_deg,q5_deg,q6_deg",
                            0),
            0u);
  EXPECT_EQ(std::count(plan_text.begin(), plan_text.end(), '\n'), 3);
  const std::string summary = read("summary.json");
  EXPECT_NE(summary.find("\"improvement_over_gamma0_percent\""), std::string::npos);
  EXPECT_NE(summary.find("\"active_constraints\""), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(folder / "result.h5"));
}

}  // namespace
}  // namespace redmill::planner
