#include "tools/optimize_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cellsim/paper_cell.hpp"
#include "modal/constants.hpp"
#include "planner/planner_models.hpp"
#include "planner/posture_map_source.hpp"
#include "tools/sdm_work_limit.hpp"
#include "tools/terminal.hpp"

namespace redmill::cli {
namespace {
double rad(double deg) { return deg * kPi / 180.0; }

void load_map(OptimizeRun& run) {
  auto& job = run.job;
  if (job.map_kind == planner::MapSourceKind::kNone) {
    run.sources.map_source = "none (gamma.dynamics = false: kinematics only)";
    return;
  }
  planner::CampaignMapOptions options;
  options.method = job.map_method;
  planner::LoadedMap loaded = unwrap(
      job.map_kind == planner::MapSourceKind::kMapFile
          ? planner::load_map_file(job.map_file)
          : planner::map_from_campaign(job.map_file, options, terminal_progress_bar("campaign")));
  unwrap(planner::check_map_robot(loaded.map, job.robot, job.map_file.string()));
  if (!loaded.map.record().robot.recorded()) {
    std::fprintf(stderr,
                 "redmill: note: %s records no robot (a map written before maps recorded "
                 "it): not checked against the job's robot\n",
                 job.map_file.string().c_str());
  }
  run.map = std::move(loaded.map);
  run.sources.map_source = std::move(loaded.description);
}

double highest_map_frequency_hz(const idw::PostureMap& map) {
  double f = 0.0;
  for (const auto& sample : map.samples()) {
    for (const auto& modes : sample.modes) {
      for (const auto& mode : modes) f = std::max(f, mode.natural_frequency_hz);
    }
  }
  return f;
}

// The bundled datasets folder: $REDMILL_DATASETS, else the source tree's datasets/ (a build-tree
// binary), else <prefix>/share/redmill/datasets beside the executable, else the configured
// install folder. The first that holds `relative` wins.
std::filesystem::path find_dataset(const std::filesystem::path& relative) {
  std::vector<std::filesystem::path> candidates;
  if (const char* env = std::getenv("REDMILL_DATASETS"); env != nullptr && *env != '\0') {
    const auto p = std::filesystem::path(env) / relative;
    if (!std::filesystem::exists(p)) {
      throw CommandError("REDMILL_DATASETS=" + std::string(env) + ": no " + relative.string());
    }
    return p;
  }
#ifdef REDMILL_DATASETS_DIR
  candidates.emplace_back(REDMILL_DATASETS_DIR);
#endif
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share" / "redmill" / "datasets");
#ifdef REDMILL_INSTALLED_DATASETS_DIR
  candidates.emplace_back(REDMILL_INSTALLED_DATASETS_DIR);
#endif
  std::string tried;
  for (const auto& folder : candidates) {
    if (std::filesystem::exists(folder / relative)) return folder / relative;
    tried += (tried.empty() ? "" : ", ") + (folder / relative).string();
  }
  throw CommandError("bundled dataset " + relative.string() + " not found (tried " + tried +
                     "; set REDMILL_DATASETS to the datasets folder)");
}

// `map_override` (--map) replaces the job's map or campaign.
}  // namespace

OptimizeRun read_optimize_job(const std::filesystem::path& file, const std::string& map_override) {
  OptimizeRun run;
  run.job = unwrap(planner::read_optimizer_job(file, !map_override.empty()));
  run.sources.job = file.string();
  if (!map_override.empty()) {
    if (run.job.map_method_given) {
      std::fprintf(stderr, "redmill: note: %s: map_method is ignored: --map gives the map\n",
                   file.string().c_str());
    }
    run.job.map_kind = planner::MapSourceKind::kMapFile;
    run.job.map_file = map_override;
  }
  load_map(run);
  return run;
}

// --- the bundled example -----------------------------------------------------------------------

OptimizeRun bundled_optimize_example(const std::string& map_override) {
  OptimizeRun run;
  auto& job = run.job;
  const auto cell = cellsim::paper_cell();
  job.source = "bundled example";
  job.robot = cell.robot;
  // Table 2's cut.
  auto& cut = job.cut.job;
  cut.tool.teeth = 3;
  cut.tool.diameter_m = 6e-3;
  cut.coefficients.kt_n_per_m2 = 1661.8e6;
  cut.coefficients.kr_n_per_m2 = 1240.8e6;
  cut.cut.milling = stability::MillingKind::kSlot;
  cut.cut.radial_immersion = 1.0;
  cut.cut.spindle_rpm = 5000.0;
  cut.cut.axial_depth_m = 1e-3;
  cut.cut.feed_per_tooth_m = 120e-3 / (5000.0 * 3.0);
  job.has_cut = true;
  // The path: the paper's slots as APT CLDATA (datasets/paper_cell/slots.apt), fed along +y_base
  // through the 15 test points at FEDRAT 120 mm/min, RAPID between slots (kinematics only).
  job.path = unwrap(
      planner::read_cl_points(find_dataset(std::filesystem::path("paper_cell") / "slots.apt")));
  job.options.gamma_min_rad = cell.gamma_min_rad;
  job.options.gamma_max_rad = cell.gamma_max_rad;
  job.options.gamma_step_rad = rad(5.0);
  // The example's lobe plot (lobes_point1.*): 120 speeds over the [lobes] default range.
  job.cut.lobes.rpm_points = 120;
  // The map: the bundled SYNTHETIC campaign (gamma -40..40 by 10 deg at the 15 points), processed
  // on the fly; the map of least cross-validation error (map_method = "auto").
  job.map_kind = planner::MapSourceKind::kCampaign;
  job.map_file = find_dataset(std::filesystem::path("paper_cell") / "campaign.h5");
  if (!map_override.empty()) {
    job.map_kind = planner::MapSourceKind::kMapFile;
    job.map_file = map_override;
  }
  run.sources.job =
      "bundled SYNTHETIC paper cell (IRB 2400 + spindle bracket, the slots of datasets/paper_cell/"
      "slots.apt through the 15 points of Table 1, map chosen by cross-validation from the bundled "
      "oriented campaign datasets/paper_cell/campaign.h5 processed on the fly)";
  load_map(run);
  return run;
}

planner::PlannerInputs planner_inputs(const OptimizeRun& run) {
  const auto& job = run.job;
  planner::PlannerInputs inputs;
  inputs.robot = &job.robot;
  inputs.path = job.path;
  inputs.job = job.cut.job;
  if (run.map) {
    inputs.modes = planner::modes_from_map(*run.map);
    inputs.response = planner::dynamic_response_evaluator(job.cut.response);
    inputs.reach = planner::reach_from_map(*run.map);
    if (job.options.uncertainty_draws > 0) {
      inputs.mode_draws = planner::mode_draws_from_map(*run.map, job.options.uncertainty_draws);
    }
  }
  return inputs;
}

void check_run_sdm_work(const OptimizeRun& run, double nodes, bool lobe_plot, bool allow_large) {
  const auto& job = run.job;
  if (!run.map || !job.has_cut || !job.options.dynamics) return;
  stability::MillingJob at_cut = job.cut.job;
  Mode highest;
  highest.natural_frequency_hz = highest_map_frequency_hz(*run.map);
  at_cut.modes = {{highest}, {highest}};
  check_sdm_work(at_cut, job.options.sdm, {run.sources.job, "cut.spindle_rpm", nodes}, allow_large);
  if (!lobe_plot) return;
  const auto& lobes = job.cut.lobes;
  stability::MillingJob slowest = at_cut;
  slowest.cut.spindle_rpm = lobes.rpm_min;
  slowest.cut.axial_depth_m = lobes.depth_max_m;
  check_sdm_work(
      slowest, job.options.sdm,
      {run.sources.job, "lobes.rpm_min", 2.0 * kSdmSolvesPerLobeSpeed * lobes.rpm_points},
      allow_large);
}

}  // namespace redmill::cli
