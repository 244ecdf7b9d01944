#include "idw/map_file.hpp"

#include <cmath>
#include <cstdint>
#include <ctime>

#include "modal/constants.hpp"
#include "modal/internal/hdf5_file.hpp"
#include "modal/internal/hdf5_integrity.hpp"
#include "modal/timestamp.hpp"
#include "modal/version.hpp"

namespace redmill::idw {
namespace {
using Dims = std::vector<std::uint64_t>;
const char* const kDirectionGroup[] = {"x", "y"};

using Int = std::int64_t;

// Reads a dataset and checks its shape.
template <class T>
Expected<std::vector<T>> read_shaped(const h5::Node& group, const std::string& name,
                                     const Dims& dims, const std::string& units) {
  auto array = group.read<T>(name, static_cast<int>(dims.size()), {units});
  if (!array) return tl::unexpected(array.error());
  if (array->dims != dims) {
    std::string want, got;
    for (auto d : dims) want += (want.empty() ? "" : " x ") + std::to_string(d);
    for (auto d : array->dims) got += (got.empty() ? "" : " x ") + std::to_string(d);
    return fail(group.where(name) + "shape " + got + ", expected " + want);
  }
  return std::move(array->values);
}

Expected<void> write_selection(const h5::Node& root, const MapSelection& selection) {
  auto group = root.create_group("selection");
  if (!group) return tl::unexpected(group.error());
  const auto& c = selection.candidates;
  const std::uint64_t count = c.size();
  REDMILL_TRY(group->set_attribute("scheme", std::string_view(selection.scheme)));
  REDMILL_TRY(group->set_attribute("folds", Int{selection.folds}));
  REDMILL_TRY(group->set_attribute("chosen", std::string_view(c[selection.chosen].name)));
  std::vector<std::string> names, methods, notes;
  std::vector<double> error, error_f, error_k, power;
  std::vector<Int> neighbours;
  for (const auto& candidate : c) {
    names.push_back(candidate.name);
    methods.push_back(candidate.method);
    notes.push_back(candidate.note);
    error.push_back(candidate.cv_error);
    error_f.push_back(candidate.cv_error_frequency);
    error_k.push_back(candidate.cv_error_stiffness);
    power.push_back(candidate.idw_power);
    neighbours.push_back(candidate.idw_neighbours);
  }
  REDMILL_TRY(group->write_strings("name", names));
  REDMILL_TRY(group->write_strings("method", methods));
  REDMILL_TRY(group->write_strings("note", notes));
  REDMILL_TRY(group->write("cv_error", error, Dims{count}, "1"));
  REDMILL_TRY(group->write("cv_error_frequency", error_f, Dims{count}, "1"));
  REDMILL_TRY(group->write("cv_error_stiffness", error_k, Dims{count}, "1"));
  REDMILL_TRY(group->write("idw_power", power, Dims{count}, "1"));
  REDMILL_TRY(group->write("idw_neighbours", neighbours, Dims{count}, "1"));
  return {};
}

// The optional /selection group (absent in maps not chosen by cross-validation).
Expected<MapSelection> read_selection(const h5::Node& root) {
  MapSelection selection;
  if (!root.has("selection")) return selection;
  auto group = root.open_group("selection");
  if (!group) return tl::unexpected(group.error());
  auto scheme = group->string_attribute("scheme");
  if (!scheme) return tl::unexpected(scheme.error());
  auto folds = group->int_attribute("folds");
  if (!folds) return tl::unexpected(folds.error());
  auto chosen = group->string_attribute("chosen");
  if (!chosen) return tl::unexpected(chosen.error());
  auto names = group->read_strings("name");
  if (!names) return tl::unexpected(names.error());
  auto methods = group->read_strings("method");
  if (!methods) return tl::unexpected(methods.error());
  auto notes = group->read_strings("note");
  if (!notes) return tl::unexpected(notes.error());
  const Dims dims{names->size()};
  auto error = read_shaped<double>(*group, "cv_error", dims, "1");
  if (!error) return tl::unexpected(error.error());
  auto error_f = read_shaped<double>(*group, "cv_error_frequency", dims, "1");
  if (!error_f) return tl::unexpected(error_f.error());
  auto error_k = read_shaped<double>(*group, "cv_error_stiffness", dims, "1");
  if (!error_k) return tl::unexpected(error_k.error());
  auto power = read_shaped<double>(*group, "idw_power", dims, "1");
  if (!power) return tl::unexpected(power.error());
  auto neighbours = read_shaped<std::int64_t>(*group, "idw_neighbours", dims, "1");
  if (!neighbours) return tl::unexpected(neighbours.error());
  if (methods->size() != names->size() || notes->size() != names->size()) {
    return fail(group->where() + "name, method and note differ in length");
  }
  selection.scheme = *scheme;
  selection.folds = static_cast<int>(*folds);
  for (std::size_t i = 0; i < names->size(); ++i) {
    MapCandidateScore c;
    c.name = (*names)[i];
    c.method = (*methods)[i];
    c.note = (*notes)[i];
    c.cv_error = (*error)[i];
    c.cv_error_frequency = (*error_f)[i];
    c.cv_error_stiffness = (*error_k)[i];
    c.idw_power = (*power)[i];
    c.idw_neighbours = static_cast<int>((*neighbours)[i]);
    if (c.name == *chosen) selection.chosen = static_cast<int>(i);
    selection.candidates.push_back(c);
  }
  if (selection.chosen < 0) {
    return fail(group->where() + "attribute 'chosen': '" + *chosen + "' is not a candidate");
  }
  return selection;
}

Expected<void> write_contents(const std::filesystem::path& file, const PostureMap& map,
                              const std::string& source) {
  auto root = h5::create_file(file);
  if (!root) return tl::unexpected(root.error());
  const MapSettings& s = map.settings();
  REDMILL_TRY(root->set_attribute("schema", std::string_view(kMapSchema)));
  REDMILL_TRY(root->set_attribute("schema_version", Int{kMapSchemaVersion}));
  REDMILL_TRY(root->set_attribute("software", std::string_view("redmill")));
  REDMILL_TRY(root->set_attribute("software_version", version()));
  REDMILL_TRY(root->set_attribute("created_utc", std::string_view(utc_timestamp_iso8601())));
  REDMILL_TRY(root->set_attribute("method", std::string_view(to_string(s.method))));
  REDMILL_TRY(root->set_attribute("source", std::string_view(source)));

  auto settings = root->create_group("settings");
  if (!settings) return tl::unexpected(settings.error());
  REDMILL_TRY(settings->set_attribute("idw_power", s.idw.power));
  REDMILL_TRY(settings->set_attribute("idw_neighbours", Int{s.idw.neighbours}));
  REDMILL_TRY(
      settings->set_attribute("idw_coincidence_tolerance_rad", s.idw.coincidence_tolerance_rad));
  REDMILL_TRY(settings->set_attribute("wrap_angles", Int{s.idw.metric.wrap_angles ? 1 : 0}));
  REDMILL_TRY(settings->set_attribute("far_distance_rad", s.far_distance_rad));
  REDMILL_TRY(settings->set_attribute("gp_kernel", std::string_view(to_string(s.gp.kernel))));
  REDMILL_TRY(settings->set_attribute("gp_log_targets", Int{s.gp.log_targets ? 1 : 0}));
  REDMILL_TRY(settings->set_attribute("gp_min_noise_std", s.gp.min_noise_std));
  REDMILL_TRY(settings->set_attribute("gp_prior_log_sd", s.gp.prior_log_sd));
  REDMILL_TRY(settings->set_attribute("gp_signal_prior_log_sd", s.gp.signal_prior_log_sd));
  REDMILL_TRY(settings->set_attribute("gp_restarts", Int{s.gp.restarts}));
  REDMILL_TRY(settings->set_attribute("gp_max_iterations", Int{s.gp.max_iterations}));
  const auto& w = s.idw.metric.joint_weights;
  REDMILL_TRY(settings->write("joint_weights", std::vector<double>(w.begin(), w.end()),
                              Dims{kJoints}, "1"));

  const auto& samples = map.samples();
  const std::uint64_t n = samples.size();
  auto group = root->create_group("samples");
  if (!group) return tl::unexpected(group.error());
  std::vector<double> q;
  std::vector<Int> index;
  for (const auto& sample : samples) {
    for (double v : sample.q_rad) q.push_back(v * kDegPerRad);
    index.push_back(sample.posture_index);
  }
  REDMILL_TRY(group->write("q_deg", q, Dims{n, kJoints}, "deg"));
  REDMILL_TRY(group->write("posture_index", index, Dims{n}, "1"));
  {
    const JointVector lo = map.joint_min_rad(), hi = map.joint_max_rad();
    std::vector<double> lo_deg, hi_deg;
    for (int j = 0; j < kJoints; ++j) {
      lo_deg.push_back(lo[j] * kDegPerRad);
      hi_deg.push_back(hi[j] * kDegPerRad);
    }
    REDMILL_TRY(group->write("joint_min_deg", lo_deg, Dims{kJoints}, "deg"));
    REDMILL_TRY(group->write("joint_max_deg", hi_deg, Dims{kJoints}, "deg"));
  }
  for (int d = 0; d < kDirections; ++d) {
    auto dir = group->create_group(kDirectionGroup[d]);
    if (!dir) return tl::unexpected(dir.error());
    const std::uint64_t m = map.modes_in(d);
    REDMILL_TRY(dir->set_attribute("modes", static_cast<Int>(m)));
    std::vector<double> f, z, mass, k;
    for (const auto& sample : samples) {
      for (const Mode& mode : sample.modes[d]) {
        f.push_back(mode.natural_frequency_hz);
        z.push_back(mode.damping_ratio);
        mass.push_back(mode.modal_mass_kg);
        k.push_back(mode.stiffness_n_per_m);
      }
    }
    REDMILL_TRY(dir->write("natural_frequency_hz", f, Dims{n, m}, "Hz"));
    REDMILL_TRY(dir->write("damping_ratio", z, Dims{n, m}, "1"));
    REDMILL_TRY(dir->write("modal_mass_kg", mass, Dims{n, m}, "kg"));
    REDMILL_TRY(dir->write("stiffness_n_per_m", k, Dims{n, m}, "N/m"));
    if (d == 0 && map.oriented()) {
      // Oriented map: the x group holds the tracked modes, `shape` their base-frame shapes.
      std::vector<double> shape;
      for (const auto& sample : samples) {
        for (const auto& u : sample.shapes) shape.insert(shape.end(), {u.x(), u.y(), u.z()});
      }
      REDMILL_TRY(dir->write("shape", shape, Dims{n, m, 3}, "1"));
    }
  }
  if (map.oriented()) {
    REDMILL_TRY(group->set_attribute("mode_model", std::string_view("oriented")));
  }

  const MapRecord& record = map.record();
  if (record.robot.recorded()) {
    REDMILL_TRY(root->set_attribute("robot_name", std::string_view(record.robot.name)));
    REDMILL_TRY(
        root->set_attribute("robot_fingerprint", std::string_view(record.robot.fingerprint)));
  }
  if (!record.selection.empty()) REDMILL_TRY(write_selection(*root, record.selection));

  if (s.method == MapMethod::kGaussianProcess) {
    auto gp = root->create_group("gp");
    if (!gp) return tl::unexpected(gp.error());
    const auto& models = map.gp_models();
    const std::uint64_t count = models.size();
    std::vector<Int> direction, mode, parameter;
    std::vector<double> length, signal, noise, nll;
    for (const auto& model : models) {
      direction.push_back(model.direction);
      mode.push_back(model.mode);
      parameter.push_back(static_cast<Int>(model.parameter));
      const GpHyperparameters& h = model.gp.hyperparameters();
      length.insert(length.end(), h.length_scale.begin(), h.length_scale.end());
      signal.push_back(h.signal_std);
      noise.push_back(h.noise_std);
      nll.push_back(model.summary.negative_log_likelihood);
    }
    REDMILL_TRY(gp->set_attribute("direction_codes", std::string_view("0=x,1=y")));
    REDMILL_TRY(gp->set_attribute("parameter_codes",
                                  std::string_view("0=f_hz,1=zeta,2=stiffness_n_per_m")));
    REDMILL_TRY(gp->write("direction", direction, Dims{count}, "1"));
    REDMILL_TRY(gp->write("mode", mode, Dims{count}, "1"));
    REDMILL_TRY(gp->write("parameter", parameter, Dims{count}, "1"));
    REDMILL_TRY(gp->write("length_scale_rad", length, Dims{count, kJoints}, "rad"));
    REDMILL_TRY(gp->write("signal_std", signal, Dims{count}, "1"));
    REDMILL_TRY(gp->write("noise_std", noise, Dims{count}, "1"));
    REDMILL_TRY(gp->write("negative_log_likelihood", nll, Dims{count}, "1"));
    if (map.oriented()) {
      // One row per oriented mode: the hyperparameters its shape components share.
      const auto& shape = map.shape_hyperparameters();
      const std::uint64_t modes = shape.size();
      std::vector<double> shape_length, shape_signal, shape_noise, shape_nll;
      for (std::size_t r = 0; r < shape.size(); ++r) {
        shape_length.insert(shape_length.end(), shape[r].length_scale.begin(),
                            shape[r].length_scale.end());
        shape_signal.push_back(shape[r].signal_std);
        shape_noise.push_back(shape[r].noise_std);
        shape_nll.push_back(map.shape_fit_summaries()[r].negative_log_likelihood);
      }
      REDMILL_TRY(gp->write("shape_length_scale_rad", shape_length, Dims{modes, kJoints}, "rad"));
      REDMILL_TRY(gp->write("shape_signal_std", shape_signal, Dims{modes}, "1"));
      REDMILL_TRY(gp->write("shape_noise_std", shape_noise, Dims{modes}, "1"));
      REDMILL_TRY(gp->write("shape_negative_log_likelihood", shape_nll, Dims{modes}, "1"));
    }
  }
  return root->close();
}

}  // namespace

Expected<void> write_map(const std::filesystem::path& path, const PostureMap& map,
                         const std::string& source, const AtomicWriteOptions& options) {
  if (map.samples().empty()) return fail(path.string() + ": the map has no samples");
  return write_atomically(
      path,
      [&](const std::filesystem::path& temporary) -> Expected<void> {
        auto written = write_contents(temporary, map, source);
        if (written) written = h5::verify_written(temporary);  // read back before the rename
        if (!written) {
          // Name the target, not the temporary file.
          std::string message = written.error().message;
          const std::string tmp = temporary.string();
          if (auto at = message.find(tmp); at != std::string::npos) {
            message.replace(at, tmp.size(), path.string());
          }
          return fail(message);
        }
        return {};
      },
      options);
}

Expected<PostureMap> read_map(const std::filesystem::path& path, MapFileInfo* info) {
  auto root = h5::open_file(path);
  if (!root) return tl::unexpected(root.error());
  auto schema = root->string_attribute("schema");
  if (!schema) return tl::unexpected(schema.error());
  if (*schema != kMapSchema) {
    return fail(root->where() + "attribute 'schema': '" + *schema + "', expected '" + kMapSchema +
                "' (not a posture map file)");
  }
  auto version_found = root->int_attribute("schema_version");
  if (!version_found) return tl::unexpected(version_found.error());
  if (*version_found != kMapSchemaVersion) {
    return fail(root->where() + "attribute 'schema_version': " + std::to_string(*version_found) +
                ", this software reads version " + std::to_string(kMapSchemaVersion));
  }
  auto method_text = root->string_attribute("method");
  if (!method_text) return tl::unexpected(method_text.error());
  auto method = parse_map_method(*method_text);
  if (!method) return fail(root->where() + "attribute 'method': " + method.error().message);
  if (info) {
    info->source = root->string_attribute("source").value_or("");
    info->software_version = root->string_attribute("software_version").value_or("");
    info->created_utc = root->string_attribute("created_utc").value_or("");
  }

  MapSettings s;
  s.method = *method;
  auto settings = root->open_group("settings");
  if (!settings) return tl::unexpected(settings.error());
  {
    auto power = settings->double_attribute("idw_power");
    auto neighbours = settings->int_attribute("idw_neighbours");
    auto tolerance = settings->double_attribute("idw_coincidence_tolerance_rad");
    auto wrap = settings->int_attribute("wrap_angles");
    auto far = settings->double_attribute("far_distance_rad");
    auto kernel_text = settings->string_attribute("gp_kernel");
    auto log_targets = settings->int_attribute("gp_log_targets");
    auto min_noise = settings->double_attribute("gp_min_noise_std");
    auto prior = settings->double_attribute("gp_prior_log_sd");
    auto signal_prior = settings->double_attribute("gp_signal_prior_log_sd");
    auto restarts = settings->int_attribute("gp_restarts");
    auto iterations = settings->int_attribute("gp_max_iterations");
    for (const Error* e :
         {power ? nullptr : &power.error(), neighbours ? nullptr : &neighbours.error(),
          tolerance ? nullptr : &tolerance.error(), wrap ? nullptr : &wrap.error(),
          far ? nullptr : &far.error(), kernel_text ? nullptr : &kernel_text.error(),
          log_targets ? nullptr : &log_targets.error(), min_noise ? nullptr : &min_noise.error(),
          prior ? nullptr : &prior.error(), signal_prior ? nullptr : &signal_prior.error(),
          restarts ? nullptr : &restarts.error(), iterations ? nullptr : &iterations.error()}) {
      if (e) return tl::unexpected(*e);
    }
    auto kernel = parse_gp_kernel(*kernel_text);
    if (!kernel) {
      return fail(settings->where() + "attribute 'gp_kernel': " + kernel.error().message);
    }
    s.idw.power = *power;
    s.idw.neighbours = static_cast<int>(*neighbours);
    s.idw.coincidence_tolerance_rad = *tolerance;
    s.idw.metric.wrap_angles = *wrap != 0;
    s.far_distance_rad = *far;
    s.gp.kernel = *kernel;
    s.gp.wrap_angles = *wrap != 0;
    s.gp.log_targets = *log_targets != 0;
    s.gp.min_noise_std = *min_noise;
    s.gp.prior_log_sd = *prior;
    s.gp.signal_prior_log_sd = *signal_prior;
    s.gp.restarts = static_cast<int>(*restarts);
    s.gp.max_iterations = static_cast<int>(*iterations);
    auto weights = read_shaped<double>(*settings, "joint_weights", Dims{kJoints}, "1");
    if (!weights) return tl::unexpected(weights.error());
    for (int j = 0; j < kJoints; ++j) s.idw.metric.joint_weights[j] = (*weights)[j];
    if (auto valid = s.validate(); !valid) {
      return fail(settings->where() + valid.error().message);
    }
  }

  auto group = root->open_group("samples");
  if (!group) return tl::unexpected(group.error());
  auto q_dims = group->dims_of("q_deg");
  if (!q_dims) return tl::unexpected(q_dims.error());
  if (q_dims->size() != 2 || (*q_dims)[1] != kJoints) {
    return fail(group->where("q_deg") + "expected shape n x 6");
  }
  const std::uint64_t n = (*q_dims)[0];
  auto q = read_shaped<double>(*group, "q_deg", Dims{n, kJoints}, "deg");
  if (!q) return tl::unexpected(q.error());
  auto index = read_shaped<std::int64_t>(*group, "posture_index", Dims{n}, "1");
  if (!index) return tl::unexpected(index.error());
  std::vector<ModalSample> samples(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    samples[i].posture_index = static_cast<int>((*index)[i]);
    for (int j = 0; j < kJoints; ++j) {
      const double v = (*q)[i * kJoints + j];
      if (!std::isfinite(v)) {
        return fail(group->where("q_deg") + "row " + std::to_string(i) + ", joint " +
                    std::to_string(j + 1) + ": not finite");
      }
      samples[i].q_rad[j] = v / kDegPerRad;
    }
  }
  for (int d = 0; d < kDirections; ++d) {
    auto dir = group->open_group(kDirectionGroup[d]);
    if (!dir) return tl::unexpected(dir.error());
    auto modes = dir->int_attribute("modes");
    if (!modes) return tl::unexpected(modes.error());
    if (*modes < 0 || *modes > 1000) {
      return fail(dir->where() + "attribute 'modes': " + std::to_string(*modes) +
                  ": must be in 0..1000");
    }
    const std::uint64_t m = static_cast<std::uint64_t>(*modes);
    auto f = read_shaped<double>(*dir, "natural_frequency_hz", Dims{n, m}, "Hz");
    if (!f) return tl::unexpected(f.error());
    auto z = read_shaped<double>(*dir, "damping_ratio", Dims{n, m}, "1");
    if (!z) return tl::unexpected(z.error());
    auto mass = read_shaped<double>(*dir, "modal_mass_kg", Dims{n, m}, "kg");
    if (!mass) return tl::unexpected(mass.error());
    auto k = read_shaped<double>(*dir, "stiffness_n_per_m", Dims{n, m}, "N/m");
    if (!k) return tl::unexpected(k.error());
    for (std::uint64_t i = 0; i < n; ++i) {
      for (std::uint64_t r = 0; r < m; ++r) {
        Mode mode;
        mode.natural_frequency_hz = (*f)[i * m + r];
        mode.damping_ratio = (*z)[i * m + r];
        mode.modal_mass_kg = (*mass)[i * m + r];
        mode.stiffness_n_per_m = (*k)[i * m + r];
        const double omega = 2.0 * kPi * mode.natural_frequency_hz;
        const double omega_d =
            omega * std::sqrt(std::max(0.0, 1.0 - mode.damping_ratio * mode.damping_ratio));
        if (mode.modal_mass_kg > 0.0 && omega_d > 0.0) {
          mode.residue = {0.0, -1.0 / (2.0 * mode.modal_mass_kg * omega_d)};
        }
        samples[i].modes[d].push_back(mode);
      }
    }
    if (d == 0 && group->has_attribute("mode_model")) {
      auto model = group->string_attribute("mode_model");
      if (!model) return tl::unexpected(model.error());
      if (*model != "oriented") {
        return fail(group->where() + "attribute 'mode_model': '" + *model +
                    "', expected 'oriented'");
      }
      auto shape = read_shaped<double>(*dir, "shape", Dims{n, m, 3}, "1");
      if (!shape) return tl::unexpected(shape.error());
      for (std::uint64_t i = 0; i < n; ++i) {
        for (std::uint64_t r = 0; r < m; ++r) {
          const Eigen::Vector3d u((*shape)[(i * m + r) * 3], (*shape)[(i * m + r) * 3 + 1],
                                  (*shape)[(i * m + r) * 3 + 2]);
          if (!u.allFinite() || !(u.norm() > 0.0)) {
            return fail(dir->where("shape") + "sample " + std::to_string(i) + ", mode " +
                        std::to_string(r) + ": not finite or of zero length");
          }
          samples[i].shapes.push_back(u.normalized());
        }
      }
    }
  }

  Expected<PostureMap> map = fail("");
  if (s.method == MapMethod::kGaussianProcess) {
    auto gp = root->open_group("gp");
    if (!gp) return tl::unexpected(gp.error());
    auto dims = gp->dims_of("signal_std");
    if (!dims) return tl::unexpected(dims.error());
    if (dims->size() != 1) return fail(gp->where("signal_std") + "expected rank 1");
    const std::uint64_t count = (*dims)[0];
    auto direction = read_shaped<std::int64_t>(*gp, "direction", Dims{count}, "1");
    if (!direction) return tl::unexpected(direction.error());
    auto mode = read_shaped<std::int64_t>(*gp, "mode", Dims{count}, "1");
    if (!mode) return tl::unexpected(mode.error());
    auto parameter = read_shaped<std::int64_t>(*gp, "parameter", Dims{count}, "1");
    if (!parameter) return tl::unexpected(parameter.error());
    auto length = read_shaped<double>(*gp, "length_scale_rad", Dims{count, kJoints}, "rad");
    if (!length) return tl::unexpected(length.error());
    auto signal = read_shaped<double>(*gp, "signal_std", Dims{count}, "1");
    if (!signal) return tl::unexpected(signal.error());
    auto noise = read_shaped<double>(*gp, "noise_std", Dims{count}, "1");
    if (!noise) return tl::unexpected(noise.error());
    // Rows must come in the order the map builds them: direction, mode, parameter.
    std::uint64_t row = 0;
    for (int d = 0; d < kDirections; ++d) {
      for (std::size_t r = 0; r < samples.front().modes[d].size(); ++r) {
        for (int p = 0; p < 3; ++p, ++row) {
          if (row >= count || (*direction)[row] != d || (*mode)[row] != static_cast<Int>(r) ||
              (*parameter)[row] != p) {
            return fail(gp->where() + "row " + std::to_string(row) + ": expected direction " +
                        std::to_string(d) + ", mode " + std::to_string(r) + ", parameter " +
                        std::to_string(p) + " (rows are ordered direction, mode, parameter; " +
                        std::to_string(count) + " rows stored)");
          }
        }
      }
    }
    if (row != count) {
      return fail(gp->where("signal_std") + std::to_string(count) +
                  " rows, the samples' modes need " + std::to_string(row));
    }
    std::vector<GpHyperparameters> hyper(count);
    for (std::uint64_t i = 0; i < count; ++i) {
      for (int j = 0; j < kJoints; ++j) hyper[i].length_scale[j] = (*length)[i * kJoints + j];
      hyper[i].signal_std = (*signal)[i];
      hyper[i].noise_std = (*noise)[i];
    }
    // Shape hyperparameters: optional (maps written before they were fitted use the stiffness
    // GP's, which is what those maps predicted with).
    std::vector<GpHyperparameters> shape_hyper;
    if (samples.front().oriented() && gp->has("shape_signal_std")) {
      const std::uint64_t modes = samples.front().modes[0].size();
      auto shape_length =
          read_shaped<double>(*gp, "shape_length_scale_rad", Dims{modes, kJoints}, "rad");
      if (!shape_length) return tl::unexpected(shape_length.error());
      auto shape_signal = read_shaped<double>(*gp, "shape_signal_std", Dims{modes}, "1");
      if (!shape_signal) return tl::unexpected(shape_signal.error());
      auto shape_noise = read_shaped<double>(*gp, "shape_noise_std", Dims{modes}, "1");
      if (!shape_noise) return tl::unexpected(shape_noise.error());
      shape_hyper.resize(modes);
      for (std::uint64_t r = 0; r < modes; ++r) {
        for (int j = 0; j < kJoints; ++j) {
          shape_hyper[r].length_scale[j] = (*shape_length)[r * kJoints + j];
        }
        shape_hyper[r].signal_std = (*shape_signal)[r];
        shape_hyper[r].noise_std = (*shape_noise)[r];
      }
    }
    map = PostureMap::with_hyperparameters(std::move(samples), s, hyper, shape_hyper);
  } else {
    map = PostureMap::build(std::move(samples), s);
  }
  if (!map) return fail(path.string() + ": " + map.error().message);
  // The robot and the method choice: optional (maps written before they were recorded).
  MapRecord record;
  if (root->has_attribute("robot_fingerprint")) {
    auto fingerprint = root->string_attribute("robot_fingerprint");
    if (!fingerprint) return tl::unexpected(fingerprint.error());
    record.robot.fingerprint = *fingerprint;
    record.robot.name = root->string_attribute("robot_name").value_or("");
  }
  auto selection = read_selection(*root);
  if (!selection) return tl::unexpected(selection.error());
  record.selection = std::move(*selection);
  map->set_record(std::move(record));
  return map;
}

}  // namespace redmill::idw
