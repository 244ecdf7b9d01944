#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "planner/internal/node_uncertainty.hpp"
#include "planner/internal/point_cut.hpp"

namespace redmill::planner {
namespace {

// The job of a draw: its modes projected onto the point's cutting plane.
Expected<stability::MillingJob> draw_job(const stability::ToolTipModes& base,
                                         const CuttingFrame& frame,
                                         const stability::MillingJob& job) {
  auto projected = project_onto_cutting_plane(base, frame);
  if (!projected) return tl::unexpected(projected.error());
  if (projected->modes.empty()) return fail("a draw has no mode in the cutting plane");
  stability::MillingJob out = job;
  out.modes = std::move(projected->modes);
  return out;
}

// Linear-interpolation quantile of sorted values (q in [0, 1]).
double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  const double position = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double t = position - static_cast<double>(below);
  return sorted[below] + t * (sorted[above] - sorted[below]);
}

// The draws' objective at one competing node; false when fewer than two draws were usable.
bool node_objective(const PlannerInputs& inputs, const PointCut& cut,
                    const GammaSearchOptions& options, const ResponseEvaluator& response,
                    GammaCandidate& candidate) {
  auto draws = inputs.mode_draws(candidate.q);
  if (!draws) return false;
  std::vector<double> values;
  for (std::size_t i = 0; i < draws->size() && i < candidate.draw_stable.size(); ++i) {
    if (!candidate.draw_stable[i]) continue;
    auto job = draw_job((*draws)[i], cut.frame, cut.job);
    if (!job) continue;
    auto metrics = response(*job);
    if (!metrics) continue;
    const double value = objective_value(options.objective, *metrics);
    if (std::isfinite(value)) values.push_back(value);
  }
  if (values.size() < 2) return false;
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  double ss = 0.0;
  for (double v : values) ss += (v - mean) * (v - mean);
  candidate.objective_mean = mean;
  candidate.objective_sd = std::sqrt(ss / static_cast<double>(values.size() - 1));
  candidate.objective_draws = static_cast<int>(values.size());
  if (options.objective_quantile > 0.0) {
    std::sort(values.begin(), values.end());
    candidate.objective = quantile_of_sorted(values, options.objective_quantile);
  } else {
    candidate.objective = mean;
  }
  return true;
}

}  // namespace

Expected<void> evaluate_stability_draws(const ModeDrawsAtPosture& mode_draws,
                                        const CuttingFrame& frame, const stability::MillingJob& job,
                                        const GammaSearchOptions& options,
                                        stability::SdmWorkspace& workspace,
                                        GammaCandidate& candidate) {
  auto draws = mode_draws(candidate.q);
  if (!draws) return tl::unexpected(draws.error());
  const int n = static_cast<int>(draws->size());
  if (n < 2) return fail("map: fewer than two posterior draws");
  const double rho_point = candidate.spectral_radius;
  // A draw is stable when its rho plus the extrapolation margin is below 1.
  const double limit =
      1.0 - (std::isfinite(candidate.extrapolation_margin) ? candidate.extrapolation_margin : 0.0);
  std::vector<double> rho(static_cast<std::size_t>(n), std::numeric_limits<double>::quiet_NaN());
  auto solve = [&](int i) -> Expected<void> {
    auto drawn = draw_job((*draws)[static_cast<std::size_t>(i)], frame, job);
    if (!drawn) return tl::unexpected(drawn.error());
    auto sdm = stability::sdm_stability(*drawn, options.sdm, workspace);
    if (!sdm) return tl::unexpected(sdm.error());
    rho[static_cast<std::size_t>(i)] = sdm->spectral_radius;
    return {};
  };
  const int pilot = std::min(n, kPilotDraws);
  double squares = 0.0;
  bool same_side = true;
  for (int i = 0; i < pilot; ++i) {
    if (auto ok = solve(i); !ok) return ok;
    const double r = rho[static_cast<std::size_t>(i)];
    squares += (r - rho_point) * (r - rho_point);
    same_side = same_side && ((r < limit) == (rho_point < limit));
  }
  const double spread = std::sqrt(squares / pilot);
  const bool decided = same_side && std::abs(rho_point - limit) > kScreenSpread * spread;
  int evaluated = pilot;
  if (!decided) {
    // Early exit once the node cannot reach the minimum probability: more unstable draws than
    // the minimum allows.
    const int allowed_unstable =
        n - static_cast<int>(std::ceil(options.min_stability_probability * n - 1e-9));
    int unstable = 0;
    for (int i = 0; i < pilot; ++i) unstable += rho[static_cast<std::size_t>(i)] < limit ? 0 : 1;
    for (int i = pilot; i < n && unstable <= allowed_unstable; ++i) {
      if (auto ok = solve(i); !ok) return ok;
      unstable += rho[static_cast<std::size_t>(i)] < limit ? 0 : 1;
      evaluated = i + 1;
    }
  }
  // Draws not solved after an early exit count as unstable (the node is infeasible anyway).
  candidate.draw_stable.assign(static_cast<std::size_t>(n), decided && rho_point < limit);
  int stable = decided && rho_point < limit ? n : 0;
  double sum = 0.0;
  for (int i = 0; i < evaluated; ++i) {
    const double r = rho[static_cast<std::size_t>(i)];
    sum += r;
    if (!decided) {
      candidate.draw_stable[static_cast<std::size_t>(i)] = r < limit;
      stable += r < limit ? 1 : 0;
    }
  }
  candidate.spectral_radius_mean = sum / evaluated;
  // After an early exit the unsolved draws count as unstable: a lower bound, below the minimum.
  candidate.stability_probability = static_cast<double>(stable) / n;
  candidate.stability_draws_evaluated = evaluated;
  return {};
}

Expected<void> extrapolation_margin(const ModesAtPosture& modes, const robot::JointVector& hull_q,
                                    const CuttingFrame& frame, const stability::MillingJob& job,
                                    const GammaSearchOptions& options,
                                    stability::SdmWorkspace& workspace, GammaCandidate& candidate) {
  auto at_hull = modes(hull_q);
  if (!at_hull) return tl::unexpected(at_hull.error());
  auto hull_job = draw_job(*at_hull, frame, job);
  if (!hull_job) return tl::unexpected(hull_job.error());
  // Started from the node's own dominant eigenvector (the workspace's last solve): the hull point
  // is near the node, so is its map.
  stability::SdmOptions sdm_options = options.sdm;
  sdm_options.warm_start = true;
  auto sdm = stability::sdm_stability(*hull_job, sdm_options, workspace);
  if (!sdm) return tl::unexpected(sdm.error());
  candidate.hull_spectral_radius = sdm->spectral_radius;
  candidate.extrapolation_margin = std::abs(candidate.spectral_radius - sdm->spectral_radius);
  return {};
}

bool probably_stable(const GammaCandidate& candidate, const GammaSearchOptions& options) {
  return !std::isfinite(candidate.stability_probability) ||
         candidate.stability_probability >= options.min_stability_probability;
}

void draw_objectives(const PlannerInputs& inputs, const GammaSearchOptions& options,
                     GammaPlan& plan) {
  std::vector<GammaCandidate*> work;
  std::vector<PointCut> cuts(plan.candidates.size());
  for (std::size_t p = 0; p < plan.candidates.size(); ++p) {
    if (!plan.path[p].cutting()) continue;
    auto& row = plan.candidates[p];
    double best = std::numeric_limits<double>::infinity();
    for (const auto& c : row) {
      if (c.feasible()) best = std::min(best, c.objective);
    }
    if (!std::isfinite(best)) continue;
    cuts[p] = point_cut(inputs, plan.path[p]);
    for (auto& c : row) {
      if (c.feasible() && !c.draw_stable.empty() &&
          c.objective <= best + kCompetingMargin * std::abs(best)) {
        work.push_back(&c);
      }
    }
  }
  const int threads = std::clamp(plan.threads, 1, std::max(1, static_cast<int>(work.size())));
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    const ResponseEvaluator response = inputs.response();
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= work.size()) return;
      GammaCandidate& c = *work[i];
      node_objective(inputs, cuts[static_cast<std::size_t>(c.point)], options, response, c);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& thread : pool) thread.join();
}

}  // namespace redmill::planner
