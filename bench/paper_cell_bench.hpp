#pragma once
// What the planner benches share: the paper's cut and the synthetic cell's ground-truth samples
// at its 15 points x gamma -40..40 by 10 (kinematics by the planner): per direction on the
// diagonal cell, modes with shapes on the oriented one.
#include <vector>

#include "cellsim/paper_cell.hpp"
#include "idw/posture_map.hpp"
#include "modal/constants.hpp"
#include "planner/gamma_planner.hpp"
#include "tests/planner/paper_cut.hpp"

namespace redmill::bench {

using testing::paper_cut;

inline std::vector<idw::ModalSample> ground_truth_samples(const cellsim::PaperCell& cell) {
  std::vector<planner::ClPoint> grid;
  for (const auto& point : cell.points) {
    planner::ClPoint p;
    p.id = point.id;
    p.position_m = point.position_m;
    grid.push_back(p);
  }
  planner::PlannerInputs inputs;
  inputs.robot = &cell.robot;
  inputs.path = grid;
  planner::GammaSearchOptions kinematics;
  kinematics.dynamics = false;
  kinematics.gamma_min_rad = deg_to_rad(-40);
  kinematics.gamma_max_rad = deg_to_rad(40);
  kinematics.gamma_step_rad = deg_to_rad(10);
  const auto sampled = planner::plan_gamma(inputs, kinematics);
  std::vector<idw::ModalSample> samples;
  for (const auto& row : sampled->candidates) {
    for (const auto& c : row) {
      if (!c.has_q) continue;
      idw::ModalSample sample;
      for (int j = 0; j < 6; ++j) sample.q_rad[j] = c.q[j];
      if (cell.dynamics.model == cellsim::CellModel::kOriented) {
        for (const auto& m : cellsim::oriented_ground_truth_modes(cell, c.q)) {
          sample.modes[0].push_back(m.mode);
          sample.shapes.push_back(m.shape);
        }
      } else {
        const auto modes = cellsim::ground_truth_modes(cell, c.q);
        sample.modes = {modes.x, modes.y};
      }
      samples.push_back(sample);
    }
  }
  return samples;
}

}  // namespace redmill::bench
