#pragma once
// The synthetic paper cell's test points (Table 1) as a path: one CL point per test point, in
// order, numbered as the cell numbers them, the tool axis along the workpiece z.
#include <vector>

#include "cellsim/paper_cell.hpp"
#include "robot/cl_path.hpp"

namespace redmill::testing {

inline std::vector<robot::ClPoint> paper_cell_path(const cellsim::PaperCell& cell) {
  std::vector<robot::ClPoint> path;
  for (const auto& p : cell.points) {
    robot::ClPoint point;
    point.id = p.id;
    point.position_m = p.position_m;
    path.push_back(point);
  }
  return path;
}

}  // namespace redmill::testing
