// `redmill lobes --job J.toml --out LOBES.csv [--plot LOBES.svg|.png] [--threads N]`: the
// stability lobe diagram (critical axial depth per spindle speed) by semi-discretization, with
// the zero-order (Altintas-Budak) solution alongside.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <string>

#include "modal/atomic_write.hpp"
#include "stability/job_file.hpp"
#include "stability/lobes.hpp"
#include "tools/command_registry.hpp"
#include "tools/gnuplot_plot.hpp"
#include "tools/lobes_plot.hpp"
#include "tools/sdm_work_limit.hpp"
#include "tools/terminal.hpp"
#include "tools/tool_tip_frf.hpp"
#include "tools/work_limit.hpp"

namespace redmill::cli {
namespace {

std::string csv(const stability::LobeResult& result) {
  std::string text =
      "spindle_rpm,depth_limit_mm,chatter_frequency_hz,bifurcation,unstable_found,"
      "zero_order_depth_mm,zero_order_chatter_hz,steps,converged\n";
  for (const auto& p : result.points) {
    text += fmt::format("{},{},{},{},{},{},{},{},{}\n", format_number(p.spindle_rpm),
                        format_number(p.depth_limit_m * 1e3), format_number(p.chatter_frequency_hz),
                        to_string(p.bifurcation), format_bool(p.unstable_found),
                        format_number(p.zero_order_depth_m * 1e3),
                        format_number(p.zero_order_chatter_hz), p.steps, format_bool(p.converged));
  }
  return text;
}

// LOBES.csv of `--frf-x/--frf-y` (and the cross FRFs): the zero-order solution alone (no modal
// model, no SDM).
std::string zero_order_csv(const stability::LobeResult& result) {
  std::string text = "spindle_rpm,zero_order_depth_mm,zero_order_chatter_hz,unstable_found\n";
  for (const auto& p : result.points) {
    text += fmt::format("{},{},{},{}\n", format_number(p.spindle_rpm),
                        format_number(p.zero_order_depth_m * 1e3),
                        format_number(p.zero_order_chatter_hz), format_bool(p.unstable_found));
  }
  return text;
}

void setup(CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "lobes", "Stability lobe diagram (critical axial depth per spindle speed)");
  auto job_path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto plot_path = std::make_shared<std::string>();
  auto threads = std::make_shared<int>(-1);
  auto frfs = std::make_shared<ToolTipFrfPaths>();
  auto allow_large = std::make_shared<bool>(false);
  cmd->add_option("--job", *job_path, "Stability job (TOML, docs/interface.md \"Job files\")")
      ->required();
  cmd->add_option("--out", *out, "Lobe table (CSV)")->required();
  cmd->add_option("--plot", *plot_path, "Also draw the lobes (.svg or .png, needs gnuplot)");
  cmd->add_option("--threads", *threads, "Worker threads (default: [lobes] threads, 0 = all)");
  cmd->add_option("--frf-x", frfs->x,
                  "Measured tool-tip FRF in x (FRF CSV or UFF 58): zero-order lobes from the "
                  "FRFs instead of the job's modes");
  cmd->add_option("--frf-y", frfs->y, "Measured tool-tip FRF in y (FRF CSV or UFF 58)");
  cmd->add_option("--frf-xy", frfs->xy,
                  "Measured cross FRF, x response to a y force (needs --frf-x and --frf-y)");
  cmd->add_option("--frf-yx", frfs->yx,
                  "Measured cross FRF, y response to an x force (alone it stands for both)");

  add_allow_large_flag(cmd, *allow_large);
  cmd->callback([job_path, out, plot_path, threads, frfs, allow_large] {
    if (!plot_path->empty()) check_plot_path("--plot", *plot_path);
    const bool sampled = frfs->any();
    stability::JobReadOptions read_options;
    read_options.require_operating_point = false;
    if (sampled) read_options.modes = stability::ModesPolicy::kOptional;
    auto job = stability::read_job_file(*job_path, read_options);
    if (!job) throw CommandError(job.error().message);
    stability::LobeOptions options = job->lobes;
    if (*threads >= 0) options.threads = *threads;
    // Measured: 11 ms per spindle speed (examples/lobes/job.toml: 40 speeds in 0.44 s, one
    // thread, Release); a finer [sdm] or more modes cost more.
    constexpr double kSecondsPerRpmPoint = 0.011;
    check_work({*job_path + ": lobes.rpm_points", static_cast<double>(options.rpm_points), 20000.0,
                kSecondsPerRpmPoint * options.rpm_points},
               *allow_large);
    if (!sampled) {
      // The slowest speed of the sweep needs the most automatic steps (the longest cut per tooth).
      stability::MillingJob slowest = job->job;
      slowest.cut.spindle_rpm = options.rpm_min;
      slowest.cut.axial_depth_m = options.depth_max_m;
      check_sdm_work(slowest, job->sdm,
                     {*job_path, "lobes.rpm_min", kSdmSolvesPerLobeSpeed * options.rpm_points},
                     *allow_large);
    }
    if (sampled) {
      if (!job->job.modes.empty()) {
        throw CommandError(*job_path +
                           ": modes: the job has modes and --frf-x/--frf-y were given: one "
                           "source of dynamics (drop [modes]/modes_file or the FRFs)");
      }
      if (!plot_path->empty()) {
        throw CommandError("--plot: not drawn for --frf-x/--frf-y lobes (plot LOBES.csv)");
      }
      const ToolTipFrfs sampled_frfs = read_tool_tip_frfs(*frfs);
      auto result = stability::zero_order_lobes(job->job, options, sampled_frfs.frf);
      if (!result) throw CommandError(*job_path + ": " + result.error().message);
      if (auto ok = write_text_atomically(*out, zero_order_csv(*result)); !ok) {
        throw CommandError(ok.error().message);
      }
      return;
    }
    auto result =
        stability::stability_lobes(job->job, options, job->sdm, terminal_progress_bar("lobes"));
    if (!result) throw CommandError(*job_path + ": " + result.error().message);
    if (result->cancelled) throw CommandError("lobes: cancelled", 1);
    if (auto ok = write_text_atomically(*out, csv(*result)); !ok) {
      throw CommandError(ok.error().message);
    }
    if (!plot_path->empty()) {
      draw_lobes_plot("--plot", *plot_path, *job_path + " (" + result->method + ")", *result,
                      job->job.cut.spindle_rpm, job->job.cut.axial_depth_m * 1e3);
    }
  });
}

const bool registered = register_command("lobes", setup);

}  // namespace
}  // namespace redmill::cli
