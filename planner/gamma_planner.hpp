#pragma once
// The gamma optimizer (Liu et al. 2024, Eq. 3 and Fig. 3, plus path smoothing): for every
// CL point and every redundant angle gamma on a grid, the joint solution that continues the path,
// its joint limits and singularity margin, the tool-tip modes predicted at that posture, the
// spectral radius of the milling map at the requested depth and the dynamic response (the
// objective); then the gamma sequence along the path, either per point (smooth = false) or as the
// shortest path over (point, gamma) nodes with a joint-jump penalty and a hard jump bound.
//
// Ceres style: GammaSearchOptions (documented defaults, check()), plan_gamma(), GammaPlan (what
// happened, with a message; an infeasible job is a plan with success = false, not an error).
// SI inside: metres, radians.
#include <array>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "modal/constants.hpp"
#include "modal/error.hpp"
#include "modal/progress.hpp"
#include "planner/process_group.hpp"
#include "robot/cl_path.hpp"
#include "robot/opw_robot.hpp"
#include "stability/dynamic_response_index.hpp"
#include "stability/milling_model.hpp"
#include "stability/sdm.hpp"

namespace redmill::planner {

// The CL point of robot/cl_path.hpp (id = the point number in the output files). The planner
// normalises the tool axis.
using ClPoint = robot::ClPoint;

enum class Objective { kDri, kRa, kSle };
const char* to_string(Objective objective);  // "dri", "ra", "sle"
Expected<Objective> parse_objective(const std::string& text);

// Why a (point, gamma) node was removed; kOk for a feasible one. The order is the order of the
// checks: the first failing constraint is recorded.
enum class Constraint {
  kOk,
  kUnreachable,  // no IK solution (pose out of the workspace)
  kJointLimits,  // solutions exist, none within the joint limits
  kSingular,     // the in-limit solutions are all within the singularity margin
  kModel,        // the modal map could not predict modes at the posture
  kUnstable,     // spectral radius >= 1 at the requested depth, or (with draws) the stability
                 // probability below GammaSearchOptions::min_stability_probability
  kResponse,     // the dynamic response could not be computed
  // The map's prediction at the posture is an extrapolation (GammaSearchOptions::extrapolation =
  // kRefuse). Checked after kModel, before kUnstable; last in the enum so that the codes of the
  // others stay as they were.
  kExtrapolated,
};
const char* to_string(Constraint constraint);  // "ok", "unreachable", "joint_limits", ...
inline constexpr int kConstraintCount = 8;

// The dynamic response of a stable cut is stability::DynamicResponseSummary (µm, as the
// `redmill dri` JSON); the objectives read dri (the index [dri] definition selects), ra_um and
// sle_*_um.
using ResponseMetrics = stability::DynamicResponseSummary;

// Computes the response of one job (its modes already set to the posture's). One evaluator per
// worker thread is made by the factory, so an evaluator may keep mutable workspaces.
using ResponseEvaluator = std::function<Expected<ResponseMetrics>(const stability::MillingJob&)>;
using ResponseEvaluatorFactory = std::function<ResponseEvaluator()>;

// Tool-tip modes in the robot base frame at a joint vector (x and y lists: modes along base x and
// y; oriented: shapes in the base frame); must be thread-safe. The planner projects them onto
// each point's cutting plane (planner/cutting_frame.hpp).
using ModesAtPosture = std::function<Expected<stability::ToolTipModes>(const robot::JointVector&)>;

// How far a posture is from what the map knows (planner_models.hpp: reach_from_map).
struct MapReach {
  double nearest_sample_distance_rad = 0.0;  // map metric
  bool far = false;                          // beyond the map's far distance
  // GP: the largest predictive sd relative to the value over the modal parameters; NaN for IDW
  // (no variance).
  double relative_sd = std::numeric_limits<double>::quiet_NaN();
  // How far beyond the samples' joint box the posture lies: the largest amount by which one of
  // its joints is below the samples' smallest or above their largest angle of that joint (rad,
  // no wrapping); 0 inside the box.
  double sample_box_excess_rad = 0.0;
  // Oriented map: how many of its modes the nearest sample lacks (a posture of the campaign that
  // lost them; they come from samples farther away).
  int modes_missing_at_nearest = 0;
  // How far the posture lies outside the convex hull of the samples' joint vectors (map metric,
  // rad; planner/sample_hull.hpp), 0 inside, and the hull's point nearest it (q inside).
  double sample_hull_distance_rad = 0.0;
  robot::JointVector hull_nearest_q = robot::JointVector::Zero();
  // The map's far distance (map metric, rad; infinite when unknown).
  double far_distance_rad = std::numeric_limits<double>::infinity();
};
using ReachAtPosture = std::function<MapReach(const robot::JointVector&)>;

// Joint draws of the tool-tip modes at a joint vector from the map's posterior (base frame, as
// ModesAtPosture), the same number at every posture, reproducibly (planner_models.hpp:
// mode_draws_from_map); must be thread-safe. Empty for a map without predictive variance (IDW).
using ModeDrawsAtPosture =
    std::function<Expected<std::vector<stability::ToolTipModes>>(const robot::JointVector&)>;

// What the planner does with a node whose prediction is an extrapolation (far from every
// sample, or GP relative sd above GammaSearchOptions::max_map_relative_sd).
enum class Extrapolation { kRefuse, kFlag };
const char* to_string(Extrapolation extrapolation);  // "refuse", "flag"
Expected<Extrapolation> parse_extrapolation(const std::string& text);

struct GammaSearchOptions {
  // The gamma grid (robot/gamma_grid.hpp): min, min + step, ..., up to max (inclusive within
  // step / 1000).
  double gamma_min_rad = deg_to_rad(-45.0);
  double gamma_max_rad = deg_to_rad(45.0);
  double gamma_step_rad = deg_to_rad(5.0);
  Objective objective = Objective::kDri;
  // true: shortest path over (point, gamma) with the joint-jump penalty and bound below;
  // false: the per-point optimum.
  bool smooth = true;
  // Penalty per rad of joint jump between consecutive points (objective units per rad). The jump
  // is the largest absolute joint difference.
  double joint_jump_weight_per_rad = 1.0;
  // Hard bound on that jump; edges above it are forbidden (smooth = true only).
  double max_joint_jump_rad = deg_to_rad(30.0);
  // false: ignore the dynamics (no map, no stability, no response): kinematics only, every
  // feasible node costs 0 and the smoothed plan minimises joint jumps.
  bool dynamics = true;
  // Singularity margin of the IK solutions.
  robot::SingularityThresholds singularity;
  // Starting configuration of the branch tracking: the first point's solution at the gamma
  // nearest 0 is the in-limit, non-singular one nearest to it.
  robot::JointVector reference_q = robot::JointVector::Zero();
  stability::SdmOptions sdm;
  // Worker threads over (point, gamma) nodes; 0 = std::thread::hardware_concurrency().
  int threads = 0;
  // Points per unit of work of the dynamics sweep (node_chunks) when a path shortcut is on
  // (without one, every point is a unit); the results do not depend on the thread count.
  int chunk_points = 16;
  // Shortcuts along the path (docs/design.md, "Cheaper nodes along a path"). Each one borrows
  // only from the same chunk and starts fresh at its first point, so the results do not depend
  // on the threads or on how the chunks are distributed. Warm-started eigen-solves and
  // step-matrix reuse are sdm.warm_start and sdm.reuse_tolerance (stability/sdm.hpp): each gamma
  // keeps its own SDM workspace through the chunk.
  // Adaptive evaluation: the SDM and the response are computed at every adaptive_stride-th
  // point of a chunk and at its last point; the points between are interpolated (linearly in
  // the point index) when the two bracketing rows agree (planner/internal/path_shortcuts.hpp:
  // the same per-point best gamma, the same reason at every gamma, spectral radii within
  // adaptive_rho_tolerance of each other and farther than that from 1, objective and dri within
  // adaptive_dri_tolerance relative), else the interval is bisected at an evaluated point.
  // 1 = every point evaluated (off).
  int adaptive_stride = 1;
  double adaptive_rho_tolerance = 0.01;  // absolute, on the spectral radius; in (0, 1)
  double adaptive_dri_tolerance = 0.02;  // relative, on the objective and the dri; in (0, 1)
  // Nodes beyond the map's reach: removed (kRefuse, reason kExtrapolated) or kept and flagged.
  Extrapolation extrapolation = Extrapolation::kRefuse;
  // A GP prediction whose largest relative sd exceeds this is an extrapolation too (> 0).
  double max_map_relative_sd = 0.25;
  // A node whose joints leave the map's sample box (MapReach::sample_box_excess_rad) by more than
  // this is outside the sampled box: the map extrapolates there, and its draws, centred on that
  // extrapolation, cannot vouch for stability, so its stability probability is capped at
  // kOutsideBoxStabilityProbability (>= 0).
  double sample_box_margin_rad = deg_to_rad(360.0);  // off by default (no node is that far out)
  static constexpr double kOutsideBoxStabilityProbability = 0.25;
  // The extrapolation margin (docs/design.md "Uncertainty to the decision"): at a node outside
  // the convex hull of the map's samples (MapReach::sample_hull_distance_rad above
  // kHullToleranceRad) whose point prediction is stable, the map is also asked at the hull's
  // nearest point; the change of the spectral radius between the two, |rho(q) - rho(q_hull)|,
  // is what the prediction owes to extrapolation, and a draw counts as stable only when its rho
  // plus that margin is below 1. Draws only (point values are not changed). false = off.
  bool hull_margin = true;
  // Closer to the hull than this (map metric) a node is taken as inside: the sag of the path's
  // posture surface between dense samples, where the margin is negligible (measured at most
  // 0.07 per degree of hull distance on the synthetic cell) and one more SDM solve per node
  // would not be.
  static constexpr double kHullToleranceRad = deg_to_rad(0.25);
  // Uncertainty to the decision (PlannerInputs::mode_draws, planner/node_uncertainty.hpp): joint
  // posterior draws of the modes per node (0 = off; else >= 2, at most kMaxUncertaintyDraws).
  int uncertainty_draws = 32;
  // A node is feasible only if the fraction of its draws with rho < 1 is at least this, in (0, 1).
  double min_stability_probability = 0.95;
  // What the plan minimises at a node with draws: 0 = the mean objective over the stable draws;
  // in [0.5, 1): that upper quantile of it.
  double objective_quantile = 0.0;
  static constexpr int kMaxUncertaintyDraws = 1024;

  Expected<void> check() const;  // names the option and the value at fault
  std::vector<double> gamma_grid() const;
};

// A range [begin, end) of path points.
struct PointRange {
  int begin = 0;
  int end = 0;
};
// The dynamics sweep's units of work: consecutive points, chunk_points at a time (the last chunk
// may be shorter). Every node of a chunk is evaluated by one worker in path order.
std::vector<PointRange> node_chunks(int point_count, int chunk_points);

// One (point, gamma) node of the sweep.
struct GammaCandidate {
  int point = 0;  // index into the path
  double gamma_rad = 0.0;
  Constraint reason = Constraint::kOk;
  bool has_q = false;  // a joint solution was chosen (kinematically feasible)
  robot::JointVector q = robot::JointVector::Zero();
  int branch = -1;
  double manipulability = std::numeric_limits<double>::quiet_NaN();
  // Dynamics (NaN when not evaluated).
  double spectral_radius = std::numeric_limits<double>::quiet_NaN();
  bool stable = false;
  ResponseMetrics response;
  bool has_response = false;
  double objective = std::numeric_limits<double>::quiet_NaN();
  // Predicted first-mode stiffness and frequency per base direction (x, y) as the map gives them
  // (before the projection onto the cutting plane), NaN when not evaluated.
  std::array<double, 2> stiffness_n_per_m{std::numeric_limits<double>::quiet_NaN(),
                                          std::numeric_limits<double>::quiet_NaN()};
  std::array<double, 2> frequency_hz{std::numeric_limits<double>::quiet_NaN(),
                                     std::numeric_limits<double>::quiet_NaN()};
  std::string detail;  // extra text for kModel / kResponse / kUnreachable
  // The map's reach at q (NaN when not evaluated; relative sd NaN for an IDW map).
  double map_nearest_sample_distance_rad = std::numeric_limits<double>::quiet_NaN();
  double map_relative_sd = std::numeric_limits<double>::quiet_NaN();
  bool extrapolated = false;  // far from every sample or relative sd above the limit
  // MapReach::sample_box_excess_rad (NaN when not evaluated), and whether it exceeds
  // GammaSearchOptions::sample_box_margin_rad.
  double sample_box_excess_rad = std::numeric_limits<double>::quiet_NaN();
  bool outside_sample_box = false;
  int map_modes_missing = 0;  // MapReach::modes_missing_at_nearest
  // MapReach::sample_hull_distance_rad (NaN when not evaluated), the point spectral radius at the
  // hull's nearest point and the extrapolation margin |rho - hull rho| (NaN when not computed:
  // inside the hull, point-unstable, without draws or with GammaSearchOptions::hull_margin off).
  double sample_hull_distance_rad = std::numeric_limits<double>::quiet_NaN();
  double hull_spectral_radius = std::numeric_limits<double>::quiet_NaN();
  double extrapolation_margin = std::numeric_limits<double>::quiet_NaN();
  // The margin took the stability probability below the minimum; without it the node met it.
  bool margin_refused = false;
  // Farther from the samples' hull than the map's far distance (kUncoveredFarFraction of it): the
  // map's prediction here, objective included, is an extrapolation in every direction (such a
  // node is also beyond the far distance from every sample, so extrapolated); the point's plan is
  // low confidence (PointPlan::uncovered_nodes). Half the far distance flagged every point of the
  // dense bundled campaign (its gamma = +-45 deg nodes lie 3-7 deg outside, far distance 7.1 deg).
  bool uncovered = false;
  static constexpr double kUncoveredFarFraction = 1.0;
  // Uncertainty (planner/node_uncertainty.hpp; NaN when the map has no variance or the node was
  // not evaluated): the mean spectral radius over the draws, the fraction of draws with rho < 1,
  // the objective's mean and sd over the stable draws (computed for the nodes that compete for
  // their point's optimum only).
  double spectral_radius_mean = std::numeric_limits<double>::quiet_NaN();
  double stability_probability = std::numeric_limits<double>::quiet_NaN();
  double objective_mean = std::numeric_limits<double>::quiet_NaN();
  double objective_sd = std::numeric_limits<double>::quiet_NaN();
  int stability_draws_evaluated = 0;  // SDM solves of draws (the others were screened)
  int objective_draws = 0;            // stable draws whose response was computed
  std::vector<bool> draw_stable;      // per draw: rho < 1 (empty: no draws)
  // Its spectral radius and response were interpolated between evaluated points of its chunk
  // (GammaSearchOptions::adaptive_stride).
  bool interpolated = false;

  bool feasible() const { return reason == Constraint::kOk; }
};

struct PointPlan {
  int point = 0;
  int chosen = -1;              // index into the point's candidates; -1 when none
  int per_point_best = -1;      // the lowest-objective feasible candidate
  int gamma_zero = -1;          // the candidate at gamma = 0, if on the grid
  double joint_jump_rad = 0.0;  // from the previous point's chosen solution (0 for the first)
  std::array<int, kConstraintCount> removed{};  // candidates removed per constraint
  // Nodes of the point with GammaCandidate::uncovered: the plan could not compare them with the
  // chosen gamma on the map's evidence (a low-confidence point when > 0).
  int uncovered_nodes = 0;
  bool low_confidence() const { return uncovered_nodes > 0; }
};

// What a plan was made with, recorded in its outputs (plan_io.hpp) so that `redmill export` can
// rebuild the robot and refuse a plan made for another one.
struct PlanProvenance {
  std::string robot_name;
  std::string robot_fingerprint;  // robot::kinematic_fingerprint
  std::string robot_toml;         // robot::robot_toml_text
  double feed_m_per_s = 0.0;      // the job's feed: teeth x feed per tooth x rpm / 60 (0 = none)
};

// What the dynamics sweep computed (sums over the chunks; they do not depend on the threads).
struct SweepStats {
  long long nodes_evaluated = 0;     // SDM (and response when stable) computed or reused
  long long nodes_interpolated = 0;  // GammaCandidate::interpolated
  long long sdm_solves = 0;          // eigen-solves run (not reused)
  long long sdm_reused = 0;          // step matrices and result reused (sdm.reuse_tolerance)
  long long sdm_warm_started = 0;    // solves started from the neighbour's eigenvector
  long long krylov_vectors = 0;      // Arnoldi vectors over the solves run

  SweepStats& operator+=(const SweepStats& other) {
    nodes_evaluated += other.nodes_evaluated;
    nodes_interpolated += other.nodes_interpolated;
    sdm_solves += other.sdm_solves;
    sdm_reused += other.sdm_reused;
    sdm_warm_started += other.sdm_warm_started;
    krylov_vectors += other.krylov_vectors;
    return *this;
  }
};

struct GammaPlan {
  bool success = false;
  bool cancelled = false;
  std::string message;  // why it failed, or a one-line summary
  std::vector<double> gammas_rad;
  // candidates[point][gamma index]
  std::vector<std::vector<GammaCandidate>> candidates;
  std::vector<PointPlan> points;
  double total_cost = 0.0;  // objective + jump penalty along the chosen path
  int threads = 0;
  int ranks = 1;  // processes that shared the sweep (PlannerInputs::group)
  // On a process of a group other than the root: this process's share of the sweep went to the
  // root, whose plan is the whole one; this one holds no plan.
  bool partial = false;
  double seconds = 0.0;
  PlanProvenance provenance;
  // The path as planned: the inputs' points with every cutting point's feed direction assigned
  // (robot::assign_feed_directions).
  std::vector<ClPoint> path;
  // Notes on the model, once each: dropped modes (no component in a cutting plane), a path of a
  // single point.
  std::vector<std::string> notes;
  int extrapolated_nodes = 0;  // nodes with GammaCandidate::extrapolated (refused or flagged)
  // Uncertainty: whether the nodes were drawn from the map's posterior (false: point values, e.g.
  // an IDW map), and the nodes removed because their stability probability was below the minimum
  // (their point prediction was stable; reason kUnstable).
  bool uncertainty = false;
  int low_probability_nodes = 0;
  // Nodes outside the map's sampled joint box (GammaCandidate::outside_sample_box), and those of
  // them whose stability probability was capped (GammaSearchOptions::sample_box_margin_rad).
  int outside_sample_box_nodes = 0;
  // Nodes where some mode of the map is missing at the nearest sample (GammaCandidate::
  // map_modes_missing > 0): predicted there from samples farther away.
  int missing_mode_nodes = 0;
  int capped_probability_nodes = 0;
  // Nodes outside the samples' convex hull, those given an extrapolation margin, and those of
  // them the margin made infeasible (stability probability below the minimum, reason kUnstable,
  // that would have met it without the margin: counted in low_probability_nodes too).
  int outside_sample_hull_nodes = 0;
  int margin_nodes = 0;
  int margin_refused_nodes = 0;
  int low_confidence_points = 0;  // points with PointPlan::low_confidence()
  SweepStats sweep;

  std::string brief_report() const;
};

// Each cutting point is planned in its own frame (planner/cutting_frame.hpp): feed = its
// feed_direction (assigned from the neighbouring points where zero), normal = axis x feed; its
// FEDRAT, when given, replaces the job's feed per tooth (f_z = feed / (teeth * rpm / 60)). A
// non-cutting point (reached with RAPID) is kinematics only: no dynamics, objective 0.
struct PlannerInputs {
  const robot::Robot* robot = nullptr;
  std::vector<ClPoint> path;
  stability::MillingJob job;          // tool, material, cut; its modes are replaced per posture
  ModesAtPosture modes;               // required when options.dynamics
  ResponseEvaluatorFactory response;  // required when options.dynamics
  ReachAtPosture reach;               // optional: no extrapolation check without it
  ModeDrawsAtPosture mode_draws;      // optional: no uncertainty without it (point values)
  // Processes sharing the run (MPI ranks); null = this process alone. plan_gamma: each process
  // evaluates the dynamics of its chunks (node_chunks, round robin), the root gathers them and
  // finishes the plan. search_placements: each process plans its placements (round robin), the
  // root gathers the outcomes and the best plan. The results are those of a single process.
  ProcessGroup* group = nullptr;
};

// Errors: invalid options or inputs (named). Infeasible jobs are plans with success = false.
Expected<GammaPlan> plan_gamma(const PlannerInputs& inputs, const GammaSearchOptions& options,
                               const ProgressCallback& progress = {});

// The objective value of a response.
double objective_value(Objective objective, const ResponseMetrics& response);

}  // namespace redmill::planner
