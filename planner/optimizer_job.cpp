#include "planner/optimizer_job.hpp"

#include <optional>

#include "modal/constants.hpp"
#include "robot/cl_path.hpp"
#include "robot/robot_io.hpp"

namespace redmill::planner {
namespace {

using K = KeyBuilder;

FileSchema make_schema() {
  const GammaSearchOptions g;
  FileSchema schema;
  schema.name = "optimizer job";
  schema.tables = {
      {"",
       "the optimizer's keys beside the cut tables",
       {K("robot", KeyType::kPath).required().doc("the cell: robot TOML or URDF"),
        K("map", KeyType::kPath)
            .fallback("one of map / campaign (neither with gamma.dynamics = false)")
            .doc("posture map (redmill map build)"),
        K("campaign", KeyType::kPath)
            .fallback("one of map / campaign")
            .doc("campaign: its stored modes, or its records processed on the fly; the map as "
                 "map_method says"),
        K("map_method", KeyType::kString)
            .fallback("\"auto\"")
            .choices({"auto", "idw", "gp"})
            .doc("campaign only: the map of least cross-validation error (auto), the paper's IDW "
                 "(power 1, all samples) or the GP"),
        K("path", KeyType::kTable).required().doc("the CL path"),
        K("gamma", KeyType::kTable).doc("the gamma grid and the plan")}},
      {"path",
       "the CL path",
       {K("cl_file", KeyType::kPath).required().doc("APT CLDATA or CSV (x_mm,y_mm,z_mm,i,j,k)")}},
      {"gamma",
       "the gamma grid and the plan",
       {K("min_deg", KeyType::kReal, "deg")
            .fallback(message_number(rad_to_deg(g.gamma_min_rad)))
            .at_least(-360.0)
            .at_most(360.0)
            .doc("first gamma of the grid"),
        K("max_deg", KeyType::kReal, "deg")
            .fallback(message_number(rad_to_deg(g.gamma_max_rad)))
            .at_least(-360.0)
            .at_most(360.0)
            .doc("last gamma of the grid (>= min_deg)"),
        K("step_deg", KeyType::kReal, "deg")
            .fallback(message_number(rad_to_deg(g.gamma_step_rad)))
            .positive()
            .at_most(360.0)
            .doc("grid step"),
        K("objective", KeyType::kString)
            .fallback("\"dri\"")
            .choices({"dri", "ra", "sle"})
            .doc("what the plan minimises (the [dri] definition selects dri)"),
        K("smooth", KeyType::kBoolean)
            .fallback("true")
            .doc("shortest path with the joint-jump penalty (false: per-point optimum)"),
        K("joint_jump_weight_per_deg", KeyType::kReal, "1/deg")
            .fallback(message_number(deg_to_rad(g.joint_jump_weight_per_rad)))
            .at_least(0.0)
            .doc("penalty per degree of joint jump (objective units)"),
        K("max_joint_jump_deg", KeyType::kReal, "deg")
            .fallback(message_number(rad_to_deg(g.max_joint_jump_rad)))
            .positive()
            .doc("hard bound on the joint jump between consecutive points"),
        K("threads", KeyType::kInteger)
            .fallback(std::to_string(g.threads))
            .at_least(0)
            .at_most(4096)
            .doc("worker threads (0 = all cores)"),
        K("extrapolation", KeyType::kString)
            .fallback("\"refuse\"")
            .choices({"refuse", "flag"})
            .doc("nodes beyond the map's reach: removed (reason extrapolated) or kept and flagged"),
        K("max_map_relative_sd", KeyType::kReal)
            .fallback(message_number(g.max_map_relative_sd))
            .positive()
            .doc("GP map: a node whose largest relative predictive sd exceeds this is beyond the "
                 "map's reach"),
        K("sample_box_margin_deg", KeyType::kReal, "deg")
            .fallback(message_number(rad_to_deg(g.sample_box_margin_rad)))
            .at_least(0.0)
            .doc("GP map: a node whose joints leave the samples' joint box by more than this is "
                 "outside it; its stability probability is capped at 0.25"),
        K("hull_margin", KeyType::kBoolean)
            .fallback(g.hull_margin ? "true" : "false")
            .doc("GP map: beyond the samples' convex hull a draw is stable only with the "
                 "extrapolation margin |rho(q) - rho(nearest hull point)| below 1"),
        K("uncertainty_draws", KeyType::kInteger)
            .fallback(std::to_string(g.uncertainty_draws))
            .at_least(0)
            .at_most(GammaSearchOptions::kMaxUncertaintyDraws)
            .doc("GP map: joint posterior draws of the modes per node (0 = off; else >= 2)"),
        K("min_stability_probability", KeyType::kReal)
            .fallback(message_number(g.min_stability_probability))
            .doc("GP map: least fraction of a node's draws with rho < 1 for it to be feasible, "
                 "in (0, 1)"),
        K("objective_quantile", KeyType::kReal)
            .fallback(message_number(g.objective_quantile))
            .doc("GP map: what the plan minimises, 0 = the mean objective over the draws, in "
                 "[0.5, 1) = that upper quantile"),
        K("dynamics", KeyType::kBoolean)
            .fallback("true")
            .doc("false: kinematics only (no map, no cut tables needed)"),
        K("warm_start", KeyType::kBoolean)
            .fallback("false")
            .doc("start each Arnoldi solve from the previous point's dominant eigenvector (same "
                 "gamma, same chunk)"),
        K("reuse_tolerance", KeyType::kReal)
            .fallback("0")
            .at_least(0.0)
            .at_most(0.01)
            .doc("reuse the previous point's SDM step matrices while every mode differs by at most "
                 "this (relative; absolute on unit shapes) and rho is farther than 0.05 from 1; 0 "
                 "= off"),
        K("adaptive_stride", KeyType::kInteger)
            .fallback(std::to_string(g.adaptive_stride))
            .at_least(1)
            .at_most(1024)
            .doc("SDM and response at every n-th point of a chunk, the rest interpolated where "
                 "the neighbours agree (1 = every point)"),
        K("adaptive_rho_tolerance", KeyType::kReal)
            .fallback(message_number(g.adaptive_rho_tolerance))
            .above(0.0)
            .below(1.0)
            .doc("adaptive: neighbours whose spectral radii differ by more (or lie closer to 1) "
                 "are refined"),
        K("adaptive_dri_tolerance", KeyType::kReal)
            .fallback(message_number(g.adaptive_dri_tolerance))
            .above(0.0)
            .below(1.0)
            .doc("adaptive: neighbours whose objective or dri differ by more (relative) are "
                 "refined")}},
  };
  return schema;
}

const TableSpec& spec(const char* name) { return *optimizer_job_schema().find(name); }

template <class Target, class Source>
Expected<void> assign(Expected<std::optional<Source>> read, Target& target) {
  if (!read) return tl::unexpected(read.error());
  if (*read) target = static_cast<Target>(**read);
  return {};
}

// An angle in degrees into radians (deg_to_rad, exact for the usual grid values).
Expected<void> assign_deg(Expected<std::optional<double>> read, double& target_rad) {
  if (!read) return tl::unexpected(read.error());
  if (*read) target_rad = deg_to_rad(**read);
  return {};
}

Expected<void> read_gamma(const TomlTable& t, GammaSearchOptions& o) {
  if (auto ok = t.check_keys(); !ok) return ok;
  for (auto ok :
       {assign_deg(t.real("min_deg"), o.gamma_min_rad),
        assign_deg(t.real("max_deg"), o.gamma_max_rad),
        assign_deg(t.real("step_deg"), o.gamma_step_rad),
        assign_deg(t.real("max_joint_jump_deg"), o.max_joint_jump_rad),
        assign(t.integer("threads"), o.threads), assign(t.boolean("smooth"), o.smooth),
        assign(t.boolean("dynamics"), o.dynamics), assign(t.boolean("hull_margin"), o.hull_margin),
        assign(t.boolean("warm_start"), o.sdm.warm_start),
        assign(t.real("reuse_tolerance"), o.sdm.reuse_tolerance),
        assign(t.integer("adaptive_stride"), o.adaptive_stride),
        assign(t.real("adaptive_rho_tolerance"), o.adaptive_rho_tolerance),
        assign(t.real("adaptive_dri_tolerance"), o.adaptive_dri_tolerance)}) {
    if (!ok) return ok;
  }
  // Per degree in the file, per radian inside.
  auto weight = t.real("joint_jump_weight_per_deg");
  if (!weight) return tl::unexpected(weight.error());
  if (*weight) o.joint_jump_weight_per_rad = rad_to_deg(**weight);
  if (auto ok = assign(t.real("max_map_relative_sd"), o.max_map_relative_sd); !ok) return ok;
  if (auto ok = assign_deg(t.real("sample_box_margin_deg"), o.sample_box_margin_rad); !ok) {
    return ok;
  }
  for (auto ok : {assign(t.integer("uncertainty_draws"), o.uncertainty_draws),
                  assign(t.real("min_stability_probability"), o.min_stability_probability),
                  assign(t.real("objective_quantile"), o.objective_quantile)}) {
    if (!ok) return ok;
  }
  auto extrapolation = t.text("extrapolation");
  if (!extrapolation) return tl::unexpected(extrapolation.error());
  if (*extrapolation) {
    auto parsed = parse_extrapolation(**extrapolation);
    if (!parsed) return fail(t.source() + ": " + parsed.error().message);
    o.extrapolation = *parsed;
  }
  auto objective = t.text("objective");
  if (!objective) return tl::unexpected(objective.error());
  if (*objective) {
    auto parsed = parse_objective(**objective);
    if (!parsed) return fail(t.source() + ": " + parsed.error().message);
    o.objective = *parsed;
  }
  return {};
}

std::vector<std::string> own_top_level_keys() {
  std::vector<std::string> keys;
  for (const auto& key : spec("").keys) keys.push_back(key.name);
  return keys;
}

}  // namespace

const FileSchema& optimizer_job_schema() {
  static const FileSchema schema = make_schema();
  return schema;
}

Expected<std::vector<ClPoint>> read_cl_points(const std::filesystem::path& file) {
  auto tool_path = robot::read_tool_path(file.string());
  if (!tool_path) return tl::unexpected(tool_path.error());
  std::vector<ClPoint> path = std::move(tool_path->points);
  for (std::size_t i = 0; i < path.size(); ++i) path[i].id = static_cast<int>(i) + 1;
  if (path.empty()) return fail(file.string() + ": no CL point");
  if (auto feeds = robot::assign_feed_directions(path, file.string()); !feeds) {
    return tl::unexpected(feeds.error());
  }
  return path;
}

Expected<OptimizerJob> parse_optimizer_job(const TomlDocument& document, bool map_given_elsewhere) {
  OptimizerJob job;
  job.source = document.source();
  const TomlTable root = document.root(spec(""));
  std::vector<std::string> cut_keys;
  for (const auto& key : stability::job_schema().find("")->keys) cut_keys.push_back(key.name);
  if (auto ok = root.check_keys(cut_keys); !ok) return tl::unexpected(ok.error());

  auto gamma = root.table("gamma", spec("gamma"));
  if (!gamma) return tl::unexpected(gamma.error());
  if (auto ok = read_gamma(*gamma, job.options); !ok) return tl::unexpected(ok.error());

  // A kinematics-only job may leave out the cut tables; otherwise they are read as for
  // `redmill dri` (modes forbidden).
  const bool any_cut = root.has("tool") || root.has("material") || root.has("cut");
  job.has_cut = job.options.dynamics || any_cut;
  if (job.has_cut) {
    stability::JobReadOptions read;
    read.modes = stability::ModesPolicy::kForbidden;
    read.modes_forbidden_reason =
        "in an optimizer job the map predicts the tool-tip modes at every posture";
    read.extra_top_level = own_top_level_keys();
    auto cut = stability::parse_job_file(document, read);
    if (!cut) return tl::unexpected(cut.error());
    job.cut = std::move(*cut);
    const stability::SdmOptions shortcuts = job.options.sdm;  // [gamma]'s path shortcuts
    job.options.sdm = job.cut.sdm;
    job.options.sdm.warm_start = shortcuts.warm_start;
    job.options.sdm.reuse_tolerance = shortcuts.reuse_tolerance;
  }

  auto robot_file = root.path("robot");
  if (!robot_file) return tl::unexpected(robot_file.error());
  job.robot_file = **robot_file;
  auto robot = robot::read_robot(job.robot_file.string());
  if (!robot) return fail(job.source + ": robot: " + robot.error().message);
  job.robot = std::move(*robot);

  auto map = root.path("map");
  if (!map) return tl::unexpected(map.error());
  auto campaign = root.path("campaign");
  if (!campaign) return tl::unexpected(campaign.error());
  if (*map && *campaign) {
    return fail(job.source + ": map and campaign: give one of them, not both");
  }
  auto map_method = root.text("map_method");
  if (!map_method) return tl::unexpected(map_method.error());
  if (*map_method) {
    auto choice = idw::parse_map_method_choice(**map_method);
    if (!choice) return fail(job.source + ": map_method: " + choice.error().message);
    job.map_method = *choice;
    job.map_method_given = true;
    if (*map) {
      return fail(job.source + ": map_method = \"" + **map_method +
                  "\": applies to a campaign only (a map file has its own method)");
    }
  }
  if (*map) {
    job.map_kind = MapSourceKind::kMapFile;
    job.map_file = **map;
  } else if (*campaign) {
    job.map_kind = MapSourceKind::kCampaign;
    job.map_file = **campaign;
  } else if (job.options.dynamics && !map_given_elsewhere) {
    return fail(job.source +
                ": map / campaign: missing (give one of them, or gamma.dynamics = false)");
  }

  auto path = root.table("path", spec("path"));
  if (!path) return tl::unexpected(path.error());
  if (auto ok = path->check_keys(); !ok) return tl::unexpected(ok.error());
  auto cl_file = path->path("cl_file");
  if (!cl_file) return tl::unexpected(cl_file.error());
  job.cl_file = **cl_file;
  auto points = read_cl_points(job.cl_file);
  if (!points) return fail(job.source + ": path.cl_file: " + points.error().message);
  job.path = std::move(*points);

  if (auto ok = job.options.check(); !ok) return fail(job.source + ": " + ok.error().message);
  return job;
}

Expected<OptimizerJob> read_optimizer_job(const std::filesystem::path& file,
                                          bool map_given_elsewhere) {
  auto document = TomlDocument::read(file);
  if (!document) return tl::unexpected(document.error());
  return parse_optimizer_job(*document, map_given_elsewhere);
}

}  // namespace redmill::planner
