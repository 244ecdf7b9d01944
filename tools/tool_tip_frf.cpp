#include "tools/tool_tip_frf.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <tuple>

#include "modal/number_format.hpp"
#include "modal/record_io.hpp"
#include "modal/uff58.hpp"
#include "tools/command_registry.hpp"

namespace redmill::cli {
namespace {

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// The file's FRF in its own form, and whether the file stated the form.
std::pair<Frf, bool> read_one(const std::string& path) {
  const std::string e = lower_extension(path);
  if (e == ".uff" || e == ".unv") {
    auto functions = read_uff58(path);
    if (!functions) throw CommandError(functions.error().message);
    const UffFunction* h = nullptr;
    for (const auto& f : *functions) {
      if (f.function_type == uff::kFrf) {
        h = &f;
        break;
      }
    }
    if (h == nullptr) throw CommandError(path + ": no FRF (dataset 58, function type 4)");
    const bool motion = h->ordinate_type == uff::kDisplacement ||
                        h->ordinate_type == uff::kVelocity ||
                        h->ordinate_type == uff::kAcceleration;
    const bool unstated = h->ordinate_type == uff::kUnknown || h->ordinate_type == uff::kGeneral;
    const bool over_force = h->denominator_type == uff::kExcitationForce ||
                            h->denominator_type == uff::kUnknown ||
                            h->denominator_type == uff::kGeneral;
    if (!(motion || unstated) || !over_force) {
      throw CommandError(path + ": FRF ordinate type " + std::to_string(h->ordinate_type) +
                         " over denominator type " + std::to_string(h->denominator_type) +
                         " is not a receptance, mobility or accelerance");
    }
    auto frf = frf_from_uff_functions(*functions, path);
    if (!frf) throw CommandError(frf.error().message);
    return {*frf, motion};
  }
  auto file = read_frf_csv_file(path);
  if (!file) throw CommandError(file.error().message);
  return {file->frf, file->form_stated};
}

// Same number of frequencies and each within 1e-9 of the band's top (the files' printed digits).
void check_same_grid(const std::string& path, const Eigen::VectorXd& f_hz,
                     const std::string& reference_path, const Eigen::VectorXd& reference_hz) {
  const auto describe = [](const Eigen::VectorXd& f) {
    return std::to_string(f.size()) + " frequencies " + format_number(f[0]) + " to " +
           format_number(f[f.size() - 1]) + " Hz";
  };
  const auto mismatch = [&](const std::string& where) {
    throw CommandError(path + ": f_hz" + where + ": " + describe(f_hz) + ", " + reference_path +
                       " has " + describe(reference_hz) +
                       " (the FRFs of a matrix must share the frequency grid)");
  };
  if (f_hz.size() != reference_hz.size()) mismatch("");
  const double tolerance = 1e-9 * std::max(1.0, std::abs(reference_hz[reference_hz.size() - 1]));
  for (Eigen::Index i = 0; i < f_hz.size(); ++i) {
    if (std::abs(f_hz[i] - reference_hz[i]) > tolerance) {
      mismatch("[" + std::to_string(i) + "] = " + format_number(f_hz[i]) + " (not " +
               format_number(reference_hz[i]) + ")");
    }
  }
}

}  // namespace

ToolTipFrfs read_tool_tip_frfs(const ToolTipFrfPaths& paths) {
  const bool cross = !paths.xy.empty() || !paths.yx.empty();
  if (cross && (paths.x.empty() || paths.y.empty())) {
    const std::string& file = paths.xy.empty() ? paths.yx : paths.xy;
    throw CommandError(std::string(paths.xy.empty() ? "--frf-yx " : "--frf-xy ") + file +
                       ": a cross FRF needs both driving-point FRFs (--frf-x and --frf-y" +
                       (paths.x.empty() ? ", --frf-x missing)" : ", --frf-y missing)"));
  }
  ToolTipFrfs out;
  out.sources = nlohmann::json::object();
  Eigen::VectorXd grid_hz;  // the --frf-x file's frequencies, as the file gives them
  for (const auto& [path, target, axis] :
       {std::tuple{paths.x, &out.frf.xx, "x"}, std::tuple{paths.y, &out.frf.yy, "y"},
        std::tuple{paths.xy, &out.frf.xy, "xy"}, std::tuple{paths.yx, &out.frf.yx, "yx"}}) {
    if (path.empty()) continue;
    auto [frf, stated] = read_one(path);
    if (frf.f_hz.size() < 2) throw CommandError(path + ": fewer than 2 frequencies");
    // The four FRFs of a matrix are measured together, on one grid: another grid means files of
    // different measurements (or a wrong file).
    if (cross && grid_hz.size() == 0) {
      grid_hz = frf.f_hz;
    } else if (cross) {
      check_same_grid(path, frf.f_hz, paths.x, grid_hz);
    }
    const FrfForm form = frf.form;
    *target = stability::receptance_of(frf);
    if (target->f_hz.size() < 2) throw CommandError(path + ": fewer than 2 frequencies");
    out.sources[axis] = {{"file", path},
                         {"form", std::string(to_string(form))},
                         {"form_stated", stated},
                         {"converted", form != FrfForm::kReceptance}};
  }
  return out;
}

}  // namespace redmill::cli
