// Regret of the gamma plan against the synthetic cell's dense ground truth (issue 17 part 5,
// tests/planner/plan_regret.hpp; docs/optimizer.md "Regret against the ground truth"), per
// campaign and map method, as a table:
//   135  the bundled campaign (datasets/paper_cell/campaign.h5, processed in process), or the
//        same 15 points x gamma -40..40 by 10 simulated with --cell-model when that differs
//   45   the 15 points x gamma {-40, 0, 40}
//   18   6 points (1, 4, 7, 10, 13, 15 of the path) x gamma {-40, 0, 40}
//   18s1..3  18 postures drawn from the 135 (seeds 1, 2, 3; >= 5 points, >= 3 gamma, gamma -40
//        and 40 among them)
//   18r  18 postures drawn from the 135 (seed 1; >= 5 points, >= 3 gamma; gamma at most 30)
//   d8, d12, d16, d20  `campaign design` from nothing: 8 maximin postures, then rounds of 4
//        designed around what was measured (maximin)
//   v12, v16, v20  the same 8 maximin postures (d8), then rounds of 4 by the variance design on
//        the auto map of what was measured (`campaign design --map M --job J`)
// Every campaign is simulated on the cell (cellsim), processed as `campaign process` does and
// mapped by each method: idw_paper (power 1, all samples), idw_cv (the cross-validated IDW
// candidate), gp, auto (optimize's default). The plan is the demo's (15 points fed along +y_base
// as the slots of slots.apt, or along base x with --feed x; gamma -45..45 by 5, Table 2's cut,
// default options: smoothed, 32 draws for a GP map, P(stable) >= 0.95, extrapolation margin).
//   build/bench/redmill_regret_bench [--cell-model diagonal|oriented] [--feed x|y] [--threads N]
//       [--only CAMPAIGN] [--detail CAMPAIGN]    (CAMPAIGN: 135, 45, 18, 18s, 18r, d, v = the
//                                                 maximin and variance designs)
// --detail prints, per point, the plan of the auto map against the truth.
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "modal/campaign_io.hpp"
#include "tests/planner/plan_regret.hpp"

namespace {

using namespace redmill;
using testing::RegretMap;

struct Row {
  std::string campaign;
  int postures = 0;
  std::vector<testing::RegretRun> runs;  // per method
  std::string auto_choice;
  double far_distance_deg = 0.0;  // the auto map's (automatic) far distance
  int margin_refused = 0;         // nodes of the auto plan made infeasible by the margin
};

[[noreturn]] void die(const std::string& message) {
  std::fprintf(stderr, "redmill_regret_bench: %s\n", message.c_str());
  std::exit(2);
}

template <class T>
T need(Expected<T> value, const std::string& what) {
  if (!value) die(what + ": " + value.error().message);
  return std::move(*value);
}

}  // namespace

int main(int argc, char** argv) {
  std::optional<cellsim::CellModel> model;
  int threads = 2;
  std::string detail;  // a campaign whose per-point plan to print (auto map)
  std::string only;    // run this campaign only
  Eigen::Vector3d feed = testing::demo_feed();
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--cell-model" && (value == "diagonal" || value == "oriented")) {
      model = value == "oriented" ? cellsim::CellModel::kOriented : cellsim::CellModel::kDiagonal;
    } else if (key == "--feed" && (value == "x" || value == "y")) {
      feed = value == "x" ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    } else if (key == "--only") {
      only = value;
    } else if (key == "--detail") {
      detail = value;
    } else if (key == "--threads") {
      threads = std::atoi(value.c_str());
    } else {
      die("usage: redmill_regret_bench [--cell-model diagonal|oriented] [--feed x|y] [--threads "
          "N] [--only CAMPAIGN] [--detail CAMPAIGN]");
    }
  }
  const std::string bundled = std::string(REDMILL_SOURCE_DIR) + "/datasets/paper_cell/campaign.h5";
  Campaign campaign = need(read_campaign(bundled), bundled);
  cellsim::PaperCell cell = testing::cell_of(campaign);
  const bool simulate_full = model && *model != cell.dynamics.model;
  if (model) cell.dynamics.model = *model;
  const planner::GammaSearchOptions options = testing::demo_options(cell, threads);
  const planner::GammaPlan truth =
      need(testing::truth_sweep(cell, testing::truth_inputs(cell, feed), options), "truth");
  std::printf("cell model %s, feed along base %s; truth: %zu points x %zu gamma\n",
              cellsim::to_string(cell.dynamics.model), feed.x() != 0.0 ? "x" : "y",
              truth.candidates.size(), truth.gammas_rad.size());

  // What smoothing alone costs: the smoothed plan on the true modes.
  {
    auto smoothed = need(planner::plan_gamma(testing::truth_inputs(cell, feed),
                                             [&] {
                                               auto o = options;
                                               o.uncertainty_draws = 0;
                                               return o;
                                             }()),
                         "truth plan");
    const auto r = need(testing::plan_regret(smoothed, truth, true), "truth plan");
    std::printf("smoothed plan on the true modes: regret %.3f %% (%d of %d points at the best)\n",
                100 * r.regret, r.exact_picks, r.points);
  }

  const std::vector<RegretMap> methods = {RegretMap::kIdwPaper, RegretMap::kIdwCv, RegretMap::kGp,
                                          RegretMap::kAuto};
  std::vector<Row> rows;
  auto add = [&](const std::string& name, const testing::ProcessedCampaign& processed) {
    Row row;
    row.campaign = name;
    row.postures = static_cast<int>(processed.samples.size());
    for (RegretMap method : methods) {
      const idw::PostureMap map =
          need(testing::campaign_map(processed, method), name + " " + to_string(method));
      if (method == RegretMap::kAuto) {
        row.auto_choice = testing::chosen_method(map);
        row.far_distance_deg = rad_to_deg(map.far_distance_rad());
      }
      row.runs.push_back(need(testing::map_regret(cell, map, options, truth, feed),
                              name + " " + to_string(method)));
      if (method == RegretMap::kAuto) row.margin_refused = row.runs.back().margin_refused_nodes;
      if (name == detail && method == RegretMap::kAuto) {
        std::printf("%s, auto (%s):\n%s", name.c_str(), row.auto_choice.c_str(),
                    testing::regret_detail(row.runs.back().plan, truth).c_str());
      }
    }
    std::fprintf(stderr, "%s done\n", name.c_str());
    rows.push_back(std::move(row));
  };

  const auto full = testing::grid_postures({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14},
                                           {-40, -30, -20, -10, 0, 10, 20, 30, 40});
  auto want = [&only](const std::string& name) { return only.empty() || only == name; };
  if (!want("135")) {
  } else if (simulate_full) {
    add("135", need(testing::simulate_campaign(
                        cell, need(testing::requested_postures(cell, full), "postures")),
                    "135"));
  } else {
    add("135", need(testing::process_for_map(campaign), bundled));
  }
  if (want("45"))
    add("45", need(testing::simulate_campaign(
                       cell, need(testing::requested_postures(
                                      cell, testing::grid_postures(
                                                {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14},
                                                {-40, 0, 40})),
                                  "postures")),
                   "45"));
  if (want("18"))
    add("18",
        need(testing::simulate_campaign(
                 cell, need(testing::requested_postures(
                                cell, testing::grid_postures({0, 3, 6, 9, 12, 14}, {-40, 0, 40})),
                            "postures")),
             "18"));
  for (int seed : {1, 2, 3}) {
    if (!want("18s")) break;
    const std::string name = "18s" + std::to_string(seed);
    add(name, need(testing::simulate_campaign(
                       cell, need(testing::requested_postures(
                                      cell, testing::random_postures(seed, 18, 5, 3, true)),
                                  "postures")),
                   name));
  }
  if (want("18r"))
    add("18r",
        need(testing::simulate_campaign(cell, need(testing::requested_postures(
                                                       cell, testing::random_postures(1, 18, 5, 3)),
                                                   "postures")),
             "18r"));

  // Design rounds: 8 maximin postures from nothing, then 4 more per round around those measured
  // (maximin), or by the variance design on the auto map of those measured.
  for (const auto kind : {testing::DesignRounds::kMaximin, testing::DesignRounds::kVariance}) {
    const bool variance = kind == testing::DesignRounds::kVariance;
    if (!only.empty() && only != (variance ? "v" : "d")) continue;
    const auto rounds =
        need(testing::design_rounds(cell, options, kind, {8, 4, 4, 4}, feed), "design");
    for (std::size_t r = variance ? 1 : 0; r < rounds.size(); ++r) {
      add((variance ? "v" : "d") + std::to_string(rounds[r].postures), rounds[r]);
    }
  }

  std::printf(
      "\nregret %% of each point's best gamma (of the smoothed path in brackets); '!n': n "
      "points planned at a truly unstable gamma or at none\n");
  std::printf("%-8s %8s", "campaign", "postures");
  for (RegretMap m : methods) std::printf(" %16s", to_string(m));
  std::printf("  auto chose  far distance  margin-refused nodes (auto)\n");
  for (const auto& row : rows) {
    std::printf("%-8s %8d", row.campaign.c_str(), row.postures);
    for (const auto& run : row.runs) {
      const int lost = run.per_point.unstable_picks + run.per_point.no_pick;
      char text[64];
      std::snprintf(text, sizeof text, "%.2f (%.2f)%s", 100 * run.per_point.regret,
                    100 * run.smoothed.regret,
                    lost > 0 ? ("!" + std::to_string(lost)).c_str() : "");
      std::printf(" %16s", text);
    }
    std::printf("  %-10s  %.1f deg  %d\n", row.auto_choice.c_str(), row.far_distance_deg,
                row.margin_refused);
  }
  return 0;
}
