// `redmill frf`: impact records -> averaged FRF with coherence and per-hit acceptance.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "modal/campaign_io.hpp"
#include "modal/frf_estimation.hpp"
#include "modal/record_io.hpp"
#include "modal/uff58.hpp"
#include "tools/command_registry.hpp"
#include "tools/flag_checks.hpp"
#include "tools/frf_plot.hpp"
#include "tools/gnuplot_plot.hpp"
#include "tools/terminal.hpp"

namespace redmill::cli {
namespace {

namespace fs = std::filesystem;

struct FrfArguments {
  std::vector<std::string> inputs;
  std::string out;
  std::string response = "acceleration";
  std::string form = "receptance";
  std::string estimator = "H1";
  double force_window = 0.0;
  double exp_window = 1.0;
  std::string report;
  std::string plot;
  int posture = -1;
  std::string direction;
  double max_frequency_hz = 0.0;
  int pretrigger_samples = -1;
  bool keep_bad_hits = false;
  bool binary_uff = false;
};

std::string lower_extension(const fs::path& path) {
  std::string e = path.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// The records of every --input, with the label each gets in the report.
void load_inputs(const FrfArguments& a, ResponseQuantity quantity,
                 std::vector<ImpactRecord>& records, std::vector<std::string>& labels) {
  for (const auto& input : a.inputs) {
    if (lower_extension(input) == ".h5") {
      if (a.posture < 0 || a.direction.empty()) {
        throw CommandError(input + ": a campaign input needs --posture INDEX and --direction x|y");
      }
      const auto direction = parse_direction(a.direction);
      if (!direction) throw CommandError("--direction '" + a.direction + "' is not x, y or z");
      auto campaign = read_campaign(input);
      if (!campaign) throw CommandError(campaign.error().message);
      if (a.posture >= static_cast<int>(campaign->postures.size())) {
        throw CommandError(input + ": --posture " + std::to_string(a.posture) +
                           " is not a posture index (campaign has " +
                           std::to_string(campaign->postures.size()) + ")");
      }
      int found = 0;
      for (std::size_t k = 0; k < campaign->records.size(); ++k) {
        const auto& r = campaign->records[k];
        if (r.posture_index == a.posture && r.excitation_direction == *direction &&
            r.response_direction == *direction) {
          records.push_back(r);
          labels.push_back(input + ":record " + std::to_string(k));
          ++found;
        }
      }
      if (found == 0) {
        throw CommandError(input + ": posture " + std::to_string(a.posture) +
                           " has no records in direction " + a.direction);
      }
      continue;
    }
    auto read = read_records(input, quantity);
    if (!read) throw CommandError(read.error().message);
    for (std::size_t k = 0; k < read->size(); ++k) {
      records.push_back(std::move((*read)[k]));
      labels.push_back(read->size() == 1 ? input : input + "#" + std::to_string(k));
    }
  }
}

nlohmann::json report_json(const FrfResult& result, const std::vector<std::string>& labels) {
  nlohmann::json records = nlohmann::json::array();
  for (std::size_t k = 0; k < result.hits.size(); ++k) {
    const auto& h = result.hits[k];
    const auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; };
    records.push_back({{"input", labels[k]},
                       {"accepted", h.assessment.accepted},
                       {"reason", h.assessment.reason},
                       {"peak_force_n", h.assessment.peak_force_n},
                       {"second_pulse_ratio", h.second_pulse_ratio},
                       {"second_pulse_delay_s", h.second_pulse_delay_s},
                       {"spectral_dip_ratio", h.spectral_dip_ratio},
                       {"force_clipped_samples", h.force_clipped_samples},
                       {"response_clipped_samples", h.response_clipped_samples},
                       {"force_snr", finite(h.force_snr)},
                       {"response_tail_ratio", h.response_tail_ratio}});
  }
  const Frf& f = result.frf;
  return {{"records", records},
          {"averages", result.accepted},
          {"estimator", std::string(to_string(f.estimator))},
          {"form", std::string(to_string(f.form))},
          {"units", std::string(si_unit(f.form))},
          {"force_window_fraction", f.windows.force_window_fraction},
          {"exp_window_final_value", f.windows.exp_window_final_value},
          {"exp_window_decay_per_s", f.windows.exp_window_decay_per_s},
          {"bins", f.f_hz.size()},
          {"message", result.message}};
}

void run(const FrfArguments& a) {
  const auto quantity = parse_response_quantity(a.response);
  if (!quantity) {
    throw CommandError("--response '" + a.response +
                       "' is not acceleration, velocity or displacement");
  }
  const auto form = parse_frf_form(a.form);
  if (!form)
    throw CommandError("--form '" + a.form + "' is not receptance, mobility or accelerance");
  const auto estimator = parse_frf_estimator(a.estimator);
  if (!estimator) throw CommandError("--estimator '" + a.estimator + "' is not H1, H2 or Hv");
  FrfOptions options;
  options.form = *form;
  options.estimator = *estimator;
  options.force_window_fraction = a.force_window;
  options.exp_window_final_value = a.exp_window;
  options.max_frequency_hz = a.max_frequency_hz;
  options.pretrigger_samples = a.pretrigger_samples;
  options.reject_bad_hits = !a.keep_bad_hits;
  if (auto valid = options.validate(); !valid) {
    throw CommandError("invalid option: " + valid.error().message);
  }
  if (!a.plot.empty()) check_plot_path("--plot", a.plot);
  std::vector<ImpactRecord> records;
  std::vector<std::string> labels;
  load_inputs(a, *quantity, records, labels);
  auto result = estimate_frf(records, options);
  if (!result) {
    std::string message = result.error().message;
    // Name the input file rather than the record's position.
    if (message.rfind("record ", 0) == 0) {
      const std::size_t colon = message.find(':');
      const std::size_t index = std::stoul(message.substr(7, colon - 7));
      if (index < labels.size()) message = labels[index] + message.substr(colon);
    }
    throw CommandError(message);
  }
  if (!a.report.empty()) write_json(a.report, report_json(*result, labels));
  if (!result->ok()) throw CommandError(result->message, 3);
  const std::string extension = lower_extension(a.out);
  if (extension == ".uff" || extension == ".unv") {
    UffWriteOptions uff;
    uff.binary = a.binary_uff;
    auto written = write_uff58(a.out, uff_functions_from_frf(result->frf), uff);
    if (!written) throw CommandError(written.error().message);
  } else {
    auto written = write_frf_csv(a.out, result->frf);
    if (!written) throw CommandError(written.error().message);
  }
  if (!a.plot.empty()) draw_frf_plot(a.plot, result->frf);
}

void setup(CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "frf",
      "Impact records (one --input per hit) -> averaged FRF with coherence; bad hits are "
      "rejected (double hit, overload, weak, not decayed)");
  auto a = std::make_shared<FrfArguments>();
  cmd->add_option("--input", a->inputs,
                  "Record file, repeated: .csv (time_s,force_N,response), .npy (3 x n float64), "
                  ".uff/.unv (UFF 58 / 58b time functions) or .h5 campaign (with --posture and "
                  "--direction)")
      ->required();
  cmd->add_option("--out", a->out,
                  "FRF file: .csv with # lines (form, units, windows) and f_hz,re,im,coherence (SI "
                  "units of --form), or .uff/.unv "
                  "(UFF 58 FRF + coherence)")
      ->required()
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            const std::string e = lower_extension(value);
            if (e == ".csv" || e == ".uff" || e == ".unv") return {};
            return "--out " + value + ": the FRF file must end in .csv, .uff or .unv";
          },
          "FILE(.csv|.uff|.unv)"));
  cmd->add_option("--response", a->response,
                  "What the response channel measures: acceleration|velocity|displacement")
      ->capture_default_str();
  cmd->add_option("--form", a->form, "Output form: receptance|mobility|accelerance")
      ->capture_default_str();
  cmd->add_option("--estimator", a->estimator, "H1|H2|Hv")->capture_default_str();
  cmd->add_option("--force-window", a->force_window,
                  "Keep the force over the first FRACTION of the record, zero after (0: none)");
  cmd->add_option("--exp-window", a->exp_window,
                  "Exponential window on the record: 1 at the first sample, FINAL_VALUE at the "
                  "last (1: none); its decay rate goes to the report")
      ->check(finite_in(0.0, 1.0, true));
  cmd->add_option("--report", a->report, "Per-hit acceptance and averages as JSON");
  cmd->add_option("--plot", a->plot, "Magnitude, phase and coherence plot (.svg or .png, gnuplot)");
  cmd->add_option("--posture", a->posture, "Campaign input: posture index (0-based)");
  cmd->add_option("--direction", a->direction, "Campaign input: x|y (driving point)");
  cmd->add_option("--max-frequency-hz", a->max_frequency_hz,
                  "Upper end of the output (0: Nyquist)");
  cmd->add_option("--pretrigger-samples", a->pretrigger_samples,
                  "Align every hit's trigger to this sample (-1: keep the record's timing)");
  cmd->add_flag("--keep-bad-hits", a->keep_bad_hits,
                "Average rejected hits too (they are still reported)");
  cmd->add_flag("--binary", a->binary_uff, "With a .uff/.unv --out: write binary 58b");
  cmd->callback([a] { run(*a); });
}

const bool registered = register_command("frf", setup);

}  // namespace
}  // namespace redmill::cli
