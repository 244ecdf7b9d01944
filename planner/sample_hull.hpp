#pragma once
// How far a posture lies outside the convex hull of a map's sample postures in joint space (issue
// 17, "the map's reach"; docs/design.md "Uncertainty to the decision"): the distance from q to
// the nearest convex combination of the samples, in the map's joint metric (per-joint weights,
// differences wrapped relative to q when the metric wraps). 0 inside the hull.
//
// Wolfe's minimum-norm-point algorithm (P. Wolfe, Math. Programming 11, 1976) on the points
// p_i = W (s_i - q): exact after finitely many steps, each an affine least-squares solve over at
// most dimension + 1 points.
#include <vector>

#include "idw/idw.hpp"
#include "robot/opw_robot.hpp"

namespace redmill::planner {

struct HullDistance {
  double distance_rad = 0.0;  // from q to the samples' convex hull, map metric
  // The hull's point nearest q (q itself inside the hull), its joints within (-pi, pi] of q's
  // when the metric wraps.
  robot::JointVector nearest_q = robot::JointVector::Zero();
  int support = 0;        // samples with a positive weight in the nearest hull point
  bool converged = true;  // false: stopped at the iteration cap (distance an upper bound)
};

// Infinite for no samples.
HullDistance distance_to_sample_hull(const std::vector<robot::JointVector>& samples,
                                     const robot::JointVector& q, const idw::JointMetric& metric);

}  // namespace redmill::planner
