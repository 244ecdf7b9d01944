#include "idw/map_selection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

namespace redmill::idw {
namespace {

struct Scores {
  double all = 0.0, frequency = 0.0, stiffness = 0.0;
};

// rms over directions and modes (and over f, zeta, k for `all`) of the per-parameter rms errors.
Scores scores_of(const std::vector<ParameterError>& errors) {
  double all = 0.0, f = 0.0, k = 0.0;
  int n_all = 0, n_f = 0, n_k = 0;
  for (const auto& e : errors) {
    const double e2 = e.rms_relative * e.rms_relative;
    if (e.parameter == ModalParameter::kMass) continue;
    all += e2;
    ++n_all;
    if (e.parameter == ModalParameter::kFrequency) f += e2, ++n_f;
    if (e.parameter == ModalParameter::kStiffness) k += e2, ++n_k;
  }
  const auto root = [](double sum, int n) { return n > 0 ? std::sqrt(sum / n) : 0.0; };
  return {root(all, n_all), root(f, n_f), root(k, n_k)};
}

void set_scores(MapCandidateScore& c, const std::vector<ParameterError>& errors) {
  const Scores s = scores_of(errors);
  c.cv_error = s.all;
  c.cv_error_frequency = s.frequency;
  c.cv_error_stiffness = s.stiffness;
}

// Held-out predictions of a fitted GP map by the closed-form leave-one-out means.
std::vector<std::array<std::vector<Mode>, kDirections>> gp_leave_one_out(const PostureMap& map) {
  const std::size_t n = map.samples().size();
  const bool logs = map.settings().gp.log_targets;
  std::vector<std::array<std::vector<Mode>, kDirections>> out(n);
  const auto& models = map.gp_models();
  std::size_t model = 0;
  for (int d = 0; d < kDirections; ++d) {
    for (int r = 0; r < map.modes_in(d); ++r) {
      std::array<std::vector<double>, 3> values;
      for (int p = 0; p < 3; ++p) {
        values[p] = models[model++].gp.leave_one_out_means();
        if (logs) {
          for (double& v : values[p]) v = std::exp(v);
        }
      }
      // The GPs are trained on the samples that have the mode; the others get none (Mode{}).
      for (std::size_t i = 0; i < n; ++i) out[i][d].push_back(Mode{});
      const auto& with = map.samples_with_mode(d, r);
      for (std::size_t i = 0; i < with.size(); ++i) {
        out[static_cast<std::size_t>(with[i])][d].back() =
            mode_from_stiffness(values[0][i], values[1][i], values[2][i]);
      }
    }
  }
  return out;
}

}  // namespace

Expected<MapMethodChoice> parse_map_method_choice(const std::string& text) {
  if (text == "auto") return MapMethodChoice{};
  auto method = parse_map_method(text);
  if (!method) return fail("map method '" + text + "': expected 'auto', 'idw' or 'gp'");
  return MapMethodChoice{false, *method};
}

Expected<SelectedMap> select_map(std::vector<ModalSample> samples, const MapSettings& base,
                                 const MapSelectionOptions& options,
                                 const ProgressCallback& progress) {
  REDMILL_TRY(base.validate());
  const int n = static_cast<int>(samples.size());
  if (n < 2) {
    return fail("posture map (auto): " + std::to_string(n) +
                " samples; choosing the method by cross-validation needs at least 2");
  }
  MapSelection selection;
  const bool loo = n <= options.leave_one_out_max_samples;
  CrossValidationOptions cv;
  cv.folds = loo ? 0 : options.folds;
  cv.seed = options.seed;
  cv.refit_hyperparameters = false;
  selection.scheme = loo ? "leave-one-out" : "k-fold";
  selection.folds = loo ? n : std::min(options.folds, n);

  // IDW: the paper's settings, then the grid. The far distance does not change predictions: a
  // fixed one spares every fold the O(n^2) automatic one.
  MapSettings idw = base;
  idw.method = MapMethod::kIdw;
  idw.far_distance_rad = 1.0;
  const std::size_t steps = options.idw_powers.size() * options.idw_neighbours.size() + 2;
  std::size_t step = 0;
  const auto idw_score = [&](double power, int neighbours) -> Expected<MapCandidateScore> {
    if (!report(progress, {"cross-validation: IDW", step++, steps})) {
      return fail("posture map (auto): cancelled");
    }
    MapSettings s = idw;
    s.idw.power = power;
    s.idw.neighbours = neighbours;
    REDMILL_TRY(result, cross_validate(samples, s, cv));
    MapCandidateScore c;
    c.method = "idw";
    c.idw_power = power;
    c.idw_neighbours = neighbours;
    set_scores(c, result.errors);
    return c;
  };
  REDMILL_TRY(paper, idw_score(1.0, 0));
  paper.name = "idw_paper";
  MapCandidateScore best_idw = paper;
  for (double power : options.idw_powers) {
    for (int neighbours : options.idw_neighbours) {
      // k >= n - 1 uses every training sample: the same as 0.
      if (neighbours < 0 || (neighbours > 0 && neighbours >= n - 1)) continue;
      REDMILL_TRY(c, idw_score(power, neighbours));
      if (c.cv_error < best_idw.cv_error) best_idw = c;
    }
  }
  best_idw.name = "idw_cv";
  selection.candidates = {paper, best_idw};

  // GP: fitted once on every sample.
  MapCandidateScore gp_score;
  gp_score.name = "gp";
  gp_score.method = "gp";
  std::optional<PostureMap> gp_map;
  MapSettings gp = base;
  gp.method = MapMethod::kGaussianProcess;
  if (n < minimum_samples(MapMethod::kGaussianProcess) + 1) {
    gp_score.note = std::to_string(n) + " samples; the GP needs at least " +
                    std::to_string(minimum_samples(MapMethod::kGaussianProcess) + 1) +
                    " to be cross-validated";
  } else if (!report(progress, {"cross-validation: GP", step++, steps})) {
    return fail("posture map (auto): cancelled");
  } else if (auto built = PostureMap::build(samples, gp); !built) {
    gp_score.note = "fit failed: " + built.error().message;
  } else if (loo) {
    set_scores(gp_score, prediction_errors(built->samples(), gp_leave_one_out(*built)));
    gp_map = std::move(*built);
  } else {
    std::vector<GpHyperparameters> hyper;
    for (const auto& m : built->gp_models()) hyper.push_back(m.gp.hyperparameters());
    CrossValidationOptions given = cv;
    given.hyperparameters = &hyper;
    auto result = cross_validate(samples, gp, given);
    if (!result) {
      gp_score.note = "cross-validation failed: " + result.error().message;
    } else {
      set_scores(gp_score, result->errors);
      gp_map = std::move(*built);
    }
  }
  selection.candidates.push_back(gp_score);

  selection.chosen = 0;
  for (std::size_t c = 1; c < selection.candidates.size(); ++c) {
    const auto& candidate = selection.candidates[c];
    if (candidate.evaluated() &&
        candidate.cv_error < selection.candidates[selection.chosen].cv_error) {
      selection.chosen = static_cast<int>(c);
    }
  }
  report(progress, {"cross-validation done", steps, steps});
  const MapCandidateScore& chosen = selection.candidates[selection.chosen];
  Expected<PostureMap> map = fail("");
  if (chosen.method == "gp") {
    map = std::move(*gp_map);
  } else {
    MapSettings s = base;
    s.method = MapMethod::kIdw;
    s.idw.power = chosen.idw_power;
    s.idw.neighbours = chosen.idw_neighbours;
    map = PostureMap::build(std::move(samples), s);
  }
  if (!map) return tl::unexpected(map.error());
  MapRecord record = map->record();
  record.selection = selection;
  map->set_record(std::move(record));
  return SelectedMap{std::move(*map), std::move(selection)};
}

}  // namespace redmill::idw
