#include "planner/plan_io.hpp"

#include <cmath>
#include <cstdint>
#include <sstream>

#include <nlohmann/json.hpp>

#include "modal/atomic_write.hpp"
#include "modal/constants.hpp"
#include "modal/internal/hdf5_file.hpp"
#include "modal/internal/hdf5_integrity.hpp"
#include "modal/number_format.hpp"

namespace redmill::planner {
namespace {
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
std::string number(double value) { return format_number(value); }

nlohmann::json json_number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

void write_q(std::ostringstream& out, const GammaCandidate& c) {
  for (int j = 0; j < 6; ++j) out << ',' << (c.has_q ? number(rad_to_deg(c.q[j])) : std::string());
}

double dri_of(const GammaCandidate& c) { return c.has_response ? c.response.dri_um : kNan; }

// The path columns added at the end of gamma_sweep.csv and plan.csv.
constexpr const char* kPathColumns =
    ",x_mm,y_mm,z_mm,i,j,k,feed_dir_x,feed_dir_y,feed_dir_z,rapid,source_line,feed_mm_per_s";

void write_path_columns(std::ostringstream& out, const ClPoint& point) {
  for (int a = 0; a < 3; ++a) out << ',' << number(point.position_m[a] * 1e3);
  for (int a = 0; a < 3; ++a) out << ',' << number(point.axis[a]);
  const bool has_feed = point.cutting() && !point.feed_direction.isZero(0.0);
  for (int a = 0; a < 3; ++a) {
    out << ',' << (has_feed ? number(point.feed_direction[a]) : std::string());
  }
  out << ',' << format_bool(point.rapid) << ','
      << (point.line > 0 ? std::to_string(point.line) : std::string()) << ','
      << (point.feed_m_per_s > 0.0 ? number(point.feed_m_per_s * 1e3) : std::string());
}

// /path: the CL point, its feed direction, whether it cuts, its source line and FEDRAT.
Expected<void> write_path_group(const h5::Node& root, const std::vector<ClPoint>& path) {
  auto group = root.create_group("path");
  if (!group) return tl::unexpected(group.error());
  const std::uint64_t P = path.size();
  std::vector<double> position(P * 3), axis(P * 3), feed(P * 3, kNan), feed_rate(P);
  std::vector<std::int32_t> rapid(P), line(P);
  for (std::size_t p = 0; p < P; ++p) {
    const ClPoint& point = path[p];
    const bool has_feed = point.cutting() && !point.feed_direction.isZero(0.0);
    for (int a = 0; a < 3; ++a) {
      position[p * 3 + a] = point.position_m[a] * 1e3;
      axis[p * 3 + a] = point.axis[a];
      if (has_feed) feed[p * 3 + a] = point.feed_direction[a];
    }
    rapid[p] = point.rapid ? 1 : 0;
    line[p] = point.line;
    feed_rate[p] = point.feed_m_per_s * 1e3;
  }
  if (auto ok = group->write("position_mm", position, {P, 3}, "mm"); !ok) return ok;
  if (auto ok = group->write("axis", axis, {P, 3}, "1"); !ok) return ok;
  if (auto ok = group->write("feed_direction", feed, {P, 3}, "1"); !ok) return ok;
  if (auto ok = group->write("rapid", rapid, {P}, "1"); !ok) return ok;
  if (auto ok = group->write("source_line", line, {P}, "1"); !ok) return ok;
  return group->write("feed_mm_per_s", feed_rate, {P}, "mm/s");
}

}  // namespace

std::string gamma_sweep_csv(const GammaPlan& plan, const std::vector<ClPoint>& path) {
  std::ostringstream out;
  out << "point_id,gamma_deg,feasible,reason,spectral_radius,stable,dri_um,q1_deg,q2_deg,q3_deg,"
         "q4_deg,q5_deg,q6_deg,dri_literal,sle_up_um,sle_down_um,ra_um,rz_um,objective,"
         "kx_n_per_m,ky_n_per_m,fx_hz,fy_hz,branch"
      << kPathColumns
      << ",nearest_sample_distance_deg,map_relative_sd,extrapolated,spectral_radius_mean,"
         "stability_probability,objective_mean,objective_sd,interpolated,sample_box_excess_deg,"
         "outside_sample_box,sample_hull_distance_deg,hull_spectral_radius,extrapolation_margin,"
         "margin_refused,uncovered\n";
  for (std::size_t p = 0; p < plan.candidates.size(); ++p) {
    for (const auto& c : plan.candidates[p]) {
      out << path[p].id << ',' << number(rad_to_deg(c.gamma_rad)) << ','
          << format_bool(c.feasible()) << ',' << to_string(c.reason) << ','
          << number(c.spectral_radius) << ','
          << (std::isfinite(c.spectral_radius) ? format_bool(c.stable) : "") << ','
          << number(dri_of(c));
      write_q(out, c);
      const auto& r = c.response;
      const bool h = c.has_response;
      out << ',' << (h ? number(r.dri_literal) : "") << ',' << (h ? number(r.sle_up_um) : "") << ','
          << (h ? number(r.sle_down_um) : "") << ',' << (h ? number(r.ra_um) : "") << ','
          << (h ? number(r.rz_um) : "") << ',' << number(c.objective) << ','
          << number(c.stiffness_n_per_m[0]) << ',' << number(c.stiffness_n_per_m[1]) << ','
          << number(c.frequency_hz[0]) << ',' << number(c.frequency_hz[1]) << ','
          << (c.has_q ? std::to_string(c.branch) : std::string());
      write_path_columns(out, path[p]);
      // The map's reach (empty where the map was not asked).
      const bool reached = std::isfinite(c.map_nearest_sample_distance_rad);
      out << ',' << number(rad_to_deg(c.map_nearest_sample_distance_rad)) << ','
          << number(c.map_relative_sd) << ',' << (reached ? format_bool(c.extrapolated) : "");
      // Uncertainty (empty without draws: an IDW map, or a node not evaluated).
      out << ',' << number(c.spectral_radius_mean) << ',' << number(c.stability_probability) << ','
          << number(c.objective_mean) << ',' << number(c.objective_sd) << ','
          << format_bool(c.interpolated);
      // The sampled joint box (empty where the map was not asked).
      const bool boxed = std::isfinite(c.sample_box_excess_rad);
      out << ',' << number(rad_to_deg(c.sample_box_excess_rad)) << ','
          << (boxed ? format_bool(c.outside_sample_box) : "");
      // The samples' convex hull and the extrapolation margin (empty where not computed).
      const bool margin = std::isfinite(c.extrapolation_margin);
      out << ',' << number(rad_to_deg(c.sample_hull_distance_rad)) << ','
          << number(c.hull_spectral_radius) << ',' << number(c.extrapolation_margin) << ','
          << (margin ? format_bool(c.margin_refused) : "") << ','
          << (std::isfinite(c.sample_hull_distance_rad) ? format_bool(c.uncovered) : "") << '\n';
    }
  }
  return out.str();
}

std::string plan_csv(const GammaPlan& plan, const std::vector<ClPoint>& path) {
  std::ostringstream out;
  out << "point_id,gamma_deg,dri_um,spectral_radius,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg,"
         "objective,joint_jump_deg,per_point_best_gamma_deg"
      << kPathColumns << '\n';
  for (const auto& point : plan.points) {
    if (point.chosen < 0) continue;
    const auto& c = plan.candidates[point.point][point.chosen];
    out << path[point.point].id << ',' << number(rad_to_deg(c.gamma_rad)) << ','
        << number(dri_of(c)) << ',' << number(c.spectral_radius);
    write_q(out, c);
    out << ',' << number(c.objective) << ',' << number(rad_to_deg(point.joint_jump_rad)) << ','
        << (point.per_point_best >= 0
                ? number(rad_to_deg(plan.candidates[point.point][point.per_point_best].gamma_rad))
                : std::string());
    write_path_columns(out, path[point.point]);
    out << '\n';
  }
  return out.str();
}

namespace {
nlohmann::json map_record_object(const idw::PostureMap& map) {
  nlohmann::json j;
  j["map_method"] = idw::to_string(map.settings().method);
  const idw::MapRecord& record = map.record();
  if (!record.selection.empty()) {
    nlohmann::json candidates = nlohmann::json::array();
    for (const auto& c : record.selection.candidates) {
      candidates.push_back({{"name", c.name},
                            {"method", c.method},
                            {"idw_power", c.idw_power},
                            {"idw_neighbours", c.idw_neighbours},
                            {"cv_error", json_number(c.cv_error)},
                            {"cv_error_frequency", json_number(c.cv_error_frequency)},
                            {"cv_error_stiffness", json_number(c.cv_error_stiffness)},
                            {"note", c.note}});
    }
    j["map_selection"] = {{"scheme", record.selection.scheme},
                          {"folds", record.selection.folds},
                          {"chosen", record.selection.candidates[record.selection.chosen].name},
                          {"candidates", candidates}};
  }
  if (record.robot.recorded()) {
    j["map_robot"] = {{"name", record.robot.name}, {"fingerprint", record.robot.fingerprint}};
  }
  const robot::JointVector lo = map.joint_min_rad(), hi = map.joint_max_rad();
  j["map_joint_min_deg"] = nlohmann::json::array();
  j["map_joint_max_deg"] = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) {
    j["map_joint_min_deg"].push_back(rad_to_deg(lo[i]));
    j["map_joint_max_deg"].push_back(rad_to_deg(hi[i]));
  }
  return j;
}
}  // namespace

std::string map_record_json(const idw::PostureMap& map) { return map_record_object(map).dump(); }

std::string summary_json(const GammaPlan& plan, const std::vector<ClPoint>& path,
                         const GammaSearchOptions& options, const PlanSources& sources) {
  nlohmann::json root;
  if (!sources.job.empty()) root["job"] = sources.job;
  if (!sources.map_source.empty()) root["map_source"] = sources.map_source;
  if (sources.map != nullptr) root.update(map_record_object(*sources.map));
  root["extrapolation"] = to_string(options.extrapolation);
  root["max_map_relative_sd"] = options.max_map_relative_sd;
  root["extrapolated_nodes"] = plan.extrapolated_nodes;
  root["uncertainty"] = plan.uncertainty ? "gp_posterior_draws" : "none";
  root["uncertainty_draws"] = plan.uncertainty ? options.uncertainty_draws : 0;
  root["min_stability_probability"] = options.min_stability_probability;
  root["objective_quantile"] = options.objective_quantile;
  root["low_probability_nodes"] = plan.low_probability_nodes;
  root["sample_box_margin_deg"] = rad_to_deg(options.sample_box_margin_rad);
  root["outside_sample_box_nodes"] = plan.outside_sample_box_nodes;
  root["missing_mode_nodes"] = plan.missing_mode_nodes;
  root["capped_probability_nodes"] = plan.capped_probability_nodes;
  root["hull_margin"] = options.hull_margin;
  root["outside_sample_hull_nodes"] = plan.outside_sample_hull_nodes;
  root["margin_nodes"] = plan.margin_nodes;
  root["margin_refused_nodes"] = plan.margin_refused_nodes;
  root["low_confidence_points"] = plan.low_confidence_points;
  root["success"] = plan.success;
  root["cancelled"] = plan.cancelled;
  root["message"] = plan.message;
  root["objective"] = to_string(options.objective);
  root["smooth"] = options.smooth;
  root["dynamics"] = options.dynamics;
  root["gamma_min_deg"] = rad_to_deg(options.gamma_min_rad);
  root["gamma_max_deg"] = rad_to_deg(options.gamma_max_rad);
  root["gamma_step_deg"] = rad_to_deg(options.gamma_step_rad);
  root["max_joint_jump_deg"] = rad_to_deg(options.max_joint_jump_rad);
  root["joint_jump_weight_per_deg"] = options.joint_jump_weight_per_rad * kPi / 180.0;
  root["points"] = plan.candidates.size();
  root["gamma_values"] = plan.gammas_rad.size();
  root["threads"] = plan.threads;
  root["ranks"] = plan.ranks;
  root["seconds"] = plan.seconds;
  root["total_cost"] = json_number(plan.total_cost);
  root["robot"] = {{"name", plan.provenance.robot_name},
                   {"fingerprint", plan.provenance.robot_fingerprint}};
  root["feed_mm_per_s"] = plan.provenance.feed_m_per_s * 1e3;
  root["notes"] = plan.notes;
  root["sweep"] = {{"nodes_evaluated", plan.sweep.nodes_evaluated},
                   {"nodes_interpolated", plan.sweep.nodes_interpolated},
                   {"sdm_solves", plan.sweep.sdm_solves},
                   {"sdm_reused", plan.sweep.sdm_reused},
                   {"sdm_warm_started", plan.sweep.sdm_warm_started},
                   {"krylov_vectors", plan.sweep.krylov_vectors}};
  std::array<int, kConstraintCount> removed{};
  nlohmann::json per_point = nlohmann::json::array();
  for (const auto& point : plan.points) {
    const auto& row = plan.candidates[point.point];
    nlohmann::json entry;
    entry["point_id"] = path[point.point].id;
    int feasible = 0, stable = 0;
    for (const auto& c : row) {
      feasible += c.feasible() ? 1 : 0;
      stable += c.stable ? 1 : 0;
    }
    entry["feasible_gammas"] = feasible;
    entry["stable_gammas"] = stable;
    nlohmann::json active = nlohmann::json::object();
    for (int k = 1; k < kConstraintCount; ++k) {
      removed[k] += point.removed[k];
      if (point.removed[k] > 0) active[to_string(static_cast<Constraint>(k))] = point.removed[k];
    }
    entry["active_constraints"] = active;
    // A point reached by RAPID does not cut: its dynamics keys are left out, not null.
    const bool cuts = path[point.point].cutting();
    entry["rapid"] = !cuts;
    const GammaCandidate* zero = point.gamma_zero >= 0 ? &row[point.gamma_zero] : nullptr;
    entry["objective_at_gamma0"] = json_number(zero && zero->feasible() ? zero->objective : kNan);
    entry["dri_um_at_gamma0"] = json_number(zero ? dri_of(*zero) : kNan);
    entry["spectral_radius_at_gamma0"] = json_number(zero ? zero->spectral_radius : kNan);
    entry["gamma0_reason"] = zero ? to_string(zero->reason) : "not_on_grid";
    entry["per_point_best_gamma_deg"] = json_number(
        point.per_point_best >= 0 ? rad_to_deg(row[point.per_point_best].gamma_rad) : kNan);
    entry["low_confidence"] = point.low_confidence();
    entry["uncovered_gammas"] = point.uncovered_nodes;
    if (point.chosen >= 0) {
      const auto& c = row[point.chosen];
      entry["best_gamma_deg"] = rad_to_deg(c.gamma_rad);
      entry["objective"] = json_number(c.objective);
      entry["dri_um"] = json_number(dri_of(c));
      entry["spectral_radius"] = json_number(c.spectral_radius);
      entry["stability_margin"] = json_number(1.0 - c.spectral_radius);
      // Present only where computed (a GP map's draws).
      if (std::isfinite(c.stability_probability)) {
        entry["stability_probability"] = c.stability_probability;
      }
      if (std::isfinite(c.objective_mean)) entry["objective_mean"] = c.objective_mean;
      if (std::isfinite(c.objective_sd)) entry["objective_sd"] = c.objective_sd;
      entry["joint_jump_deg"] = rad_to_deg(point.joint_jump_rad);
      std::vector<double> q(6);
      for (int j = 0; j < 6; ++j) q[j] = rad_to_deg(c.q[j]);
      entry["q_deg"] = q;
      double improvement = kNan;
      if (zero && zero->feasible() && std::abs(zero->objective) > 0.0) {
        improvement = 100.0 * (zero->objective - c.objective) / zero->objective;
      }
      entry["improvement_over_gamma0_percent"] = json_number(improvement);
    } else {
      entry["best_gamma_deg"] = nullptr;
    }
    if (!cuts) {
      for (const char* key :
           {"dri_um_at_gamma0", "spectral_radius_at_gamma0", "dri_um", "spectral_radius",
            "stability_margin", "improvement_over_gamma0_percent"}) {
        entry.erase(key);
      }
    }
    per_point.push_back(entry);
  }
  nlohmann::json removed_json = nlohmann::json::object();
  for (int k = 1; k < kConstraintCount; ++k) {
    removed_json[to_string(static_cast<Constraint>(k))] = removed[k];
  }
  root["removed"] = removed_json;
  root["per_point"] = per_point;
  return json_text(root);
}

Expected<void> write_plan_h5(const std::filesystem::path& file, const GammaPlan& plan,
                             const std::vector<ClPoint>& path) {
  return write_atomically(file, [&](const std::filesystem::path& temporary) -> Expected<void> {
    auto root = h5::create_file(temporary);
    if (!root) return tl::unexpected(root.error());
    const std::uint64_t P = plan.candidates.size();
    const std::uint64_t G = plan.gammas_rad.size();
    auto check = [](Expected<void> ok) { return ok; };
    if (auto ok = check(root->set_attribute("schema", std::string_view("redmill.gamma_plan"))); !ok)
      return ok;
    if (auto ok = root->set_attribute("schema_version", std::int64_t{1}); !ok) return ok;
    if (auto ok = root->set_attribute("message", std::string_view(plan.message)); !ok) return ok;
    if (auto ok = root->set_attribute("success", std::int64_t{plan.success ? 1 : 0}); !ok) {
      return ok;
    }
    const PlanProvenance& made_with = plan.provenance;
    if (auto ok = root->set_attribute("robot_name", std::string_view(made_with.robot_name)); !ok)
      return ok;
    if (auto ok =
            root->set_attribute("robot_fingerprint", std::string_view(made_with.robot_fingerprint));
        !ok)
      return ok;
    if (auto ok = root->set_attribute("robot_toml", std::string_view(made_with.robot_toml)); !ok)
      return ok;
    if (auto ok = root->set_attribute("feed_mm_per_s", made_with.feed_m_per_s * 1e3); !ok)
      return ok;
    std::vector<double> gamma(G);
    for (std::size_t g = 0; g < G; ++g) gamma[g] = rad_to_deg(plan.gammas_rad[g]);
    if (auto ok = root->write("gamma_deg", gamma, {G}, "deg"); !ok) return ok;
    std::vector<std::int64_t> ids(P);
    for (std::size_t p = 0; p < P; ++p) ids[p] = path[p].id;
    if (auto ok = root->write("point_id", ids, {P}, "1"); !ok) return ok;

    auto sweep = root->create_group("sweep");
    if (!sweep) return tl::unexpected(sweep.error());
    std::vector<std::int32_t> reason(P * G);
    std::vector<double> rho(P * G), objective(P * G), dri(P * G), kx(P * G), ky(P * G),
        q(P * G * 6);
    for (std::size_t p = 0; p < P; ++p) {
      for (std::size_t g = 0; g < G; ++g) {
        const auto& c = plan.candidates[p][g];
        const std::size_t i = p * G + g;
        reason[i] = static_cast<std::int32_t>(c.reason);
        rho[i] = c.spectral_radius;
        objective[i] = c.objective;
        dri[i] = dri_of(c);
        kx[i] = c.stiffness_n_per_m[0];
        ky[i] = c.stiffness_n_per_m[1];
        for (int j = 0; j < 6; ++j) q[i * 6 + j] = c.has_q ? rad_to_deg(c.q[j]) : kNan;
      }
    }
    std::vector<std::string> names;
    for (int k = 0; k < kConstraintCount; ++k)
      names.push_back(to_string(static_cast<Constraint>(k)));
    if (auto ok = sweep->write("reason", reason, {P, G}, "1"); !ok) return ok;
    if (auto ok = sweep->write_strings("reason_names", names); !ok) return ok;
    if (auto ok = sweep->write("spectral_radius", rho, {P, G}, "1"); !ok) return ok;
    if (auto ok = sweep->write("objective", objective, {P, G}, "1"); !ok) return ok;
    if (auto ok = sweep->write("dri_um", dri, {P, G}, "um"); !ok) return ok;
    if (auto ok = sweep->write("kx_n_per_m", kx, {P, G}, "N/m"); !ok) return ok;
    if (auto ok = sweep->write("ky_n_per_m", ky, {P, G}, "N/m"); !ok) return ok;
    if (auto ok = sweep->write("q_deg", q, {P, G, 6}, "deg"); !ok) return ok;

    auto group = root->create_group("plan");
    if (!group) return tl::unexpected(group.error());
    std::vector<double> chosen_gamma(P, kNan), chosen_objective(P, kNan), chosen_rho(P, kNan),
        chosen_q(P * 6, kNan);
    for (const auto& point : plan.points) {
      if (point.chosen < 0) continue;
      const auto& c = plan.candidates[point.point][point.chosen];
      chosen_gamma[point.point] = rad_to_deg(c.gamma_rad);
      chosen_objective[point.point] = c.objective;
      chosen_rho[point.point] = c.spectral_radius;
      for (int j = 0; j < 6; ++j) chosen_q[point.point * 6 + j] = rad_to_deg(c.q[j]);
    }
    if (auto ok = group->write("gamma_deg", chosen_gamma, {P}, "deg"); !ok) return ok;
    if (auto ok = group->write("objective", chosen_objective, {P}, "1"); !ok) return ok;
    if (auto ok = group->write("spectral_radius", chosen_rho, {P}, "1"); !ok) return ok;
    if (auto ok = group->write("q_deg", chosen_q, {P, 6}, "deg"); !ok) return ok;
    if (auto ok = write_path_group(*root, path); !ok) return ok;
    if (auto ok = root->close(); !ok) return ok;
    return h5::verify_written(temporary);  // read back whole before it replaces the target
  });
}

Expected<void> write_plan_outputs(const std::filesystem::path& folder, const GammaPlan& plan,
                                  const std::vector<ClPoint>& path,
                                  const GammaSearchOptions& options, const PlanSources& sources) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) return fail(folder.string() + ": cannot create the folder: " + error.message());
  if (auto ok = write_text_atomically(folder / "gamma_sweep.csv", gamma_sweep_csv(plan, path));
      !ok) {
    return ok;
  }
  if (plan.success) {
    if (auto ok = write_text_atomically(folder / "plan.csv", plan_csv(plan, path)); !ok) return ok;
  }
  if (auto ok = write_text_atomically(folder / "summary.json",
                                      summary_json(plan, path, options, sources));
      !ok) {
    return ok;
  }
  return write_plan_h5(folder / "result.h5", plan, path);
}

}  // namespace redmill::planner
