// Regret of the gamma plan (each point's lowest-objective feasible gamma of the plan made with the
// default settings) against the synthetic cell's dense ground
// truth (issue 17, tests/planner/plan_regret.hpp): the full bundled campaign, campaigns of 18
// postures over >= 5 points and >= 3 gamma, and a campaign of 20 postures chosen by `campaign
// design`. Every campaign is simulated on the cell model of the bundled campaign (diagonal or
// oriented, read from the file), processed as `campaign process` does and mapped as `optimize`
// maps a campaign (map_method = "auto"); the truth is computed here, nothing is stored.
#include <gtest/gtest.h>

#include <cstdio>

#include "modal/campaign_io.hpp"
#include "tests/planner/plan_regret.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::planner {
namespace {

using testing::PlanRegret;

constexpr double kMaxRegret = 0.01;  // the bound

struct Bundled {
  Campaign campaign;
  cellsim::PaperCell cell;
  GammaSearchOptions options;
  GammaPlan truth;
};

const Bundled& bundled() {
  static const Bundled b = [] {
    Bundled out;
    auto campaign = read_campaign(testing::datasets_dir() / "paper_cell" / "campaign.h5");
    EXPECT_TRUE(campaign.has_value()) << campaign.error().message;
    out.campaign = std::move(*campaign);
    out.cell = testing::cell_of(out.campaign);
    out.options = testing::demo_options(out.cell);
    auto truth = testing::truth_sweep(out.cell, testing::truth_inputs(out.cell), out.options);
    EXPECT_TRUE(truth.has_value()) << truth.error().message;
    out.truth = std::move(*truth);
    return out;
  }();
  return b;
}

// The auto map of `processed`, its plan with the default options and its regret.
testing::RegretRun auto_regret(const testing::ProcessedCampaign& processed,
                               const std::string& name) {
  const Bundled& b = bundled();
  auto map = testing::campaign_map(processed, testing::RegretMap::kAuto);
  EXPECT_TRUE(map.has_value()) << name << ": " << map.error().message;
  if (!map) return {};
  auto run = testing::map_regret(b.cell, *map, b.options, b.truth);
  EXPECT_TRUE(run.has_value()) << name << ": " << run.error().message;
  if (!run) return {};
  // The map's decision: each point's lowest-objective feasible gamma of the default plan. The
  // smoothed path trades objective for joint continuity even on the true modes (printed).
  const PlanRegret& r = run->per_point;
  std::printf(
      "%s (%s cell, %zu postures, map %s, far distance %.1f deg): regret %.3f %% (smoothed path "
      "%.3f %%), worst point %d at %.2f %%, %d of %d points at the true best, %d truly unstable "
      "picks, %d extrapolated and %d low-probability nodes (%d by the extrapolation margin), %d "
      "low-confidence points\n",
      name.c_str(), cellsim::to_string(b.cell.dynamics.model), processed.samples.size(),
      testing::chosen_method(*map).c_str(), rad_to_deg(map->far_distance_rad()), 100 * r.regret,
      100 * run->smoothed.regret, r.worst_point, 100 * r.worst_point_regret, r.exact_picks,
      r.points, r.unstable_picks, run->extrapolated_nodes, run->low_probability_nodes,
      run->margin_refused_nodes, run->plan.low_confidence_points);
  EXPECT_EQ(r.points, static_cast<int>(b.truth.candidates.size())) << name;
  EXPECT_EQ(r.unstable_picks, 0) << name;
  EXPECT_EQ(run->smoothed.unstable_picks, 0) << name;
  EXPECT_EQ(r.no_pick, 0) << name;
  EXPECT_LE(r.regret, kMaxRegret) << name << "\n" << testing::regret_detail(run->plan, b.truth);
  return *run;
}

TEST(PlanRegret, TheTruthPlannedOnItselfHasNoRegretAndThePapersIdwOnEighteenPosturesHasMuch) {
  const Bundled& b = bundled();
  ASSERT_EQ(b.truth.candidates.size(), 15u);
  GammaSearchOptions per_point = b.options;
  per_point.smooth = false;
  auto same = plan_gamma(testing::truth_inputs(b.cell), per_point);
  ASSERT_TRUE(same.has_value());
  auto r = testing::plan_regret(*same, b.truth, false);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->regret, 0.0);
  EXPECT_EQ(r->exact_picks, 15);
  EXPECT_EQ(r->points_without_stable_truth, 0);
  // A plan that picks a truly unstable gamma at a point loses that point's whole best.
  GammaPlan wrong = *same;
  int unstable = -1;
  for (std::size_t g = 0; g < b.truth.candidates[0].size(); ++g) {
    if (b.truth.candidates[0][g].reason == Constraint::kUnstable) unstable = static_cast<int>(g);
  }
  if (unstable >= 0) {
    wrong.points[0].chosen = unstable;
    wrong.points[0].per_point_best = unstable;
    auto w = testing::plan_regret(wrong, b.truth, false);
    ASSERT_TRUE(w.has_value());
    EXPECT_EQ(w->unstable_picks, 1);
    EXPECT_DOUBLE_EQ(w->worst_point_regret, 1.0);
    EXPECT_GT(w->regret, 0.5 / 15);
  }
  // The measure tells maps apart: the paper's IDW on 6 points x gamma {-40, 0, 40} picks the
  // sampled gammas.
  auto postures = testing::requested_postures(
      b.cell, testing::grid_postures({0, 3, 6, 9, 12, 14}, {-40, 0, 40}));
  ASSERT_TRUE(postures.has_value()) << postures.error().message;
  auto processed = testing::simulate_campaign(b.cell, *postures);
  ASSERT_TRUE(processed.has_value()) << processed.error().message;
  auto map = testing::campaign_map(*processed, testing::RegretMap::kIdwPaper);
  ASSERT_TRUE(map.has_value());
  auto run = testing::map_regret(b.cell, *map, b.options, b.truth);
  ASSERT_TRUE(run.has_value()) << run.error().message;
  std::printf("paper IDW, 18 postures: regret %.2f %%\n", 100 * run->per_point.regret);
  EXPECT_GT(run->per_point.regret, 0.05);
}

TEST(PlanRegret, FullBundledCampaign) {
  Campaign campaign = bundled().campaign;
  auto processed = testing::process_for_map(campaign);
  ASSERT_TRUE(processed.has_value()) << processed.error().message;
  EXPECT_EQ(processed->failed_fits, 0);
  EXPECT_EQ(processed->samples.size(), campaign.postures.size());
  auto_regret(*processed, "bundled campaign");
}

TEST(PlanRegret, EighteenPosturesOverFivePointsAndThreeGammas) {
  const Bundled& b = bundled();
  std::vector<std::pair<std::string, std::vector<testing::GridPosture>>> campaigns = {
      {"6 points x {-40, 0, 40}", testing::grid_postures({0, 3, 6, 9, 12, 14}, {-40, 0, 40})}};
  // Random ones whose gammas reach both ends of the grid. Seed 1 was a limit with the feed along
  // base x (no sample above 20 deg at points 5, 10 and 15, whose best gamma was 45 deg there:
  // 13.7 %); with the demo's feed along +y the best gamma is 10-20 deg everywhere.
  for (std::uint64_t seed : {1, 2, 3}) {
    campaigns.push_back({"random 18 spanning gamma, seed " + std::to_string(seed),
                         testing::random_postures(seed, 18, 5, 3, true)});
  }
  for (const auto& [name, grid] : campaigns) {
    auto postures = testing::requested_postures(b.cell, grid);
    ASSERT_TRUE(postures.has_value()) << postures.error().message;
    auto processed = testing::simulate_campaign(b.cell, *postures);
    ASSERT_TRUE(processed.has_value()) << name << ": " << processed.error().message;
    EXPECT_EQ(processed->samples.size(), 18u) << name;
    auto_regret(*processed, name);
  }
}

TEST(PlanRegret, TwentyPosturesByCampaignDesign) {
  const Bundled& b = bundled();
  // 8 maximin postures, then three rounds of 4 around those measured.
  auto rounds =
      testing::design_rounds(b.cell, b.options, testing::DesignRounds::kMaximin, {8, 4, 4, 4});
  ASSERT_TRUE(rounds.has_value()) << rounds.error().message;
  ASSERT_EQ(rounds->back().samples.size(), 20u);
  auto_regret(rounds->back(), "campaign design, 8 + 3 x 4 maximin");
}

TEST(PlanRegret, TwentyPosturesByTheVarianceDesign) {
  const Bundled& b = bundled();
  // The same 8 maximin postures, then three rounds of 4 by the variance design on the map of
  // those measured (`campaign design --map M --job J`).
  auto rounds =
      testing::design_rounds(b.cell, b.options, testing::DesignRounds::kVariance, {8, 4, 4, 4});
  ASSERT_TRUE(rounds.has_value()) << rounds.error().message;
  ASSERT_EQ(rounds->back().samples.size(), 20u);
  auto_regret(rounds->back(), "campaign design, 8 maximin + 3 x 4 variance");
}

}  // namespace
}  // namespace redmill::planner
