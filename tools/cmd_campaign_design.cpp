// `redmill campaign design --robot R --path P [--map M] --budget N --out postures.csv`: which
// postures to hammer next (planner/campaign_design.hpp). Registered as "campaign_design" so that
// it runs after "campaign" and adds itself to that subcommand.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "idw/map_file.hpp"
#include "modal/atomic_write.hpp"
#include "modal/constants.hpp"
#include "modal/number_format.hpp"
#include "planner/campaign_design.hpp"
#include "planner/optimizer_job.hpp"
#include "planner/posture_map_source.hpp"
#include "robot/gamma_grid.hpp"
#include "robot/robot_io.hpp"
#include "tools/command_registry.hpp"

namespace redmill::cli {
namespace {

void setup(CLI::App& root) {
  CLI::App* campaign = root.get_subcommand("campaign");
  auto* cmd = campaign->add_subcommand(
      "design",
      "Choose the postures to impact-test next: N reachable (point, gamma) postures of the path "
      "that fill the joint space the plan uses (maximin, around a map's samples when given), or "
      "with a GP map and --job the postures that most lower the posterior sd of the plan's "
      "decision");
  struct Args {
    std::string robot, path, map, out, job;
    int budget = 0;
    double gamma_min_deg = -45.0, gamma_max_deg = 45.0, gamma_step_deg = 5.0;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--robot", a->robot, "Robot: .toml or .urdf")->required();
  cmd->add_option("--path", a->path, "CL path: APT CLDATA or CSV (as [path] cl_file)")->required();
  cmd->add_option("--map", a->map,
                  "Posture map (.h5): design around its samples, in its joint metric");
  cmd->add_option("--job", a->job,
                  "Optimizer job (.toml): its cut, [sdm], [dri] and [gamma]; with a GP --map the "
                  "design is by variance (without it, or with an IDW map: maximin)");
  cmd->add_option("--budget", a->budget, "Postures to choose (>= 1)")->required();
  cmd->add_option("--out", a->out, "postures.csv to write")->required();
  auto* gamma_min =
      cmd->add_option("--gamma-min-deg", a->gamma_min_deg, "Smallest gamma [deg] (the job's)")
          ->capture_default_str();
  auto* gamma_max =
      cmd->add_option("--gamma-max-deg", a->gamma_max_deg, "Largest gamma [deg] (the job's)")
          ->capture_default_str();
  auto* gamma_step =
      cmd->add_option("--gamma-step-deg", a->gamma_step_deg, "Gamma step [deg] (the job's)")
          ->capture_default_str();
  cmd->callback([a, gamma_min, gamma_max, gamma_step] {
    if (a->budget < 1) {
      throw CommandError("--budget " + std::to_string(a->budget) + ": must be >= 1");
    }
    auto range = robot::GammaRange{a->gamma_min_deg, a->gamma_max_deg, a->gamma_step_deg}.check(
        "--gamma-min-deg", "--gamma-max-deg", "--gamma-step-deg");
    if (!range) throw CommandError(range.error().message);
    auto robot = robot::read_robot(a->robot);
    if (!robot) throw CommandError(robot.error().message);
    auto path = planner::read_cl_points(a->path);
    if (!path) throw CommandError(path.error().message);
    planner::CampaignDesignOptions options;
    options.budget = a->budget;
    std::optional<planner::OptimizerJob> job;
    if (!a->job.empty()) {
      auto read = planner::read_optimizer_job(a->job, true);
      if (!read) throw CommandError(read.error().message);
      if (!read->has_cut) throw CommandError(a->job + ": the job has no cut ([tool], [cut])");
      job = std::move(*read);
      options.gamma = job->options;
      options.response = job->cut.response;
    }
    // The flags' grid unless a job gives one and the flags are not given.
    if (!job || gamma_min->count() > 0) options.gamma.gamma_min_rad = deg_to_rad(a->gamma_min_deg);
    if (!job || gamma_max->count() > 0) options.gamma.gamma_max_rad = deg_to_rad(a->gamma_max_deg);
    if (!job || gamma_step->count() > 0) {
      options.gamma.gamma_step_rad = deg_to_rad(a->gamma_step_deg);
    }
    Expected<planner::CampaignDesign> design = fail("no design");
    std::optional<idw::PostureMap> map;
    if (!a->map.empty()) {
      auto read = idw::read_map(a->map);
      if (!read) throw CommandError(read.error().message);
      map = std::move(*read);
      if (auto ok = planner::check_map_robot(*map, *robot, a->map); !ok) {
        throw CommandError(ok.error().message);
      }
    }
    if (map && job) {
      design = planner::design_campaign(*robot, *path, *map, job->cut.job, options);
    } else {
      if (map) {
        options.metric = map->settings().idw.metric;
        for (const auto& sample : map->samples()) options.measured.push_back(sample.q_rad);
      }
      design = planner::design_campaign(*robot, *path, options);
      if (design && map) {
        design->notes.push_back(
            "no --job: the variance design needs the cut; maximin design "
            "around the map's samples");
      }
    }
    if (!design) throw CommandError(a->path + ": " + design.error().message);
    if (auto w = write_text_atomically(a->out, planner::postures_csv(*design)); !w) {
      throw CommandError(w.error().message, 1);
    }
    nlohmann::json summary = {
        {"file", a->out},
        {"postures", design->postures.size()},
        {"candidate_nodes", design->candidate_nodes},
        {"measured", map ? map->samples().size() : options.measured.size()},
        {"design", planner::to_string(design->method)},
        {"notes", design->notes},
        {"covering_radius_after_deg", rad_to_deg(design->covering_radius_after_rad)}};
    // Without measured postures there is no radius before the design: the key is left out.
    if (std::isfinite(design->covering_radius_before_rad)) {
      summary["covering_radius_before_deg"] = rad_to_deg(design->covering_radius_before_rad);
    }
    if (design->method == planner::DesignMethod::kVariance) {
      summary["rho_decision_nodes"] = design->rho_decision_nodes;
      summary["objective_decision_nodes"] = design->objective_decision_nodes;
      summary["decision_sd_before"] = design->decision_before.total();
      summary["decision_sd_after"] = design->decision_after.total();
      summary["rho_sd_sum_before"] = design->decision_before.rho_sd_sum;
      summary["rho_sd_sum_after"] = design->decision_after.rho_sd_sum;
      summary["objective_sd_sum_before"] = design->decision_before.objective_relative_sd_sum;
      summary["objective_sd_sum_after"] = design->decision_after.objective_relative_sd_sum;
    }
    for (const auto& note : design->notes) std::fprintf(stderr, "note: %s\n", note.c_str());
    std::fputs(json_text(summary).c_str(), stdout);
  });
}

const bool registered = register_command("campaign_design", setup);

}  // namespace
}  // namespace redmill::cli
