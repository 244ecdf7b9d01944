#pragma once
// Writers of the optimizer's outputs (docs/interface.md, `redmill optimize`), all atomic:
//   gamma_sweep.csv  point_id,gamma_deg,feasible,reason,spectral_radius,stable,dri_um,
//                    q1_deg..q6_deg, then added columns dri_literal,sle_up_um,sle_down_um,ra_um,
//                    rz_um,objective,kx_n_per_m,ky_n_per_m,fx_hz,fy_hz,branch, then the path
//                    columns, then nearest_sample_distance_deg,map_relative_sd,extrapolated,
//                    spectral_radius_mean,stability_probability,objective_mean,objective_sd,
//                    interpolated
//   plan.csv         point_id,gamma_deg,dri_um,spectral_radius,q1_deg..q6_deg, then objective,
//                    joint_jump_deg, per_point_best_gamma_deg, then the path columns
//   path columns     x_mm,y_mm,z_mm,i,j,k (the CL point, workpiece frame), feed_dir_x..z (unit
//                    feed direction, workpiece frame; empty for a non-cutting point), rapid
//                    (true = a non-cutting move), source_line (empty = none), feed_mm_per_s (the
//                    point's FEDRAT; empty = the job's feed)
//   summary.json     see summary_json()
//   result.h5        schema "redmill.gamma_plan" v1: /gamma_deg (G), /sweep/{reason (P x G, "1",
//                    Constraint code), spectral_radius, objective, dri_um, kx_n_per_m, ky_n_per_m
//                    (P x G), q_deg (P x G x 6)}, /plan/{gamma_deg, objective, spectral_radius
//                    (P), q_deg (P x 6)}, /path/{position_mm, axis, feed_direction (P x 3),
//                    rapid, source_line (P, int), feed_mm_per_s (P, 0 = job's feed)}; empty
//                    values are NaN. Root attributes robot_name,
//                    robot_fingerprint, robot_toml (the robot the plan was made for, as
//                    robot/robot_record.hpp writes it) and feed_mm_per_s (0 = none).
// Empty CSV cells stand for values not computed (an infeasible node has no spectral radius).
#include <filesystem>
#include <string>
#include <vector>

#include "idw/posture_map.hpp"
#include "modal/error.hpp"
#include "planner/gamma_planner.hpp"

namespace redmill::planner {

std::string gamma_sweep_csv(const GammaPlan& plan, const std::vector<ClPoint>& path);
std::string plan_csv(const GammaPlan& plan, const std::vector<ClPoint>& path);

// summary.json: {"success", "message", "objective", "smooth", "points", "gamma_values",
// "robot": {"name", "fingerprint"}, "feed_mm_per_s", "notes" (plan.notes),
// "threads", "seconds", "total_cost", "removed": {constraint: count},
// "per_point": [{"point_id", "best_gamma_deg", "per_point_best_gamma_deg", "objective",
//   "objective_at_gamma0", "improvement_over_gamma0_percent", "dri_um", "dri_um_at_gamma0",
//   "spectral_radius", "stability_margin" (1 - rho), "spectral_radius_at_gamma0",
//   "feasible_gammas", "stable_gammas", "joint_jump_deg", "active_constraints": {name: count}}]}
// Where the plan's inputs came from, written into summary.json with the plan ("map_source",
// "job"; a key is left out when its text is empty).
struct PlanSources {
  std::string map_source;  // which map: file, or campaign and how its modes were made
  std::string job;         // the job file, or the bundled example
  // The map used (for "map_method", "map_selection", "map_robot"); nullptr = none.
  const idw::PostureMap* map = nullptr;
};

// The JSON text of a map's record: {"map_method", "map_selection" (absent when the map was not
// chosen by cross-validation; else {"scheme", "folds", "chosen", "candidates": [{"name",
// "method", "idw_power", "idw_neighbours", "cv_error", "cv_error_frequency",
// "cv_error_stiffness" (null when not evaluated), "note"}]}), "map_robot" (absent when not
// recorded; else {"name", "fingerprint"}), "map_joint_min_deg", "map_joint_max_deg" (6)}.
std::string map_record_json(const idw::PostureMap& map);

std::string summary_json(const GammaPlan& plan, const std::vector<ClPoint>& path,
                         const GammaSearchOptions& options, const PlanSources& sources = {});

// Writes gamma_sweep.csv, plan.csv (when the plan succeeded), summary.json and result.h5 into
// `folder` (created if needed); each file once. `path` is the path as planned (GammaPlan::path,
// with its feed directions). point_id is the CL point's id: its 1-based place in the path file.
Expected<void> write_plan_outputs(const std::filesystem::path& folder, const GammaPlan& plan,
                                  const std::vector<ClPoint>& path,
                                  const GammaSearchOptions& options,
                                  const PlanSources& sources = {});

Expected<void> write_plan_h5(const std::filesystem::path& file, const GammaPlan& plan,
                             const std::vector<ClPoint>& path);

}  // namespace redmill::planner
