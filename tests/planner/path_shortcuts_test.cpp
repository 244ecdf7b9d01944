// The path shortcuts of the dynamics sweep (warm-started eigen-solves, step-matrix reuse,
// adaptive evaluation; docs/optimizer.md "Cheaper nodes along a path") against the full
// evaluation on the synthetic paper cell's ground-truth dynamics: the same gamma plan, the same
// reasons, spectral radius and DRI within the stated tolerances; and their SDM building blocks.
#include <cmath>

#include <gtest/gtest.h>

#include "cellsim/paper_cell.hpp"
#include "modal/constants.hpp"
#include "planner/gamma_planner.hpp"
#include "planner/planner_models.hpp"
#include "stability/sdm.hpp"
#include "tests/planner/paper_cut.hpp"

namespace redmill::planner {
namespace {

using redmill::testing::paper_cut;

// 35 points 1 mm apart along +x, then 29 along +y: a corner where the cutting frame turns by 90
// deg, away from the adaptive sweep's regular anchors (every 4 or 8 points), where no
// interpolation may reach across.
std::vector<ClPoint> corner_path() {
  std::vector<ClPoint> path;
  for (int i = 0; i < 64; ++i) {
    ClPoint point;
    point.id = i + 1;
    const double x_mm = 870.0 + std::min(i, 34);
    const double y_mm = -80.0 + std::max(0, i - 34);
    point.position_m = Eigen::Vector3d(x_mm, y_mm, 121.2) / 1000.0;
    path.push_back(point);
  }
  return path;
}

struct Cell {
  cellsim::PaperCell cell = cellsim::paper_cell();
  PlannerInputs inputs;
  Cell() {
    inputs.robot = &cell.robot;
    inputs.path = corner_path();
    inputs.job = paper_cut(1.0);
    inputs.modes = [this](const robot::JointVector& q) -> Expected<stability::ToolTipModes> {
      const auto truth = cellsim::ground_truth_modes(cell, q);
      return stability::ToolTipModes{truth.x, truth.y};
    };
    inputs.response = dynamic_response_evaluator();
  }
};

GammaPlan plan(const Cell& cell, const GammaSearchOptions& options) {
  auto result = plan_gamma(cell.inputs, options);
  EXPECT_TRUE(result);
  if (!result) return {};
  EXPECT_TRUE(result->success) << result->message;
  return *result;
}

// The plan's gamma sequence and every node's reason are the full evaluation's; rho and dri
// within the tolerances. Returns the number of nodes with dynamics compared.
int expect_matches(const GammaPlan& full, const GammaPlan& fast, double rho_tolerance,
                   double dri_relative_tolerance, const char* what) {
  int compared = 0;
  EXPECT_EQ(full.points.size(), fast.points.size()) << what;
  if (full.points.size() != fast.points.size()) return 0;
  for (std::size_t p = 0; p < full.points.size(); ++p) {
    EXPECT_EQ(full.points[p].chosen, fast.points[p].chosen) << what << ", point " << p + 1;
    for (std::size_t g = 0; g < full.candidates[p].size(); ++g) {
      const auto& a = full.candidates[p][g];
      const auto& b = fast.candidates[p][g];
      EXPECT_EQ(a.reason, b.reason) << what << ", point " << p + 1 << ", gamma " << g;
      if (std::isfinite(a.spectral_radius)) {
        ++compared;
        EXPECT_NEAR(b.spectral_radius, a.spectral_radius, rho_tolerance)
            << what << ", point " << p + 1 << ", gamma " << g;
      }
      if (a.has_response && b.has_response) {
        EXPECT_NEAR(b.response.dri, a.response.dri, dri_relative_tolerance * a.response.dri)
            << what << ", point " << p + 1 << ", gamma " << g;
      }
    }
  }
  return compared;
}

TEST(PathShortcuts, EachShortcutMatchesTheFullEvaluation) {
  const Cell cell;
  GammaSearchOptions full;
  full.threads = 2;
  full.gamma_step_rad = 10.0 * kPi / 180.0;  // 10 gamma values, -45..45 deg
  const GammaPlan reference = plan(cell, full);
  ASSERT_TRUE(reference.success);
  const long long nodes = reference.sweep.nodes_evaluated;
  ASSERT_GT(nodes, 500);
  EXPECT_EQ(reference.sweep.krylov_vectors, 24 * reference.sweep.sdm_solves);  // no warm start

  GammaSearchOptions warm = full;
  warm.sdm.warm_start = true;
  const GammaPlan warmed = plan(cell, warm);
  // The same converged value (Krylov tolerance 1e-9 relative), from fewer Arnoldi vectors.
  EXPECT_GT(expect_matches(reference, warmed, 1e-7, 1e-12, "warm start"), 500);
  EXPECT_GT(warmed.sweep.sdm_warm_started, nodes / 2);
  EXPECT_LT(warmed.sweep.krylov_vectors, reference.sweep.krylov_vectors * 4 / 5);

  GammaSearchOptions reuse = full;
  reuse.sdm.reuse_tolerance = 1e-4;
  const GammaPlan reused = plan(cell, reuse);
  // docs/interface.md: up to about 50 x the tolerance on rho; the DRI is not touched.
  expect_matches(reference, reused, 50 * 1e-4, 1e-12, "step-matrix reuse");
  EXPECT_GT(reused.sweep.sdm_reused, nodes / 10);

  GammaSearchOptions adaptive = full;
  adaptive.adaptive_stride = 8;
  const GammaPlan interpolated = plan(cell, adaptive);
  expect_matches(reference, interpolated, adaptive.adaptive_rho_tolerance,
                 adaptive.adaptive_dri_tolerance, "adaptive");
  EXPECT_GT(interpolated.sweep.nodes_interpolated, nodes / 3);
  EXPECT_EQ(interpolated.sweep.nodes_interpolated + interpolated.sweep.nodes_evaluated, nodes);

  GammaSearchOptions all = adaptive;
  all.sdm.warm_start = true;
  all.sdm.reuse_tolerance = 1e-4;
  const GammaPlan fastest = plan(cell, all);
  expect_matches(reference, fastest, adaptive.adaptive_rho_tolerance + 50 * 1e-4,
                 adaptive.adaptive_dri_tolerance, "all shortcuts");
}

// Everything a node borrows stays in its chunk: the same bits for any thread count.
TEST(PathShortcuts, ResultsDoNotDependOnThreads) {
  const Cell cell;
  GammaSearchOptions options;
  options.gamma_step_rad = 15.0 * kPi / 180.0;
  options.sdm.warm_start = true;
  options.sdm.reuse_tolerance = 1e-4;
  options.adaptive_stride = 4;
  options.chunk_points = 8;
  options.threads = 1;
  const GammaPlan serial = plan(cell, options);
  options.threads = 2;
  const GammaPlan parallel = plan(cell, options);
  ASSERT_EQ(serial.points.size(), parallel.points.size());
  EXPECT_EQ(serial.sweep.sdm_solves, parallel.sweep.sdm_solves);
  EXPECT_EQ(serial.sweep.nodes_interpolated, parallel.sweep.nodes_interpolated);
  for (std::size_t p = 0; p < serial.points.size(); ++p) {
    EXPECT_EQ(serial.points[p].chosen, parallel.points[p].chosen);
    for (std::size_t g = 0; g < serial.candidates[p].size(); ++g) {
      const auto& a = serial.candidates[p][g];
      const auto& b = parallel.candidates[p][g];
      EXPECT_EQ(a.reason, b.reason);
      EXPECT_EQ(a.interpolated, b.interpolated);
      if (std::isfinite(a.spectral_radius)) {
        EXPECT_EQ(a.spectral_radius, b.spectral_radius);
      }
      if (std::isfinite(a.objective)) {
        EXPECT_EQ(a.objective, b.objective);
      }
    }
  }
}

stability::MillingJob two_mode_job(double frequency_scale) {
  stability::MillingJob job = paper_cut(0.5);
  job.modes.x = {mode_from_stiffness(600.0 * frequency_scale, 0.04, 2.0e6)};
  job.modes.y = {mode_from_stiffness(650.0 * frequency_scale, 0.04, 2.4e6)};
  return job;
}

TEST(SdmWorkspace, StepMatricesReusedOnlyWithinTheToleranceAndUntilRestart) {
  stability::SdmOptions options;
  options.reuse_tolerance = 1e-3;
  stability::SdmWorkspace workspace;
  const auto first = stability::sdm_stability(two_mode_job(1.0), options, workspace);
  ASSERT_TRUE(first);
  ASSERT_GT(std::abs(first->spectral_radius - 1.0), options.reuse_rho_margin);
  EXPECT_FALSE(first->reused);
  const auto near = stability::sdm_stability(two_mode_job(1.0 + 5e-4), options, workspace);
  ASSERT_TRUE(near);
  EXPECT_TRUE(near->reused);
  EXPECT_EQ(near->spectral_radius, first->spectral_radius);
  const auto far = stability::sdm_stability(two_mode_job(1.0 + 5e-3), options, workspace);
  ASSERT_TRUE(far);
  EXPECT_FALSE(far->reused);
  const auto cold = stability::sdm_stability(two_mode_job(1.0 + 5e-3), stability::SdmOptions{});
  ASSERT_TRUE(cold);
  EXPECT_EQ(far->spectral_radius, cold->spectral_radius);  // rebuilt: the full computation
  workspace.restart();
  const auto again = stability::sdm_stability(two_mode_job(1.0 + 5e-3), options, workspace);
  ASSERT_TRUE(again);
  EXPECT_FALSE(again->reused);
}

TEST(SdmWorkspace, WarmStartConvergesToTheColdValueWithFewerVectors) {
  stability::SdmOptions options;
  options.warm_start = true;
  stability::SdmWorkspace workspace;
  ASSERT_TRUE(stability::sdm_stability(two_mode_job(1.0), options, workspace));
  const auto warm = stability::sdm_stability(two_mode_job(1.0 + 1e-3), options, workspace);
  const auto cold = stability::sdm_stability(two_mode_job(1.0 + 1e-3), stability::SdmOptions{});
  ASSERT_TRUE(warm && cold);
  EXPECT_TRUE(warm->warm_started);
  EXPECT_FALSE(cold->warm_started);
  EXPECT_NEAR(warm->spectral_radius, cold->spectral_radius, 1e-8 * cold->spectral_radius);
  EXPECT_LT(warm->krylov_dimension, cold->krylov_dimension);
  workspace.restart();
  const auto fresh = stability::sdm_stability(two_mode_job(1.0 + 1e-3), options, workspace);
  ASSERT_TRUE(fresh);
  EXPECT_FALSE(fresh->warm_started);
  EXPECT_EQ(fresh->spectral_radius, cold->spectral_radius);
}

}  // namespace
}  // namespace redmill::planner
