#pragma once
// The regret of a gamma plan against the synthetic cell's dense ground truth (issue 17 part 5),
// shared by tests/planner/plan_regret_slow_test.cpp and bench/regret_bench.cpp; docs/optimizer.md
// "Regret against the ground truth".
//
// The truth is the same sweep as the plan (same robot, path, cut, gamma grid, SDM and DRI
// options: plan_gamma) with the cell's TRUE modes at every (point, gamma) node (cellsim, in
// process; the diagonal or the oriented cell model), without draws or a reach check. Per cutting
// point p, with best_p the lowest true objective over the grid's truly stable (feasible) nodes:
//   loss_p = true objective at the planned gamma - best_p      (truly stable planned gamma)
//   loss_p = best_p  (a full loss: 100 % of the point's best)  (planned gamma truly unstable, or
//                                                               the plan found no gamma)
//   regret = sum_p loss_p / sum_p best_p
// Points where the truth has no stable gamma are left out (counted). The planned gamma is the
// plan's per-point best (PointPlan::per_point_best: the map's decision, what the tests bound) or
// its chosen one (PointPlan::chosen: the smoothed path when GammaSearchOptions::smooth, which
// trades objective for joint continuity even on the true modes).
//
// A campaign is simulated and processed as `campaign generate` and `campaign process` do
// (cellsim::generate_paper_campaign, fitting::process_campaign with default options, triaxial on
// the oriented cell so that its shapes are identified) and its map is built as `optimize` builds
// a campaign's (planner::build_campaign_map).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "cellsim/paper_campaign.hpp"
#include "cellsim/paper_cell.hpp"
#include "cellsim/rng.hpp"
#include "fitting/campaign_processing.hpp"
#include "idw/posture_map.hpp"
#include "modal/campaign.hpp"
#include "modal/constants.hpp"
#include "modal/error.hpp"
#include "planner/campaign_design.hpp"
#include "planner/gamma_planner.hpp"
#include "planner/planner_models.hpp"
#include "planner/posture_map_source.hpp"
#include "tests/planner/paper_cut.hpp"

namespace redmill::testing {

// The cell's true tool-tip modes at q, in the convention of the maps built from its campaigns:
// diagonal, the x and y lists of the ground truth; oriented, the modes with base-frame shapes.
inline planner::ModesAtPosture cell_truth_modes(const cellsim::PaperCell& cell) {
  return [cell](const robot::JointVector& q) -> Expected<stability::ToolTipModes> {
    if (cell.dynamics.model == cellsim::CellModel::kOriented) {
      stability::ToolTipModes modes;
      modes.oriented = cellsim::oriented_ground_truth_modes(cell, q);
      return modes;
    }
    const auto truth = cellsim::ground_truth_modes(cell, q);
    return stability::ToolTipModes{truth.x, truth.y};
  };
}

// The paper cell whose model is that of `campaign` (oriented when it holds oriented ground truth).
inline cellsim::PaperCell cell_of(const Campaign& campaign) {
  cellsim::PaperCell cell = cellsim::paper_cell();
  cell.dynamics.model = campaign.oriented_ground_truth.empty() ? cellsim::CellModel::kDiagonal
                                                               : cellsim::CellModel::kOriented;
  return cell;
}

// The demo's feed: the slots of datasets/paper_cell/slots.apt run along +y_base through the
// points. The regret tables also give the feed along base x (the demo's path before slots.apt).
inline Eigen::Vector3d demo_feed() { return Eigen::Vector3d::UnitY(); }

// The 15 points of Table 1, tool axis +z, each a slot fed along `feed` (workpiece frame).
inline std::vector<planner::ClPoint> demo_path(const cellsim::PaperCell& cell,
                                               const Eigen::Vector3d& feed = demo_feed()) {
  std::vector<planner::ClPoint> path;
  for (const auto& point : cell.points) {
    planner::ClPoint cl;
    cl.id = point.id;
    cl.position_m = point.position_m;
    cl.axis = Eigen::Vector3d::UnitZ();
    cl.feed_direction = feed;
    path.push_back(cl);
  }
  return path;
}

// The demo's options: gamma -45..45 by 5 deg, every other setting at its default.
inline planner::GammaSearchOptions demo_options(const cellsim::PaperCell& cell, int threads = 2) {
  planner::GammaSearchOptions options;
  options.gamma_min_rad = cell.gamma_min_rad;
  options.gamma_max_rad = cell.gamma_max_rad;
  options.gamma_step_rad = deg_to_rad(5.0);
  options.threads = threads;
  return options;
}

// Inputs of a plan on `map` with the default uncertainty (draws when the map has variance).
inline planner::PlannerInputs map_plan_inputs(const cellsim::PaperCell& cell,
                                              const idw::PostureMap& map,
                                              const planner::GammaSearchOptions& options,
                                              const Eigen::Vector3d& feed = demo_feed()) {
  planner::PlannerInputs inputs;
  inputs.robot = &cell.robot;
  inputs.path = demo_path(cell, feed);
  inputs.job = paper_cut();
  inputs.modes = planner::modes_from_map(map);
  inputs.reach = planner::reach_from_map(map);
  inputs.response = planner::dynamic_response_evaluator();
  if (options.uncertainty_draws > 0) {
    inputs.mode_draws = planner::mode_draws_from_map(map, options.uncertainty_draws);
  }
  return inputs;
}

// The truth's inputs on the demo path (no map needed).
inline planner::PlannerInputs truth_inputs(const cellsim::PaperCell& cell,
                                           const Eigen::Vector3d& feed = demo_feed()) {
  planner::PlannerInputs inputs;
  inputs.robot = &cell.robot;
  inputs.path = demo_path(cell, feed);
  inputs.job = paper_cut();
  inputs.modes = cell_truth_modes(cell);
  inputs.response = planner::dynamic_response_evaluator();
  return inputs;
}

// The truth sweep of a plan made with `inputs` and `options`: the cell's true modes, no draws,
// no reach check, per-point choice.
inline Expected<planner::GammaPlan> truth_sweep(const cellsim::PaperCell& cell,
                                                const planner::PlannerInputs& inputs,
                                                const planner::GammaSearchOptions& options) {
  planner::PlannerInputs truth = inputs;
  truth.modes = cell_truth_modes(cell);
  truth.reach = {};
  truth.mode_draws = {};
  planner::GammaSearchOptions o = options;
  o.smooth = false;
  o.uncertainty_draws = 0;
  return planner::plan_gamma(truth, o);
}

struct PlanRegret {
  double regret = 0.0;                  // sum of losses / sum of the points' true best
  double worst_point_regret = 0.0;      // loss_p / best_p, largest over the points
  int worst_point = -1;                 // its index into the path
  int points = 0;                       // cutting points counted
  int unstable_picks = 0;               // planned gamma truly unstable (full loss)
  int no_pick = 0;                      // the plan chose nothing where the truth has a stable gamma
  int points_without_stable_truth = 0;  // left out
  int exact_picks = 0;                  // planned gamma = the truth's best
};

// `truth` from truth_sweep of the same inputs. Errors: plans over different grids or postures.
inline Expected<PlanRegret> plan_regret(const planner::GammaPlan& plan,
                                        const planner::GammaPlan& truth, bool smoothed = true) {
  if (plan.candidates.size() != truth.candidates.size() ||
      plan.gammas_rad.size() != truth.gammas_rad.size()) {
    return fail("plan_regret: the plan and the truth are over different points or gamma grids");
  }
  PlanRegret r;
  double loss_sum = 0.0, best_sum = 0.0;
  for (std::size_t p = 0; p < truth.candidates.size(); ++p) {
    const auto& row = truth.candidates[p];
    int best = -1;
    bool cutting = false;
    for (std::size_t g = 0; g < row.size(); ++g) {
      const auto& node = row[g];
      const auto& planned = plan.candidates[p][g];
      if (node.has_q != planned.has_q ||
          (node.has_q && (node.q - planned.q).cwiseAbs().maxCoeff() > 1e-9)) {
        return fail("plan_regret: point " + std::to_string(p) + " gamma index " +
                    std::to_string(g) + ": different postures");
      }
      if (std::isfinite(node.spectral_radius)) cutting = true;
      if (node.feasible() && (best < 0 || node.objective < row[best].objective)) {
        best = static_cast<int>(g);
      }
    }
    if (!cutting) continue;  // a RAPID move: no dynamics
    if (best < 0) {
      ++r.points_without_stable_truth;
      continue;
    }
    ++r.points;
    const double best_objective = row[best].objective;
    const int pick = smoothed ? plan.points[p].chosen : plan.points[p].per_point_best;
    double loss = best_objective;
    if (pick < 0) {
      ++r.no_pick;
    } else if (!row[pick].feasible()) {
      ++r.unstable_picks;
    } else {
      loss = row[pick].objective - best_objective;
      r.exact_picks += pick == best ? 1 : 0;
    }
    loss_sum += loss;
    best_sum += best_objective;
    if (loss / best_objective > r.worst_point_regret || r.worst_point < 0) {
      r.worst_point_regret = loss / best_objective;
      r.worst_point = static_cast<int>(p);
    }
  }
  r.regret = best_sum > 0.0 ? loss_sum / best_sum : 0.0;
  return r;
}

// --- campaigns ------------------------------------------------------------------------------

// (point index into cell.points, gamma) postures of a campaign.
struct GridPosture {
  int point = 0;
  double gamma_deg = 0.0;
};

// The postures as `campaign generate --postures` takes them (joints on the cell's branch).
inline Expected<std::vector<cellsim::RequestedPosture>> requested_postures(
    const cellsim::PaperCell& cell, const std::vector<GridPosture>& postures) {
  std::vector<cellsim::RequestedPosture> out;
  for (const auto& posture : postures) {
    const auto& point = cell.points[static_cast<std::size_t>(posture.point)];
    auto q = cellsim::joint_path(cell, point, {deg_to_rad(posture.gamma_deg)});
    if (!q) return tl::unexpected(q.error());
    out.push_back({point.id, deg_to_rad(posture.gamma_deg), q->front()});
  }
  return out;
}

inline std::vector<cellsim::RequestedPosture> requested_postures(
    const std::vector<planner::DesignedPosture>& design) {
  std::vector<cellsim::RequestedPosture> out;
  for (const auto& p : design) out.push_back({p.point_id, p.gamma_rad, p.q});
  return out;
}

// Every point of `points` at every gamma of `gammas_deg`.
inline std::vector<GridPosture> grid_postures(const std::vector<int>& points,
                                              const std::vector<double>& gammas_deg) {
  std::vector<GridPosture> out;
  for (int p : points) {
    for (double g : gammas_deg) out.push_back({p, g});
  }
  return out;
}

// `count` distinct postures of the 15 points x gamma -40..40 by 10 drawn from `seed`, redrawn
// until they cover at least `min_points` points and `min_gammas` gamma values and, when
// `span_gamma`, both ends of the grid (-40 and 40 deg) somewhere.
inline std::vector<GridPosture> random_postures(std::uint64_t seed, int count, int min_points,
                                                int min_gammas, bool span_gamma = false) {
  cellsim::Rng rng(seed);
  for (;;) {
    std::vector<int> picked;
    while (static_cast<int>(picked.size()) < count) {
      const int node = static_cast<int>(rng.next() % 135);
      if (std::find(picked.begin(), picked.end(), node) == picked.end()) picked.push_back(node);
    }
    std::sort(picked.begin(), picked.end());
    std::vector<GridPosture> out;
    std::vector<int> points, gammas;
    for (int node : picked) {
      out.push_back({node / 9, -40.0 + 10.0 * (node % 9)});
      if (std::find(points.begin(), points.end(), node / 9) == points.end()) {
        points.push_back(node / 9);
      }
      if (std::find(gammas.begin(), gammas.end(), node % 9) == gammas.end()) {
        gammas.push_back(node % 9);
      }
    }
    const bool spans = std::find(gammas.begin(), gammas.end(), 0) != gammas.end() &&
                       std::find(gammas.begin(), gammas.end(), 8) != gammas.end();
    if (static_cast<int>(points.size()) >= min_points &&
        static_cast<int>(gammas.size()) >= min_gammas && (spans || !span_gamma)) {
      return out;
    }
  }
}

// A processed campaign's map inputs: the samples `optimize` would take and the robot record.
struct ProcessedCampaign {
  std::vector<idw::ModalSample> samples;
  idw::MapRobot robot;
  int postures = 0;
  int failed_fits = 0;
  double seconds = 0.0;  // processing
};

// Processes `campaign` in place (unless it holds modes already) and takes its samples.
inline Expected<ProcessedCampaign> process_for_map(Campaign& campaign) {
  ProcessedCampaign out;
  out.postures = static_cast<int>(campaign.postures.size());
  if (campaign.modes.empty()) {
    auto processed = fitting::process_campaign(campaign, fitting::CampaignProcessOptions{});
    if (!processed) return tl::unexpected(processed.error());
    out.failed_fits = static_cast<int>(processed->failures.size());
    out.seconds = processed->seconds;
  }
  auto samples = idw::samples_from_campaign(campaign, false);
  if (!samples) return tl::unexpected(samples.error());
  out.samples = std::move(*samples);
  auto robot = planner::campaign_map_robot(campaign, "campaign");
  if (!robot) return tl::unexpected(robot.error());
  out.robot = *robot;
  return out;
}

// Simulates the postures on the cell (default hits, planted bad hits and noise; triaxial on the
// oriented cell) and processes the campaign.
inline Expected<ProcessedCampaign> simulate_campaign(
    const cellsim::PaperCell& cell, std::vector<cellsim::RequestedPosture> postures,
    std::uint64_t seed = 2024) {
  cellsim::PaperCampaignOptions options;
  options.seed = seed;
  options.postures = std::move(postures);
  options.triaxial = cell.dynamics.model == cellsim::CellModel::kOriented;
  auto generated = cellsim::generate_paper_campaign(cell, options);
  if (!generated) return tl::unexpected(generated.error());
  return process_for_map(generated->campaign);
}

// The map methods of the regret table.
enum class RegretMap { kIdwPaper, kIdwCv, kGp, kAuto };
inline const char* to_string(RegretMap m) {
  switch (m) {
    case RegretMap::kIdwPaper:
      return "idw_paper";
    case RegretMap::kIdwCv:
      return "idw_cv";
    case RegretMap::kGp:
      return "gp";
    case RegretMap::kAuto:
      return "auto";
  }
  return "?";
}

// The map of `campaign` by `method`: "auto" is optimize's default (cross-validated choice);
// idw_cv is the IDW candidate of that choice (its power and neighbour count).
inline Expected<idw::PostureMap> campaign_map(const ProcessedCampaign& campaign, RegretMap method) {
  planner::CampaignMapOptions options;
  if (method == RegretMap::kIdwPaper || method == RegretMap::kGp) {
    options.method = {
        false, method == RegretMap::kGp ? idw::MapMethod::kGaussianProcess : idw::MapMethod::kIdw};
    return planner::build_campaign_map(campaign.samples, options, campaign.robot);
  }
  auto chosen = planner::build_campaign_map(campaign.samples, options, campaign.robot);
  if (!chosen || method == RegretMap::kAuto) return chosen;
  for (const auto& candidate : chosen->record().selection.candidates) {
    if (candidate.name != "idw_cv") continue;
    options.method = {false, idw::MapMethod::kIdw};
    options.map.idw.power = candidate.idw_power;
    options.map.idw.neighbours = candidate.idw_neighbours;
    return planner::build_campaign_map(campaign.samples, options, campaign.robot);
  }
  return fail("campaign_map: the cross-validated choice has no idw_cv candidate");
}

// The name of the method an "auto" map chose ("" for another map).
inline std::string chosen_method(const idw::PostureMap& map) {
  const auto& s = map.record().selection;
  return s.empty() ? std::string() : s.candidates[static_cast<std::size_t>(s.chosen)].name;
}

// One regret figure: the plan on `map` with `options` (the demo's: demo_options) against the
// truth of the same options (truth_sweep of map_plan_inputs).
struct RegretRun {
  PlanRegret smoothed;   // PointPlan::chosen
  PlanRegret per_point;  // PointPlan::per_point_best
  bool uncertainty = false;
  int low_probability_nodes = 0;
  int extrapolated_nodes = 0;
  int margin_refused_nodes = 0;  // made infeasible by the extrapolation margin
  planner::GammaPlan plan;
};

inline Expected<RegretRun> map_regret(const cellsim::PaperCell& cell, const idw::PostureMap& map,
                                      const planner::GammaSearchOptions& options,
                                      const planner::GammaPlan& truth,
                                      const Eigen::Vector3d& feed = demo_feed()) {
  auto plan = planner::plan_gamma(map_plan_inputs(cell, map, options, feed), options);
  if (!plan) return tl::unexpected(plan.error());
  if (!plan->success) return fail("plan: " + plan->message);
  RegretRun run;
  auto smoothed = plan_regret(*plan, truth, true);
  if (!smoothed) return tl::unexpected(smoothed.error());
  run.smoothed = *smoothed;
  run.per_point = *plan_regret(*plan, truth, false);
  run.uncertainty = plan->uncertainty;
  run.low_probability_nodes = plan->low_probability_nodes;
  run.extrapolated_nodes = plan->extrapolated_nodes;
  run.margin_refused_nodes = plan->margin_refused_nodes;
  run.plan = std::move(*plan);
  return run;
}

// Rounds of `campaign design` from nothing: `budgets[0]` maximin postures, then a round of
// budgets[r] more per entry, either maximin around those measured (`campaign design` without a
// map) or by variance on the map `optimize` would build of those measured (`campaign design --map
// M --job J`: the auto map; one without variance gets maximin around its samples, as the command
// does). Each round's postures are simulated with the earlier ones and processed; returns the
// campaign after every round.
enum class DesignRounds { kMaximin, kVariance };
inline Expected<std::vector<ProcessedCampaign>> design_rounds(
    const cellsim::PaperCell& cell, const planner::GammaSearchOptions& options, DesignRounds kind,
    const std::vector<int>& budgets, const Eigen::Vector3d& feed = demo_feed()) {
  planner::CampaignDesignOptions design;
  design.gamma = options;
  const auto path = demo_path(cell, feed);
  std::vector<cellsim::RequestedPosture> measured;
  std::vector<ProcessedCampaign> out;
  for (std::size_t r = 0; r < budgets.size(); ++r) {
    design.budget = budgets[r];
    Expected<planner::CampaignDesign> picked = fail("");
    if (kind == DesignRounds::kVariance && !out.empty()) {
      auto map = campaign_map(out.back(), RegretMap::kAuto);
      if (!map) return tl::unexpected(map.error());
      picked = planner::design_campaign(cell.robot, path, *map, paper_cut(), design);
    } else {
      picked = planner::design_campaign(cell.robot, path, design);
    }
    if (!picked) return tl::unexpected(picked.error());
    for (const auto& p : picked->postures) design.measured.push_back(p.q);
    const auto requested = requested_postures(picked->postures);
    measured.insert(measured.end(), requested.begin(), requested.end());
    auto processed = simulate_campaign(cell, measured);
    if (!processed) return tl::unexpected(processed.error());
    out.push_back(std::move(*processed));
  }
  return out;
}

// Per point: the truth's best gamma and objective, the plan's per-point best gamma and its true
// objective, and
// what the plan said at the truth's best node (reason, predicted rho, P(stable), objective,
// extrapolated): why the plan did not pick it.
inline std::string regret_detail(const planner::GammaPlan& plan, const planner::GammaPlan& truth) {
  std::string out;
  char line[400];
  for (std::size_t p = 0; p < truth.candidates.size(); ++p) {
    const auto& row = truth.candidates[p];
    int best = -1;
    for (std::size_t g = 0; g < row.size(); ++g) {
      if (row[g].feasible() && (best < 0 || row[g].objective < row[best].objective)) {
        best = static_cast<int>(g);
      }
    }
    const int pick = plan.points[p].per_point_best;
    if (best < 0 || pick < 0) {
      std::snprintf(line, sizeof line, "point %zu: truth best %d, pick %d\n", p, best, pick);
      out += line;
      continue;
    }
    const auto& at_best = plan.candidates[p][best];
    const auto& picked = plan.candidates[p][pick];
    std::snprintf(line, sizeof line,
                  "point %2zu: truth best %5.1f deg obj %.4g rho %.3f | pick %5.1f deg true obj "
                  "%.4g (%s, rho %.3f) pred obj %.4g P %.2f | at best: %s pred rho %.3f P %.2f "
                  "obj %.4g sd %.3f extrap %d\n",
                  p, rad_to_deg(row[best].gamma_rad), row[best].objective,
                  row[best].spectral_radius, rad_to_deg(picked.gamma_rad), row[pick].objective,
                  planner::to_string(row[pick].reason), row[pick].spectral_radius, picked.objective,
                  picked.stability_probability, planner::to_string(at_best.reason),
                  at_best.spectral_radius, at_best.stability_probability, at_best.objective,
                  at_best.map_relative_sd, at_best.extrapolated ? 1 : 0);
    out += line;
  }
  return out;
}

}  // namespace redmill::testing
