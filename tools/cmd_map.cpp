// `redmill map build|predict|validate|gamma-plot`: the posture modal map (idw/).
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>

#include <memory>
#include <sstream>

#include "idw/map_file.hpp"
#include "idw/map_selection.hpp"
#include "idw/posture_map.hpp"
#include "modal/atomic_write.hpp"
#include "modal/campaign_io.hpp"
#include "modal/constants.hpp"
#include "planner/plan_io.hpp"
#include "planner/posture_map_source.hpp"
#include "robot/branch_selection.hpp"
#include "robot/cl_path.hpp"
#include "robot/gamma_grid.hpp"
#include "robot/opw_robot.hpp"
#include "robot/robot_io.hpp"
#include "tools/command_registry.hpp"
#include "tools/flag_checks.hpp"
#include "tools/gamma_stiffness_plot.hpp"
#include "tools/gnuplot_plot.hpp"
#include "tools/modes_json.hpp"
#include "tools/terminal.hpp"
#include "tools/work_limit.hpp"

namespace redmill::cli {
namespace {

using namespace redmill::idw;
const char* const kDirectionName[] = {"x", "y"};

// An oriented map's modes have shapes, not directions: "oriented" (the JSON key stays).
std::string direction_name(const PostureMap& map, int direction) {
  return map.oriented() ? "oriented" : kDirectionName[direction];
}

nlohmann::json shape_json(const Eigen::Vector3d& u) { return {u.x(), u.y(), u.z()}; }

nlohmann::json mode_json(const PredictedMode& pm, bool with_std) {
  nlohmann::json j = {{"f_hz", pm.mode.natural_frequency_hz},
                      {"zeta", pm.mode.damping_ratio},
                      {"modal_mass_kg", pm.mode.modal_mass_kg},
                      {"stiffness_n_per_m", pm.mode.stiffness_n_per_m},
                      {"damping_n_s_per_m", mode_file_json(pm.mode).at("damping_n_s_per_m")},
                      {"residue", {pm.mode.residue.real(), pm.mode.residue.imag()}}};
  if (with_std) {
    j["f_std_hz"] = pm.natural_frequency_std_hz;
    j["zeta_std"] = pm.damping_ratio_std;
    j["modal_mass_std_kg"] = pm.modal_mass_std_kg;
    j["stiffness_std_n_per_m"] = pm.stiffness_std_n_per_m;
  }
  return j;
}

PostureMap load_map(const std::string& path) {
  auto map = read_map(path);
  if (!map) throw CommandError(map.error().message);
  return std::move(*map);
}

void setup_build(CLI::App& map) {
  struct Args {
    std::string campaign, out, method = "auto", joint_weights, kernel = "matern52", robot;
    double power = 1.0, far_distance_deg = 0.0;
    int neighbours = 0, restarts = 3;
    bool no_wrap = false, gp_linear = false, use_ground_truth = false, allow_large = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = map.add_subcommand("build", "Build a posture map from a processed campaign");
  cmd->add_option("--campaign", a->campaign, "Processed campaign file (.h5) with modes")
      ->required();
  cmd->add_option("--out", a->out, "Map file to write (.h5)")->required();
  cmd->add_option("--method", a->method,
                  "auto (least cross-validation error), idw (the paper's: power 1, all samples, "
                  "unless --power/--neighbours) or gp (Gaussian process)")
      ->capture_default_str();
  cmd->add_option("--robot", a->robot,
                  "Robot TOML or URDF to record in the map (default: the robot the campaign "
                  "records)");
  cmd->add_option("--power", a->power, "IDW power p in d^-p (paper: 1)")
      ->capture_default_str()
      ->check(finite_in(0.0, std::numeric_limits<double>::max(), true));
  cmd->add_option("--neighbours", a->neighbours, "IDW: nearest samples used (0 = all)")
      ->capture_default_str();
  cmd->add_option("--joint-weights", a->joint_weights,
                  "w1,...,w6: per-joint multipliers of the angle differences in the metric");
  cmd->add_flag("--no-wrap", a->no_wrap, "Do not treat angles 360 deg apart as equal");
  cmd->add_option("--far-distance-deg", a->far_distance_deg,
                  "Warn beyond this distance to the nearest sample (0 = automatic)")
      ->capture_default_str();
  cmd->add_option("--kernel", a->kernel, "GP kernel: matern52 or se")->capture_default_str();
  cmd->add_flag("--gp-linear", a->gp_linear, "GP of the parameters themselves, not their logs");
  cmd->add_option("--gp-restarts", a->restarts, "GP hyperparameter fit restarts")
      ->check(finite_in(1.0, 1e9))
      ->capture_default_str();
  cmd->add_flag("--use-ground-truth", a->use_ground_truth,
                "Use the campaign's ground-truth modes (synthetic campaigns)");
  add_allow_large_flag(cmd, a->allow_large);
  cmd->callback([a] {
    MapSettings settings;
    auto method = parse_map_method_choice(a->method);
    if (!method) throw CommandError("--method: " + method.error().message);
    if (!method->automatic) settings.method = method->method;
    settings.idw.power = a->power;
    settings.idw.neighbours = a->neighbours;
    settings.idw.metric.wrap_angles = !a->no_wrap;
    settings.gp.wrap_angles = !a->no_wrap;
    if (!a->joint_weights.empty()) {
      const auto w = number_list(a->joint_weights, "--joint-weights", {",", kJoints});
      for (int j = 0; j < kJoints; ++j) settings.idw.metric.joint_weights[j] = w[j];
    }
    settings.far_distance_rad = a->far_distance_deg * kRadPerDeg;
    auto kernel = parse_gp_kernel(a->kernel);
    if (!kernel) throw CommandError("--kernel: " + kernel.error().message);
    settings.gp.kernel = *kernel;
    settings.gp.log_targets = !a->gp_linear;
    settings.gp.restarts = a->restarts;
    if (auto valid = settings.validate(); !valid) throw CommandError(valid.error().message);

    auto campaign = read_campaign(a->campaign);
    if (!campaign) throw CommandError(campaign.error().message);
    auto samples = samples_from_campaign(*campaign, a->use_ground_truth);
    if (!samples) throw CommandError(a->campaign + ": " + samples.error().message);
    MapRobot robot_record;
    if (!a->robot.empty()) {
      auto robot = robot::read_robot(a->robot);
      if (!robot) throw CommandError("--robot: " + robot.error().message);
      robot_record = planner::map_robot(*robot);
    } else {
      auto recorded = planner::campaign_map_robot(*campaign, a->campaign);
      if (!recorded) throw CommandError(recorded.error().message);
      robot_record = *recorded;
    }
    if (settings.method == MapMethod::kGaussianProcess || method->automatic) {
      // Measured: 17.5 ms per restart for a 27-posture campaign with two modes per direction
      // (every GP of the map, Release); the likelihood costs samples^3.
      constexpr double kSecondsPerRestartAt27 = 17.5e-3;
      const double scale = std::pow(static_cast<double>(samples->size()) / 27.0, 3.0);
      check_work({"--gp-restarts", static_cast<double>(a->restarts), 50.0,
                  kSecondsPerRestartAt27 * std::max(scale, 1.0) * a->restarts},
                 a->allow_large);
    }
    planner::CampaignMapOptions options;
    options.method = *method;
    options.map = settings;
    auto built = planner::build_campaign_map(std::move(*samples), options, robot_record,
                                             terminal_progress_bar("map"));
    if (!built) throw CommandError(a->campaign + ": " + built.error().message);
    settings = built->settings();
    if (auto written = write_map(a->out, *built, a->campaign); !written) {
      throw CommandError(written.error().message);
    }
    nlohmann::json summary = {{"map", a->out},
                              {"campaign", a->campaign},
                              {"method", to_string(settings.method)},
                              {"samples", built->samples().size()},
                              {"modes_x", built->modes_in(0)},
                              {"modes_y", built->modes_in(1)},
                              {"far_distance_deg", built->far_distance_rad() / kRadPerDeg},
                              {"source", a->use_ground_truth ? "ground_truth" : "identified"}};
    summary.update(nlohmann::json::parse(planner::map_record_json(*built)));
    summary["mode_model"] = built->oriented() ? "oriented" : "per_direction";
    if (built->oriented()) {
      summary["mode_tracking"] = {{"worst_mac", built->tracking_worst_mac()},
                                  {"ambiguous", built->tracking_ambiguities()}};
      for (const auto& line : built->tracking_ambiguities()) {
        std::cerr << "redmill: warning: " << line << '\n';
      }
    }
    if (settings.method == MapMethod::kIdw) {
      summary["idw_power"] = settings.idw.power;
      summary["idw_neighbours"] = settings.idw.neighbours;
    }
    if (settings.method == MapMethod::kGaussianProcess) {
      nlohmann::json fits = nlohmann::json::array();
      for (const auto& m : built->gp_models()) {
        const auto& h = m.gp.hyperparameters();
        fits.push_back({{"direction", direction_name(*built, m.direction)},
                        {"mode", m.mode},
                        {"mode_label", mode_label(built->samples(), m.direction, m.mode)},
                        {"parameter", to_string(m.parameter)},
                        {"converged", m.summary.converged},
                        {"negative_log_likelihood", m.summary.negative_log_likelihood},
                        {"length_scale_rad", h.length_scale},
                        {"signal_std", h.signal_std},
                        {"noise_std", h.noise_std}});
        if (built->oriented()) {
          fits.back()["shape"] = shape_json(mean_shape(built->samples(), m.mode));
        }
      }
      summary["gp"] = fits;
      if (built->oriented()) {
        nlohmann::json shape_fits = nlohmann::json::array();
        for (std::size_t r = 0; r < built->shape_hyperparameters().size(); ++r) {
          const auto& h = built->shape_hyperparameters()[r];
          const auto& fit = built->shape_fit_summaries()[r];
          const int mode = static_cast<int>(r);
          shape_fits.push_back({{"mode", mode},
                                {"mode_label", mode_label(built->samples(), 0, mode)},
                                {"converged", fit.converged},
                                {"negative_log_likelihood", fit.negative_log_likelihood},
                                {"length_scale_rad", h.length_scale},
                                {"signal_std", h.signal_std},
                                {"noise_std", h.noise_std}});
        }
        summary["gp_shape"] = shape_fits;
      }
    }
    write_json("", summary);
  });
}

void setup_predict(CLI::App& map) {
  auto path = std::make_shared<std::string>();
  auto q_text = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto* cmd = map.add_subcommand("predict", "Modal parameters at a joint configuration");
  cmd->add_option("--map", *path, "Map file (.h5)")->required();
  cmd->add_option("--q-deg", *q_text, "q1,...,q6 in degrees")->required();
  cmd->add_option("--out", *out, "Write the JSON here instead of standard output");
  cmd->callback([path, q_text, out] {
    const auto q_deg = number_list(*q_text, "--q-deg", {",", kJoints});
    const PostureMap map = load_map(*path);
    JointVector q;
    for (int j = 0; j < kJoints; ++j) q[j] = q_deg[j] * kRadPerDeg;
    const MapPrediction p = map.predict(q);
    const bool gp = map.settings().method == MapMethod::kGaussianProcess;
    nlohmann::json modes;
    for (int d = 0; d < 2; ++d) {
      nlohmann::json list = nlohmann::json::array();
      for (const auto& pm : p.modes[d]) list.push_back(mode_json(pm, gp));
      modes[kDirectionName[d]] = list;
    }
    // Oriented map: its modes with their base-frame shapes (the x and y lists stay empty).
    nlohmann::json oriented = nlohmann::json::array();
    if (map.oriented()) {
      for (std::size_t r = 0; r < p.shapes.size(); ++r) {
        nlohmann::json mode = mode_json(p.modes[0][r], gp);
        mode["shape"] = {p.shapes[r].x(), p.shapes[r].y(), p.shapes[r].z()};
        oriented.push_back(std::move(mode));
      }
      modes["x"] = nlohmann::json::array();
    }
    const auto& nearest = map.samples()[p.nearest_sample];
    nlohmann::json j = {{"map", *path},
                        {"method", to_string(map.settings().method)},
                        {"q_deg", q_deg},
                        {"modes", modes},
                        {"nearest_sample",
                         {{"index", p.nearest_sample},
                          {"posture_index", nearest.posture_index},
                          {"distance_deg", p.nearest_distance_rad / kRadPerDeg},
                          {"distance_rad", p.nearest_distance_rad}}},
                        {"far_distance_deg", map.far_distance_rad() / kRadPerDeg},
                        {"far", p.far},
                        {"warnings", p.warnings}};
    if (gp) j["max_relative_std"] = p.max_relative_std;
    j["mode_model"] = map.oriented() ? "oriented" : "per_direction";
    j["oriented_modes"] = oriented;
    std::vector<Mode> tool_tip[2];
    for (int d = 0; d < 2 && !map.oriented(); ++d) {
      for (const auto& pm : p.modes[d]) tool_tip[d].push_back(pm.mode);
    }
    add_tool_tip_modes(j, tool_tip[0], tool_tip[1]);
    for (const auto& w : p.warnings) std::cerr << "redmill: warning: " << w << '\n';
    write_json(*out, j);
  });
}

void setup_validate(CLI::App& map) {
  struct Args {
    std::string path, out, method;
    int folds = 0;
    unsigned seed = 1;
    bool no_refit = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = map.add_subcommand(
      "validate", "Leave-one-out (or k-fold) cross-validation errors per parameter and direction");
  cmd->add_option("--map", a->path, "Map file (.h5)")->required();
  cmd->add_option("--folds", a->folds, "0 = leave-one-out; else k-fold")->capture_default_str();
  cmd->add_option("--seed", a->seed, "Fold assignment seed (k-fold)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            // An unsigned option would wrap "-5" to 2^64 - 5.
            if (value.find('-') == std::string::npos) return {};
            return value + ": must be >= 0";
          },
          "UINT >= 0"));
  cmd->add_option("--method", a->method,
                  "Cross-validate this method (idw|gp) on the map's samples instead of its own");
  cmd->add_flag("--no-refit", a->no_refit,
                "GP: keep the map's hyperparameters in every fold (faster, optimistic)");
  cmd->add_option("--out", a->out, "Write the JSON here instead of standard output");
  cmd->callback([a] {
    const PostureMap map = load_map(a->path);
    MapSettings settings = map.settings();
    if (!a->method.empty()) {
      auto method = parse_map_method(a->method);
      if (!method) throw CommandError("--method: " + method.error().message);
      settings.method = *method;
    }
    CrossValidationOptions options;
    options.folds = a->folds;
    options.seed = a->seed;
    options.refit_hyperparameters = !a->no_refit;
    auto cv = cross_validate(map.samples(), settings, options, terminal_progress_bar("validate"));
    if (!cv) throw CommandError(a->path + ": " + cv.error().message);
    nlohmann::json errors = nlohmann::json::array();
    for (const auto& e : cv->errors) {
      errors.push_back({{"direction", direction_name(map, e.direction)},
                        {"mode", e.mode},
                        {"mode_label", mode_label(map.samples(), e.direction, e.mode)},
                        {"parameter", to_string(e.parameter)},
                        {"rms_relative", e.rms_relative},
                        {"max_relative", e.max_relative},
                        {"worst_sample", e.worst_sample},
                        {"worst_posture_index", map.samples()[e.worst_sample].posture_index}});
      if (map.oriented()) errors.back()["shape"] = shape_json(mean_shape(map.samples(), e.mode));
    }
    nlohmann::json j = {{"map", a->path},
                        {"method", to_string(cv->method)},
                        {"scheme", cv->folds == cv->samples ? "leave-one-out" : "k-fold"},
                        {"folds", cv->folds},
                        {"samples", cv->samples},
                        {"refit_hyperparameters", options.refit_hyperparameters},
                        {"errors", errors}};
    write_json(a->out, j);
  });
}

// The paper's Fig. 6: predicted modal stiffness against gamma at one CL point. Kinematics are the
// tool's business (idw/ knows nothing of robots): for each gamma the TCP frame is
// R = Rx(alpha) Ry(beta) Rz(gamma) with the tool axis (I, J, K) = (sin b, -sin a cos b, cos a cos
// b) (Liu et al. 2024, Eqs. 1-2) at the point, in the robot's workpiece frame; the IK branch starts
// at the in-limit, non-singular solution nearest (map metric) to the map's samples and is then
// tracked to the nearest solution from one gamma to the next.
void setup_gamma_plot(CLI::App& map) {
  struct Args {
    std::string path, robot, point, axis = "0,0,1", out, plot;
    double gamma_min_deg = -45.0, gamma_max_deg = 45.0, gamma_step_deg = 1.0;
    int mode = 0;
    bool allow_large = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = map.add_subcommand(
      "gamma-plot", "Predicted modal stiffness (and GP band) against gamma at a CL point");
  cmd->add_option("--map", a->path, "Map file (.h5)")->required();
  cmd->add_option("--robot", a->robot, "Robot TOML or URDF (with the tool)")->required();
  cmd->add_option("--point-mm", a->point, "x,y,z of the CL point in the workpiece frame, mm")
      ->required();
  cmd->add_option("--axis", a->axis, "Tool axis I,J,K (unit vector)")->capture_default_str();
  cmd->add_option("--gamma-min-deg", a->gamma_min_deg, "Smallest gamma")->capture_default_str();
  cmd->add_option("--gamma-max-deg", a->gamma_max_deg, "Largest gamma")->capture_default_str();
  cmd->add_option("--gamma-step-deg", a->gamma_step_deg, "gamma step")->capture_default_str();
  cmd->add_option("--mode", a->mode,
                  "Mode index (per direction; an oriented map: of its modes with shapes) to plot")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "CSV to write (standard output when absent)");
  cmd->add_option("--plot", a->plot, "Plot file (.svg or .png, needs gnuplot)");
  add_allow_large_flag(cmd, a->allow_large);
  cmd->callback([a] {
    if (!a->plot.empty()) check_plot_path("--plot", a->plot);
    const PostureMap map = load_map(a->path);
    auto robot = robot::read_robot(a->robot);
    if (!robot) throw CommandError(robot.error().message);
    const auto p_mm = number_list(a->point, "--point-mm", {",", 3});
    const auto axis = number_list(a->axis, "--axis", {",", 3});
    const double norm = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    if (!(std::abs(norm - 1.0) < 1e-3)) {
      throw CommandError("--axis '" + a->axis + "': not a unit vector (norm " +
                         std::to_string(norm) + ")");
    }
    const robot::GammaRange range_deg{a->gamma_min_deg, a->gamma_max_deg, a->gamma_step_deg};
    auto range = range_deg.check("--gamma-min-deg", "--gamma-max-deg", "--gamma-step-deg");
    if (!range) throw CommandError(range.error().message);
    {
      // Measured: 18 us per gamma value (IK, branch rule and a prediction of a 5-sample GP map,
      // Release); the prediction grows with the samples.
      constexpr double kSecondsPerGammaAt5Samples = 1.8e-5;
      const double scale = std::max(1.0, static_cast<double>(map.samples().size()) / 5.0);
      check_work({"--gamma-step-deg " + fmt::format("{:g}", a->gamma_step_deg) + ": gamma values",
                  static_cast<double>(range_deg.count()), 100000.0,
                  kSecondsPerGammaAt5Samples * scale * range_deg.count()},
                 a->allow_large);
    }
    const bool oriented = map.oriented();
    if (oriented && (a->mode < 0 || a->mode >= map.modes_in(0))) {
      throw CommandError("--mode " + std::to_string(a->mode) + ": the map has " +
                         std::to_string(map.modes_in(0)) + " modes with shapes");
    }
    if (!oriented && (a->mode < 0 || a->mode >= std::min(map.modes_in(0), map.modes_in(1)))) {
      throw CommandError("--mode " + std::to_string(a->mode) + ": the map has " +
                         std::to_string(map.modes_in(0)) + " x and " +
                         std::to_string(map.modes_in(1)) + " y modes");
    }
    robot::ClPoint point;
    point.position_m = Eigen::Vector3d(p_mm[0], p_mm[1], p_mm[2]) / 1000.0;
    point.axis = Eigen::Vector3d(axis[0], axis[1], axis[2]) / norm;
    const bool gp = map.settings().method == MapMethod::kGaussianProcess;

    std::ostringstream csv;
    csv << "gamma_deg,feasible,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg,fx_hz,kx_n_per_m,"
           "kx_std_n_per_m,fy_hz,ky_n_per_m,ky_std_n_per_m,nearest_sample_distance_deg,far\n";
    // The joint solution at each gamma by the one branch rule (robot/branch_selection.hpp).
    const std::vector<double> gammas_deg = range_deg.values();
    std::vector<double> gammas_rad;
    std::vector<robot::IkResult> ik;
    robot::IkOptions options;
    options.keep_out_of_limits = false;
    options.jacobian_measures = false;
    const auto progress = terminal_progress_bar("gamma-plot");
    const std::size_t steps = 2 * gammas_deg.size();  // the IK, then the predictions
    for (double g : gammas_deg) {
      gammas_rad.push_back(g * kRadPerDeg);
      ik.push_back(robot::solve_cl_point(*robot, point, gammas_rad.back(), options));
      if (ik.size() % 256 == 0) report(progress, {"inverse kinematics", ik.size(), steps});
    }
    const auto choices = robot::choose_along_gamma(ik, gammas_rad);
    int feasible = 0, far = 0;
    std::vector<GammaStiffnessRow> plot_rows;
    for (std::size_t i = 0; i < gammas_deg.size(); ++i) {
      if (i % 256 == 0) report(progress, {"map predictions", gammas_deg.size() + i, steps});
      csv << format_number(gammas_deg[i]) << ',';
      plot_rows.push_back({gammas_deg[i], choices[i].selected()});
      if (!choices[i].selected()) {
        csv << format_bool(false) << ",,,,,,,,,,,,,,\n";
        continue;
      }
      const robot::IkSolution* best = &ik[i].solutions[static_cast<std::size_t>(choices[i].index)];
      ++feasible;
      const MapPrediction pred = map.predict(best->q);
      if (pred.far) ++far;
      csv << format_bool(true);
      for (int j = 0; j < kJoints; ++j) csv << ',' << format_number(best->q[j] / kRadPerDeg);
      for (int d = 0; d < 2; ++d) {
        // An oriented map's mode as the base-x (y) driving point sees it: k / u_d^2 (none when
        // its shape has no such component).
        const PredictedMode& pm = pred.modes[oriented ? 0 : d][a->mode];
        const double u = oriented ? pred.shapes[a->mode][d] : 1.0;
        auto& row = plot_rows.back();
        csv << ',' << format_number(pm.mode.natural_frequency_hz);
        if (std::abs(u) <= 1e-9) {
          csv << ",,";
          row.feasible = false;
          continue;
        }
        const double k = pm.mode.stiffness_n_per_m / (u * u);
        const double k_std = gp ? pm.stiffness_std_n_per_m / (u * u) : 0.0;
        csv << ',' << format_number(k) << ',' << format_number(k_std);
        (d == 0 ? row.kx_n_per_m : row.ky_n_per_m) = k;
        (d == 0 ? row.kx_std_n_per_m : row.ky_std_n_per_m) = k_std;
      }
      csv << ',' << format_number(pred.nearest_distance_rad / kRadPerDeg) << ','
          << format_bool(pred.far) << '\n';
    }
    if (feasible == 0) {
      throw CommandError("--point-mm '" + a->point +
                         "': no in-limit, non-singular IK solution at any gamma");
    }
    if (far > 0) {
      std::cerr << "redmill: warning: " << far << " of " << feasible
                << " postures along gamma are beyond the map's far distance ("
                << map.far_distance_rad() / kRadPerDeg << " deg) from every sample\n";
    }
    write_output(a->out, csv.str());
    if (a->plot.empty()) return;
    draw_gamma_stiffness_plot(a->plot,
                              "predicted modal stiffness at CL point (" + a->point + ") mm, " +
                                  std::string(to_string(map.settings().method)) + " map",
                              plot_rows, gp);
  });
}

void setup(CLI::App& root) {
  auto* map = root.add_subcommand("map", "Posture modal map: build, predict, validate");
  map->require_subcommand(1);
  setup_build(*map);
  setup_predict(*map);
  setup_validate(*map);
  setup_gamma_plot(*map);
}

const bool registered = register_command("map", setup);

}  // namespace
}  // namespace redmill::cli
