#pragma once
// Workpiece placement search (`redmill placement`): the gamma plan of the same path and cut for
// every workpiece frame of a grid of offsets (translation in the floor plane of the robot base,
// rotation about the vertical through the workpiece origin), ranked.
//
// A placement (dx, dy, rz) moves the job's workpiece frame T = (R, p) to
//   R' = Rz(rz) R,   p' = p + (dx, dy, 0)
// so the path turns with the part about its own origin and the part slides over the floor.
//
// Ranking: plans that succeeded first, by the sum of the chosen nodes' objectives (lower first;
// for a kinematics-only plan every objective is 0 and the plan's total cost, the joint-jump
// penalty, decides), then by the larger stability margin 1 - max rho; failed plans last, by the
// larger fraction of feasible (point, gamma) nodes.
#include <array>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "modal/error.hpp"
#include "modal/progress.hpp"
#include "planner/gamma_planner.hpp"

namespace redmill::planner {

struct WorkpiecePlacement {
  double dx_m = 0.0;
  double dy_m = 0.0;
  double rz_rad = 0.0;
};

// The workpiece frame of the job moved by `placement` (see the header comment).
Eigen::Isometry3d placed_workpiece(const Eigen::Isometry3d& workpiece,
                                   const WorkpiecePlacement& placement);

struct PlacementSearchOptions {
  // The grid axes; every combination is one placement (x fastest, then y, then rz).
  std::vector<double> dx_m{0.0};
  std::vector<double> dy_m{0.0};
  std::vector<double> rz_rad{0.0};
  GammaSearchOptions gamma;

  Expected<void> check() const;  // names the axis and the value at fault
  std::size_t placement_count() const { return dx_m.size() * dy_m.size() * rz_rad.size(); }
};

struct PlacementOutcome {
  WorkpiecePlacement placement;
  Eigen::Isometry3d workpiece = Eigen::Isometry3d::Identity();  // the placed frame
  bool success = false;
  std::string message;  // the plan's message (why it failed)
  // Sum over the path of the chosen nodes' objectives; NaN when the plan failed.
  double objective_total = std::numeric_limits<double>::quiet_NaN();
  double total_cost = std::numeric_limits<double>::quiet_NaN();  // objective + jump penalty
  // Largest spectral radius along the chosen path and 1 - that; NaN without dynamics or plan.
  double worst_spectral_radius = std::numeric_limits<double>::quiet_NaN();
  double stability_margin = std::numeric_limits<double>::quiet_NaN();
  double feasible_fraction = 0.0;  // feasible (point, gamma) nodes / all nodes
  int planned_points = 0;          // points with a chosen gamma
  // Nodes beyond the map's reach (GammaPlan::extrapolated_nodes): refused or flagged as
  // [gamma] extrapolation says; a placement far from the measured postures has many.
  int extrapolated_nodes = 0;
  std::array<int, kConstraintCount> removed{};  // nodes removed per constraint
  // The constraint that removed the most nodes ("ok" when none was removed).
  Constraint main_constraint = Constraint::kOk;
  double seconds = 0.0;
  int rank = 0;  // 1 = best
};

struct PlacementSearch {
  bool cancelled = false;
  std::vector<PlacementOutcome> outcomes;  // grid order
  std::vector<int> ranking;                // indices into outcomes, best first
  GammaPlan best_plan;  // the plan of ranking.front() (kept during the search, not re-run)
  int threads = 0;
  int ranks = 1;  // processes that shared the search (PlannerInputs::group)
  // On a process of a group other than the root: its outcomes went to the root, whose search is
  // the whole one; this one holds no results.
  bool partial = false;
  double seconds = 0.0;

  const PlacementOutcome* best() const {
    return ranking.empty() || !outcomes[ranking.front()].success ? nullptr
                                                                 : &outcomes[ranking.front()];
  }
};

// The ranking order of the header comment: true when `a` ranks before `b`.
bool ranks_before(const PlacementOutcome& a, const PlacementOutcome& b);

// Plans every placement with plan_gamma (inputs.robot's workpiece replaced per placement); with
// inputs.group, each process its share (PlannerInputs::group).
// Errors: invalid options or inputs. A placement whose plan fails is an outcome, not an error.
Expected<PlacementSearch> search_placements(const PlannerInputs& inputs,
                                            const PlacementSearchOptions& options,
                                            const ProgressCallback& progress = {});

}  // namespace redmill::planner
