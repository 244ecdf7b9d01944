// `redmill campaign generate --seed N --out FILE.h5 [...]`: the SYNTHETIC paper-like campaign
// (cellsim/, datasets/paper_cell). Registered under "campaign_generate" so that it runs after
// "campaign" (the registry is ordered by name) and adds itself to that subcommand.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <sstream>

#include "cellsim/paper_campaign.hpp"
#include "modal/atomic_write.hpp"
#include "modal/campaign_io.hpp"
#include "modal/constants.hpp"
#include "planner/campaign_design.hpp"
#include "tools/command_registry.hpp"
#include "tools/flag_checks.hpp"
#include "tools/terminal.hpp"
#include "tools/work_limit.hpp"

namespace redmill::cli {
namespace {
nlohmann::json modes_json(const std::vector<Mode>& modes) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& m : modes) {
    list.push_back({{"f_hz", m.natural_frequency_hz},
                    {"zeta", m.damping_ratio},
                    {"modal_mass_kg", m.modal_mass_kg},
                    {"stiffness_n_per_m", m.stiffness_n_per_m},
                    {"residue", {m.residue.real(), m.residue.imag()}}});
  }
  return list;
}

nlohmann::json shaped_modes_json(const std::vector<ShapedMode>& modes) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : modes) {
    const Mode& m = s.mode;
    list.push_back({{"f_hz", m.natural_frequency_hz},
                    {"zeta", m.damping_ratio},
                    {"modal_mass_kg", m.modal_mass_kg},
                    {"stiffness_n_per_m", m.stiffness_n_per_m},
                    {"shape", {s.shape.x(), s.shape.y(), s.shape.z()}}});
  }
  return list;
}

nlohmann::json ground_truth_json(const cellsim::PaperCampaign& generated, std::uint64_t seed) {
  const Campaign& c = generated.campaign;
  nlohmann::json postures = nlohmann::json::array();
  for (std::size_t i = 0; i < c.postures.size(); ++i) {
    const Posture& p = c.postures[i];
    nlohmann::json q = nlohmann::json::array();
    for (double v : p.q_rad) q.push_back(v / kRadPerDeg);
    nlohmann::json posture = {{"posture_index", i},
                              {"point_id", p.point_id},
                              {"gamma_deg", std::round(p.gamma_rad / kRadPerDeg * 1e9) / 1e9},
                              {"q_deg", q},
                              {"modes",
                               {{"x", modes_json(c.ground_truth[2 * i].modes)},
                                {"y", modes_json(c.ground_truth[2 * i + 1].modes)}}}};
    if (i < c.oriented_ground_truth.size()) {
      posture["oriented_modes"] = shaped_modes_json(c.oriented_ground_truth[i].modes);
    }
    postures.push_back(std::move(posture));
  }
  nlohmann::json planted = nlohmann::json::array();
  for (const auto& b : generated.planted) {
    planted.push_back({{"record_index", b.record_index},
                       {"posture_index", b.posture_index},
                       {"direction", std::string(to_string(b.direction))},
                       {"hit_index", b.hit_index},
                       {"reason", cellsim::to_string(b.defect)}});
  }
  return {{"synthetic", true},
          {"cell_model", c.oriented_ground_truth.empty() ? "diagonal" : "oriented"},
          {"note", "SYNTHETIC ground truth of redmill's paper-like campaign (not a measurement)"},
          {"seed", seed},
          {"postures", postures},
          {"planted_bad_hits", planted}};
}

void setup(CLI::App& root) {
  CLI::App* campaign = root.get_subcommand("campaign");
  auto* generate = campaign->add_subcommand(
      "generate",
      "Generate the SYNTHETIC paper-like campaign (IRB 2400 cell, Table 1 points, simulated hits "
      "with known ground truth) bit for bit from a seed");
  struct Args {
    std::uint64_t seed = cellsim::PaperCampaignOptions{}.seed;
    std::string out, ground_truth, path_out, robot_out, apt_out;
    double apt_feed_mm_per_min = cellsim::kPaperFeedMmPerMin;
    std::vector<int> points;
    double gamma_min_deg = -40.0, gamma_max_deg = 40.0, gamma_step_deg = 10.0;
    int hits = 3, bad_every = 5;
    bool no_spindle_mode = false;
    bool triaxial = false;
    std::string cell_model = "diagonal";
    std::string postures;
    bool allow_large = false;
  };
  auto a = std::make_shared<Args>();
  generate->add_option("--seed", a->seed, "Random seed (default 2024)")
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            // An unsigned option would wrap "-5" to 2^64 - 5.
            if (value.find('-') == std::string::npos) return {};
            return value + ": must be >= 0";
          },
          "UINT >= 0"));
  generate->add_option("--out", a->out, "Campaign file to write (.h5)")->required();
  generate->add_option("--ground-truth", a->ground_truth,
                       "Also write the ground truth (modes per posture, planted bad hits) as JSON");
  generate->add_option("--path-out", a->path_out,
                       "Also write the paper's slot tool path (CSV x_mm,y_mm,z_mm,i,j,k)");
  generate->add_option("--apt-out", a->apt_out,
                       "Also write the paper's slots as APT CLDATA: FEDRAT, the test points as "
                       "cutting GOTOs, RAPID approach and retract moves between slots");
  generate
      ->add_option("--apt-feed-mm-per-min", a->apt_feed_mm_per_min,
                   "FEDRAT of --apt-out [mm/min] (default 120, Table 2's feed)")
      ->check(finite_in(1e-6, 1e6));
  generate->add_option("--robot-out", a->robot_out, "Also write the cell's robot TOML");
  generate->add_option("--points", a->points, "Table 1 point ids (default: all 15)")
      ->delimiter(',');
  generate->add_option("--gamma-min-deg", a->gamma_min_deg, "Smallest gamma (default -40)");
  generate->add_option("--gamma-max-deg", a->gamma_max_deg, "Largest gamma (default 40)");
  generate->add_option("--gamma-step-deg", a->gamma_step_deg, "gamma step (default 10)");
  generate->add_option("--hits", a->hits, "Good hits per posture and direction (default 3)")
      ->check(finite_in(1.0, 1e9));
  generate->add_option("--bad-hit-every", a->bad_every,
                       "Plant one bad hit in every N-th (posture, direction); 0: none (default 5)");
  generate->add_flag("--no-spindle-mode", a->no_spindle_mode,
                     "Leave out the posture-independent spindle mode (1200 Hz)");
  generate->add_flag("--triaxial", a->triaxial,
                     "Record each hit's responses in all three base axes (cross FRFs)");
  generate
      ->add_option("--cell-model", a->cell_model,
                   "diagonal: one mode per direction, no cross terms (the recipe); oriented: "
                   "modes along the principal axes of the in-plane compliance, turning with "
                   "the posture (default diagonal)")
      ->check(CLI::IsMember({"diagonal", "oriented"}));
  auto* postures = generate->add_option(
      "--postures", a->postures,
      "Simulate exactly the postures of this CSV (redmill campaign design: point_id, gamma_deg, "
      "q1_deg..q6_deg) instead of --points x the gamma grid");
  postures->excludes("--points")
      ->excludes("--gamma-min-deg")
      ->excludes("--gamma-max-deg")
      ->excludes("--gamma-step-deg");
  add_allow_large_flag(generate, a->allow_large);
  generate->callback([a] {
    {
      // Measured: 1.5 ms per simulated hit (one posture and direction, 1024 samples, Release).
      constexpr double kSecondsPerHit = 1.5e-3;
      const double points = a->points.empty() ? 15.0 : static_cast<double>(a->points.size());
      const double gammas =
          a->gamma_step_deg > 0.0
              ? std::floor((a->gamma_max_deg - a->gamma_min_deg) / a->gamma_step_deg + 1e-9) + 1.0
              : 1.0;
      const double hits = points * std::max(gammas, 1.0) * 2.0 * std::max(a->hits, 0);
      check_work({"--hits", static_cast<double>(a->hits), 1000.0, hits * kSecondsPerHit},
                 a->allow_large);
    }
    cellsim::PaperCell cell = cellsim::paper_cell();
    cell.dynamics.spindle_mode = !a->no_spindle_mode;
    cell.dynamics.model =
        a->cell_model == "oriented" ? cellsim::CellModel::kOriented : cellsim::CellModel::kDiagonal;
    cellsim::PaperCampaignOptions options;
    options.seed = a->seed;
    options.point_ids = a->points;
    options.gamma_min_deg = a->gamma_min_deg;
    options.gamma_max_deg = a->gamma_max_deg;
    options.gamma_step_deg = a->gamma_step_deg;
    options.good_hits = a->hits;
    options.bad_hit_every = a->bad_every;
    options.triaxial = a->triaxial;
    if (!a->postures.empty()) {
      auto requested = planner::read_postures_csv(a->postures);
      if (!requested) throw CommandError(requested.error().message);
      for (const auto& p : *requested) options.postures.push_back({p.point_id, p.gamma_rad, p.q});
    }
    auto generated =
        cellsim::generate_paper_campaign(cell, options, terminal_progress_bar("generating"));
    if (!generated) throw CommandError(generated.error().message);
    if (auto written = write_campaign(a->out, generated->campaign); !written) {
      throw CommandError(written.error().message, 1);
    }
    if (!a->ground_truth.empty()) {
      auto w =
          write_text_atomically(a->ground_truth, json_text(ground_truth_json(*generated, a->seed)));
      if (!w) throw CommandError(w.error().message, 1);
    }
    if (!a->path_out.empty()) {
      auto w = write_text_atomically(a->path_out, cellsim::paper_toolpath_csv(cell));
      if (!w) throw CommandError(w.error().message, 1);
    }
    if (!a->apt_out.empty()) {
      auto w = write_text_atomically(a->apt_out,
                                     cellsim::paper_toolpath_apt(cell, a->apt_feed_mm_per_min));
      if (!w) throw CommandError(w.error().message, 1);
    }
    if (!a->robot_out.empty()) {
      auto w = write_text_atomically(a->robot_out, cellsim::robot_toml(cell));
      if (!w) throw CommandError(w.error().message, 1);
    }
    const CampaignSummary s = summarize(generated->campaign);
    nlohmann::json summary = {{"file", a->out},
                              {"synthetic", true},
                              {"seed", a->seed},
                              {"postures", s.postures},
                              {"records", s.records},
                              {"planted_bad_hits", generated->planted.size()},
                              {"spindle_mode", cell.dynamics.spindle_mode},
                              {"cell_model", cellsim::to_string(cell.dynamics.model)}};
    write_json("", summary);
  });
}

const bool registered = register_command("campaign_generate", setup);

}  // namespace
}  // namespace redmill::cli
