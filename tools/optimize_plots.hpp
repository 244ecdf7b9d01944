#pragma once
// The figures of `redmill optimize` (tools/gnuplot_plot.hpp style), written into the output
// folder with their .dat and .gp files: objective_vs_gamma.png, spectral_radius_vs_gamma.png,
// stiffness_vs_gamma.png (one curve per CL point, broken where a gamma is infeasible or
// unstable) and lobes_point1.png (+ lobes_point1.csv) of the first cutting point (a path's RAPID
// moves do not cut) at the chosen gamma beside gamma = 0.
#include <cstddef>
#include <filesystem>
#include <vector>

#include "modal/progress.hpp"
#include "planner/gamma_planner.hpp"
#include "stability/lobes.hpp"

namespace redmill::cli {

struct OptimizePlotInputs {
  const planner::GammaPlan* plan = nullptr;
  std::vector<int> point_ids;  // CL point id per path index
  planner::Objective objective = planner::Objective::kDri;
  stability::MillingJob job;  // the cut; its modes are replaced by the map's per posture
  stability::LobeOptions lobes;
  stability::SdmOptions sdm;
  // The first cutting point (path index) and its modes in its cutting frame; empty (no lobe
  // plot) when no point cuts.
  std::size_t lobe_point = 0;
  planner::ModesAtPosture modes;
};

void write_optimize_plots(const std::filesystem::path& folder, const OptimizePlotInputs& in,
                          const ProgressCallback& progress);

}  // namespace redmill::cli
