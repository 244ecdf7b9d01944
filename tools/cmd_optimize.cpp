// `redmill optimize [--job JOB.toml] --out DIR [--threads N] [--no-smooth]`: the gamma optimizer
// (docs/interface.md "redmill optimize"). Thin over planner/: read the job
// (planner/optimizer_job.hpp), load the map (planner/posture_map_source.hpp), run plan_gamma,
// write DIR/gamma_sweep.csv, plan.csv, summary.json, result.h5 and the plots (gnuplot, when
// installed).
//
// Without --job it runs the bundled synthetic paper-like example: the paper cell of
// cellsim/ (ABB IRB 2400 + spindle bracket), the slots of datasets/paper_cell/slots.apt through
// the 15 points of Table 1 (RAPID between slots), gamma -45..45 deg, Table 2's cut, and the map
// of least cross-validation error (map_method = "auto") of the bundled SYNTHETIC oriented
// triaxial campaign datasets/paper_cell/campaign.h5 (gamma -40..40 deg in 10 deg steps),
// processed on the fly.
// summary.json "map_source" says which map was used.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "cellsim/paper_cell.hpp"
#include "modal/atomic_write.hpp"
#include "modal/constants.hpp"
#include "planner/cutting_frame.hpp"
#include "planner/gamma_planner.hpp"
#include "planner/optimizer_job.hpp"
#include "planner/plan_io.hpp"
#include "planner/planner_models.hpp"
#include "planner/posture_map_source.hpp"
#include "stability/lobes.hpp"
#include "tools/command_registry.hpp"
#include "tools/optimize_plots.hpp"
#include "tools/optimize_run.hpp"
#include "tools/ranks/ranks.hpp"
#include "tools/terminal.hpp"
#include "tools/work_limit.hpp"

namespace redmill::cli {
namespace {
double deg(double r) { return r * 180.0 / kPi; }

// --- plots (tools/optimize_plots.cpp) -----------------------------------------------------------

OptimizePlotInputs plot_inputs(const OptimizeRun& run, const planner::GammaPlan& plan) {
  const auto& job = run.job;
  OptimizePlotInputs in;
  in.plan = &plan;
  for (const auto& point : job.path) in.point_ids.push_back(point.id);
  in.objective = job.options.objective;
  in.job = job.cut.job;
  in.lobes = job.cut.lobes;
  in.lobes.threads = job.options.threads;
  in.sdm = job.options.sdm;
  // The lobes of the first cutting point, in its cutting frame.
  std::size_t first_cut = 0;
  while (first_cut < plan.path.size() && !plan.path[first_cut].cutting()) ++first_cut;
  if (run.map && first_cut < plan.path.size()) {
    in.lobe_point = first_cut;
    in.modes =
        planner::in_cutting_frame(planner::modes_from_map(*run.map),
                                  planner::cutting_frame(run.job.robot, plan.path[first_cut]));
  }
  return in;
}

void setup(CLI::App& root) {
  auto* command = root.add_subcommand(
      "optimize",
      "Choose the redundant angle gamma at every CL point (stable, feasible, minimal response)");
  auto job_file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto threads = std::make_shared<int>(-1);
  auto no_smooth = std::make_shared<bool>(false);
  auto no_plots = std::make_shared<bool>(false);
  auto map_file = std::make_shared<std::string>();
  auto allow_large = std::make_shared<bool>(false);
  command->add_option("--job", *job_file,
                      "Job TOML (docs/interface.md \"Job files\": the cut tables + robot, "
                      "map|campaign, [path], [gamma]); without it the bundled synthetic "
                      "paper-like example runs");
  command->add_option("--out", *out, "Output folder")->required();
  command->add_option("--map", *map_file,
                      "Posture map (.h5, redmill map build) instead of the job's map / campaign");
  command->add_option("--threads", *threads, "Worker threads (0 = all cores)");
  command->add_flag("--no-smooth", *no_smooth, "Per-point optimum (gamma.smooth = false)");
  command->add_flag("--no-plots", *no_plots, "Do not draw the plots (nor write their .dat/.gp)");
  add_allow_large_flag(command, *allow_large);
  command->callback([=] {
    // Over MPI ranks every rank loads the job; a rank that cannot stops them all here.
    OptimizeRun run = ranks::agreed([&] {
      return job_file->empty() ? bundled_optimize_example(*map_file)
                               : read_optimize_job(*job_file, *map_file);
    });
    auto& job = run.job;
    check_run_sdm_work(run, static_cast<double>(job.path.size() * job.options.gamma_grid().size()),
                       !*no_plots, *allow_large);
    run.sources.map = run.map ? &*run.map : nullptr;  // `run` no longer moves
    if (*threads >= 0) job.options.threads = *threads;
    if (*no_smooth) job.options.smooth = false;
    planner::PlannerInputs inputs = planner_inputs(run);
    inputs.group = ranks::group();  // the sweep's chunks shared among the ranks
    const auto progress = terminal_progress_bar("optimize");
    auto plan = unwrap(planner::plan_gamma(inputs, job.options, progress));
    if (ranks::rank() != 0) return;  // rank 0 holds the whole plan and writes it
    if (run.map && job.options.dynamics && job.options.uncertainty_draws > 0 && !plan.uncertainty) {
      plan.notes.push_back(
          "the map gives no predictive variance (IDW): stability and objective are the point "
          "values, no stability_probability (gamma.min_stability_probability and "
          "gamma.objective_quantile do not apply)");
    }
    if (plan.extrapolated_nodes > 0) {
      std::fprintf(
          stderr,
          "redmill: warning: %d of %zu (point, gamma) nodes are beyond the map's reach "
          "(nearest sample farther than %.3g deg%s): %s (gamma_sweep.csv column "
          "extrapolated)\n",
          plan.extrapolated_nodes, plan.candidates.size() * plan.gammas_rad.size(),
          run.map->far_distance_rad() * 180.0 / kPi,
          run.map->settings().method == idw::MapMethod::kGaussianProcess
              ? fmt::format(", or GP relative sd above {:g}", job.options.max_map_relative_sd)
                    .c_str()
              : "",
          job.options.extrapolation == planner::Extrapolation::kRefuse
              ? "refused (gamma.extrapolation = \"refuse\")"
              : "kept and flagged (gamma.extrapolation = \"flag\")");
    }
    if (plan.low_confidence_points > 0) {
      std::string ids;
      for (const auto& point : plan.points) {
        if (point.low_confidence()) {
          ids += (ids.empty() ? "" : ", ") + std::to_string(plan.path[point.point].id);
        }
      }
      std::fprintf(stderr,
                   "redmill: warning: %d points have gamma values whose posture lies farther from "
                   "the map samples' hull than the far distance (%.3g deg): their plan "
                   "compares the chosen gamma with an extrapolation (low confidence; measure "
                   "there, `campaign design`): points %s (summary.json per_point low_confidence, "
                   "gamma_sweep.csv uncovered)\n",
                   plan.low_confidence_points,
                   planner::GammaCandidate::kUncoveredFarFraction * run.map->far_distance_rad() *
                       180.0 / kPi,
                   ids.c_str());
    }
    // The output folder is replaced whole: all of this run's files or all of the previous run's.
    unwrap(
        write_folder_atomically(*out, [&](const std::filesystem::path& folder) -> Expected<void> {
          unwrap(planner::write_plan_outputs(folder, plan, plan.path, job.options, run.sources));
          if (!*no_plots && run.map) {
            write_optimize_plots(folder, plot_inputs(run, plan), progress);
          }
          return {};
        }));
    for (const auto& note : plan.notes) std::fprintf(stderr, "note: %s\n", note.c_str());
    if (!plan.success) {
      throw CommandError(run.sources.job + ": " + plan.message, 1);
    }
    std::printf("%s\n%s\n", run.sources.job.c_str(), plan.brief_report().c_str());
    std::printf("%-6s %10s %12s %10s %14s\n", "point", "gamma_deg", "objective", "rho",
                "vs_gamma0_pct");
    for (const auto& point : plan.points) {
      const auto& c = plan.candidates[point.point][point.chosen];
      double improvement = std::nan("");
      if (point.gamma_zero >= 0 && plan.candidates[point.point][point.gamma_zero].feasible()) {
        const double z = plan.candidates[point.point][point.gamma_zero].objective;
        improvement = 100.0 * (z - c.objective) / z;
      }
      // Not computed (kinematics only, or no gamma = 0 to compare with): "-".
      const auto cell = [](double value, const char* format) {
        return std::isfinite(value) ? fmt::format(fmt::runtime(format), value) : std::string("-");
      };
      std::printf("%-6d %10.1f %12.4g %10s %14s\n", job.path[point.point].id, deg(c.gamma_rad),
                  c.objective, cell(c.spectral_radius, "{:.4f}").c_str(),
                  cell(improvement, "{:.1f}").c_str());
    }
  });
}

const bool registered = register_command("optimize", setup);

}  // namespace
}  // namespace redmill::cli
