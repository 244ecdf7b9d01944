#include "planner/placement_io.hpp"

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "modal/atomic_write.hpp"
#include "modal/constants.hpp"
#include "modal/number_format.hpp"
#include "robot/robot_record.hpp"

namespace redmill::planner {
namespace {

nlohmann::json json_number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

std::string csv_text(const std::string& text) {
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c == '\n' ? ' ' : c;
  }
  return quoted + "\"";
}

nlohmann::json outcome_json(const PlacementOutcome& o) {
  nlohmann::json j;
  j["rank"] = o.rank;
  j["x_mm"] = o.placement.dx_m * 1e3;
  j["y_mm"] = o.placement.dy_m * 1e3;
  j["rz_deg"] = rad_to_deg(o.placement.rz_rad);
  j["success"] = o.success;
  j["objective_total"] = json_number(o.objective_total);
  j["total_cost"] = json_number(o.total_cost);
  j["worst_spectral_radius"] = json_number(o.worst_spectral_radius);
  j["stability_margin"] = json_number(o.stability_margin);
  j["feasible_fraction"] = o.feasible_fraction;
  j["planned_points"] = o.planned_points;
  j["extrapolated_nodes"] = o.extrapolated_nodes;
  j["main_constraint"] = to_string(o.main_constraint);
  nlohmann::json removed = nlohmann::json::object();
  for (int c = 1; c < kConstraintCount; ++c) {
    removed[to_string(static_cast<Constraint>(c))] = o.removed[static_cast<std::size_t>(c)];
  }
  j["removed"] = removed;
  j["message"] = o.message;
  return j;
}

nlohmann::json axis_json(const std::vector<double>& values, double to_unit) {
  nlohmann::json axis = nlohmann::json::array();
  for (const double v : values) axis.push_back(v * to_unit);
  return axis;
}

}  // namespace

std::string placements_csv(const PlacementSearch& search) {
  std::ostringstream out;
  out << "rank,x_mm,y_mm,rz_deg,success,objective_total,total_cost,worst_spectral_radius,"
         "stability_margin,feasible_fraction,planned_points,main_constraint";
  for (int c = 1; c < kConstraintCount; ++c) {
    out << ",removed_" << to_string(static_cast<Constraint>(c));
  }
  out << ",extrapolated_nodes,seconds,message\n";
  for (const int index : search.ranking) {
    const auto& o = search.outcomes[static_cast<std::size_t>(index)];
    out << o.rank << ',' << format_number(o.placement.dx_m * 1e3) << ','
        << format_number(o.placement.dy_m * 1e3) << ','
        << format_number(rad_to_deg(o.placement.rz_rad)) << ',' << format_bool(o.success) << ','
        << format_number(o.objective_total) << ',' << format_number(o.total_cost) << ','
        << format_number(o.worst_spectral_radius) << ',' << format_number(o.stability_margin) << ','
        << format_number(o.feasible_fraction) << ',' << o.planned_points << ','
        << to_string(o.main_constraint);
    for (int c = 1; c < kConstraintCount; ++c) out << ',' << o.removed[static_cast<std::size_t>(c)];
    out << ',' << o.extrapolated_nodes << ',' << format_number(o.seconds) << ','
        << csv_text(o.message) << '\n';
  }
  return out.str();
}

std::string placement_summary_json(const PlacementSearch& search,
                                   const PlacementSearchOptions& options,
                                   const std::vector<ClPoint>& path, const PlanSources& sources) {
  nlohmann::json root;
  if (!sources.job.empty()) root["job"] = sources.job;
  if (!sources.map_source.empty()) root["map_source"] = sources.map_source;
  root["placements"] = search.outcomes.size();
  int succeeded = 0;
  for (const auto& o : search.outcomes) succeeded += o.success ? 1 : 0;
  root["succeeded"] = succeeded;
  root["grid"] = {{"x_mm", axis_json(options.dx_m, 1e3)},
                  {"y_mm", axis_json(options.dy_m, 1e3)},
                  {"rz_deg", axis_json(options.rz_rad, 180.0 / kPi)}};
  if (const auto* best = search.best()) root["best"] = outcome_json(*best);
  nlohmann::json ranked = nlohmann::json::array();
  for (const int index : search.ranking) {
    ranked.push_back(outcome_json(search.outcomes[static_cast<std::size_t>(index)]));
  }
  root["ranked"] = ranked;
  root["objective"] = to_string(options.gamma.objective);
  root["smooth"] = options.gamma.smooth;
  root["points"] = path.size();
  root["gamma_values"] = options.gamma.gamma_grid().size();
  root["threads"] = search.threads;
  root["ranks"] = search.ranks;
  root["seconds"] = search.seconds;
  return json_text(root);
}

Expected<void> write_placement_outputs(const std::filesystem::path& folder,
                                       const PlacementSearch& search,
                                       const PlacementSearchOptions& options,
                                       const std::vector<ClPoint>& path, const robot::Robot& robot,
                                       const PlanSources& sources) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) return fail(folder.string() + ": cannot create the folder: " + error.message());
  if (auto ok = write_text_atomically(folder / "placements.csv", placements_csv(search)); !ok) {
    return ok;
  }
  if (auto ok = write_text_atomically(folder / "summary.json",
                                      placement_summary_json(search, options, path, sources));
      !ok) {
    return ok;
  }
  const auto* best = search.best();
  if (best == nullptr) return {};
  PlanSources best_sources = sources;
  std::ostringstream job;
  job << sources.job << " (placement rank 1: x_mm " << format_number(best->placement.dx_m * 1e3)
      << ", y_mm " << format_number(best->placement.dy_m * 1e3) << ", rz_deg "
      << format_number(rad_to_deg(best->placement.rz_rad)) << ")";
  best_sources.job = job.str();
  if (auto ok = write_plan_outputs(folder / "best", search.best_plan, search.best_plan.path,
                                   options.gamma, best_sources);
      !ok) {
    return ok;
  }
  robot::Robot placed = robot;
  placed.workpiece = best->workpiece;
  return write_text_atomically(folder / "best" / "robot.toml", robot::robot_toml_text(placed));
}

}  // namespace redmill::planner
