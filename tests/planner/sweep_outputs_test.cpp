// What gamma_sweep.csv and summary.json say of the dynamics sweep (docs/interface.md, `redmill
// optimize`): the `interpolated` column marks the nodes the adaptive_stride shortcut interpolated,
// and summary.json's `sweep` counts agree with the rows, on the synthetic paper cell's
// ground-truth dynamics.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cellsim/paper_cell.hpp"
#include "modal/constants.hpp"
#include "planner/gamma_planner.hpp"
#include "planner/plan_io.hpp"
#include "planner/planner_models.hpp"
#include "tests/planner/paper_cut.hpp"

namespace redmill::planner {
namespace {

// 25 points 1 mm apart along +x through the measured region.
std::vector<ClPoint> straight_path() {
  std::vector<ClPoint> path;
  for (int i = 0; i < 25; ++i) {
    ClPoint point;
    point.id = i + 1;
    point.position_m = Eigen::Vector3d(880.0 + i, -60.0, 121.2) / 1000.0;
    path.push_back(point);
  }
  return path;
}

struct SweepRows {
  int rows = 0;
  int interpolated = 0;      // interpolated = true
  int not_false = 0;         // interpolated neither true nor false
  int with_rho = 0;          // a spectral radius written
  int interpolated_rho = 0;  // interpolated rows with a spectral radius
};

SweepRows read_sweep(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::istringstream names(line);
  for (std::string name; std::getline(names, name, ',');) header.push_back(name);
  const auto column = [&header](const std::string& name) {
    for (std::size_t c = 0; c < header.size(); ++c) {
      if (header[c] == name) return static_cast<int>(c);
    }
    ADD_FAILURE() << "gamma_sweep.csv has no column " << name;
    return -1;
  };
  const int interpolated = column("interpolated");
  const int rho = column("spectral_radius");
  SweepRows result;
  if (interpolated < 0 || rho < 0) return result;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    EXPECT_EQ(cells.size(), header.size()) << line;
    if (cells.size() != header.size()) continue;
    ++result.rows;
    const bool is_interpolated = cells[interpolated] == "true";
    result.interpolated += is_interpolated ? 1 : 0;
    result.not_false += !is_interpolated && cells[interpolated] != "false" ? 1 : 0;
    result.with_rho += cells[rho].empty() ? 0 : 1;
    result.interpolated_rho += is_interpolated && !cells[rho].empty() ? 1 : 0;
  }
  return result;
}

struct Outputs {
  GammaPlan plan;
  SweepRows rows;
  nlohmann::json sweep;
};

Outputs plan_and_write(int adaptive_stride) {
  const cellsim::PaperCell cell = cellsim::paper_cell();
  PlannerInputs inputs;
  inputs.robot = &cell.robot;
  inputs.path = straight_path();
  inputs.job = testing::paper_cut(1.0);
  inputs.modes = [&cell](const robot::JointVector& q) -> Expected<stability::ToolTipModes> {
    const auto truth = cellsim::ground_truth_modes(cell, q);
    return stability::ToolTipModes{truth.x, truth.y};
  };
  inputs.response = dynamic_response_evaluator();
  GammaSearchOptions options;
  options.threads = 2;
  options.gamma_step_rad = 15.0 * kPi / 180.0;  // 7 gamma values, -45..45 deg
  options.adaptive_stride = adaptive_stride;
  Outputs out;
  auto plan = plan_gamma(inputs, options);
  EXPECT_TRUE(plan) << plan.error().message;
  if (!plan) return out;
  out.plan = std::move(*plan);
  out.rows = read_sweep(gamma_sweep_csv(out.plan, out.plan.path));
  const auto summary = nlohmann::json::parse(summary_json(out.plan, out.plan.path, options));
  EXPECT_TRUE(summary.contains("sweep")) << summary.dump();
  if (summary.contains("sweep")) out.sweep = summary["sweep"];
  return out;
}

long long count(const nlohmann::json& sweep, const char* key) {
  EXPECT_TRUE(sweep.contains(key) && sweep[key].is_number_integer()) << key << ": " << sweep;
  return sweep.contains(key) && sweep[key].is_number_integer() ? sweep[key].get<long long>() : -1;
}

TEST(SweepOutputs, WithoutShortcutsNoNodeIsInterpolatedAndEveryRhoWasEvaluated) {
  const Outputs full = plan_and_write(1);
  ASSERT_TRUE(full.plan.success) << full.plan.message;
  EXPECT_EQ(full.rows.rows, 25 * 7);
  EXPECT_EQ(full.rows.interpolated, 0);
  EXPECT_EQ(full.rows.not_false, 0);
  EXPECT_EQ(count(full.sweep, "nodes_interpolated"), 0);
  EXPECT_GT(full.rows.with_rho, 0);
  EXPECT_EQ(count(full.sweep, "nodes_evaluated"), full.rows.with_rho);
  // Without reuse every evaluated node is a solve of its own.
  EXPECT_EQ(count(full.sweep, "sdm_solves"), full.rows.with_rho);
  EXPECT_EQ(count(full.sweep, "sdm_reused"), 0);
  EXPECT_EQ(count(full.sweep, "sdm_warm_started"), 0);
  EXPECT_GT(count(full.sweep, "krylov_vectors"), 0);
}

TEST(SweepOutputs, WithTheAdaptiveStrideTheInterpolatedRowsAreTheSummarysCount) {
  const Outputs full = plan_and_write(1);
  const Outputs adaptive = plan_and_write(4);
  ASSERT_TRUE(adaptive.plan.success) << adaptive.plan.message;
  EXPECT_EQ(adaptive.rows.rows, full.rows.rows);
  EXPECT_EQ(adaptive.rows.not_false, 0);
  EXPECT_GT(adaptive.rows.interpolated, 0);
  EXPECT_EQ(count(adaptive.sweep, "nodes_interpolated"), adaptive.rows.interpolated);
  // An interpolated node has a spectral radius, and the nodes with dynamics are the same as in
  // the full sweep: evaluated + interpolated.
  EXPECT_EQ(adaptive.rows.interpolated_rho, adaptive.rows.interpolated);
  EXPECT_EQ(adaptive.rows.with_rho, full.rows.with_rho);
  EXPECT_EQ(count(adaptive.sweep, "nodes_evaluated") + count(adaptive.sweep, "nodes_interpolated"),
            full.rows.with_rho);
  EXPECT_LT(count(adaptive.sweep, "sdm_solves"), count(full.sweep, "sdm_solves"));
}

}  // namespace
}  // namespace redmill::planner
