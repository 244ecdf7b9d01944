#pragma once
// A reachable (point, gamma) node of the kinematic sweep as a posture a design may pick.
#include <vector>

#include "planner/campaign_design.hpp"

namespace redmill::planner {

inline DesignedPosture designed_node(const robot::Robot& robot, const std::vector<ClPoint>& path,
                                     std::size_t point, const GammaCandidate& candidate) {
  DesignedPosture node;
  node.point = static_cast<int>(point);
  node.point_id = path[point].id;
  node.gamma_rad = candidate.gamma_rad;
  node.q = candidate.q;
  node.tcp_m = robot::forward_kinematics(robot, candidate.q).translation();
  return node;
}

}  // namespace redmill::planner
