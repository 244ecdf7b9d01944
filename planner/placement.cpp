#include "planner/placement.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>

#include "modal/constants.hpp"
#include "planner/internal/plan_codec.hpp"

namespace redmill::planner {
namespace {

Expected<void> check_axis(const char* name, const std::vector<double>& values, double limit,
                          const char* unit, double to_unit) {
  if (values.empty()) return fail(std::string(name) + ": the placement grid axis is empty");
  for (const double v : values) {
    if (!std::isfinite(v) || std::abs(v) > limit) {
      std::ostringstream out;
      out << name << " = " << v * to_unit << " " << unit << ": must be finite and within +-"
          << limit * to_unit << " " << unit;
      return fail(out.str());
    }
  }
  return {};
}

// The outcome's figures from its plan.
void summarize(const GammaPlan& plan, PlacementOutcome& outcome) {
  outcome.success = plan.success;
  outcome.message = plan.message;
  outcome.seconds = plan.seconds;
  outcome.extrapolated_nodes = plan.extrapolated_nodes;
  int nodes = 0;
  int feasible = 0;
  for (const auto& row : plan.candidates) {
    for (const auto& candidate : row) {
      ++nodes;
      feasible += candidate.feasible() ? 1 : 0;
      if (!candidate.feasible()) ++outcome.removed[static_cast<int>(candidate.reason)];
    }
  }
  outcome.feasible_fraction = nodes > 0 ? static_cast<double>(feasible) / nodes : 0.0;
  const auto most = std::max_element(outcome.removed.begin(), outcome.removed.end());
  outcome.main_constraint =
      *most > 0 ? static_cast<Constraint>(most - outcome.removed.begin()) : Constraint::kOk;
  if (!plan.success) return;
  double objective = 0.0;
  double worst_rho = -1.0;
  for (const auto& point : plan.points) {
    if (point.chosen < 0) continue;
    ++outcome.planned_points;
    const auto& chosen = plan.candidates[point.point][point.chosen];
    objective += chosen.objective;
    if (std::isfinite(chosen.spectral_radius)) {
      worst_rho = std::max(worst_rho, chosen.spectral_radius);
    }
  }
  outcome.objective_total = objective;
  outcome.total_cost = plan.total_cost;
  if (worst_rho >= 0.0) {
    outcome.worst_spectral_radius = worst_rho;
    outcome.stability_margin = 1.0 - worst_rho;
  }
}

// Orders NaN after every number.
int compare_ascending(double a, double b) {
  if (std::isnan(a) || std::isnan(b))
    return std::isnan(a) == std::isnan(b) ? 0 : (std::isnan(a) ? 1 : -1);
  return a < b ? -1 : (b < a ? 1 : 0);
}

}  // namespace

Eigen::Isometry3d placed_workpiece(const Eigen::Isometry3d& workpiece,
                                   const WorkpiecePlacement& placement) {
  Eigen::Isometry3d placed = workpiece;
  placed.linear() =
      Eigen::AngleAxisd(placement.rz_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      workpiece.linear();
  placed.translation() =
      workpiece.translation() + Eigen::Vector3d(placement.dx_m, placement.dy_m, 0.0);
  return placed;
}

Expected<void> PlacementSearchOptions::check() const {
  // 100 m and one turn either way: beyond that a placement is a typing error, not a cell layout.
  if (auto ok = check_axis("x_mm", dx_m, 100.0, "mm", 1e3); !ok) return ok;
  if (auto ok = check_axis("y_mm", dy_m, 100.0, "mm", 1e3); !ok) return ok;
  if (auto ok = check_axis("rz_deg", rz_rad, 2.0 * kPi, "deg", 180.0 / kPi); !ok) return ok;
  return gamma.check();
}

bool ranks_before(const PlacementOutcome& a, const PlacementOutcome& b) {
  if (a.success != b.success) return a.success;
  if (a.success) {
    if (const int c = compare_ascending(a.objective_total, b.objective_total); c != 0) return c < 0;
    if (const int c = compare_ascending(a.total_cost, b.total_cost); c != 0) return c < 0;
    if (const int c = compare_ascending(-a.stability_margin, -b.stability_margin); c != 0) {
      return c < 0;
    }
    return false;
  }
  return a.feasible_fraction > b.feasible_fraction;
}

namespace {

// The ranking of the header comment; stable: among equally ranked placements the first of the
// grid wins.
void rank_outcomes(PlacementSearch& search) {
  search.ranking.resize(search.outcomes.size());
  std::iota(search.ranking.begin(), search.ranking.end(), 0);
  std::stable_sort(search.ranking.begin(), search.ranking.end(), [&](int a, int b) {
    return ranks_before(search.outcomes[static_cast<std::size_t>(a)],
                        search.outcomes[static_cast<std::size_t>(b)]);
  });
  for (std::size_t r = 0; r < search.ranking.size(); ++r) {
    search.outcomes[static_cast<std::size_t>(search.ranking[r])].rank = static_cast<int>(r) + 1;
  }
}

}  // namespace

Expected<PlacementSearch> search_placements(const PlannerInputs& inputs,
                                            const PlacementSearchOptions& options,
                                            const ProgressCallback& progress) {
  if (auto ok = options.check(); !ok) return tl::unexpected(ok.error());
  if (inputs.robot == nullptr) return fail("placement search: no robot");
  const auto start = std::chrono::steady_clock::now();
  // With a process group (MPI ranks) each process plans the placements it owns (round robin)
  // and reports progress over them; only the root's progress counts. The root's decision after
  // its first placement (the whole search's time is known there) is shared once by every process.
  ProcessGroup* group =
      inputs.group != nullptr && inputs.group->size() > 1 ? inputs.group : nullptr;
  const int rank = group != nullptr ? group->rank() : 0;
  const int ranks = group != nullptr ? group->size() : 1;
  const bool reports = group == nullptr || group->root();
  std::vector<WorkpiecePlacement> grid;  // x fastest, then y, then rz
  for (const double rz : options.rz_rad) {
    for (const double dy : options.dy_m) {
      for (const double dx : options.dx_m) grid.push_back({dx, dy, rz});
    }
  }
  std::vector<int> mine;
  for (int i = 0; i < static_cast<int>(grid.size()); ++i) {
    if (owned_by(i, rank, ranks)) mine.push_back(i);
  }
  const std::size_t total = mine.size();

  robot::Robot placed_robot = *inputs.robot;
  PlannerInputs placed_inputs = inputs;
  placed_inputs.robot = &placed_robot;
  placed_inputs.group = nullptr;  // one placement's plan is this process's own
  const auto plan_placement = [&](int index, PlacementOutcome& outcome) -> Expected<GammaPlan> {
    outcome.placement = grid[static_cast<std::size_t>(index)];
    outcome.workpiece = placed_workpiece(inputs.robot->workpiece, outcome.placement);
    placed_robot.workpiece = outcome.workpiece;
    return plan_gamma(placed_inputs, options.gamma);
  };

  PlacementSearch search;
  search.outcomes.reserve(total);
  std::vector<int> indices;  // grid index of each of search.outcomes
  int best = -1;             // into search.outcomes
  bool cancelled = false;
  std::string error;
  bool decided = group == nullptr;
  const auto decide = [&]() -> Expected<void> {
    std::string go = cancelled ? "0" : "1";
    if (auto ok = group->broadcast_from_root(go); !ok) return ok;
    cancelled = go != "1";
    decided = true;
    return {};
  };
  for (std::size_t done = 0; done < total; ++done) {
    std::ostringstream stage;
    stage << "placement " << done + 1 << "/" << total;
    if (reports && !report(progress, {stage.str(), done, total})) cancelled = true;
    if (!decided && done == 1) {
      if (auto ok = decide(); !ok) return tl::unexpected(ok.error());
    }
    if (cancelled) break;
    PlacementOutcome outcome;
    auto plan = plan_placement(mine[done], outcome);
    if (!plan) {
      if (group == nullptr) return tl::unexpected(plan.error());
      error = plan.error().message;  // every process learns it at the gather below
      break;
    }
    if (plan->cancelled) {
      cancelled = true;
      break;
    }
    summarize(*plan, outcome);
    search.threads = std::max(search.threads, plan->threads);
    const bool best_so_far =
        best < 0 || ranks_before(outcome, search.outcomes[static_cast<std::size_t>(best)]);
    search.outcomes.push_back(outcome);
    indices.push_back(mine[done]);
    if (best_so_far) {
      best = static_cast<int>(search.outcomes.size() - 1);
      search.best_plan = std::move(*plan);
    }
  }
  if (!decided) {
    if (auto ok = decide(); !ok) return tl::unexpected(ok.error());
  }
  if (group == nullptr) {
    if (cancelled) {
      search.cancelled = true;
      return search;
    }
    rank_outcomes(search);
    search.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report(progress, {"placements", total, total});
    return search;
  }

  // Every process's outcomes to the root, which ranks them all; then the best placement's plan
  // from the process that made it.
  ByteWriter out;
  out.put(cancelled);
  out.put(error);
  out.put(search.threads);
  out.put(static_cast<std::uint64_t>(search.outcomes.size()));
  for (std::size_t k = 0; k < search.outcomes.size(); ++k) {
    out.put(indices[k]);
    put(out, search.outcomes[k]);
  }
  auto parts = group->gather_to_root(out.take());
  if (!parts) return tl::unexpected(parts.error());
  PlacementSearch whole;
  std::string verdict;  // the root's: "plan N", "cancelled" or "error: ..."
  if (group->root()) {
    whole.outcomes.resize(grid.size());
    std::vector<bool> received(grid.size(), false);
    for (int r = 0; r < ranks && verdict.empty(); ++r) {
      ByteReader in((*parts)[static_cast<std::size_t>(r)]);
      bool rank_cancelled = false;
      std::string rank_error;
      int threads = 0;
      std::uint64_t count = 0;
      in.get(rank_cancelled);
      in.get(rank_error);
      in.get(threads);
      in.get(count);
      whole.threads = std::max(whole.threads, threads);
      for (std::uint64_t k = 0; k < count && in.ok(); ++k) {
        int index = -1;
        in.get(index);
        if (index < 0 || index >= static_cast<int>(grid.size())) break;
        get(in, whole.outcomes[static_cast<std::size_t>(index)]);
        received[static_cast<std::size_t>(index)] = true;
      }
      if (!rank_error.empty()) {
        verdict = "error: " + rank_error;
      } else if (rank_cancelled) {
        verdict = "cancelled";
      } else if (!in.complete()) {
        verdict = "error: the placement outcomes of rank " + std::to_string(r) + " are damaged";
      }
    }
    if (verdict.empty() && std::find(received.begin(), received.end(), false) != received.end()) {
      verdict = "error: a placement's outcome is missing from the gathered results";
    }
    if (verdict.empty()) {
      rank_outcomes(whole);
      verdict = "plan " + std::to_string(whole.ranking.front());
    }
  }
  if (auto ok = group->broadcast_from_root(verdict); !ok) return tl::unexpected(ok.error());
  if (verdict.rfind("error: ", 0) == 0) return fail(verdict.substr(7));
  if (verdict == "cancelled") {
    whole.cancelled = true;
    return whole;
  }
  const int best_index = std::stoi(verdict.substr(5));
  std::string best_bytes;
  if (owned_by(best_index, rank, ranks)) {
    GammaPlan plan;
    if (best >= 0 && indices[static_cast<std::size_t>(best)] == best_index) {
      plan = std::move(search.best_plan);
    } else {  // not this process's best by its own ranking (ties): plan it again
      PlacementOutcome outcome;
      auto again = plan_placement(best_index, outcome);
      if (!again) return tl::unexpected(again.error());
      plan = std::move(*again);
    }
    ByteWriter plan_out;
    put(plan_out, plan);
    best_bytes = plan_out.take();
  }
  auto plans = group->gather_to_root(best_bytes);
  if (!plans) return tl::unexpected(plans.error());
  if (!group->root()) {
    whole.partial = true;
    return whole;
  }
  ByteReader in((*plans)[static_cast<std::size_t>(best_index % ranks)]);
  get(in, whole.best_plan);
  if (!in.complete()) return fail("the best placement's plan is damaged in transfer");
  whole.ranks = ranks;
  whole.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report(progress, {"placements", total, total});
  return whole;
}

}  // namespace redmill::planner
