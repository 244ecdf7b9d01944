#include "planner/gamma_planner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "modal/constants.hpp"
#include "planner/cutting_frame.hpp"
#include "planner/internal/layered_path.hpp"
#include "planner/internal/node_uncertainty.hpp"
#include "planner/internal/path_shortcuts.hpp"
#include "planner/internal/plan_codec.hpp"
#include "planner/internal/point_cut.hpp"
#include "robot/branch_selection.hpp"
#include "robot/cl_path.hpp"
#include "robot/gamma_grid.hpp"
#include "robot/robot_record.hpp"

namespace redmill::planner {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string format_deg(double rad) {
  std::ostringstream out;
  out << std::round(rad_to_deg(rad) * 1000.0) / 1000.0;
  return out.str();
}

Constraint reason_of(robot::Selection status) {
  switch (status) {
    case robot::Selection::kSelected:
      return Constraint::kOk;
    case robot::Selection::kUnreachable:
      return Constraint::kUnreachable;
    case robot::Selection::kJointLimits:
      return Constraint::kJointLimits;
    case robot::Selection::kSingular:
      return Constraint::kSingular;
  }
  return Constraint::kUnreachable;
}

Expected<void> check_inputs(const PlannerInputs& inputs, const GammaSearchOptions& options) {
  if (inputs.robot == nullptr) return fail("robot: no robot given");
  if (inputs.path.empty()) return fail("path: no CL point");
  for (std::size_t i = 0; i < inputs.path.size(); ++i) {
    const auto& point = inputs.path[i];
    if (!point.position_m.allFinite() || !point.axis.allFinite() || point.axis.norm() < 1e-12) {
      return fail("path: point " + std::to_string(point.id) +
                  ": position and tool axis must be finite, the axis non-zero");
    }
  }
  for (const auto& point : inputs.path) {
    if (!point.feed_direction.allFinite()) {
      return fail("path: point " + std::to_string(point.id) + ": feed direction must be finite");
    }
  }
  if (options.dynamics) {
    if (!inputs.modes) return fail("map: no modal map (needed unless the dynamics are ignored)");
    if (!inputs.response) return fail("response: no response evaluator");
  }
  return {};
}

// Kinematics of every (point, gamma): branch tracking along gamma and along the path.
void sweep_kinematics(const PlannerInputs& inputs, const GammaSearchOptions& options,
                      GammaPlan& plan) {
  const auto& robot = *inputs.robot;
  const int n_gamma = static_cast<int>(plan.gammas_rad.size());
  const std::vector<int> order = robot::gamma_visit_order(plan.gammas_rad);
  const int g0 = order.front();

  robot::IkOptions ik_options;
  ik_options.jacobian_measures = false;
  ik_options.thresholds = options.singularity;

  std::vector<ClPoint> unit_path = inputs.path;
  for (ClPoint& point : unit_path) point.axis.normalize();
  for (std::size_t p = 0; p < inputs.path.size(); ++p) {
    auto& row = plan.candidates[p];
    for (int g : order) {
      auto& candidate = row[g];
      // Reference: the previous point at this gamma, else this point's neighbour towards g0,
      // else the previous point's nearest solved gamma, else the configured start. For the
      // first point this is robot::choose_along_gamma (robot/branch_selection.hpp).
      const robot::JointVector* reference = nullptr;
      if (p > 0 && plan.candidates[p - 1][g].has_q) reference = &plan.candidates[p - 1][g].q;
      if (reference == nullptr && g != g0) {
        const int neighbour = g > g0 ? g - 1 : g + 1;
        if (row[neighbour].has_q) reference = &row[neighbour].q;
      }
      if (reference == nullptr && p > 0) {
        for (int d = 1; d < n_gamma && reference == nullptr; ++d) {
          for (int s : {g - d, g + d}) {
            if (s >= 0 && s < n_gamma && plan.candidates[p - 1][s].has_q) {
              reference = &plan.candidates[p - 1][s].q;
              break;
            }
          }
        }
      }
      if (reference == nullptr) reference = &options.reference_q;

      const Eigen::Isometry3d target =
          robot.workpiece * robot::tool_frame(unit_path[p], candidate.gamma_rad);
      const robot::IkResult ik = robot::inverse_kinematics(robot, target, ik_options);
      const robot::BranchChoice choice = robot::nearest_solution(ik, *reference);
      candidate.reason = reason_of(choice.status);
      if (candidate.reason == Constraint::kUnreachable) candidate.detail = ik.reason;
      if (choice.selected()) {
        const robot::IkSolution& solution = ik.solutions[static_cast<std::size_t>(choice.index)];
        candidate.has_q = true;
        candidate.q = solution.q;
        candidate.branch = solution.branch;
      }
    }
  }
}

// Notes gathered by the worker threads, once each, handed out in path order (then by text) so
// that the outputs do not depend on the thread schedule.
class NoteSet {
 public:
  void add(int point, const std::string& note) {
    std::lock_guard<std::mutex> lock(mutex_);
    notes_.emplace(point, note);
  }
  std::vector<std::string> take() const {
    std::vector<std::string> out;
    for (const auto& [point, note] : notes_) out.push_back(note);
    return out;
  }
  std::vector<std::pair<int, std::string>> entries() const {
    return {notes_.begin(), notes_.end()};
  }

 private:
  std::mutex mutex_;
  std::set<std::pair<int, std::string>> notes_;
};

// Dynamics of one kinematically feasible node. model_only: the modes, the map's reach and the
// projection only (the adaptive sweep interpolates the rest).
void evaluate_dynamics(const PlannerInputs& inputs, const PointCut& cut, const ClPoint& point,
                       const GammaSearchOptions& options, stability::SdmWorkspace& workspace,
                       const ResponseEvaluator& response, NoteSet& notes, GammaCandidate& candidate,
                       SweepStats& stats, bool model_only = false) {
  robot::JointVector hull_q = candidate.q;
  auto modes = inputs.modes(candidate.q);  // base frame
  if (!modes) {
    candidate.reason = Constraint::kModel;
    candidate.detail = modes.error().message;
    return;
  }
  if (inputs.reach) {
    const MapReach reach = inputs.reach(candidate.q);
    candidate.map_nearest_sample_distance_rad = reach.nearest_sample_distance_rad;
    candidate.map_relative_sd = reach.relative_sd;
    candidate.extrapolated = reach.far || (std::isfinite(reach.relative_sd) &&
                                           reach.relative_sd > options.max_map_relative_sd);
    candidate.sample_box_excess_rad = reach.sample_box_excess_rad;
    candidate.outside_sample_box = reach.sample_box_excess_rad > options.sample_box_margin_rad;
    candidate.map_modes_missing = reach.modes_missing_at_nearest;
    candidate.sample_hull_distance_rad = reach.sample_hull_distance_rad;
    candidate.uncovered = reach.sample_hull_distance_rad >
                          GammaCandidate::kUncoveredFarFraction * reach.far_distance_rad;
    hull_q = reach.hull_nearest_q;
  }
  if (!modes->x.empty()) {
    candidate.stiffness_n_per_m[0] = modes->x.front().stiffness_n_per_m;
    candidate.frequency_hz[0] = modes->x.front().natural_frequency_hz;
  }
  if (!modes->y.empty()) {
    candidate.stiffness_n_per_m[1] = modes->y.front().stiffness_n_per_m;
    candidate.frequency_hz[1] = modes->y.front().natural_frequency_hz;
  }
  // Oriented modes: the first mode (lowest frequency) a base x or y driving point sees, with its
  // driving-point stiffness k / u_d^2 (what a per-direction model of the same cell holds).
  for (int d = 0; d < 2; ++d) {
    if (!std::isnan(candidate.stiffness_n_per_m[d])) continue;
    const ShapedMode* first = nullptr;
    for (const auto& m : modes->oriented) {
      if (std::abs(m.shape[d]) > 1e-6 * m.shape.norm() &&
          (!first || m.mode.natural_frequency_hz < first->mode.natural_frequency_hz)) {
        first = &m;
      }
    }
    if (first) {
      const double u = first->shape[d] / first->shape.norm();
      candidate.stiffness_n_per_m[d] = first->mode.stiffness_n_per_m / (u * u);
      candidate.frequency_hz[d] = first->mode.natural_frequency_hz;
    }
  }
  if (candidate.extrapolated && options.extrapolation == Extrapolation::kRefuse) {
    candidate.reason = Constraint::kExtrapolated;
    return;
  }
  auto projected = project_onto_cutting_plane(*modes, cut.frame);
  if (!projected) {
    candidate.reason = Constraint::kModel;
    candidate.detail = projected.error().message;
    return;
  }
  for (const auto& note : projected->notes)
    notes.add(candidate.point, "point " + std::to_string(point.id) + ": " + note);
  if (projected->modes.empty()) {
    candidate.reason = Constraint::kModel;
    candidate.detail = "no mode has a component in the cutting plane";
    return;
  }
  if (model_only) return;
  stability::MillingJob job = cut.job;
  job.modes = std::move(projected->modes);
  auto sdm = stability::sdm_stability(job, options.sdm, workspace);
  if (!sdm) {
    candidate.reason = Constraint::kModel;
    candidate.detail = sdm.error().message;
    return;
  }
  ++stats.nodes_evaluated;
  if (sdm->reused) {
    ++stats.sdm_reused;
  } else {
    ++stats.sdm_solves;
    stats.sdm_warm_started += sdm->warm_started ? 1 : 0;
    stats.krylov_vectors += sdm->krylov_dimension;
  }
  candidate.spectral_radius = sdm->spectral_radius;
  candidate.stable = sdm->spectral_radius < 1.0;
  if (inputs.mode_draws && options.uncertainty_draws > 0) {
    if (options.hull_margin && candidate.stable &&
        candidate.sample_hull_distance_rad > GammaSearchOptions::kHullToleranceRad) {
      if (auto margin = extrapolation_margin(inputs.modes, hull_q, cut.frame, cut.job, options,
                                             workspace, candidate);
          !margin) {
        candidate.reason = Constraint::kModel;
        candidate.detail = "the map at the samples' hull: " + margin.error().message;
        return;
      }
    }
    if (auto drawn = evaluate_stability_draws(inputs.mode_draws, cut.frame, cut.job, options,
                                              workspace, candidate);
        !drawn) {
      candidate.reason = Constraint::kModel;
      candidate.detail = drawn.error().message;
      return;
    }
    if (std::isfinite(candidate.extrapolation_margin) && !probably_stable(candidate, options)) {
      GammaCandidate plain = candidate;
      plain.extrapolation_margin = std::numeric_limits<double>::quiet_NaN();
      if (evaluate_stability_draws(inputs.mode_draws, cut.frame, cut.job, options, workspace,
                                   plain)) {
        candidate.margin_refused = probably_stable(plain, options);
      }
    }
  }
  if (!candidate.stable || !probably_stable(candidate, options)) {
    candidate.reason = Constraint::kUnstable;
    return;
  }
  auto metrics = response(job);
  if (!metrics) {
    candidate.reason = Constraint::kResponse;
    candidate.detail = metrics.error().message;
    return;
  }
  candidate.response = *metrics;
  candidate.has_response = true;
  candidate.objective = objective_value(options.objective, *metrics);
  if (!std::isfinite(candidate.objective)) {
    candidate.reason = Constraint::kResponse;
    candidate.detail = "objective is not finite";
  }
}

// A distributed sweep's end (PlannerInputs::group): this process's chunks go to the root, which
// puts every process's nodes and notes into its plan; the other processes' plans are partial.
// Returns false when some process was cancelled.
Expected<bool> gather_sweep(ProcessGroup& group, const std::vector<PointRange>& chunks,
                            bool finished, NoteSet& notes, GammaPlan& plan) {
  const auto each_node = [&](int rank, const auto& visit) {
    for (int c = 0; c < static_cast<int>(chunks.size()); ++c) {
      if (!owned_by(c, rank, group.size())) continue;
      for (int p = chunks[c].begin; p < chunks[c].end; ++p) {
        for (auto& candidate : plan.candidates[static_cast<std::size_t>(p)]) visit(candidate);
      }
    }
  };
  ByteWriter out;
  out.put(finished);
  const auto local_notes = notes.entries();
  out.put(static_cast<std::uint64_t>(local_notes.size()));
  for (const auto& [point, note] : local_notes) {
    out.put(point);
    out.put(note);
  }
  out.put(plan.sweep);
  each_node(group.rank(), [&](const GammaCandidate& candidate) { put(out, candidate); });
  auto parts = group.gather_to_root(out.take());
  if (!parts) return tl::unexpected(parts.error());
  plan.ranks = group.size();
  if (!group.root()) {
    plan.partial = true;
    return finished;
  }
  bool all_finished = finished;
  for (int rank = 1; rank < group.size(); ++rank) {
    ByteReader in((*parts)[static_cast<std::size_t>(rank)]);
    bool rank_finished = false;
    in.get(rank_finished);
    all_finished = all_finished && rank_finished;
    std::uint64_t note_count = 0;
    in.get(note_count);
    for (std::uint64_t n = 0; n < note_count && in.ok(); ++n) {
      int point = 0;
      std::string note;
      in.get(point);
      in.get(note);
      notes.add(point, note);
    }
    SweepStats stats;
    in.get(stats);
    plan.sweep += stats;
    each_node(rank, [&](GammaCandidate& candidate) { get(in, candidate); });
    if (!in.complete()) {
      return fail("the sweep results of rank " + std::to_string(rank) + " are damaged");
    }
  }
  return all_finished;
}

// What a worker keeps from chunk to chunk: one SDM workspace per gamma (restarted at every
// chunk's first point, so nothing is borrowed across chunks) and its response evaluator.
struct ChunkWorker {
  std::vector<stability::SdmWorkspace> sdm;  // per gamma index
  ResponseEvaluator response;
};

// Evaluates the dynamics of the chunk's points in path order (every point, or with
// options.adaptive_stride > 1 a subset refined by bisection and the rest interpolated).
// on_nodes(count) reports progress and returns false to stop. Returns false when stopped.
bool evaluate_chunk(const PlannerInputs& inputs, const std::vector<PointCut>& cuts,
                    const GammaSearchOptions& options, const PointRange& chunk, GammaPlan& plan,
                    ChunkWorker& worker, NoteSet& notes, SweepStats& stats,
                    const std::function<bool(std::size_t)>& on_nodes) {
  for (auto& workspace : worker.sdm) workspace.restart();
  const auto cutting = [&](int p) { return plan.path[static_cast<std::size_t>(p)].cutting(); };
  const auto evaluate_point = [&](int p) {
    const auto point = static_cast<std::size_t>(p);
    std::size_t count = 0;
    auto& row = plan.candidates[point];
    for (std::size_t g = 0; g < row.size(); ++g) {
      if (!row[g].has_q) continue;
      evaluate_dynamics(inputs, cuts[point], plan.path[point], options, worker.sdm[g],
                        worker.response, notes, row[g], stats);
      ++count;
    }
    return on_nodes(count);
  };
  const int stride = options.adaptive_stride;
  if (stride <= 1) {
    for (int p = chunk.begin; p < chunk.end; ++p) {
      if (cutting(p) && !evaluate_point(p)) return false;
    }
    return true;
  }
  // Adaptive: anchors every stride points and at the last point. A non-cutting point is an
  // anchor too (it has no dynamics to interpolate across), and so are both sides of a break in
  // the cut: the feed direction or the tool axis turning by more than 2 deg between consecutive
  // points (a corner, a stepover) or a change of feed per tooth. Interpolation only spans a
  // smoothly varying cut.
  const double cos_break = std::cos(deg_to_rad(2.0));
  const auto cut_break = [&](int p) {  // between p - 1 and p
    if (p <= chunk.begin || p >= chunk.end) return false;
    const PointCut& a = cuts[static_cast<std::size_t>(p - 1)];
    const PointCut& b = cuts[static_cast<std::size_t>(p)];
    return a.frame.feed.dot(b.frame.feed) < cos_break ||
           a.frame.axis.dot(b.frame.axis) < cos_break ||
           a.job.cut.feed_per_tooth_m != b.job.cut.feed_per_tooth_m;
  };
  std::vector<int> anchors;
  for (int p = chunk.begin; p < chunk.end; ++p) {
    if ((p - chunk.begin) % stride == 0 || p + 1 == chunk.end || !cutting(p) || cut_break(p) ||
        cut_break(p + 1)) {
      anchors.push_back(p);
    }
  }
  // Interior points of [a, b]: interpolated where the rows agree, else bisected.
  const std::function<bool(int, int)> refine = [&](int a, int b) -> bool {
    if (b - a <= 1) return true;
    if (!cutting(a) || !cutting(b) ||
        !rows_agree(plan.candidates[a], plan.candidates[b], options)) {
      const int mid = a + (b - a) / 2;
      if (!evaluate_point(mid)) return false;
      return refine(a, mid) && refine(mid, b);
    }
    for (int p = a + 1; p < b; ++p) {
      const auto point = static_cast<std::size_t>(p);
      const double t = static_cast<double>(p - a) / static_cast<double>(b - a);
      auto& row = plan.candidates[point];
      std::size_t count = 0;
      for (std::size_t g = 0; g < row.size(); ++g) {
        if (!row[g].has_q) continue;
        ++count;
        evaluate_dynamics(inputs, cuts[point], plan.path[point], options, worker.sdm[g],
                          worker.response, notes, row[g], stats, true);
        if (!row[g].feasible()) continue;
        const auto& from = plan.candidates[a][g];
        const auto& to = plan.candidates[b][g];
        if (has_dynamics(from) && has_dynamics(to)) {
          interpolate_dynamics(from, to, t, options.objective, row[g]);
          ++stats.nodes_interpolated;
        } else {
          // The ends have no dynamics at this gamma (removed before the SDM) but this node
          // has: computed.
          evaluate_dynamics(inputs, cuts[point], plan.path[point], options, worker.sdm[g],
                            worker.response, notes, row[g], stats);
        }
      }
      if (!on_nodes(count)) return false;
    }
    return true;
  };
  // Interval by interval, so that a warm start or a reuse comes from a nearby point.
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    if (cutting(anchors[i]) && !evaluate_point(anchors[i])) return false;
    if (i > 0 && !refine(anchors[i - 1], anchors[i])) return false;
  }
  return true;
}

Expected<bool> sweep_dynamics(const PlannerInputs& inputs, const GammaSearchOptions& options,
                              GammaPlan& plan, const ProgressCallback& progress) {
  std::vector<PointCut> cuts;
  for (std::size_t p = 0; p < plan.candidates.size(); ++p) {
    cuts.push_back(plan.path[p].cutting() ? point_cut(inputs, plan.path[p])
                                          : PointCut{CuttingFrame{}, inputs.job});
    for (auto& candidate : plan.candidates[p]) {
      if (candidate.has_q && !plan.path[p].cutting()) {
        candidate.objective = 0.0;  // a non-cutting move: kinematics only
      }
    }
  }
  // The unit of work is a chunk of consecutive points (node_chunks): a worker evaluates a whole
  // chunk in path order, so what one node may borrow from its neighbour stays inside the chunk
  // and the results do not depend on the number of threads, nor on the processes of a group
  // (each evaluates the chunks it owns). Without a shortcut no node borrows anything, so every
  // point is a chunk of its own: a short path still shares out over threads and ranks.
  const bool borrows =
      options.sdm.warm_start || options.sdm.reuse_tolerance > 0.0 || options.adaptive_stride > 1;
  const std::vector<PointRange> chunks =
      node_chunks(static_cast<int>(plan.candidates.size()), borrows ? options.chunk_points : 1);
  ProcessGroup* group =
      inputs.group != nullptr && inputs.group->size() > 1 ? inputs.group : nullptr;
  std::vector<std::size_t> owned;
  std::size_t node_count = 0;
  for (std::size_t c = 0; c < chunks.size(); ++c) {
    if (group != nullptr && !owned_by(static_cast<int>(c), group->rank(), group->size())) continue;
    owned.push_back(c);
    for (int p = chunks[c].begin; p < chunks[c].end; ++p) {
      const auto point = static_cast<std::size_t>(p);
      if (!plan.path[point].cutting()) continue;
      for (const auto& candidate : plan.candidates[point]) node_count += candidate.has_q ? 1 : 0;
    }
  }
  NoteSet notes;
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, std::max(1, static_cast<int>(owned.size())));
  plan.threads = threads;
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::atomic<bool> stop{false};
  std::mutex progress_mutex;
  std::mutex stats_mutex;
  auto worker = [&](int thread) {
    ChunkWorker chunk_worker;
    chunk_worker.sdm.resize(plan.gammas_rad.size());
    chunk_worker.response = inputs.response();
    SweepStats stats;
    const auto on_nodes = [&](std::size_t count) {
      if (count == 0) return !stop.load();
      const std::size_t finished = done.fetch_add(count) + count;
      if (thread == 0 || finished == node_count) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        if (!report(progress, {"gamma sweep", finished, node_count})) stop.store(true);
      }
      return !stop.load();
    };
    for (;;) {
      if (stop.load()) break;
      const std::size_t k = next.fetch_add(1);
      if (k >= owned.size()) break;
      if (!evaluate_chunk(inputs, cuts, options, chunks[owned[k]], plan, chunk_worker, notes, stats,
                          on_nodes)) {
        break;
      }
    }
    std::lock_guard<std::mutex> lock(stats_mutex);
    plan.sweep += stats;
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& thread : pool) thread.join();
  bool finished = !stop.load();
  if (group != nullptr) {
    auto gathered = gather_sweep(*group, chunks, finished, notes, plan);
    if (!gathered) return gathered;
    finished = *gathered;
  }
  for (auto& note : notes.take()) plan.notes.push_back(std::move(note));
  return finished;
}

int per_point_best(const std::vector<GammaCandidate>& row) {
  int best = -1;
  for (int g = 0; g < static_cast<int>(row.size()); ++g) {
    if (!row[g].feasible()) continue;
    if (best < 0 || row[g].objective < row[best].objective ||
        (row[g].objective == row[best].objective &&
         std::abs(row[g].gamma_rad) < std::abs(row[best].gamma_rad))) {
      best = g;
    }
  }
  return best;
}

std::string describe_removed(const ClPoint& point, const std::vector<GammaCandidate>& row) {
  std::ostringstream out;
  out << "point " << point.id << ": no feasible gamma:";
  for (std::size_t g = 0; g < row.size(); ++g) {
    out << (g == 0 ? " " : ", ") << format_deg(row[g].gamma_rad) << " deg "
        << to_string(row[g].reason);
    if (row[g].reason == Constraint::kUnstable) {
      out << " (spectral radius " << row[g].spectral_radius << ")";
    }
  }
  return out.str();
}

}  // namespace

const char* to_string(Objective objective) {
  switch (objective) {
    case Objective::kDri:
      return "dri";
    case Objective::kRa:
      return "ra";
    case Objective::kSle:
      return "sle";
  }
  return "?";
}

Expected<Objective> parse_objective(const std::string& text) {
  if (text == "dri") return Objective::kDri;
  if (text == "ra") return Objective::kRa;
  if (text == "sle") return Objective::kSle;
  return fail("gamma.objective = \"" + text + "\": must be \"dri\", \"ra\" or \"sle\"");
}

const char* to_string(Constraint constraint) {
  switch (constraint) {
    case Constraint::kOk:
      return "ok";
    case Constraint::kUnreachable:
      return "unreachable";
    case Constraint::kJointLimits:
      return "joint_limits";
    case Constraint::kSingular:
      return "singular";
    case Constraint::kModel:
      return "model";
    case Constraint::kUnstable:
      return "unstable";
    case Constraint::kResponse:
      return "response";
    case Constraint::kExtrapolated:
      return "extrapolated";
  }
  return "?";
}

const char* to_string(Extrapolation extrapolation) {
  return extrapolation == Extrapolation::kRefuse ? "refuse" : "flag";
}

Expected<Extrapolation> parse_extrapolation(const std::string& text) {
  if (text == "refuse") return Extrapolation::kRefuse;
  if (text == "flag") return Extrapolation::kFlag;
  return fail("gamma.extrapolation = \"" + text + "\": must be \"refuse\" or \"flag\"");
}

double objective_value(Objective objective, const ResponseMetrics& response) {
  switch (objective) {
    case Objective::kDri:
      return response.dri;
    case Objective::kRa:
      return response.ra_um;
    case Objective::kSle: {
      // The larger error of the walls the cut leaves (NaN = that wall is not machined).
      double worst = -kInf;
      for (double sle : {response.sle_up_um, response.sle_down_um}) {
        if (std::isfinite(sle)) worst = std::max(worst, std::abs(sle));
      }
      return worst == -kInf ? kInf : worst;
    }
  }
  return kInf;
}

Expected<void> GammaSearchOptions::check() const {
  auto bad = [](const std::string& key, double value, const std::string& rule) {
    std::ostringstream out;
    out << key << " = " << value << ": " << rule;
    return fail(out.str());
  };
  if (!std::isfinite(gamma_min_rad) || !std::isfinite(gamma_max_rad)) {
    return fail("gamma.min_deg / gamma.max_deg: must be finite");
  }
  if (gamma_max_rad < gamma_min_rad) {
    return bad("gamma.max_deg", rad_to_deg(gamma_max_rad),
               "must be >= gamma.min_deg = " + format_deg(gamma_min_rad));
  }
  if (!(gamma_step_rad > 0.0) || !std::isfinite(gamma_step_rad)) {
    return bad("gamma.step_deg", rad_to_deg(gamma_step_rad), "must be > 0");
  }
  if ((gamma_max_rad - gamma_min_rad) / gamma_step_rad > 100000.0) {
    return bad("gamma.step_deg", rad_to_deg(gamma_step_rad), "gives more than 100000 gamma values");
  }
  if (!(joint_jump_weight_per_rad >= 0.0) || !std::isfinite(joint_jump_weight_per_rad)) {
    return bad("gamma.joint_jump_weight_per_deg", joint_jump_weight_per_rad * kPi / 180.0,
               "must be finite and >= 0");
  }
  if (!(max_joint_jump_rad > 0.0)) {
    return bad("gamma.max_joint_jump_deg", rad_to_deg(max_joint_jump_rad), "must be > 0");
  }
  if (threads < 0) return bad("gamma.threads", threads, "must be >= 0 (0 = all cores)");
  if (chunk_points < 1) return bad("gamma.chunk_points", chunk_points, "must be >= 1");
  if (adaptive_stride < 1 || adaptive_stride > 1024) {
    return bad("gamma.adaptive_stride", adaptive_stride, "must lie in [1, 1024] (1 = off)");
  }
  if (!(adaptive_rho_tolerance > 0.0 && adaptive_rho_tolerance < 1.0)) {
    return bad("gamma.adaptive_rho_tolerance", adaptive_rho_tolerance, "must lie in (0, 1)");
  }
  if (!(adaptive_dri_tolerance > 0.0 && adaptive_dri_tolerance < 1.0)) {
    return bad("gamma.adaptive_dri_tolerance", adaptive_dri_tolerance, "must lie in (0, 1)");
  }
  if (!(max_map_relative_sd > 0.0) || !std::isfinite(max_map_relative_sd)) {
    return bad("gamma.max_map_relative_sd", max_map_relative_sd, "must be finite and > 0");
  }
  if (!(sample_box_margin_rad >= 0.0) || !std::isfinite(sample_box_margin_rad)) {
    return bad("gamma.sample_box_margin_deg", rad_to_deg(sample_box_margin_rad),
               "must be finite and >= 0");
  }
  if (uncertainty_draws != 0 &&
      (uncertainty_draws < 2 || uncertainty_draws > kMaxUncertaintyDraws)) {
    return bad("gamma.uncertainty_draws", uncertainty_draws,
               "must be 0 (off) or in [2, " + std::to_string(kMaxUncertaintyDraws) + "]");
  }
  if (!(min_stability_probability > 0.0 && min_stability_probability < 1.0)) {
    return bad("gamma.min_stability_probability", min_stability_probability, "must be in (0, 1)");
  }
  if (!(objective_quantile == 0.0 || (objective_quantile >= 0.5 && objective_quantile < 1.0))) {
    return bad("gamma.objective_quantile", objective_quantile,
               "must be 0 (the mean) or in [0.5, 1)");
  }
  if (!reference_q.allFinite()) return fail("reference_q: must be finite");
  return stability::check(sdm);
}

std::vector<double> GammaSearchOptions::gamma_grid() const {
  return robot::GammaRange{gamma_min_rad, gamma_max_rad, gamma_step_rad}.values();
}

std::vector<PointRange> node_chunks(int point_count, int chunk_points) {
  std::vector<PointRange> chunks;
  const int size = std::max(1, chunk_points);
  for (int begin = 0; begin < point_count; begin += size)
    chunks.push_back({begin, std::min(point_count, begin + size)});
  return chunks;
}

std::string GammaPlan::brief_report() const {
  std::ostringstream out;
  out << (success ? "gamma plan: " : "gamma plan FAILED: ") << points.size() << " points x "
      << gammas_rad.size() << " gamma values, " << threads << " threads, " << seconds << " s";
  if (!message.empty()) out << "; " << message;
  return out.str();
}

Expected<GammaPlan> plan_gamma(const PlannerInputs& inputs, const GammaSearchOptions& options,
                               const ProgressCallback& progress) {
  if (auto ok = options.check(); !ok) return tl::unexpected(ok.error());
  if (auto ok = check_inputs(inputs, options); !ok) return tl::unexpected(ok.error());
  const auto start = std::chrono::steady_clock::now();

  GammaPlan plan;
  plan.provenance.robot_name = inputs.robot->name;
  plan.provenance.robot_fingerprint = robot::kinematic_fingerprint(*inputs.robot);
  plan.provenance.robot_toml = robot::robot_toml_text(*inputs.robot);
  const auto& cut = inputs.job.cut;
  const double feed = cut.feed_per_tooth_m * inputs.job.tool.teeth * cut.spindle_rpm / 60.0;
  plan.provenance.feed_m_per_s = std::isfinite(feed) && feed > 0.0 ? feed : 0.0;
  plan.path = inputs.path;
  for (ClPoint& point : plan.path) point.axis.normalize();
  auto feeds = robot::assign_feed_directions(plan.path);
  if (!feeds) return tl::unexpected(feeds.error());
  if (feeds->single_point) {
    const Eigen::Vector3d& f = plan.path[0].feed_direction;
    std::ostringstream note;
    note << "the path has a single point: no move gives its feed direction, taken along the tool "
            "frame's x at gamma = 0, ("
         << f.x() << ", " << f.y() << ", " << f.z() << ")";
    plan.notes.push_back(note.str());
  }
  plan.gammas_rad = options.gamma_grid();
  const int n_points = static_cast<int>(inputs.path.size());
  const int n_gamma = static_cast<int>(plan.gammas_rad.size());
  plan.candidates.assign(n_points, std::vector<GammaCandidate>(n_gamma));
  for (int p = 0; p < n_points; ++p) {
    for (int g = 0; g < n_gamma; ++g) {
      plan.candidates[p][g].point = p;
      plan.candidates[p][g].gamma_rad = plan.gammas_rad[g];
    }
  }
  sweep_kinematics(inputs, options, plan);
  if (options.dynamics) {
    const auto finished = sweep_dynamics(inputs, options, plan, progress);
    if (!finished) return tl::unexpected(finished.error());
    if (plan.partial) {
      plan.message = "this process's share of the sweep went to rank 0";
      plan.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return plan;
    }
    if (!*finished) {
      plan.cancelled = true;
      plan.message = "cancelled";
      return plan;
    }
    plan.uncertainty = inputs.mode_draws && options.uncertainty_draws > 0;
    // Beyond the sampled box the draws cannot vouch for stability (GammaSearchOptions).
    for (auto& row : plan.candidates) {
      for (auto& c : row) {
        if (!c.outside_sample_box || !std::isfinite(c.stability_probability) ||
            c.stability_probability <= GammaSearchOptions::kOutsideBoxStabilityProbability) {
          continue;
        }
        c.stability_probability = GammaSearchOptions::kOutsideBoxStabilityProbability;
        ++plan.capped_probability_nodes;
        if (c.feasible() && !probably_stable(c, options)) c.reason = Constraint::kUnstable;
      }
    }
    if (plan.uncertainty) draw_objectives(inputs, options, plan);
  } else {
    plan.threads = 1;
    for (auto& row : plan.candidates) {
      for (auto& candidate : row) {
        if (candidate.feasible()) candidate.objective = 0.0;
      }
    }
  }

  plan.points.resize(n_points);
  std::vector<std::string> failures;
  for (int p = 0; p < n_points; ++p) {
    auto& point = plan.points[p];
    point.point = p;
    const auto& row = plan.candidates[p];
    for (int g = 0; g < n_gamma; ++g) {
      point.removed[static_cast<int>(row[g].reason)] += row[g].feasible() ? 0 : 1;
      plan.extrapolated_nodes += row[g].extrapolated ? 1 : 0;
      plan.outside_sample_box_nodes += row[g].outside_sample_box ? 1 : 0;
      plan.missing_mode_nodes += row[g].map_modes_missing > 0 ? 1 : 0;
      plan.outside_sample_hull_nodes +=
          row[g].sample_hull_distance_rad > GammaSearchOptions::kHullToleranceRad ? 1 : 0;
      plan.margin_nodes += std::isfinite(row[g].extrapolation_margin) ? 1 : 0;
      plan.margin_refused_nodes += row[g].margin_refused ? 1 : 0;
      point.uncovered_nodes += row[g].uncovered ? 1 : 0;
      plan.low_probability_nodes += row[g].reason == Constraint::kUnstable && row[g].stable ? 1 : 0;
      if (plan.gammas_rad[g] == 0.0) point.gamma_zero = g;
    }
    plan.low_confidence_points += point.low_confidence() ? 1 : 0;
    point.per_point_best = per_point_best(row);
    if (point.per_point_best < 0) failures.push_back(describe_removed(inputs.path[p], row));
  }
  if (plan.missing_mode_nodes > 0) {
    plan.notes.push_back(std::to_string(plan.missing_mode_nodes) +
                         " nodes: a mode of the map is missing at their nearest sample (a campaign "
                         "posture that lost it); it is predicted there from the samples that have "
                         "it, farther away (map predict names it)");
  }
  if (!failures.empty()) {
    std::ostringstream out;
    for (std::size_t i = 0; i < failures.size(); ++i) out << (i ? "; " : "") << failures[i];
    plan.message = out.str();
    plan.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return plan;
  }

  if (!options.smooth) {
    for (auto& point : plan.points) {
      point.chosen = point.per_point_best;
      plan.total_cost += plan.candidates[point.point][point.chosen].objective;
    }
  } else {
    std::vector<std::vector<double>> cost(n_points, std::vector<double>(n_gamma, kInf));
    for (int p = 0; p < n_points; ++p) {
      for (int g = 0; g < n_gamma; ++g) {
        if (plan.candidates[p][g].feasible()) cost[p][g] = plan.candidates[p][g].objective;
      }
    }
    const auto edge = [&](int layer, int from, int to) {
      const double jump =
          robot::joint_step(plan.candidates[layer - 1][from].q, plan.candidates[layer][to].q);
      if (jump > options.max_joint_jump_rad) return kInf;
      return options.joint_jump_weight_per_rad * jump;
    };
    const LayeredPathResult path = shortest_layered_path(cost, edge);
    if (!path.found) {
      std::ostringstream out;
      out << "no gamma sequence keeps every joint jump within gamma.max_joint_jump_deg = "
          << rad_to_deg(options.max_joint_jump_rad) << " between point "
          << inputs.path[path.blocked_layer - 1].id << " and point "
          << inputs.path[path.blocked_layer].id;
      plan.message = out.str();
      plan.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return plan;
    }
    plan.total_cost = path.cost;
    for (int p = 0; p < n_points; ++p) plan.points[p].chosen = path.nodes[p];
  }
  for (int p = 1; p < n_points; ++p) {
    plan.points[p].joint_jump_rad =
        robot::joint_step(plan.candidates[p - 1][plan.points[p - 1].chosen].q,
                          plan.candidates[p][plan.points[p].chosen].q);
  }
  plan.success = true;
  plan.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ostringstream out;
  out << "objective " << to_string(options.objective) << ", "
      << (options.smooth ? "smoothed" : "per point") << ", total cost " << plan.total_cost;
  plan.message = out.str();
  return plan;
}

}  // namespace redmill::planner
