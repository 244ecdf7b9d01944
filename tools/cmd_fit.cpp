// `redmill fit --frf FRF.csv [--frf FRF2.csv|FRFS.uff ...] --out MODES.json [...]`: modal
// identification of one or more FRFs with shared poles (LSCE or LSCF poles, stabilization diagram
// over all FRFs, LSFD residues, Ceres refinement), and the mode shapes over their DOFs.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>

#include "fitting/modal_fit.hpp"
#include "modal/atomic_write.hpp"
#include "modal/record_io.hpp"
#include "modal/uff58.hpp"
#include "tools/command_registry.hpp"
#include "tools/fit_plots.hpp"
#include "tools/flag_checks.hpp"
#include "tools/gnuplot_plot.hpp"
#include "tools/modes_json.hpp"
#include "tools/terminal.hpp"
#include "tools/work_limit.hpp"

namespace redmill::cli {
namespace {

using fitting::FitOptions;
using fitting::FitResult;

nlohmann::json modes_json(const FitResult& result) {
  nlohmann::json modes = nlohmann::json::array();
  if (!result.modes.empty()) {
    for (std::size_t r = 0; r < result.modes[0].size(); ++r) {
      const Mode& m = result.modes[0][r];
      const auto& q = result.quality[0][r];
      modes.push_back({{"f_hz", m.natural_frequency_hz},
                       {"zeta", m.damping_ratio},
                       {"modal_mass_kg", m.modal_mass_kg},
                       {"stiffness_n_per_m", m.stiffness_n_per_m},
                       {"damping_n_s_per_m", fitting::damping_coefficient(m)},
                       {"residue", {m.residue.real(), m.residue.imag()}},
                       {"damped_f_hz", result.corrected_poles[r].damped_frequency_hz()},
                       {"measured_zeta", result.poles[r].damping_ratio()},
                       {"contribution", q.contribution},
                       {"residue_phase_error_deg", q.residue_phase_error_deg},
                       {"complex_residue", q.complex_residue}});
    }
  }
  return modes;
}

nlohmann::json shapes_json(const FitResult& result) {
  const auto& set = result.shapes;
  nlohmann::json modes = nlohmann::json::array();
  for (std::size_t r = 0; r < set.modes.size() && r < result.corrected_poles.size(); ++r) {
    const auto& m = set.modes[r];
    nlohmann::json complex_shape = nlohmann::json::array();
    for (const auto& c : m.complex_shape) complex_shape.push_back({c.real(), c.imag()});
    modes.push_back({{"f_hz", result.corrected_poles[r].natural_frequency_hz()},
                     {"zeta", result.corrected_poles[r].damping_ratio()},
                     {"scaled", m.scaled},
                     {"modal_mass_kg", m.modal_mass_kg},
                     {"stiffness_n_per_m", m.stiffness_n_per_m},
                     {"damping_n_s_per_m", m.damping_n_s_per_m},
                     {"real_shape", std::vector<double>(m.real_shape.begin(), m.real_shape.end())},
                     {"complex_shape", complex_shape},
                     {"complexity", m.complexity},
                     {"rank_one_error", m.rank_one_error}});
  }
  nlohmann::json mac = nlohmann::json::array();
  for (Eigen::Index i = 0; i < set.mac.rows(); ++i) {
    mac.push_back(std::vector<double>(set.mac.row(i).begin(), set.mac.row(i).end()));
  }
  return {{"dofs", set.dofs}, {"modes", modes}, {"mac", mac}};
}

nlohmann::json fit_json(const FitResult& result) {
  const auto& s = result.summary;
  nlohmann::json companions = nlohmann::json::array();
  for (const auto& p : result.companion_poles) companions.push_back(p.natural_frequency_hz());
  return {{"success", s.success},
          {"message", s.message},
          {"method", std::string(to_string(s.method))},
          {"band_hz", {s.band_lo_hz, s.band_hi_hz}},
          {"bins", s.bins},
          {"orders", s.orders},
          {"stable_poles", s.stable_poles},
          {"exp_window_decay_per_s", s.exp_window_decay_per_s},
          {"synthesis_error", s.synthesis_error},
          {"lsfd_synthesis_error", s.lsfd_synthesis_error},
          {"companion_f_hz", companions},
          {"refinement",
           {{"termination", s.refinement.termination},
            {"converged", s.refinement.converged},
            {"used", s.refinement.usable},
            {"message", s.refinement.message},
            {"iterations", s.refinement.iterations},
            {"initial_cost", s.refinement.initial_cost},
            {"final_cost", s.refinement.final_cost}}},
          {"warnings", s.warnings},
          {"report", s.brief_report()}};
}

// A DOF label and the sign of a UFF direction (1 +X ... -3 -Z): "<node>x", "<node>y", "<node>z".
std::pair<std::string, double> uff_dof(int node, int direction) {
  static const char* axes[] = {"x", "y", "z", "rx", "ry", "rz"};
  const int axis = std::abs(direction);
  const std::string name = axis >= 1 && axis <= 6 ? axes[axis - 1] : std::to_string(axis);
  return {std::to_string(node) + name, direction < 0 ? -1.0 : 1.0};
}

struct LoadedFrfs {
  std::vector<Frf> frfs;
  std::vector<fitting::FrfDof> dofs;
  std::vector<std::string> sources;  // file (and dataset) of each FRF, for messages
  std::vector<bool> form_stated;     // the file said what form the FRF is
  std::vector<bool> decay_stated;    // the file said which exponential window it had
};

// The FRF form of a UFF 58 FRF: from the ordinate type (8, 11, 12) over a force denominator;
// nullopt when the file does not say (ordinate type 0 or 1). Any other ordinate or denominator
// is a form fit cannot use: an error naming the file, the dataset and the types.
std::optional<FrfForm> uff_frf_form(const UffFunction& fn, const std::string& source) {
  const bool force = fn.denominator_type == uff::kExcitationForce ||
                     fn.denominator_type == uff::kUnknown || fn.denominator_type == uff::kGeneral;
  if (force) {
    if (fn.ordinate_type == uff::kDisplacement) return FrfForm::kReceptance;
    if (fn.ordinate_type == uff::kVelocity) return FrfForm::kMobility;
    if (fn.ordinate_type == uff::kAcceleration) return FrfForm::kAccelerance;
    if (fn.ordinate_type == uff::kUnknown || fn.ordinate_type == uff::kGeneral) return std::nullopt;
  }
  throw CommandError(
      fmt::format("{}: FRF form '{} ({}) / {} ({})' (ordinate type {}, denominator type {}) is not "
                  "receptance, mobility or accelerance; fit cannot use it",
                  source, fn.ordinate_label, fn.ordinate_units, fn.denominator_label,
                  fn.denominator_units, fn.ordinate_type, fn.denominator_type));
}

// CSV: one FRF, DOFs "<k+1>" / "1" for the k-th FRF of the command line (roving response, fixed
// reference at DOF 1: the first CSV is the driving point). UFF: every FRF (function type 4) of
// the file, DOFs from its nodes and directions (a negative direction flips the sign). The form
// and the window decay come from the file where it states them.
void load_frfs(const std::string& path, LoadedFrfs& out) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".uff" || ext == ".unv") {
    auto functions = read_uff58(path);
    if (!functions) throw CommandError(functions.error().message);
    int count = 0;
    for (std::size_t i = 0; i < functions->size(); ++i) {
      const UffFunction& fn = (*functions)[i];
      if (fn.function_type != uff::kFrf) continue;
      const std::string source = fmt::format("{} (dataset {})", path, i + 1);
      const auto form = uff_frf_form(fn, source);
      auto frf = frf_from_uff_functions({fn}, path);
      if (!frf) throw CommandError(frf.error().message);
      if (form) frf->form = *form;
      const auto [response, sign_response] = uff_dof(fn.response_node, fn.response_direction);
      const auto [reference, sign_reference] = uff_dof(fn.reference_node, fn.reference_direction);
      frf->values *= sign_response * sign_reference;
      out.frfs.push_back(*frf);
      out.dofs.push_back({response, reference});
      out.sources.push_back(source);
      out.form_stated.push_back(form.has_value());
      out.decay_stated.push_back(uff_frf_windows(fn).has_value());
      ++count;
    }
    if (count == 0) throw CommandError(path + ": no FRF (dataset 58, function type 4) in the file");
    return;
  }
  auto file = read_frf_csv_file(path);
  if (!file) throw CommandError(file.error().message);
  out.dofs.push_back({std::to_string(out.frfs.size() + 1), "1"});
  out.frfs.push_back(file->frf);
  out.sources.push_back(path);
  out.form_stated.push_back(file->form_stated);
  out.decay_stated.push_back(file->exp_window_decay_stated);
}

// 0 / 1 for a driving point in x / y ("x:x", "1y:1y"), else -1: those FRFs' modes are the
// tool-tip modes of MODES.json.
int driving_point_direction(const fitting::FrfDof& dof) {
  const std::string& r = dof.response;
  if (r != dof.reference || r.empty()) return -1;
  if (r.size() >= 2 && (r[r.size() - 2] == 'r' || r[r.size() - 2] == 'R')) return -1;
  const char axis = static_cast<char>(std::tolower(static_cast<unsigned char>(r.back())));
  return axis == 'x' ? 0 : axis == 'y' ? 1 : -1;
}

struct Args {
  std::vector<std::string> frf, dof;
  std::string out, form, band, near, method = "lsce", stabilization, overlay;
  int max_order = 40;
  double exp_decay = -1.0;  // -1: the rate the FRF files record
  bool exp_decay_given = false;
  bool allow_large = false;
  bool no_refine = false, coherence_weighting = false;
};

// --form and --exp-window-decay-per-s against what the files state: a flag fills in what a file
// does not say and must agree with what it does; the FRFs must agree with each other.
void reconcile_with_files(const Args& a, LoadedFrfs& loaded) {
  std::optional<FrfForm> form_flag;
  if (!a.form.empty()) {
    form_flag = parse_frf_form(a.form);
    if (!form_flag) {
      throw CommandError("--form " + a.form + ": expected receptance, mobility or accelerance");
    }
  }
  for (std::size_t j = 0; j < loaded.frfs.size(); ++j) {
    Frf& frf = loaded.frfs[j];
    if (!loaded.form_stated[j]) {
      frf.form = form_flag.value_or(FrfForm::kReceptance);
    } else if (form_flag && *form_flag != frf.form) {
      throw CommandError(fmt::format("{}: the file states form {} but --form is {}",
                                     loaded.sources[j], to_string(frf.form), a.form));
    }
    if (a.exp_decay >= 0.0 && loaded.decay_stated[j]) {
      const double stated = frf.windows.exp_window_decay_per_s;
      if (std::abs(stated - a.exp_decay) > 1e-6 * std::max(1.0, std::abs(stated))) {
        throw CommandError(fmt::format(
            "{}: the file states exp_window_decay_per_s {} but --exp-window-decay-per-s is {}",
            loaded.sources[j], stated, a.exp_decay));
      }
    }
  }
  for (std::size_t j = 1; j < loaded.frfs.size(); ++j) {
    if (!loaded.decay_stated[j] || !loaded.decay_stated[0]) continue;
    const double d0 = loaded.frfs[0].windows.exp_window_decay_per_s;
    const double dj = loaded.frfs[j].windows.exp_window_decay_per_s;
    if (std::abs(dj - d0) > 1e-6 * std::max(1.0, std::abs(d0))) {
      throw CommandError(fmt::format(
          "{}: exp_window_decay_per_s {} differs from {} of {} (FRFs fitted with shared poles "
          "need one window)",
          loaded.sources[j], dj, d0, loaded.sources[0]));
    }
  }
}

void run(const Args& a) {
  FitOptions options;
  if (a.method == "lsce") {
    options.sweep.method = fitting::PoleMethod::kLsce;
  } else if (a.method == "lscf") {
    options.sweep.method = fitting::PoleMethod::kLscf;
  } else {
    throw CommandError("--method " + a.method + ": expected lsce or lscf");
  }
  options.sweep.max_order = a.max_order;
  if (!a.band.empty()) {
    const auto band = number_list(a.band, "--band-hz", {":", 2});
    options.band_lo_hz = band[0];
    options.band_hi_hz = band[1];
  }
  if (!a.near.empty()) options.selection.near_hz = number_list(a.near, "--near-hz");
  if (a.exp_decay_given && !(a.exp_decay >= 0.0 && std::isfinite(a.exp_decay))) {
    // -1 is the "from the file" marker inside; a given negative rate is not taken as that.
    throw CommandError(
        fmt::format("--exp-window-decay-per-s {}: must be a finite rate >= 0 (1/s)", a.exp_decay));
  }
  options.exp_window_decay_per_s = a.exp_decay;
  options.refine = !a.no_refine;
  options.coherence_weighting = a.coherence_weighting;
  options.progress = terminal_progress_bar("fit");

  if (!a.stabilization.empty()) check_plot_path("--stabilization", a.stabilization);
  if (!a.overlay.empty()) check_plot_path("--overlay", a.overlay);
  LoadedFrfs loaded;
  for (const auto& path : a.frf) load_frfs(path, loaded);
  reconcile_with_files(a, loaded);
  {
    // Measured: 0.13 s for the sweep up to order 40 of one 2001-line FRF (one mode, Release);
    // the sweep grows about as max_order^2.5 and linearly with lines and FRFs.
    constexpr double kSecondsAtOrder40Per2000Lines = 0.13;
    double lines = 0.0;
    for (const auto& frf : loaded.frfs) lines += static_cast<double>(frf.f_hz.size());
    check_work({"--max-order", static_cast<double>(a.max_order), 120.0,
                kSecondsAtOrder40Per2000Lines * std::max(lines, 1.0) / 2000.0 *
                    std::pow(a.max_order / 40.0, 2.5)},
               a.allow_large);
  }
  if (!a.dof.empty()) {
    if (a.dof.size() != loaded.frfs.size()) {
      throw CommandError(fmt::format("--dof: {} given for {} FRFs (one RESPONSE:REFERENCE each)",
                                     a.dof.size(), loaded.frfs.size()));
    }
    for (std::size_t j = 0; j < a.dof.size(); ++j) {
      const auto colon = a.dof[j].find(':');
      if (colon == std::string::npos || colon == 0 || colon + 1 == a.dof[j].size()) {
        throw CommandError("--dof " + a.dof[j] + ": expected RESPONSE:REFERENCE, e.g. x:x");
      }
      loaded.dofs[j] = {a.dof[j].substr(0, colon), a.dof[j].substr(colon + 1)};
    }
  }
  for (std::size_t j = 1; j < loaded.frfs.size(); ++j) {
    if (loaded.frfs[j].form != loaded.frfs[0].form) {
      throw CommandError(fmt::format("{}: the FRF is {} but {} is {}", loaded.sources[j],
                                     to_string(loaded.frfs[j].form), loaded.sources[0],
                                     to_string(loaded.frfs[0].form)));
    }
    if (loaded.frfs[j].f_hz.size() != loaded.frfs[0].f_hz.size() ||
        !loaded.frfs[j].f_hz.isApprox(loaded.frfs[0].f_hz, 1e-9)) {
      throw CommandError(
          fmt::format("{}: frequency grid differs from {} (the FRFs share poles "
                      "and must share one grid)",
                      loaded.sources[j], loaded.sources[0]));
    }
  }
  options.dofs = loaded.dofs;
  const FitResult result = fitting::fit_modes(loaded.frfs, options);
  nlohmann::json frfs_json = nlohmann::json::array();
  for (std::size_t j = 0; j < loaded.frfs.size(); ++j) {
    frfs_json.push_back(
        {{"source", loaded.sources[j]},
         {"response_dof", loaded.dofs[j].response},
         {"reference_dof", loaded.dofs[j].reference},
         {"synthesis_error",
          j < result.summary.synthesis_error.size() ? result.summary.synthesis_error[j] : 0.0}});
  }
  nlohmann::json json = {{"modes", modes_json(result)},
                         {"fit", fit_json(result)},
                         {"frfs", frfs_json},
                         {"shapes", shapes_json(result)}};
  std::vector<Mode> tool_tip[2];
  for (std::size_t j = 0; j < loaded.frfs.size() && j < result.modes.size(); ++j) {
    const int d = driving_point_direction(loaded.dofs[j]);
    if (d >= 0 && tool_tip[d].empty()) tool_tip[d] = result.modes[j];
  }
  add_tool_tip_modes(json, tool_tip[0], tool_tip[1]);
  write_json(a.out, json);
  if (!a.stabilization.empty() && !result.diagram.orders.empty()) {
    draw_stabilization_plot(a.stabilization, loaded.frfs, result, options);
  }
  if (!a.overlay.empty() && !result.models.empty()) {
    draw_overlay_plot(a.overlay, loaded.frfs[0], result);
  }
  for (const auto& w : result.summary.warnings) std::cerr << "redmill fit: warning: " << w << "\n";
  if (!result.summary.success) {
    throw CommandError(loaded.sources[0] + ": fit failed: " + result.summary.message, 3);
  }
}

void setup(CLI::App& root) {
  auto* cmd = root.add_subcommand("fit",
                                  "Identify modes (frequency, damping, modal mass, "
                                  "stiffness) from an FRF");
  auto a = std::make_shared<Args>();
  cmd->add_option("--frf", a->frf,
                  "FRF file, repeatable (CSV: f_hz,re,im,coherence; .uff/.unv: every UFF 58 FRF); "
                  "all FRFs share the poles")
      ->required();
  cmd->add_option("--dof", a->dof,
                  "RESPONSE:REFERENCE DOF labels of each FRF, in order, repeatable (default: CSV "
                  "k is k:1, UFF from the file's nodes and directions)");
  cmd->add_option("--out", a->out, "MODES.json (standard output when absent)");
  cmd->add_option("--form", a->form,
                  "Form of an input that does not state it: receptance|mobility|accelerance "
                  "(default receptance; must agree with a file that states its form)");
  cmd->add_option("--band-hz", a->band, "Fit band LO:HI in Hz (default: the whole FRF)");
  cmd->add_option("--near-hz", a->near,
                  "Modes to report, near these frequencies F1,F2,... (default: every cluster of "
                  "stable poles)");
  cmd->add_option("--max-order", a->max_order, "Highest model order of the sweep")
      ->capture_default_str()
      ->check(finite_in(2.0, 400.0));
  cmd->add_option("--method", a->method, "Pole estimator: lsce|lscf")->capture_default_str();
  cmd->add_option("--exp-window-decay-per-s", a->exp_decay,
                  "Decay rate sigma (1/s) of an exponential window to remove from the damping "
                  "(default: the one the FRF file states, else 0; must agree with it)");
  cmd->add_option("--stabilization", a->stabilization,
                  "Draw the stabilization diagram (.svg or .png, needs gnuplot)");
  cmd->add_option("--overlay", a->overlay,
                  "Draw measured and fitted FRF (.svg or .png, needs gnuplot)");
  cmd->add_flag("--no-refine", a->no_refine, "Skip the Ceres refinement (LSFD result)");
  cmd->add_flag("--coherence-weighting", a->coherence_weighting,
                "Weight each bin by its coherence in LSFD and refinement");
  add_allow_large_flag(cmd, a->allow_large);
  cmd->callback([a, cmd] {
    a->exp_decay_given = cmd->count("--exp-window-decay-per-s") > 0;
    run(*a);
  });
}

const bool registered = register_command("fit", setup);

}  // namespace
}  // namespace redmill::cli
