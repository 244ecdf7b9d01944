// Uncertainty to the decision (issue 17 part 3, planner/internal/node_uncertainty.hpp): joint
// posterior draws of a GP map carried to each node's spectral radius and objective, against the
// synthetic cell's ground truth (computed here, not stored) and against solving every draw.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cellsim/paper_cell.hpp"
#include "idw/posterior_draws.hpp"
#include "modal/constants.hpp"
#include "planner/cutting_frame.hpp"
#include "planner/gamma_planner.hpp"
#include "planner/planner_models.hpp"
#include "stability/sdm.hpp"
#include "tests/planner/paper_cut.hpp"

namespace redmill::planner {
namespace {

constexpr int kScreenedDraws = 2;  // the pilot draws (planner/internal/node_uncertainty.hpp)

struct Cell {
  cellsim::PaperCell cell = cellsim::paper_cell();
  idw::PostureMap map;  // GP of the truth at 6 points x gamma {-40, 0, 40}: 18 postures
  std::vector<ClPoint> path;
};

const Cell& cell18() {
  static const Cell c = [] {
    Cell out;
    std::vector<idw::ModalSample> samples;
    for (int i : {0, 3, 6, 9, 12, 14}) {
      const auto& point = out.cell.points[static_cast<std::size_t>(i)];
      auto q = cellsim::joint_path(out.cell, point,
                                   {deg_to_rad(-40.0), deg_to_rad(0.0), deg_to_rad(40.0)});
      EXPECT_TRUE(q.has_value());
      for (const auto& posture : *q) {
        idw::ModalSample s;
        s.posture_index = static_cast<int>(samples.size());
        s.q_rad = posture;
        const auto truth = cellsim::ground_truth_modes(out.cell, posture);
        s.modes = {truth.x, truth.y};
        samples.push_back(s);
      }
    }
    idw::MapSettings gp;
    gp.method = idw::MapMethod::kGaussianProcess;
    auto map = idw::PostureMap::build(std::move(samples), gp);
    EXPECT_TRUE(map.has_value()) << map.error().message;
    out.map = std::move(*map);
    for (const auto& point : out.cell.points) {
      ClPoint p;
      p.id = point.id;
      p.position_m = point.position_m;
      out.path.push_back(p);
    }
    return out;
  }();
  return c;
}

PlannerInputs map_inputs(const Cell& c, int draws) {
  PlannerInputs inputs;
  inputs.robot = &c.cell.robot;
  inputs.path = c.path;
  inputs.job = testing::paper_cut();
  inputs.modes = modes_from_map(c.map);
  inputs.reach = reach_from_map(c.map);
  inputs.response = dynamic_response_evaluator();
  if (draws > 0) inputs.mode_draws = mode_draws_from_map(c.map, draws);
  return inputs;
}

// The default options (extrapolation margin on, sample-box cap off), every node evaluated.
GammaSearchOptions flag_options(int threads) {
  GammaSearchOptions options;
  options.threads = threads;
  options.extrapolation = Extrapolation::kFlag;
  return options;
}

TEST(DecisionUncertainty, NoNodeTrulyUnstableIsConfidentlyStableAndTheTableIsPrinted) {
  const Cell& c = cell18();
  auto plan = plan_gamma(map_inputs(c, 32), flag_options(2));
  ASSERT_TRUE(plan.has_value()) << plan.error().message;
  ASSERT_TRUE(plan->uncertainty);
  // The truth: the same sweep on the cell's ground-truth modes.
  PlannerInputs truth_inputs = map_inputs(c, 0);
  truth_inputs.modes = [&c](const robot::JointVector& q) -> Expected<stability::ToolTipModes> {
    const auto truth = cellsim::ground_truth_modes(c.cell, q);
    return stability::ToolTipModes{truth.x, truth.y};
  };
  truth_inputs.reach = {};
  auto truth = plan_gamma(truth_inputs, flag_options(2));
  ASSERT_TRUE(truth.has_value());
  // Calibration table: predicted probability bins against the fraction truly stable.
  const double edges[] = {0.0, 0.05, 0.5, 0.95, 1.0 + 1e-12};
  int count[4] = {}, truly_stable[4] = {};
  int nodes = 0, truly_unstable = 0, outside = 0;
  double worst_margin = 0.0, most_probable_unstable = 0.0;
  for (std::size_t p = 0; p < plan->candidates.size(); ++p) {
    for (std::size_t g = 0; g < plan->candidates[p].size(); ++g) {
      const auto& node = plan->candidates[p][g];
      const double rho_true = truth->candidates[p][g].spectral_radius;
      if (!std::isfinite(node.stability_probability) || !std::isfinite(rho_true)) continue;
      ++nodes;
      for (int b = 0; b < 4; ++b) {
        if (node.stability_probability >= edges[b] && node.stability_probability < edges[b + 1]) {
          ++count[b];
          truly_stable[b] += rho_true < 1.0 ? 1 : 0;
        }
      }
      const bool inside = (node.q.array() >= c.map.joint_min_rad().array() - 1e-9).all() &&
                          (node.q.array() <= c.map.joint_max_rad().array() + 1e-9).all();
      if (!inside) ++outside;
      // The extrapolation margin: every point-stable node farther than the tolerance from the
      // samples' hull has one, the change of rho from the hull's nearest point; no other node.
      const bool beyond = node.sample_hull_distance_rad > GammaSearchOptions::kHullToleranceRad;
      EXPECT_EQ(std::isfinite(node.extrapolation_margin), beyond && node.stable)
          << "point " << c.path[p].id << " gamma " << rad_to_deg(node.gamma_rad);
      if (std::isfinite(node.extrapolation_margin)) {
        EXPECT_NEAR(node.extrapolation_margin,
                    std::abs(node.spectral_radius - node.hull_spectral_radius), 1e-15);
        worst_margin = std::max(worst_margin, node.extrapolation_margin);
      }
      EXPECT_FALSE(node.outside_sample_box);  // the box cap is off by default
      // Uncovered: farther from the hull than the map's far distance (kUncoveredFarFraction).
      EXPECT_EQ(node.uncovered,
                node.sample_hull_distance_rad >
                    GammaCandidate::kUncoveredFarFraction * c.map.far_distance_rad());
      if (rho_true >= 1.0) {
        ++truly_unstable;
        most_probable_unstable = std::max(most_probable_unstable, node.stability_probability);
        // Every truly unstable node, inside the campaign's joint box or beyond it.
        EXPECT_LT(node.stability_probability, 0.5)
            << "point " << c.path[p].id << " gamma " << rad_to_deg(node.gamma_rad) << ": true rho "
            << rho_true << ", predicted " << node.spectral_radius << ", "
            << node.stability_draws_evaluated << " draws solved, map relative sd "
            << node.map_relative_sd << ", hull distance "
            << rad_to_deg(node.sample_hull_distance_rad) << " deg, extrapolation margin "
            << node.extrapolation_margin << ", extrapolated " << node.extrapolated;
      }
    }
  }
  EXPECT_GT(nodes, 200);
  EXPECT_GT(truly_unstable, 20);  // the cut crosses the stability limit over the sweep
  EXPECT_GT(outside, 0);          // gamma +-45 deg, beyond the sampled +-40
  EXPECT_GT(plan->margin_nodes, 0);
  EXPECT_GT(plan->margin_refused_nodes, 0);  // point 1 at gamma 45 deg among them
  EXPECT_EQ(plan->outside_sample_box_nodes, 0);
  int low_confidence = 0;
  for (const auto& point : plan->points) {
    int uncovered = 0;
    for (const auto& node : plan->candidates[point.point]) uncovered += node.uncovered ? 1 : 0;
    EXPECT_EQ(point.uncovered_nodes, uncovered);
    low_confidence += point.low_confidence() ? 1 : 0;
  }
  EXPECT_EQ(plan->low_confidence_points, low_confidence);
  std::printf(
      "calibration, 18 postures, %d nodes (%d truly unstable, the most probable of them at %.3f; "
      "%d outside the campaign's joint box; %d outside the samples' hull, %d of them with an "
      "extrapolation margin, largest %.3f, %d made infeasible by it; %d low-confidence points):\n",
      nodes, truly_unstable, most_probable_unstable, outside, plan->outside_sample_hull_nodes,
      plan->margin_nodes, worst_margin, plan->margin_refused_nodes, low_confidence);
  for (int b = 0; b < 4; ++b) {
    std::printf("  P in [%.2f, %.2f): %d nodes, %.3f truly stable\n", edges[b],
                std::min(1.0, edges[b + 1]), count[b],
                count[b] ? static_cast<double>(truly_stable[b]) / count[b] : 0.0);
  }
  // The decision: feasible nodes meet the minimum; point-stable nodes below it are removed.
  for (const auto& row : plan->candidates) {
    for (const auto& node : row) {
      if (node.feasible()) {
        EXPECT_GE(node.stability_probability, 0.95);
      }
      if (node.stable && node.stability_probability < 0.95) {
        EXPECT_EQ(node.reason, Constraint::kUnstable);
      }
    }
  }
}

TEST(DecisionUncertainty, ScreenedAndEarlyExitNodesAgreeWithSolvingEveryDraw) {
  const Cell& c = cell18();
  PlannerInputs inputs = map_inputs(c, 32);
  inputs.path.resize(3);
  const GammaSearchOptions options = flag_options(2);
  auto plan = plan_gamma(inputs, options);
  ASSERT_TRUE(plan.has_value());
  int checked = 0, with_margin = 0;
  for (std::size_t p = 0; p < plan->candidates.size(); ++p) {
    const CuttingFrame frame = cutting_frame(c.cell.robot, plan->path[p]);
    for (const auto& node : plan->candidates[p]) {
      if (!std::isfinite(node.stability_probability)) continue;
      with_margin += std::isfinite(node.extrapolation_margin) ? 1 : 0;
      auto draws = inputs.mode_draws(node.q);
      ASSERT_TRUE(draws.has_value());
      int stable = 0;
      for (const auto& draw : *draws) {
        auto projected = project_onto_cutting_plane(draw, frame);
        ASSERT_TRUE(projected.has_value());
        stability::MillingJob job = inputs.job;
        job.modes = projected->modes;
        auto sdm = stability::sdm_stability(job, options.sdm);
        ASSERT_TRUE(sdm.has_value());
        // With an extrapolation margin a draw is stable when rho + margin < 1.
        const double margin =
            std::isfinite(node.extrapolation_margin) ? node.extrapolation_margin : 0.0;
        stable += sdm->spectral_radius + margin < 1.0 ? 1 : 0;
      }
      const double exact = stable / 32.0;
      if (node.stability_draws_evaluated == 32) {
        EXPECT_DOUBLE_EQ(node.stability_probability, exact);
      } else {
        // Screened (every draw on the point value's side: 0 or 1, exact) or early exit (a lower
        // bound; the node fails the minimum either way).
        EXPECT_EQ(node.stability_probability >= options.min_stability_probability,
                  exact >= options.min_stability_probability)
            << "point " << p << " gamma " << rad_to_deg(node.gamma_rad) << ": reported "
            << node.stability_probability << ", every draw " << exact;
        EXPECT_LE(node.stability_probability, exact);
        if (node.stability_draws_evaluated == kScreenedDraws) {
          EXPECT_DOUBLE_EQ(node.stability_probability, exact);
        }
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 30);
  EXPECT_GT(with_margin, 3);
}

// The sample-box cap (`sample_box_margin_deg`, off by default) still caps when it is set.
TEST(DecisionUncertainty, TheSampleBoxCapCapsEveryNodeBeyondTheMargin) {
  const Cell& c = cell18();
  PlannerInputs inputs = map_inputs(c, 32);
  inputs.path.resize(3);
  GammaSearchOptions options = flag_options(2);
  options.sample_box_margin_rad = deg_to_rad(0.1);
  auto plan = plan_gamma(inputs, options);
  ASSERT_TRUE(plan.has_value());
  int outside = 0;
  for (const auto& row : plan->candidates) {
    for (const auto& node : row) {
      if (!std::isfinite(node.sample_box_excess_rad)) continue;
      EXPECT_EQ(node.outside_sample_box,
                node.sample_box_excess_rad > options.sample_box_margin_rad);
      if (!node.outside_sample_box) continue;
      ++outside;
      if (std::isfinite(node.stability_probability)) {
        EXPECT_LE(node.stability_probability, GammaSearchOptions::kOutsideBoxStabilityProbability);
        EXPECT_FALSE(node.feasible());
      }
    }
  }
  EXPECT_GE(outside, 3);  // gamma 45 deg at the three points, beyond the sampled 40
  EXPECT_EQ(plan->outside_sample_box_nodes, outside);
}

TEST(DecisionUncertainty, ResultsDoNotDependOnTheThreadsAndTheQuantileIsAboveTheMean) {
  const Cell& c = cell18();
  PlannerInputs inputs = map_inputs(c, 32);
  inputs.path.resize(4);
  auto one = plan_gamma(inputs, flag_options(1));
  auto two = plan_gamma(inputs, flag_options(2));
  GammaSearchOptions upper = flag_options(2);
  upper.objective_quantile = 0.9;
  auto quantile = plan_gamma(inputs, upper);
  ASSERT_TRUE(one && two && quantile);
  int drawn = 0;
  for (std::size_t p = 0; p < one->candidates.size(); ++p) {
    for (std::size_t g = 0; g < one->candidates[p].size(); ++g) {
      const auto &a = one->candidates[p][g], &b = two->candidates[p][g],
                 &q = quantile->candidates[p][g];
      EXPECT_EQ(std::isfinite(a.stability_probability), std::isfinite(b.stability_probability));
      if (std::isfinite(a.stability_probability)) {
        EXPECT_EQ(a.stability_probability, b.stability_probability);
        EXPECT_EQ(a.spectral_radius_mean, b.spectral_radius_mean);
      }
      if (std::isfinite(a.objective_mean)) {
        ++drawn;
        EXPECT_EQ(a.objective_mean, b.objective_mean);
        EXPECT_EQ(a.objective_sd, b.objective_sd);
        EXPECT_GT(a.objective_sd, 0.0);
        EXPECT_EQ(a.objective, a.objective_mean);
        // The 0.9 quantile of the same draws lies above their mean unless they are very skewed.
        EXPECT_GT(q.objective, q.objective_mean - 1e-12);
      }
    }
  }
  EXPECT_GE(drawn, 4);  // at least each point's best
}

TEST(DecisionUncertainty, DrawsAreJointReproducibleAndAnIdwMapHasNone) {
  const Cell& c = cell18();
  auto sampler = idw::PosteriorSampler::make(c.map, 2000);
  ASSERT_TRUE(sampler.has_value()) << sampler.error().message;
  const auto& r = sampler->correlation();
  EXPECT_LT((r - r.transpose()).norm(), 1e-12);
  // Frequency and stiffness of the first x mode move together over the cell's postures.
  EXPECT_GT(std::abs(r(0, 2)), 0.2);
  const robot::JointVector q = c.map.samples()[4].q_rad + robot::JointVector::Constant(0.05);
  const auto a = sampler->draw(q), b = sampler->draw(q);
  ASSERT_EQ(a.size(), 2000u);
  EXPECT_EQ(a[7][1][0].stiffness_n_per_m, b[7][1][0].stiffness_n_per_m);
  // The draws' log f and log k of the first x mode: sds as the GPs predict, correlation as R.
  const auto f_gp = c.map.gp_models()[0].gp.predict(q);
  const auto k_gp = c.map.gp_models()[2].gp.predict(q);
  double mf = 0, mk = 0, sff = 0, skk = 0, sfk = 0;
  for (const auto& d : a) {
    mf += std::log(d[0][0].natural_frequency_hz);
    mk += std::log(d[0][0].stiffness_n_per_m);
  }
  mf /= a.size();
  mk /= a.size();
  for (const auto& d : a) {
    const double x = std::log(d[0][0].natural_frequency_hz) - mf;
    const double y = std::log(d[0][0].stiffness_n_per_m) - mk;
    sff += x * x;
    skk += y * y;
    sfk += x * y;
  }
  const double f_sd = f_gp.std * sampler->sd_factor()[0];
  const double k_sd = k_gp.std * sampler->sd_factor()[2];
  EXPECT_GE(sampler->sd_factor().minCoeff(), 1.0);
  EXPECT_NEAR(mf, f_gp.mean, 0.1 * f_sd);
  EXPECT_NEAR(std::sqrt(sff / a.size()), f_sd, 0.08 * f_sd);
  EXPECT_NEAR(std::sqrt(skk / a.size()), k_sd, 0.08 * k_sd);
  EXPECT_NEAR(sfk / std::sqrt(sff * skk), r(0, 2), 0.08);

  idw::MapSettings idw_settings;
  auto idw_map = idw::PostureMap::build(c.map.samples(), idw_settings);
  ASSERT_TRUE(idw_map.has_value());
  auto none = idw::PosteriorSampler::make(*idw_map, 32);
  ASSERT_FALSE(none.has_value());
  EXPECT_NE(none.error().message.find("no predictive variance"), std::string::npos);
  EXPECT_FALSE(static_cast<bool>(mode_draws_from_map(*idw_map, 32)));
}

TEST(DecisionUncertainty, BadOptionsNameTheKey) {
  for (double p : {0.0, 1.0, -0.2, 1.5, std::nan("")}) {
    GammaSearchOptions options;
    options.min_stability_probability = p;
    auto ok = options.check();
    ASSERT_FALSE(ok.has_value()) << p;
    EXPECT_EQ(ok.error().message.rfind("gamma.min_stability_probability = ", 0), 0u)
        << ok.error().message;
  }
  GammaSearchOptions options;
  options.objective_quantile = 0.3;
  EXPECT_NE(options.check().error().message.find("gamma.objective_quantile = 0.3"),
            std::string::npos);
  options = {};
  options.uncertainty_draws = 1;
  EXPECT_NE(options.check().error().message.find("gamma.uncertainty_draws = 1"), std::string::npos);
}

}  // namespace
}  // namespace redmill::planner
