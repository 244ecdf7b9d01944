#pragma once
// A job of `redmill optimize` (and `redmill placement`) with its posture map loaded: the job file
// (planner/optimizer_job.hpp) or the bundled SYNTHETIC paper-cell example, and the map it names
// (planner/posture_map_source.hpp), or the one given by --map.
#include <filesystem>
#include <optional>
#include <string>

#include "idw/posture_map.hpp"
#include "modal/error.hpp"
#include "planner/gamma_planner.hpp"
#include "planner/optimizer_job.hpp"
#include "planner/plan_io.hpp"
#include "tools/command_registry.hpp"

namespace redmill::cli {

template <class T>
T unwrap(Expected<T> value) {
  if (!value) throw CommandError(value.error().message);
  return std::move(*value);
}
inline void unwrap(Expected<void> value) {
  if (!value) throw CommandError(value.error().message);
}

struct OptimizeRun {
  planner::OptimizerJob job;
  std::optional<idw::PostureMap> map;  // none for a kinematics-only job
  planner::PlanSources sources;
};

// The planner's inputs of a run: robot, path, cut, and with a map its modes, reach and the job's
// dynamic response. The run must outlive them (they point into it).
planner::PlannerInputs planner_inputs(const OptimizeRun& run);

// `map_override` (--map) replaces the job's map or campaign.
OptimizeRun read_optimize_job(const std::filesystem::path& file, const std::string& map_override);

// The bundled example of `redmill optimize` without --job (docs/interface.md).
OptimizeRun bundled_optimize_example(const std::string& map_override);

// The SDM step cap (tools/sdm_work_limit.hpp) for a run of `nodes` (point, gamma) spectral radii
// at the job's cut, plus with `lobe_plot` the two lobe diagrams of the first point. The steps
// follow from the map's highest natural frequency (the planner's modes at every posture come
// from the map). Nothing to check for a kinematics-only run.
void check_run_sdm_work(const OptimizeRun& run, double nodes, bool lobe_plot, bool allow_large);

}  // namespace redmill::cli
