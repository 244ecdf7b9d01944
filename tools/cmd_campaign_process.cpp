// `redmill campaign process C.h5 --out P.h5`: records -> FRFs (modal/frf_estimation.hpp, with
// per-hit acceptance) -> modes (fitting/modal_fit.hpp) for every posture and direction, through
// fitting/campaign_processing.hpp (process_campaign), written
// into a copy of the campaign atomically. Hooks into the `campaign` subcommand of
// tools/cmd_campaign.cpp without touching it: the registry sets commands up in name order, so
// "campaign.process" runs after "campaign" and finds it.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <sstream>
#include <string>

#include "fitting/campaign_processing.hpp"
#include "fitting/modal_fit.hpp"
#include "modal/campaign_io.hpp"
#include "modal/frf_estimation.hpp"
#include "tools/command_registry.hpp"
#include "tools/terminal.hpp"

namespace redmill::cli {
namespace {

struct Args {
  std::string input, out, report, estimator = "H1", method = "lsce", band, near;
  double force_window = 0.0, exp_window = 1.0;
  int max_order = 40, threads = 2;
  bool keep_bad_hits = false;
};

void run(const Args& a) {
  const auto t0 = std::chrono::steady_clock::now();
  auto campaign = read_campaign(a.input);
  if (!campaign) throw CommandError(campaign.error().message);

  FrfOptions frf_options;
  const auto estimator = parse_frf_estimator(a.estimator);
  if (!estimator) throw CommandError("--estimator " + a.estimator + ": expected H1, H2 or Hv");
  frf_options.estimator = *estimator;
  frf_options.form = FrfForm::kReceptance;
  frf_options.force_window_fraction = a.force_window;
  frf_options.exp_window_final_value = a.exp_window;
  frf_options.reject_bad_hits = !a.keep_bad_hits;
  if (auto valid = frf_options.validate(); !valid) throw CommandError(valid.error().message);

  fitting::FitOptions fit = fitting::CampaignProcessOptions::default_fit_options();
  if (a.method == "lsce") {
    fit.sweep.method = fitting::PoleMethod::kLsce;
  } else if (a.method == "lscf") {
    fit.sweep.method = fitting::PoleMethod::kLscf;
  } else {
    throw CommandError("--method " + a.method + ": expected lsce or lscf");
  }
  fit.sweep.max_order = a.max_order;
  if (!a.band.empty()) {
    const auto b = number_list(a.band, "--band-hz", {":", 2});
    fit.band_lo_hz = b[0];
    fit.band_hi_hz = b[1];
  }
  if (!a.near.empty()) fit.selection.near_hz = number_list(a.near, "--near-hz");
  if (auto valid = fit.validate(); !valid) throw CommandError(valid.error().message);
  if (a.threads < 1) throw CommandError(fmt::format("--threads {}: must be >= 1", a.threads));

  fitting::CampaignProcessOptions process;
  process.frf = frf_options;
  process.fit = fit;
  process.threads = a.threads;
  auto processed = fitting::process_campaign(*campaign, process, terminal_progress_bar("process"));
  if (!processed) throw CommandError(a.input + ": " + processed.error().message);
  if (processed->cancelled) throw CommandError("campaign process: cancelled", 1);
  const auto& frfs = processed->frfs;
  const std::size_t n = processed->fits.size();
  if (frfs.frfs == 0) {
    // Nothing was done: no output, and an exit status that says so.
    throw CommandError(fmt::format(
        "{}: every hit was rejected ({} of them), no FRF to fit, nothing written{}", a.input,
        frfs.hits_rejected, frfs.skipped.empty() ? "" : "; first: " + frfs.skipped.front()));
  }

  nlohmann::json failures = nlohmann::json::array();
  nlohmann::json fits = nlohmann::json::array();
  for (const auto& r : processed->fits) {
    const std::string dir(to_string(r.direction));
    if (!r.summary.success) {
      failures.push_back(
          {{"posture", r.posture_index}, {"direction", dir}, {"message", r.summary.message}});
    }
    fits.push_back({{"posture", r.posture_index},
                    {"direction", dir},
                    {"success", r.summary.success},
                    {"f_hz", r.f_hz},
                    {"synthesis_error",
                     r.summary.synthesis_error.empty() ? 0.0 : r.summary.synthesis_error.front()},
                    {"warnings", r.summary.warnings}});
  }

  nlohmann::json shape_fits = nlohmann::json::array();
  for (const auto& r : processed->shape_fits) {
    shape_fits.push_back({{"posture", r.posture_index},
                          {"success", r.summary.success},
                          {"message", r.summary.message},
                          {"f_hz", r.f_hz}});
  }

  // One atomic write.
  if (auto written = write_campaign(a.out, *campaign); !written) {
    throw CommandError(written.error().message);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const nlohmann::json summary = {{"file", a.out},
                                  {"frfs", frfs.frfs},
                                  {"hits_rejected", frfs.hits_rejected},
                                  {"skipped", frfs.skipped},
                                  {"mode_sets", processed->mode_sets},
                                  {"fit_failures", failures},
                                  {"fits", fits},
                                  {"oriented_mode_sets", campaign->oriented_modes.size()},
                                  {"shape_fits", shape_fits},
                                  {"seconds", seconds}};
  write_json(a.report, summary);
  if (!failures.empty()) {
    std::string first = failures.front()["message"].get<std::string>();
    throw CommandError(
        fmt::format("{}: {} of {} fits failed (no modes stored for them); first: "
                    "posture {} {}: {}",
                    a.out, failures.size(), n, failures.front()["posture"].get<int>(),
                    failures.front()["direction"].get<std::string>(), first),
        3);
  }
}

void setup(CLI::App& root) {
  CLI::App* campaign = nullptr;
  try {
    campaign = root.get_subcommand("campaign");
  } catch (const CLI::Error&) {
    return;  // no `campaign` command in this build
  }
  auto* cmd = campaign->add_subcommand(
      "process", "FRFs (with per-hit acceptance) and modes for every posture and direction");
  auto a = std::make_shared<Args>();
  cmd->add_option("file", a->input, "Campaign file (.h5)")->required();
  cmd->add_option("--out", a->out, "Processed campaign file (.h5)")->required();
  cmd->add_option("--report", a->report, "Processing summary JSON (standard output when absent)");
  cmd->add_option("--estimator", a->estimator, "H1|H2|Hv")->capture_default_str();
  cmd->add_option("--force-window", a->force_window, "Force window: kept fraction of the record");
  cmd->add_option("--exp-window", a->exp_window, "Exponential window value at the last sample");
  cmd->add_flag("--keep-bad-hits", a->keep_bad_hits, "Average rejected hits too");
  cmd->add_option("--method", a->method, "Pole estimator lsce|lscf")->capture_default_str();
  cmd->add_option("--band-hz", a->band,
                  "Fit band LO:HI in Hz (default 150:1600; 0:0 = the whole FRF)");
  cmd->add_option("--near-hz", a->near, "Modes near F1,F2,... (default: automatic)");
  cmd->add_option("--max-order", a->max_order, "Highest model order")->capture_default_str();
  cmd->add_option("--threads", a->threads, "Fitting threads")->capture_default_str();
  cmd->callback([a] { run(*a); });
}

const bool registered = register_command("campaign.process", setup);

}  // namespace
}  // namespace redmill::cli
