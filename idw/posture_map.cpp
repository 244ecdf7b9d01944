#include "idw/posture_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>

#include "modal/constants.hpp"

namespace redmill::idw {
namespace {
constexpr ModalParameter kFitted[] = {ModalParameter::kFrequency, ModalParameter::kDamping,
                                      ModalParameter::kStiffness};
const char* const kDirectionName[] = {"x", "y"};

double value_of(const Mode& m, ModalParameter p) {
  switch (p) {
    case ModalParameter::kFrequency:
      return m.natural_frequency_hz;
    case ModalParameter::kDamping:
      return m.damping_ratio;
    case ModalParameter::kStiffness:
      return m.stiffness_n_per_m;
    case ModalParameter::kMass:
      return m.modal_mass_kg;
  }
  return 0.0;
}

std::string format_number(double v, const char* format = "%.4g") {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

std::string sample_name(const std::vector<ModalSample>& samples, std::size_t s) {
  std::string name = "sample " + std::to_string(s);
  if (samples[s].posture_index >= 0) {
    name += " (posture " + std::to_string(samples[s].posture_index) + ")";
  }
  return name;
}

// "direction x, mode 1", or for an oriented sample "mode 1 (412 Hz, shape (0.91, 0.41, 0.02))".
std::string sample_mode_label(const ModalSample& sample, int d, std::size_t r) {
  if (!sample.oriented())
    return "direction " + std::string(kDirectionName[d]) + ", mode " + std::to_string(r);
  std::string label = "mode " + std::to_string(r);
  if (r < sample.modes[0].size() && r < sample.shapes.size()) {
    const Eigen::Vector3d& u = sample.shapes[r];
    label += " (" + format_number(sample.modes[0][r].natural_frequency_hz) + " Hz, shape (" +
             format_number(u.x(), "%.3g") + ", " + format_number(u.y(), "%.3g") + ", " +
             format_number(u.z(), "%.3g") + "))";
  }
  return label;
}

Expected<std::array<int, kDirections>> check_samples(const std::vector<ModalSample>& samples,
                                                     const MapSettings& settings) {
  const int need = minimum_samples(settings.method);
  if (static_cast<int>(samples.size()) < need) {
    return fail("posture map (" + std::string(to_string(settings.method)) +
                "): " + std::to_string(samples.size()) + " samples; the method needs at least " +
                std::to_string(need));
  }
  std::array<int, kDirections> count{};
  for (int d = 0; d < kDirections; ++d) {
    count[d] = static_cast<int>(samples[0].modes[d].size());
  }
  const bool log_targets =
      settings.method == MapMethod::kGaussianProcess && settings.gp.log_targets;
  for (std::size_t s = 0; s < samples.size(); ++s) {
    for (int j = 0; j < kJoints; ++j) {
      if (!std::isfinite(samples[s].q_rad[j])) {
        return fail("posture map: " + sample_name(samples, s) + ": joint " + std::to_string(j + 1) +
                    " angle is not finite");
      }
    }
    for (int d = 0; d < kDirections; ++d) {
      const auto& modes = samples[s].modes[d];
      if (static_cast<int>(modes.size()) != count[d]) {
        if (samples[s].oriented()) {
          return fail("posture map: " + sample_name(samples, s) + ": " +
                      std::to_string(modes.size()) + " oriented modes, " + sample_name(samples, 0) +
                      " has " + std::to_string(count[d]) + " (every posture needs the same count)");
        }
        return fail("posture map: " + sample_name(samples, s) + ", direction " + kDirectionName[d] +
                    ": " + std::to_string(modes.size()) + " modes, " + sample_name(samples, 0) +
                    " has " + std::to_string(count[d]) +
                    " (modes are matched by index: every sample needs the same count)");
      }
      for (std::size_t r = 0; r < modes.size(); ++r) {
        const Mode& m = modes[r];
        const std::string who = "posture map: " + sample_name(samples, s) + ", " +
                                sample_mode_label(samples[s], d, r) + ": ";
        if (!(m.natural_frequency_hz > 0.0) || !std::isfinite(m.natural_frequency_hz)) {
          return fail(who + "f_hz = " + format_number(m.natural_frequency_hz) + ": must be > 0");
        }
        if (!(m.stiffness_n_per_m > 0.0) || !std::isfinite(m.stiffness_n_per_m)) {
          return fail(who + "stiffness_n_per_m = " + format_number(m.stiffness_n_per_m) +
                      ": must be > 0");
        }
        if (!(m.damping_ratio >= 0.0) || !(m.damping_ratio < 1.0) ||
            (log_targets && m.damping_ratio == 0.0)) {
          return fail(
              who + "zeta = " + format_number(m.damping_ratio) +
              (log_targets ? ": must be in (0, 1) for a GP of logs" : ": must be in [0, 1)"));
        }
      }
    }
  }
  if (count[0] + count[1] == 0) return fail("posture map: the samples have no modes");
  const bool oriented = samples[0].oriented();
  for (std::size_t s = 0; s < samples.size(); ++s) {
    if (samples[s].oriented() != oriented) {
      return fail("posture map: " + sample_name(samples, s) + " is " +
                  (oriented ? "per direction" : "oriented") + ", " + sample_name(samples, 0) +
                  " is not: a map's samples are all oriented (modes with shapes) or none");
    }
    if (oriented &&
        (samples[s].shapes.size() != samples[s].modes[0].size() || !samples[s].modes[1].empty())) {
      return fail("posture map: " + sample_name(samples, s) +
                  ": an oriented sample needs one shape per mode and no y list");
    }
  }
  return count;
}

// The larger of twice the largest nearest-neighbour distance among the samples and the longest
// edge of their minimum spanning tree (the smallest distance at which the samples form one
// connected cloud). The second matters for a structured campaign: 6 points x gamma {-40, 0, 40}
// has near neighbours at the other points and 40 deg of gamma between its layers, and a posture
// halfway between two layers is an interpolation, not an extrapolation.
double automatic_far_distance(const std::vector<JointVector>& q, const JointMetric& metric) {
  if (q.size() < 2) return std::numeric_limits<double>::infinity();
  double largest_nearest = 0.0;
  for (std::size_t a = 0; a < q.size(); ++a) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < q.size(); ++b) {
      if (a != b) nearest = std::min(nearest, joint_distance(q[a], q[b], metric));
    }
    largest_nearest = std::max(largest_nearest, nearest);
  }
  // Prim's algorithm: to_tree[b] is the distance from sample b to the tree grown so far.
  std::vector<double> to_tree(q.size(), std::numeric_limits<double>::infinity());
  std::vector<bool> in_tree(q.size(), false);
  double longest_edge = 0.0;
  std::size_t added = 0;
  for (std::size_t step = 0; step < q.size(); ++step) {
    in_tree[added] = true;
    std::size_t next = q.size();
    for (std::size_t b = 0; b < q.size(); ++b) {
      if (in_tree[b]) continue;
      to_tree[b] = std::min(to_tree[b], joint_distance(q[added], q[b], metric));
      if (next == q.size() || to_tree[b] < to_tree[next]) next = b;
    }
    if (next == q.size()) break;
    longest_edge = std::max(longest_edge, to_tree[next]);
    added = next;
  }
  return std::max(2.0 * largest_nearest, longest_edge);
}

std::vector<double> targets(const std::vector<ModalSample>& samples, int d, int r, ModalParameter p,
                            bool log_targets) {
  std::vector<double> y;
  y.reserve(samples.size());
  for (const auto& s : samples) {
    const double v = value_of(s.modes[d][r], p);
    y.push_back(log_targets ? std::log(v) : v);
  }
  return y;
}

}  // namespace

Eigen::Vector3d mean_shape(const std::vector<ModalSample>& samples, int mode) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& s : samples) {
    if (s.oriented() && mode >= 0 && static_cast<std::size_t>(mode) < s.shapes.size()) {
      const Eigen::Vector3d u = s.shapes[static_cast<std::size_t>(mode)].normalized();
      // Tracked shapes are sign-aligned between neighbours; align with the running sum too.
      sum += sum.dot(u) < 0.0 ? Eigen::Vector3d(-u) : u;
    }
  }
  return sum.norm() > 0.0 ? Eigen::Vector3d(sum.normalized()) : Eigen::Vector3d::Zero();
}

std::string mode_label(const std::vector<ModalSample>& samples, int direction, int mode) {
  if (samples.empty() || !samples.front().oriented()) {
    return "direction " + std::string(kDirectionName[direction == 1 ? 1 : 0]) + ", mode " +
           std::to_string(mode);
  }
  double f = 0.0;
  int n = 0;
  for (const auto& s : samples) {
    if (mode >= 0 && static_cast<std::size_t>(mode) < s.modes[0].size()) {
      f += s.modes[0][static_cast<std::size_t>(mode)].natural_frequency_hz;
      ++n;
    }
  }
  std::string label = "mode " + std::to_string(mode);
  if (n == 0) return label;
  const Eigen::Vector3d u = mean_shape(samples, mode);
  return label + " (" + format_number(f / n, "%.0f") + " Hz, shape (" +
         format_number(u.x(), "%.2f") + ", " + format_number(u.y(), "%.2f") + ", " +
         format_number(u.z(), "%.2f") + "))";
}

const char* to_string(MapMethod method) { return method == MapMethod::kIdw ? "idw" : "gp"; }

Expected<MapMethod> parse_map_method(const std::string& text) {
  if (text == "idw") return MapMethod::kIdw;
  if (text == "gp") return MapMethod::kGaussianProcess;
  return fail("map method '" + text + "': expected 'idw' or 'gp'");
}

const char* to_string(ModalParameter parameter) {
  switch (parameter) {
    case ModalParameter::kFrequency:
      return "f_hz";
    case ModalParameter::kDamping:
      return "zeta";
    case ModalParameter::kStiffness:
      return "stiffness_n_per_m";
    case ModalParameter::kMass:
      return "modal_mass_kg";
  }
  return "?";
}

int minimum_samples(MapMethod method) { return method == MapMethod::kIdw ? 1 : 5; }

Expected<void> MapSettings::validate() const {
  if (auto v = idw.validate(); !v) return v;
  if (auto v = gp.validate(); !v) return v;
  if (!(far_distance_rad >= 0.0)) {
    return fail("map settings: far_distance_rad = " + format_number(far_distance_rad) +
                ": must be >= 0 (0 = automatic)");
  }
  return {};
}

Expected<PostureMap> PostureMap::from_samples(std::vector<ModalSample> samples,
                                              const MapSettings& settings) {
  REDMILL_TRY(settings.validate());
  REDMILL_TRY(count, check_samples(samples, settings));
  PostureMap map;
  if (samples.front().oriented()) {
    // Track (reorder, align signs) in the map's own metric: sample r of every posture is then one
    // physical mode. Samples from samples_from_campaign are tracked already (same result).
    std::vector<JointVector> q;
    std::vector<std::vector<ShapedMode>> sets;
    std::vector<std::string> names;
    for (std::size_t s = 0; s < samples.size(); ++s) {
      q.push_back(samples[s].q_rad);
      names.push_back(sample_name(samples, s));
      std::vector<ShapedMode> set;
      for (std::size_t r = 0; r < samples[s].shapes.size(); ++r) {
        set.push_back({samples[s].modes[0][r], samples[s].shapes[r]});
      }
      sets.push_back(std::move(set));
    }
    TrackingOptions tracking;
    tracking.metric = settings.idw.metric;
    REDMILL_TRY(tracked, track_modes(q, sets, names, tracking));
    for (std::size_t s = 0; s < samples.size(); ++s) {
      for (std::size_t r = 0; r < tracked.sets[s].size(); ++r) {
        samples[s].modes[0][r] = tracked.sets[s][r].mode;
        samples[s].shapes[r] = tracked.sets[s][r].shape;
      }
    }
    map.tracking_worst_mac_ = tracked.worst_mac;
    map.tracking_ambiguities_ = std::move(tracked.ambiguities);
  }
  map.samples_ = std::move(samples);
  map.settings_ = settings;
  map.mode_count_ = count;
  for (const auto& s : map.samples_) map.q_.push_back(s.q_rad);
  map.far_distance_ = settings.far_distance_rad > 0.0
                          ? settings.far_distance_rad
                          : automatic_far_distance(map.q_, settings.idw.metric);
  return map;
}

std::size_t PostureMap::gp_count() const {
  return 3 * static_cast<std::size_t>(mode_count_[0] + mode_count_[1]);
}

Expected<void> PostureMap::make_gp_models(const GpMaker& make, const ShapeHyperMaker& shape_hyper) {
  for (int d = 0; d < kDirections; ++d) {
    for (int r = 0; r < mode_count_[d]; ++r) {
      for (ModalParameter p : kFitted) {
        GpParameterModel model;
        model.direction = d;
        model.mode = r;
        model.parameter = p;
        auto gp =
            make(d, r, p, targets(samples_, d, r, p, settings_.gp.log_targets), gp_.size(), model);
        if (!gp) {
          return fail("posture map: " + mode_label(samples_, d, r) + ", " + to_string(p) + ": " +
                      gp.error().message);
        }
        model.gp = std::move(*gp);
        gp_.push_back(std::move(model));
      }
    }
  }
  if (!oriented()) return {};
  // The shapes of an oriented GP map: GPs of the components of the tracked (sign-aligned) sample
  // shapes, with hyperparameters of their own. IDW weights of all samples (the paper's power 1)
  // average shapes that turn with the posture into a wrong direction between samples, and the
  // stiffness GP's length scales are far too long for a mode whose k is constant while its shape
  // turns (the spindle's close pair).
  GpOptions linear = settings_.gp;
  linear.log_targets = false;
  for (int r = 0; r < mode_count_[0]; ++r) {
    std::vector<std::vector<double>> y(3);
    for (const auto& s : samples_) {
      for (int c = 0; c < 3; ++c) y[c].push_back(s.shapes[static_cast<std::size_t>(r)][c]);
    }
    GpFitSummary summary;
    auto hyper = shape_hyper(r, y, summary);
    if (!hyper) {
      return fail("posture map: " + mode_label(samples_, 0, r) +
                  ", shape: " + hyper.error().message);
    }
    shape_hyper_.push_back(*hyper);
    shape_fit_.push_back(summary);
    std::array<GaussianProcess, 3> components;
    for (int c = 0; c < 3; ++c) {
      auto gp = GaussianProcess::condition(q_, y[c], *hyper, linear);
      if (!gp) {
        return fail("posture map: oriented mode " + std::to_string(r) + ", shape component " +
                    std::to_string(c) + ": " + gp.error().message);
      }
      components[static_cast<std::size_t>(c)] = std::move(*gp);
    }
    shape_gp_.push_back(std::move(components));
  }
  return {};
}

Expected<PostureMap> PostureMap::build(std::vector<ModalSample> samples,
                                       const MapSettings& settings,
                                       const ProgressCallback& progress) {
  REDMILL_TRY(map, from_samples(std::move(samples), settings));
  if (settings.method != MapMethod::kGaussianProcess) return map;
  const std::size_t shapes = map.oriented() ? static_cast<std::size_t>(map.mode_count_[0]) : 0;
  const std::size_t total = map.gp_count() + shapes;
  bool cancelled = false;
  const auto fit_parameter = [&](int d, int r, ModalParameter p, const std::vector<double>& y,
                                 std::size_t index,
                                 GpParameterModel& model) -> Expected<GaussianProcess> {
    if (!report(progress, {"GP " +
                               (map.oriented() ? "mode " + std::to_string(r)
                                               : std::string(kDirectionName[d]) + " mode " +
                                                     std::to_string(r)) +
                               " " + to_string(p),
                           index, total})) {
      cancelled = true;
      return fail("cancelled");
    }
    return GaussianProcess::fit(map.q_, y, settings.gp, &model.summary);
  };
  const auto fit_shape = [&](int r, const std::vector<std::vector<double>>& components,
                             GpFitSummary& summary) -> Expected<GpHyperparameters> {
    if (!report(progress, {"GP mode " + std::to_string(r) + " shape",
                           map.gp_count() + static_cast<std::size_t>(r), total})) {
      cancelled = true;
      return fail("cancelled");
    }
    GpOptions linear = settings.gp;
    linear.log_targets = false;
    return GaussianProcess::fit_shared(map.q_, components, linear, &summary);
  };
  auto fitted = map.make_gp_models(fit_parameter, fit_shape);
  if (cancelled) return fail("posture map: cancelled");
  if (!fitted) return tl::unexpected(fitted.error());
  report(progress, {"GP done", total, total});
  return map;
}

Expected<PostureMap> PostureMap::with_hyperparameters(
    std::vector<ModalSample> samples, const MapSettings& settings,
    const std::vector<GpHyperparameters>& hyperparameters,
    const std::vector<GpHyperparameters>& shape_hyperparameters) {
  REDMILL_TRY(map, from_samples(std::move(samples), settings));
  if (settings.method != MapMethod::kGaussianProcess) return map;
  const std::size_t needed = map.gp_count();
  if (hyperparameters.size() != needed) {
    return fail("posture map: " + std::to_string(hyperparameters.size()) +
                " GP hyperparameter sets; the samples' modes need " + std::to_string(needed));
  }
  const std::size_t shapes = map.oriented() ? static_cast<std::size_t>(map.mode_count_[0]) : 0;
  if (!shape_hyperparameters.empty() && shape_hyperparameters.size() != shapes) {
    return fail("posture map: " + std::to_string(shape_hyperparameters.size()) +
                " shape hyperparameter sets; the samples' oriented modes need " +
                std::to_string(shapes));
  }
  const auto given = [&](int, int, ModalParameter, const std::vector<double>& y, std::size_t index,
                         GpParameterModel& model) -> Expected<GaussianProcess> {
    model.summary.message = "hyperparameters given";
    model.summary.converged = true;
    return GaussianProcess::condition(map.q_, y, hyperparameters[index], settings.gp);
  };
  const auto given_shape = [&](int r, const std::vector<std::vector<double>>&,
                               GpFitSummary& summary) -> Expected<GpHyperparameters> {
    summary.converged = true;
    if (shape_hyperparameters.empty()) {
      summary.message = "the stiffness GP's hyperparameters (no shape hyperparameters given)";
      return hyperparameters[static_cast<std::size_t>(3 * r + 2)];  // x list, mode r, k
    }
    summary.message = "hyperparameters given";
    return shape_hyperparameters[static_cast<std::size_t>(r)];
  };
  REDMILL_TRY(map.make_gp_models(given, given_shape));
  return map;
}

JointVector PostureMap::joint_min_rad() const {
  JointVector out = q_.empty() ? JointVector::Zero() : q_.front();
  for (const auto& q : q_) out = out.cwiseMin(q);
  return out;
}

JointVector PostureMap::joint_max_rad() const {
  JointVector out = q_.empty() ? JointVector::Zero() : q_.front();
  for (const auto& q : q_) out = out.cwiseMax(q);
  return out;
}

MapPrediction PostureMap::predict(const JointVector& q) const {
  MapPrediction out;
  if (samples_.empty()) return out;
  // Nearest sample (both methods) and the IDW weights (IDW only).
  IdwWeights w;
  if (settings_.method == MapMethod::kIdw) {
    w = idw_weights(q_, q, settings_.idw);
    out.nearest_distance_rad = w.nearest_distance;
    out.nearest_sample = w.nearest_sample;
  } else {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < q_.size(); ++s) {
      const double d = joint_distance(q_[s], q, settings_.idw.metric);
      if (d < best) {
        best = d;
        out.nearest_sample = static_cast<int>(s);
      }
    }
    out.nearest_distance_rad = best;
  }
  std::size_t model = 0;
  for (int d = 0; d < kDirections; ++d) {
    out.modes[d].resize(mode_count_[d]);
    for (int r = 0; r < mode_count_[d]; ++r) {
      PredictedMode& pm = out.modes[d][r];
      if (settings_.method == MapMethod::kIdw) {
        double f = 0.0, zeta = 0.0, k = 0.0;
        for (std::size_t i = 0; i < w.sample.size(); ++i) {
          const double a = w.weight[i];
          if (a == 0.0) continue;
          const Mode& m = samples_[w.sample[i]].modes[d][r];
          f += a * m.natural_frequency_hz;
          zeta += a * m.damping_ratio;
          k += a * m.stiffness_n_per_m;
        }
        pm.mode = mode_from_stiffness(f, zeta, k);
        continue;
      }
      std::array<double, 3> value{}, sd{};
      for (int p = 0; p < 3; ++p) {
        const GpPrediction g = gp_[model++].gp.predict(q);
        if (settings_.gp.log_targets) {
          value[p] = std::exp(g.mean);  // the median of the log-normal prediction
          sd[p] = value[p] * std::sqrt(std::expm1(g.std * g.std));
        } else {
          value[p] = g.mean;
          sd[p] = g.std;
        }
      }
      pm.mode = mode_from_stiffness(value[0], value[1], value[2]);
      pm.natural_frequency_std_hz = sd[0];
      pm.damping_ratio_std = sd[1];
      pm.stiffness_std_n_per_m = sd[2];
      const double rel_f = sd[0] / value[0], rel_k = sd[2] / value[2];
      pm.modal_mass_std_kg = pm.mode.modal_mass_kg * std::hypot(rel_k, 2.0 * rel_f);
      for (int p = 0; p < 3; ++p) {
        if (value[p] != 0.0) {
          out.max_relative_std = std::max(out.max_relative_std, std::abs(sd[p] / value[p]));
        }
      }
    }
  }
  if (oriented()) {
    const bool gp_shapes = shape_gp_.size() == static_cast<std::size_t>(mode_count_[0]);
    const IdwWeights shape_weights =
        settings_.method == MapMethod::kIdw || gp_shapes ? w : idw_weights(q_, q, settings_.idw);
    for (int r = 0; r < mode_count_[0]; ++r) {
      Eigen::Vector3d u = Eigen::Vector3d::Zero();
      if (gp_shapes) {
        for (int c = 0; c < 3; ++c)
          u[c] = shape_gp_[static_cast<std::size_t>(r)][c].predict(q).mean;
      } else {
        for (std::size_t i = 0; i < shape_weights.sample.size(); ++i) {
          u += shape_weights.weight[i] * samples_[shape_weights.sample[i]].shapes[r];
        }
      }
      // Tracked shapes are sign-aligned, so their weighted sum only shrinks where neighbours'
      // shapes disagree a lot: say so.
      if (u.norm() < 0.5) {
        out.warnings.push_back("oriented mode " + std::to_string(r) +
                               ": the samples' shapes disagree near this posture (weighted sum " +
                               format_number(u.norm(), "%.2f") + " of unit shapes)");
      }
      out.shapes.push_back(u.norm() > 0.0 ? Eigen::Vector3d(u.normalized())
                                          : samples_[out.nearest_sample].shapes[r]);
    }
  }
  if (out.nearest_distance_rad > far_distance_) {
    out.far = true;
    std::string text = "posture is " + format_number(out.nearest_distance_rad, "%.3f") + " rad (" +
                       format_number(out.nearest_distance_rad * 180.0 / kPi, "%.1f") +
                       " deg) from the nearest sample, " +
                       sample_name(samples_, out.nearest_sample) +
                       ", beyond the map's far distance " + format_number(far_distance_, "%.3f") +
                       " rad: the prediction is an extrapolation";
    if (settings_.method == MapMethod::kGaussianProcess) {
      text +=
          "; GP relative std up to " + format_number(100.0 * out.max_relative_std, "%.1f") + " %";
    }
    out.warnings.push_back(text);
  }
  return out;
}

namespace {
Expected<std::vector<ModalSample>> oriented_samples(const Campaign& campaign,
                                                    const std::vector<PostureShapedModes>& sets) {
  std::vector<ModalSample> samples;
  std::vector<JointVector> q;
  std::vector<std::vector<ShapedMode>> tracked_sets;
  std::vector<std::string> names;
  for (std::size_t p = 0; p < campaign.postures.size(); ++p) {
    for (const auto& set : sets) {
      if (set.posture_index != static_cast<int>(p) || set.modes.empty()) continue;
      ModalSample s;
      s.posture_index = static_cast<int>(p);
      s.q_rad = campaign.postures[p].q_rad;
      q.push_back(s.q_rad);
      names.push_back("posture " + std::to_string(p));
      tracked_sets.push_back(set.modes);
      samples.push_back(std::move(s));
      break;
    }
  }
  if (samples.empty()) return fail("campaign: no posture has modes with shapes");
  REDMILL_TRY(tracked, track_modes(q, tracked_sets, names));
  for (std::size_t s = 0; s < samples.size(); ++s) {
    for (const auto& m : tracked.sets[s]) {
      samples[s].modes[0].push_back(m.mode);
      samples[s].shapes.push_back(m.shape);
    }
  }
  return samples;
}
}  // namespace

Expected<std::vector<ModalSample>> samples_from_campaign(const Campaign& campaign,
                                                         bool use_ground_truth) {
  const auto& oriented =
      use_ground_truth ? campaign.oriented_ground_truth : campaign.oriented_modes;
  if (!oriented.empty()) return oriented_samples(campaign, oriented);
  const auto& sets = use_ground_truth ? campaign.ground_truth : campaign.modes;
  if (sets.empty()) {
    return fail(use_ground_truth
                    ? "campaign has no ground-truth modes (not a synthetic campaign?)"
                    : "campaign has no identified modes (process it first with `redmill campaign "
                      "process`, or use the ground truth of a synthetic campaign)");
  }
  std::vector<ModalSample> samples;
  for (std::size_t p = 0; p < campaign.postures.size(); ++p) {
    ModalSample s;
    s.posture_index = static_cast<int>(p);
    s.q_rad = campaign.postures[p].q_rad;
    std::array<bool, kDirections> found{};
    for (const auto& set : sets) {
      if (set.posture_index != static_cast<int>(p)) continue;
      const int d = static_cast<int>(set.direction);
      if (d >= kDirections) continue;
      s.modes[d] = set.modes;
      found[d] = true;
    }
    if (found[0] && found[1]) samples.push_back(std::move(s));
  }
  if (samples.empty()) {
    return fail("campaign: no posture has modes in both x and y");
  }
  return samples;
}

std::vector<ParameterError> prediction_errors(
    const std::vector<ModalSample>& samples,
    const std::vector<std::array<std::vector<Mode>, kDirections>>& predictions) {
  constexpr ModalParameter kAll[] = {ModalParameter::kFrequency, ModalParameter::kDamping,
                                     ModalParameter::kStiffness, ModalParameter::kMass};
  std::vector<ParameterError> errors;
  const int n = static_cast<int>(samples.size());
  if (n == 0) return errors;
  for (int d = 0; d < kDirections; ++d) {
    for (std::size_t r = 0; r < samples.front().modes[d].size(); ++r) {
      for (ModalParameter p : kAll) {
        ParameterError e;
        e.direction = d;
        e.mode = static_cast<int>(r);
        e.parameter = p;
        double sum = 0.0;
        for (int i = 0; i < n; ++i) {
          const double truth = value_of(samples[i].modes[d][r], p);
          const double pred = value_of(predictions[i][d][r], p);
          const double rel =
              truth != 0.0 ? std::abs(pred - truth) / std::abs(truth) : std::abs(pred - truth);
          sum += rel * rel;
          if (rel > e.max_relative || e.worst_sample < 0) {
            e.max_relative = rel;
            e.worst_sample = i;
          }
        }
        e.rms_relative = std::sqrt(sum / n);
        errors.push_back(e);
      }
    }
  }
  return errors;
}

Expected<CrossValidationResult> cross_validate(const std::vector<ModalSample>& samples,
                                               const MapSettings& settings,
                                               const CrossValidationOptions& options,
                                               const ProgressCallback& progress) {
  const int n = static_cast<int>(samples.size());
  const int need = minimum_samples(settings.method) + 1;
  if (n < need) {
    return fail("cross-validation (" + std::string(to_string(settings.method)) +
                "): " + std::to_string(n) + " samples; needs at least " + std::to_string(need) +
                " (the method's minimum plus one held out)");
  }
  if (options.folds < 0 || options.folds == 1) {
    return fail("cross-validation: folds = " + std::to_string(options.folds) +
                ": use 0 (leave-one-out) or >= 2");
  }
  const int folds = options.folds == 0 || options.folds >= n ? n : options.folds;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  if (folds < n) {
    std::mt19937 rng(options.seed);
    std::shuffle(order.begin(), order.end(), rng);
  }
  std::vector<int> fold_of(n);
  for (int i = 0; i < n; ++i) fold_of[order[i]] = i % folds;

  // The full map: validates the samples and gives the hyperparameters kept when not refitting.
  const bool given = settings.method == MapMethod::kGaussianProcess &&
                     !options.refit_hyperparameters && options.hyperparameters != nullptr;
  auto full = given ? PostureMap::with_hyperparameters(samples, settings, *options.hyperparameters)
                    : PostureMap::build(samples, settings);
  if (!full) return tl::unexpected(full.error());
  std::vector<GpHyperparameters> hyper;
  for (const auto& m : full->gp_models()) hyper.push_back(m.gp.hyperparameters());
  const std::vector<GpHyperparameters> shape_hyper = full->shape_hyperparameters();

  CrossValidationResult result;
  result.method = settings.method;
  result.folds = folds;
  result.samples = n;
  result.predictions.resize(n);
  for (int f = 0; f < folds; ++f) {
    if (!report(progress, {"fold " + std::to_string(f + 1), static_cast<std::size_t>(f),
                           static_cast<std::size_t>(folds)})) {
      return fail("cross-validation: cancelled");
    }
    std::vector<ModalSample> train;
    std::vector<int> held;
    for (int i = 0; i < n; ++i) {
      if (fold_of[i] == f) {
        held.push_back(i);
      } else {
        train.push_back(samples[i]);
      }
    }
    if (static_cast<int>(train.size()) < minimum_samples(settings.method)) {
      return fail("cross-validation: fold " + std::to_string(f) + " leaves " +
                  std::to_string(train.size()) + " training samples; too few for the method");
    }
    Expected<PostureMap> map =
        settings.method == MapMethod::kGaussianProcess && !options.refit_hyperparameters
            ? PostureMap::with_hyperparameters(std::move(train), settings, hyper, shape_hyper)
            : PostureMap::build(std::move(train), settings);
    if (!map)
      return fail("cross-validation: fold " + std::to_string(f) + ": " + map.error().message);
    for (int i : held) {
      const MapPrediction p = map->predict(samples[i].q_rad);
      for (int d = 0; d < kDirections; ++d) {
        for (const auto& pm : p.modes[d]) result.predictions[i][d].push_back(pm.mode);
      }
    }
  }
  report(progress, {"cross-validation done", static_cast<std::size_t>(folds),
                    static_cast<std::size_t>(folds)});
  result.errors = prediction_errors(samples, result.predictions);
  return result;
}

}  // namespace redmill::idw
