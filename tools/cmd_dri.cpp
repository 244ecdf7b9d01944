// `redmill dri --job J.toml [--out DRI.json] [--profile PROFILE.csv] [--plot P.svg|.png]`: the
// forced response of a cut, its machined walls, surface location errors, roughness and the
// dynamic response index, with the spectral radius of the semi-discretization map.
//
// The job's [dri] and [runout] tables (stability/job_file.hpp) set the options; the flags below
// override them. The tool-tip FRFs may come from FRF.csv files (--frf-x, --frf-y, and the cross
// FRFs --frf-xy, --frf-yx) instead of the modes.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>

#include "modal/atomic_write.hpp"
#include "modal/record_io.hpp"
#include "stability/dynamic_response_index.hpp"
#include "stability/job_file.hpp"
#include "stability/sdm.hpp"
#include "tools/command_registry.hpp"
#include "tools/dri_plot.hpp"
#include "tools/flag_checks.hpp"
#include "tools/gnuplot_plot.hpp"
#include "tools/progress_heartbeat.hpp"
#include "tools/sdm_work_limit.hpp"
#include "tools/terminal.hpp"
#include "tools/tool_tip_frf.hpp"
#include "tools/work_limit.hpp"

namespace redmill::cli {
namespace {

using stability::DriDefinition;

// Measured: the wall profile costs about 2.3e-6 s x revolutions^2 (3000 revolutions: 21 s, the
// example job, Release); 1000 revolutions take about 2 s.
constexpr double kSecondsPerRevolutionSquared = 2.3e-6;

struct DriArgs {
  std::string job;
  std::string out;
  std::string profile;
  std::string plot;
  std::string definition;
  int revolutions = 0;
  ToolTipFrfPaths frfs;
  std::string runout_um;
  bool runout_given = false;  // --runout-um "" is a list of no values, not "not given"
  double eccentricity_um = std::nan("");
  double runout_phase_deg = std::nan("");
  bool allow_large = false;
};

// Refuses "nan" and "inf" for options whose NaN default means "not given" (a given NaN was
// silently taken as not given).
const CLI::Validator kFinite(
    [](std::string& value) -> std::string {
      char* end = nullptr;
      const double number = std::strtod(value.c_str(), &end);
      if (end == value.c_str() || *end != '\0' || !std::isfinite(number)) {
        return value + ": must be a finite number";
      }
      return {};
    },
    "FINITE");

nlohmann::json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

std::string profile_csv(const stability::MachinedWalls& walls) {
  std::string text = "wall,x_mm,height_um\n";
  for (const auto* wall : {&walls.up, &walls.down}) {
    if (!wall->machined) continue;
    const char* name = wall == &walls.up ? "up" : "down";
    for (std::size_t i = 0; i < wall->x_m.size(); ++i) {
      text += fmt::format("{},{},{}\n", name, format_number(wall->x_m[i] * 1e3),
                          format_number(wall->height_m[i] * 1e6));
    }
  }
  return text;
}

nlohmann::json wall_json(bool machined, const stability::Roughness& r, double sle_um) {
  if (!machined) return {{"machined", false}};
  return {{"machined", true},
          {"sle_um", sle_um},
          {"ra_um", r.ra_m * 1e6},
          {"rq_um", r.rq_m * 1e6},
          {"rz_um", r.rz_m * 1e6},
          {"rt_um", r.rt_m * 1e6},
          {"rp_um", r.rp_m * 1e6},
          {"rv_um", r.rv_m * 1e6},
          {"evaluation_length_mm", r.evaluation_length_m * 1e3},
          {"mean_line", r.gaussian_mean_line ? "gaussian" : "least-squares"}};
}

void run(const DriArgs& a) {
  if (!a.plot.empty()) check_plot_path("--plot", a.plot);
  stability::JobReadOptions read_options;
  read_options.modes = stability::ModesPolicy::kOptional;  // --frf-x ... may replace them
  auto job = stability::read_job_file(a.job, read_options);
  if (!job) throw CommandError(job.error().message);
  stability::DynamicResponseOptions options = job->response;
  if (!a.definition.empty()) {
    if (a.definition == "peak-to-valley") {
      options.definition = DriDefinition::kPeakToValley;
    } else if (a.definition == "literal") {
      options.definition = DriDefinition::kLiteral;
    } else {
      throw CommandError("--dri-definition " + a.definition +
                         ": must be peak-to-valley or literal");
    }
  }
  if (a.revolutions != 0) options.surface.revolutions = a.revolutions;
  {
    const double revolutions = options.surface.revolutions;
    check_work({a.revolutions != 0 ? "--revolutions" : a.job + ": dri.revolutions", revolutions,
                1000.0, kSecondsPerRevolutionSquared * revolutions * revolutions},
               a.allow_large);
  }
  if (a.runout_given) {
    options.forced.runout.radius_offsets_m.clear();
    for (double v : number_list(a.runout_um, "--runout-um")) {
      options.forced.runout.radius_offsets_m.push_back(v * 1e-6);
    }
    if (static_cast<int>(options.forced.runout.radius_offsets_m.size()) != job->job.tool.teeth) {
      throw CommandError(fmt::format("--runout-um {}: {} values for {} teeth (one per tooth)",
                                     a.runout_um, options.forced.runout.radius_offsets_m.size(),
                                     job->job.tool.teeth));
    }
  }
  if (std::isfinite(a.eccentricity_um))
    options.forced.runout.eccentricity_m = a.eccentricity_um * 1e-6;
  if (std::isfinite(a.runout_phase_deg)) {
    options.forced.runout.phase_rad = a.runout_phase_deg * std::numbers::pi / 180.0;
  }

  check_sdm_work(job->job, job->sdm, {a.job, "cut.spindle_rpm"}, a.allow_large);

  stability::DynamicResponseWorkspace workspace;
  Expected<stability::DynamicResponseSummary> summary;
  const bool sampled = a.frfs.any();
  if (!sampled && job->job.modes.empty()) {
    throw CommandError(a.job +
                       ": modes: missing (give [[modes.x]] / [[modes.y]] / [[modes.oriented]], "
                       "or --frf-x / --frf-y)");
  }
  ToolTipFrfs frfs;
  if (sampled) frfs = read_tool_tip_frfs(a.frfs);
  const auto progress = terminal_progress_bar("dri");
  const double revolutions = options.surface.revolutions;
  with_heartbeat(progress, fmt::format("forced response and walls, {} revolutions", revolutions),
                 kSecondsPerRevolutionSquared * revolutions * revolutions, [&] {
                   summary =
                       sampled ? stability::dynamic_response(job->job, frfs.frf, options, workspace)
                               : stability::dynamic_response(job->job, options, workspace);
                 });
  if (!summary) throw CommandError(a.job + ": " + summary.error().message);
  const auto& s = *summary;

  nlohmann::json stability_json = nullptr;
  double spectral_radius = std::nan("");
  bool stable = false;
  if (!job->job.modes.empty()) {
    const SdmSolveSize size = sdm_solve_size(job->job, job->sdm);
    auto result = with_heartbeat(progress, size.description, size.estimated_s,
                                 [&] { return stability::sdm_stability(job->job, job->sdm); });
    if (!result) throw CommandError(a.job + ": " + result.error().message);
    spectral_radius = result->spectral_radius;
    stable = result->stable;
    stability_json = {{"method", result->method()}, {"steps", result->steps}};
  }

  // Which dynamics gave which figure: never the job's modes and someone's FRF unannounced.
  const bool has_modes = !job->job.modes.empty();
  const std::string modes_from = !has_modes                ? std::string()
                                 : job->modes_file.empty() ? a.job
                                                           : job->modes_file.string();
  nlohmann::json dynamics = {{"response", sampled ? "frfs" : "modes"},
                             {"stability", has_modes ? "modes" : "none"},
                             {"modes_from", modes_from}};
  if (sampled) dynamics["frfs"] = frfs.sources;
  if (sampled && has_modes) {
    std::string files;
    for (const auto& [axis, source] : frfs.sources.items()) {
      files += (files.empty() ? "" : ", ") + axis + ": " + source["file"].get<std::string>();
    }
    std::cerr << "redmill dri: note: forced response, walls and dri from the FRFs (" << files
              << "); spectral_radius and stable from the modes of " << modes_from << '\n';
  }
  const double pv_x = workspace.steady.displacement_m.row(0).maxCoeff() -
                      workspace.steady.displacement_m.row(0).minCoeff();
  nlohmann::json json = {
      {"sle_up_um", number_or_null(s.sle_up_um)},
      {"sle_down_um", number_or_null(s.sle_down_um)},
      {"dri_um", s.dri_um},
      {"dri_literal", s.dri_literal},
      {"dri", s.dri},
      {"dri_definition", s.definition == DriDefinition::kLiteral ? "literal" : "peak-to-valley"},
      {"ra_um", s.ra_um},
      {"rq_um", s.rq_um},
      {"rz_um", s.rz_um},
      {"rt_um", s.rt_um},
      {"spectral_radius", number_or_null(spectral_radius)},
      {"stable", std::isfinite(spectral_radius) ? nlohmann::json(stable) : nlohmann::json(nullptr)},
      {"sdm", stability_json},
      {"walls",
       {{"up", wall_json(s.up_machined, s.up, s.sle_up_um)},
        {"down", wall_json(s.down_machined, s.down, s.sle_down_um)}}},
      {"mean_deflection_um", {{"x", s.mean_deflection_um[0]}, {"y", s.mean_deflection_um[1]}}},
      {"vibration_peak_to_valley_um", {{"x", pv_x * 1e6}, {"y", s.dri_um}}},
      {"frf_source", sampled ? "sampled" : "modes"},
      {"dynamics", dynamics},
      {"harmonics_dropped", s.harmonics_dropped},
      {"runout_offsets_um",
       [&] {
         nlohmann::json list = nlohmann::json::array();
         for (double d :
              stability::tooth_radius_offsets(options.forced.runout, job->job.tool.teeth)) {
           list.push_back(d * 1e6);
         }
         return list;
       }()},
      {"spindle_rpm", job->job.cut.spindle_rpm},
      {"axial_depth_mm", job->job.cut.axial_depth_m * 1e3},
      {"feed_per_tooth_mm", job->job.cut.feed_per_tooth_m * 1e3},
  };
  if (std::isfinite(spectral_radius) && !stable) {
    json["warning"] =
        "the cut is unstable (spectral radius >= 1): the forced response describes no real motion";
  }
  if (!a.profile.empty()) write_output(a.profile, profile_csv(workspace.walls));
  write_json(a.out, json);
  if (!a.plot.empty()) draw_dri_plot(a.plot, a.job, job->job, options, workspace);
}

void setup(CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "dri",
      "Forced response, machined walls, surface location error, roughness and dynamic response "
      "index of one cut");
  auto a = std::make_shared<DriArgs>();
  cmd->add_option("--job", a->job,
                  "Job (TOML, docs/interface.md \"Job files\"), with optional [dri] and "
                  "[runout] tables")
      ->required();
  cmd->add_option("--out", a->out, "Write the JSON here instead of standard output");
  cmd->add_option("--profile", a->profile, "Write the wall profiles (wall,x_mm,height_um)");
  cmd->add_option("--plot", a->plot, "Draw tooth paths, walls and vibration (.svg or .png)");
  cmd->add_option("--dri-definition", a->definition,
                  "Index the `dri` key reports: peak-to-valley (default) or literal");
  cmd->add_option("--revolutions", a->revolutions, "Spindle revolutions of feed in the profile");
  cmd->add_option("--frf-x", a->frfs.x,
                  "Tool-tip FRF in x, FRF CSV or UFF 58 (instead of the modes; a stated "
                  "mobility or accelerance is converted to receptance)");
  cmd->add_option("--frf-y", a->frfs.y, "Tool-tip FRF in y, FRF CSV or UFF 58");
  cmd->add_option("--frf-xy", a->frfs.xy,
                  "Cross FRF, x response to a y force (needs --frf-x and --frf-y, their grid)");
  cmd->add_option("--frf-yx", a->frfs.yx,
                  "Cross FRF, y response to an x force (alone it stands for both, reciprocity)");
  cmd->add_option("--runout-um", a->runout_um, "Per-tooth radius offsets, e.g. 0,2.5,-1");
  cmd->add_option("--eccentricity-um", a->eccentricity_um, "Tool-axis offset (runout)")
      ->check(kFinite);
  cmd->add_option("--runout-phase-deg", a->runout_phase_deg,
                  "Angle of the offset from tooth 1 (runout)")
      ->check(kFinite);
  add_allow_large_flag(cmd, a->allow_large);
  cmd->callback([a, cmd] {
    a->runout_given = cmd->count("--runout-um") > 0;
    run(*a);
  });
}

const bool registered = register_command("dri", setup);

}  // namespace
}  // namespace redmill::cli
