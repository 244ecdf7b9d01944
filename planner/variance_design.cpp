// The variance design of `redmill campaign design --map` (planner/campaign_design.hpp): greedy
// on the linearised posterior sd of the plan's decision, the map's GP covariance conditioned on
// every pick.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "idw/posterior_draws.hpp"
#include "modal/campaign.hpp"
#include "planner/campaign_design.hpp"
#include "planner/cutting_frame.hpp"
#include "planner/internal/designed_node.hpp"
#include "planner/internal/node_uncertainty.hpp"
#include "planner/internal/point_cut.hpp"
#include "planner/planner_models.hpp"

namespace redmill::planner {
namespace {

bool kinematic_node(const GammaCandidate& c) {
  return c.has_q && c.reason != Constraint::kUnreachable && c.reason != Constraint::kJointLimits &&
         c.reason != Constraint::kSingular;
}

// A decision node: the index of its posture in the model's list and the sensitivities of the
// quantity it decides on (rho or the relative objective) to each GP's target, times that GP's
// sd widening.
struct DecisionNode {
  std::size_t posture = 0;
  Eigen::VectorXd gradient;  // d quantity / d target_g * sd_factor_g
};

// The mode a GP model describes in the (base-frame) prediction.
Mode& model_mode(stability::ToolTipModes& modes, const idw::GpParameterModel& model,
                 bool oriented) {
  if (oriented) return modes.oriented[static_cast<std::size_t>(model.mode)].mode;
  return (model.direction == 0 ? modes.x : modes.y)[static_cast<std::size_t>(model.mode)];
}

stability::ToolTipModes perturbed(stability::ToolTipModes modes, const idw::GpParameterModel& model,
                                  bool oriented, bool logs, double step) {
  Mode& mode = model_mode(modes, model, oriented);
  double value[3] = {mode.natural_frequency_hz, mode.damping_ratio, mode.stiffness_n_per_m};
  double& v = value[static_cast<int>(model.parameter)];
  v = logs ? v * std::exp(step) : v + step;
  mode = mode_from_stiffness(value[0], value[1], value[2]);
  return modes;
}

struct NodeValues {
  bool ok = false;
  double rho = 0.0;
  double objective = std::numeric_limits<double>::quiet_NaN();
};

NodeValues evaluate(const stability::ToolTipModes& base, const PointCut& cut, bool with_objective,
                    const GammaSearchOptions& options, const ResponseEvaluator& response) {
  NodeValues out;
  auto projected = project_onto_cutting_plane(base, cut.frame);
  if (!projected || projected->modes.empty()) return out;
  stability::MillingJob job = cut.job;
  job.modes = std::move(projected->modes);
  auto sdm = stability::sdm_stability(job, options.sdm);
  if (!sdm) return out;
  out.rho = sdm->spectral_radius;
  out.ok = true;
  if (with_objective && out.rho < 1.0) {
    auto metrics = response(job);
    if (metrics) out.objective = objective_value(options.objective, *metrics);
  }
  return out;
}

// What the greedy works on: the postures (reachable nodes, then any added ones, not yet
// conditioned on), each GP's posterior covariance over them and noise variance, the parameters'
// correlation, and the decision nodes.
class DecisionModel {
 public:
  static Expected<DecisionModel> make(const robot::Robot& robot, const std::vector<ClPoint>& path,
                                      const idw::PostureMap& map, const stability::MillingJob& job,
                                      const CampaignDesignOptions& options,
                                      const std::vector<robot::JointVector>& added);

  DecisionSd sd() const { return sd_with(nullptr); }
  // The decision sd after measuring posture c too.
  DecisionSd sd_after(std::size_t c) const { return sd_with(&c); }
  void condition(std::size_t c);

  std::vector<DesignedPosture> nodes;  // the reachable nodes (candidates of a pick)
  std::vector<robot::JointVector> q;   // nodes, then the added postures
  int rho_nodes() const { return static_cast<int>(rho_.size()); }
  int objective_nodes() const { return static_cast<int>(objective_.size()); }

 private:
  DecisionSd sd_with(const std::size_t* c) const;
  double node_sd(const DecisionNode& node, const std::size_t* c) const;

  std::vector<Eigen::MatrixXd> covariance_;  // per GP, over q
  std::vector<double> noise_;                // per GP
  Eigen::MatrixXd correlation_;
  std::vector<DecisionNode> rho_, objective_;
};

double DecisionModel::node_sd(const DecisionNode& node, const std::size_t* c) const {
  const int m = static_cast<int>(covariance_.size());
  Eigen::VectorXd scaled(m);
  for (int g = 0; g < m; ++g) {
    const Eigen::MatrixXd& s = covariance_[static_cast<std::size_t>(g)];
    const auto d = static_cast<Eigen::Index>(node.posture);
    double variance = s(d, d);
    if (c) {
      const auto k = static_cast<Eigen::Index>(*c);
      variance -= s(d, k) * s(d, k) / (s(k, k) + noise_[static_cast<std::size_t>(g)]);
    }
    scaled[g] = node.gradient[g] * std::sqrt(std::max(variance, 0.0));
  }
  return std::sqrt(std::max(scaled.dot(correlation_ * scaled), 0.0));
}

DecisionSd DecisionModel::sd_with(const std::size_t* c) const {
  DecisionSd out;
  for (const auto& node : rho_) out.rho_sd_sum += node_sd(node, c);
  for (const auto& node : objective_) out.objective_relative_sd_sum += node_sd(node, c);
  return out;
}

void DecisionModel::condition(std::size_t c) {
  const auto k = static_cast<Eigen::Index>(c);
  for (std::size_t g = 0; g < covariance_.size(); ++g) {
    Eigen::MatrixXd& s = covariance_[g];
    const Eigen::VectorXd column = s.col(k);
    s.noalias() -= column * column.transpose() / (column[k] + noise_[g]);
  }
}

Expected<DecisionModel> DecisionModel::make(const robot::Robot& robot,
                                            const std::vector<ClPoint>& path,
                                            const idw::PostureMap& map,
                                            const stability::MillingJob& job,
                                            const CampaignDesignOptions& options,
                                            const std::vector<robot::JointVector>& added) {
  auto sampler = idw::PosteriorSampler::make(map, 2);
  if (!sampler) return tl::unexpected(sampler.error());
  GammaSearchOptions plan_options = options.gamma;
  plan_options.dynamics = true;
  plan_options.extrapolation = Extrapolation::kFlag;  // every node evaluated
  plan_options.uncertainty_draws = 0;                 // point values; the sd is linearised
  plan_options.adaptive_stride = 1;
  PlannerInputs inputs;
  inputs.robot = &robot;
  inputs.path = path;
  inputs.job = job;
  inputs.modes = modes_from_map(map);
  inputs.response = dynamic_response_evaluator(options.response);
  auto plan = plan_gamma(inputs, plan_options);
  if (!plan) return tl::unexpected(plan.error());

  DecisionModel model;
  // The decision nodes: (point, candidate index, weight, objective?).
  struct Pending {
    std::size_t posture;
    int point;
    bool objective;
    double weight;
  };
  std::vector<Pending> pending;
  for (std::size_t p = 0; p < plan->candidates.size(); ++p) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& c : plan->candidates[p]) {
      if (c.feasible()) best = std::min(best, c.objective);
    }
    for (const auto& c : plan->candidates[p]) {
      if (!kinematic_node(c)) continue;
      const std::size_t index = model.nodes.size();
      model.nodes.push_back(designed_node(robot, path, p, c));
      if (!plan->path[p].cutting()) continue;
      if (std::isfinite(c.spectral_radius) && std::abs(c.spectral_radius - 1.0) <= kRhoBand) {
        pending.push_back({index, static_cast<int>(p), false, 1.0});
      }
      if (c.feasible() && std::isfinite(best) && std::abs(best) > 0.0 &&
          c.objective <= best + kCompetingMargin * std::abs(best)) {
        pending.push_back({index, static_cast<int>(p), true, 1.0 / std::abs(best)});
      }
    }
  }
  if (model.nodes.empty()) return fail("the path has no reachable (point, gamma) node");
  model.q.reserve(model.nodes.size() + added.size());
  for (const auto& n : model.nodes) model.q.push_back(n.q);
  for (const auto& a : added) model.q.push_back(a);

  // Sensitivities, one decision node per task.
  const auto& gps = map.gp_models();
  const int m = static_cast<int>(gps.size());
  const bool logs = map.settings().gp.log_targets;
  const bool oriented = map.oriented();
  std::vector<PointCut> cuts(plan->candidates.size());
  for (std::size_t p = 0; p < cuts.size(); ++p) {
    if (plan->path[p].cutting()) cuts[p] = point_cut(inputs, plan->path[p]);
  }
  std::vector<DecisionNode> done(pending.size());
  std::vector<bool> usable(pending.size(), false);
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    const ResponseEvaluator response = inputs.response();
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= pending.size()) return;
      const Pending& task = pending[i];
      const robot::JointVector& q = model.q[task.posture];
      auto base = inputs.modes(q);
      if (!base) continue;
      const PointCut& cut = cuts[static_cast<std::size_t>(task.point)];
      const NodeValues at = evaluate(*base, cut, task.objective, plan_options, response);
      if (!at.ok || (task.objective && !std::isfinite(at.objective))) continue;
      DecisionNode node;
      node.posture = task.posture;
      node.gradient = Eigen::VectorXd::Zero(m);
      for (int g = 0; g < m; ++g) {
        const auto& gp = gps[static_cast<std::size_t>(g)];
        // Forward difference, backward when the forward point cannot be evaluated (a response
        // beyond the stability limit); 0 when neither can.
        for (double step : {kSensitivityStep, -kSensitivityStep}) {
          const NodeValues moved = evaluate(perturbed(*base, gp, oriented, logs, step), cut,
                                            task.objective, plan_options, response);
          const double a = task.objective ? at.objective : at.rho;
          const double b = task.objective ? moved.objective : moved.rho;
          if (!moved.ok || !std::isfinite(b)) continue;
          node.gradient[g] = task.weight * (b - a) / step * sampler->sd_factor()[g];
          break;
        }
      }
      done[i] = std::move(node);
      usable[i] = true;
    }
  };
  const int threads = std::clamp(plan->threads, 1, std::max(1, static_cast<int>(pending.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& thread : pool) thread.join();
  for (std::size_t i = 0; i < pending.size(); ++i) {
    if (!usable[i]) continue;
    (pending[i].objective ? model.objective_ : model.rho_).push_back(std::move(done[i]));
  }

  model.correlation_ = sampler->correlation();
  for (const auto& gp : gps) {
    model.covariance_.push_back(gp.gp.posterior_covariance(model.q));
    model.noise_.push_back(gp.gp.noise_variance());
  }
  return model;
}

}  // namespace

const char* to_string(DesignMethod method) {
  return method == DesignMethod::kVariance ? "variance" : "maximin";
}

Expected<CampaignDesign> design_campaign(const robot::Robot& robot,
                                         const std::vector<ClPoint>& path,
                                         const idw::PostureMap& map,
                                         const stability::MillingJob& job,
                                         const CampaignDesignOptions& options) {
  CampaignDesignOptions around = options;
  around.metric = map.settings().idw.metric;
  around.measured.clear();
  for (const auto& sample : map.samples()) around.measured.push_back(sample.q_rad);
  if (map.settings().method != idw::MapMethod::kGaussianProcess || map.gp_models().empty()) {
    auto design = design_campaign(robot, path, around);
    if (!design) return design;
    design->notes.push_back(std::string("map method ") + idw::to_string(map.settings().method) +
                            ": no predictive variance; maximin design around its samples");
    return design;
  }
  if (auto ok = around.check(); !ok) return tl::unexpected(ok.error());
  auto model = DecisionModel::make(robot, path, map, job, around, {});
  if (!model) return tl::unexpected(model.error());
  CampaignDesign design;
  design.method = DesignMethod::kVariance;
  design.candidate_nodes = static_cast<int>(model->nodes.size());
  design.rho_decision_nodes = model->rho_nodes();
  design.objective_decision_nodes = model->objective_nodes();
  if (options.budget > design.candidate_nodes) {
    return fail("budget = " + std::to_string(options.budget) + " exceeds the " +
                std::to_string(design.candidate_nodes) +
                " reachable (point, gamma) nodes of the path");
  }
  design.decision_before = model->sd();
  // The covering radius, as the maximin design reports it.
  std::vector<double> nearest(model->nodes.size(), std::numeric_limits<double>::infinity());
  const auto add = [&](const robot::JointVector& q) {
    for (std::size_t n = 0; n < nearest.size(); ++n) {
      nearest[n] = std::min(nearest[n], idw::joint_distance(model->nodes[n].q, q, around.metric));
    }
  };
  for (const auto& q : around.measured) add(q);
  if (!around.measured.empty()) {
    design.covering_radius_before_rad = *std::max_element(nearest.begin(), nearest.end());
  }
  std::vector<bool> taken(model->nodes.size(), false);
  for (int k = 0; k < options.budget; ++k) {
    std::size_t pick = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < model->nodes.size(); ++c) {
      if (taken[c] || nearest[c] <= 0.0) continue;  // picked, or a posture already measured
      const double after = model->sd_after(c).total();
      if (after < best) {
        best = after;
        pick = c;
      }
    }
    if (!std::isfinite(best)) {
      return fail("budget = " + std::to_string(options.budget) +
                  " exceeds the reachable nodes not measured yet (" + std::to_string(k) + ")");
    }
    taken[pick] = true;
    model->condition(pick);
    DesignedPosture chosen = model->nodes[pick];
    chosen.nearest_rad = nearest[pick];
    chosen.decision_after = model->sd();
    design.postures.push_back(chosen);
    add(chosen.q);
  }
  design.covering_radius_after_rad = *std::max_element(nearest.begin(), nearest.end());
  design.decision_after = model->sd();
  return design;
}

Expected<DecisionSdChange> decision_sd_change(const robot::Robot& robot,
                                              const std::vector<ClPoint>& path,
                                              const idw::PostureMap& map,
                                              const stability::MillingJob& job,
                                              const CampaignDesignOptions& options,
                                              const std::vector<robot::JointVector>& added) {
  if (auto ok = options.gamma.check(); !ok) return tl::unexpected(ok.error());
  auto model = DecisionModel::make(robot, path, map, job, options, added);
  if (!model) return tl::unexpected(model.error());
  DecisionSdChange change;
  change.before = model->sd();
  for (std::size_t a = model->nodes.size(); a < model->q.size(); ++a) model->condition(a);
  change.after = model->sd();
  return change;
}

}  // namespace redmill::planner
