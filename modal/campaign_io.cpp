#include "modal/campaign_io.hpp"

#include <cmath>
#include <cstdint>
#include <ctime>
#include <limits>
#include <map>
#include <set>

#include "modal/constants.hpp"
#include "modal/internal/hdf5_file.hpp"
#include "modal/internal/hdf5_integrity.hpp"
#include "modal/timestamp.hpp"
#include "modal/version.hpp"

namespace redmill {
namespace {
constexpr double kMmPerM = 1000.0;
using Dims = std::vector<std::uint64_t>;

std::string response_unit_name(const ImpactRecord& record) {
  return record.response_unit == ChannelUnit::kVolt
             ? "V"
             : std::string(si_unit(record.response_quantity));
}

std::string sensitivity_unit_name(ResponseQuantity quantity) {
  return "V/(" + std::string(si_unit(quantity)) + ")";
}

// True when every sample is a whole number of `step` within the int16 range. The count is
// rounded before the range check: a sample at the rail, 32767 * step, divides back to
// 32767.000000000004.
bool fits_int16(const Eigen::VectorXd& values, double step) {
  if (!(step > 0.0)) return false;
  for (double v : values) {
    const double counts = std::nearbyint(v / step);
    if (!(std::abs(counts) <= 32767.0) || counts * step != v) return false;
  }
  return true;
}

template <class T, class Source, class Get>
std::vector<T> column(const std::vector<Source>& rows, Get get) {
  std::vector<T> values;
  values.reserve(rows.size());
  for (const auto& row : rows) values.push_back(static_cast<T>(get(row)));
  return values;
}

// Longest record (rows of /records/force and /records/response are padded to it).
std::size_t longest_record(const std::vector<ImpactRecord>& records) {
  std::size_t n = 0;
  for (const auto& r : records) n = std::max(n, static_cast<std::size_t>(r.force.size()));
  return n;
}

Expected<void> write_channel(const h5::Node& group, const std::string& name,
                             const std::vector<ImpactRecord>& records, bool force,
                             const std::string& units) {
  const std::size_t n = longest_record(records);
  bool quantised = !records.empty();
  for (const auto& r : records) {
    quantised = quantised &&
                fits_int16(force ? r.force : r.response, force ? r.force_step : r.response_step);
  }
  const Dims dims{records.size(), n};
  if (quantised) {
    std::vector<std::int16_t> counts(records.size() * n, 0);
    for (std::size_t k = 0; k < records.size(); ++k) {
      const auto& r = records[k];
      const double step = force ? r.force_step : r.response_step;
      const Eigen::VectorXd& values = force ? r.force : r.response;
      for (Eigen::Index j = 0; j < values.size(); ++j) {
        counts[k * n + static_cast<std::size_t>(j)] =
            static_cast<std::int16_t>(std::nearbyint(values[j] / step));
      }
    }
    return group.write(name, counts, dims, units);
  }
  std::vector<double> values(records.size() * n, 0.0);
  for (std::size_t k = 0; k < records.size(); ++k) {
    const Eigen::VectorXd& v = force ? records[k].force : records[k].response;
    std::copy(v.begin(), v.end(), values.begin() + static_cast<std::ptrdiff_t>(k * n));
  }
  return group.write(name, values, dims, units);
}

// Version 1 when every record has one length and every FRF one grid length (the layout of
// version 1 readers); version 2 when rows are padded (sample_count / bin_count say how far).
std::int64_t schema_version_for(const Campaign& c) {
  for (const auto& r : c.records) {
    if (r.force.size() != c.records.front().force.size()) return kCampaignSchemaVersionPadded;
  }
  for (const auto& f : c.frfs) {
    if (f.frf.f_hz.size() != c.frfs.front().frf.f_hz.size()) return kCampaignSchemaVersionPadded;
  }
  return kCampaignSchemaVersion;
}

// The per-mode columns of a mode-set group (ground_truth, oriented_modes, ...), in file order.
struct ModeColumns {
  std::vector<double> f_hz, zeta, mass, stiffness;
  std::vector<std::complex<double>> residue;

  void append(const Mode& m) {
    f_hz.push_back(m.natural_frequency_hz);
    zeta.push_back(m.damping_ratio);
    mass.push_back(m.modal_mass_kg);
    stiffness.push_back(m.stiffness_n_per_m);
    residue.push_back(m.residue);
  }
  Mode mode(std::size_t i) const {
    return Mode{f_hz[i], zeta[i], mass[i], stiffness[i], residue[i]};
  }
};

Expected<void> write_mode_columns(const h5::Node& group, const ModeColumns& columns) {
  const Dims m{columns.f_hz.size()};
  REDMILL_TRY(group.write("natural_frequency_hz", columns.f_hz, m, "Hz"));
  REDMILL_TRY(group.write("damping_ratio", columns.zeta, m, "1"));
  REDMILL_TRY(group.write("modal_mass_kg", columns.mass, m, "kg"));
  REDMILL_TRY(group.write("stiffness_n_per_m", columns.stiffness, m, "N/m"));
  REDMILL_TRY(group.write("residue", columns.residue, m, "m/(N*s)"));
  return {};
}

Expected<void> write_mode_sets(const h5::Node& parent, const std::string& name,
                               const std::vector<PostureModes>& sets) {
  auto group = parent.create_group(name);
  if (!group) return tl::unexpected(group.error());
  std::vector<std::int32_t> set_posture, set_count;
  std::vector<std::int8_t> set_direction;
  ModeColumns columns;
  for (const auto& set : sets) {
    set_posture.push_back(set.posture_index);
    set_direction.push_back(static_cast<std::int8_t>(set.direction));
    set_count.push_back(static_cast<std::int32_t>(set.modes.size()));
    for (const auto& m : set.modes) columns.append(m);
  }
  const Dims s{sets.size()};
  REDMILL_TRY(group->write("set_posture_index", set_posture, s, "1"));
  REDMILL_TRY(group->write("set_direction", set_direction, s, "1"));
  REDMILL_TRY(group->set_attribute("direction_codes", std::string_view("0=x,1=y,2=z")));
  REDMILL_TRY(group->write("set_mode_count", set_count, s, "1"));
  return write_mode_columns(*group, columns);
}

Expected<void> write_shaped_mode_sets(const h5::Node& parent, const std::string& name,
                                      const std::vector<PostureShapedModes>& sets) {
  auto group = parent.create_group(name);
  if (!group) return tl::unexpected(group.error());
  std::vector<std::int32_t> set_posture, set_count;
  std::vector<double> shape;
  ModeColumns columns;
  for (const auto& set : sets) {
    set_posture.push_back(set.posture_index);
    set_count.push_back(static_cast<std::int32_t>(set.modes.size()));
    for (const auto& m : set.modes) {
      columns.append(m.mode);
      for (int k = 0; k < 3; ++k) shape.push_back(m.shape[k]);
    }
  }
  const Dims s{sets.size()};
  REDMILL_TRY(group->set_attribute("frame", std::string_view("base")));
  REDMILL_TRY(group->write("set_posture_index", set_posture, s, "1"));
  REDMILL_TRY(group->write("set_mode_count", set_count, s, "1"));
  REDMILL_TRY(write_mode_columns(*group, columns));
  REDMILL_TRY(group->write("shape", shape, Dims{columns.f_hz.size(), 3}, "1"));
  return {};
}

Expected<void> write_contents(const std::filesystem::path& temporary, const std::string& shown_name,
                              const Campaign& c) {
  auto root = h5::create_file(temporary);
  if (!root) return tl::unexpected(root.error());
  (void)shown_name;
  REDMILL_TRY(root->set_attribute("schema", std::string_view(kCampaignSchema)));
  REDMILL_TRY(root->set_attribute("schema_version", std::int64_t{schema_version_for(c)}));
  REDMILL_TRY(root->set_attribute("software", std::string_view("redmill")));
  REDMILL_TRY(root->set_attribute("software_version", version()));
  REDMILL_TRY(root->set_attribute("created_utc", std::string_view(utc_timestamp_iso8601())));
  REDMILL_TRY(root->set_attribute("title", std::string_view(c.info.title)));
  REDMILL_TRY(root->set_attribute("description", std::string_view(c.info.description)));
  REDMILL_TRY(root->set_attribute("synthetic", std::int64_t{c.info.synthetic ? 1 : 0}));

  auto robot = root->create_group("robot");
  if (!robot) return tl::unexpected(robot.error());
  REDMILL_TRY(robot->set_attribute("name", std::string_view(c.robot.name)));
  REDMILL_TRY(robot->set_attribute("format", std::string_view(c.robot.format)));
  REDMILL_TRY(robot->set_attribute("text", std::string_view(c.robot.text)));

  auto postures = root->create_group("postures");
  if (!postures) return tl::unexpected(postures.error());
  const Dims p{c.postures.size()};
  std::vector<double> q_deg, tcp_mm;
  for (const auto& posture : c.postures) {
    for (double q : posture.q_rad) q_deg.push_back(q * kDegPerRad);
    for (double x : posture.tcp_position_m) tcp_mm.push_back(x * kMmPerM);
  }
  REDMILL_TRY(postures->write(
      "point_id", column<std::int32_t>(c.postures, [](auto& x) { return x.point_id; }), p, "1"));
  REDMILL_TRY(postures->write("q_deg", q_deg, Dims{c.postures.size(), 6}, "deg"));
  REDMILL_TRY(postures->write("tcp_position_mm", tcp_mm, Dims{c.postures.size(), 3}, "mm"));
  REDMILL_TRY(postures->write(
      "gamma_deg", column<double>(c.postures, [](auto& x) { return x.gamma_rad * kDegPerRad; }), p,
      "deg"));

  auto records = root->create_group("records");
  if (!records) return tl::unexpected(records.error());
  const auto& rs = c.records;
  const Dims r{rs.size()};
  REDMILL_TRY(records->set_attribute("direction_codes", std::string_view("0=x,1=y,2=z")));
  const std::string quantity =
      rs.empty() ? "acceleration" : std::string(to_string(rs[0].response_quantity));
  REDMILL_TRY(records->set_attribute("response_quantity", std::string_view(quantity)));
  REDMILL_TRY(records->write(
      "posture_index", column<std::int32_t>(rs, [](auto& x) { return x.posture_index; }), r, "1"));
  REDMILL_TRY(records->write(
      "hit_index", column<std::int32_t>(rs, [](auto& x) { return x.hit_index; }), r, "1"));
  REDMILL_TRY(records->write(
      "excitation_direction",
      column<std::int8_t>(rs, [](auto& x) { return static_cast<int>(x.excitation_direction); }), r,
      "1"));
  REDMILL_TRY(records->write(
      "response_direction",
      column<std::int8_t>(rs, [](auto& x) { return static_cast<int>(x.response_direction); }), r,
      "1"));
  REDMILL_TRY(records->write(
      "sample_rate_hz", column<double>(rs, [](auto& x) { return x.sample_rate_hz; }), r, "Hz"));
  REDMILL_TRY(records->write("pretrigger_samples",
                             column<std::int32_t>(rs, [](auto& x) { return x.pretrigger_samples; }),
                             r, "1"));
  const std::string force_units =
      rs.empty() || rs[0].force_unit == ChannelUnit::kPhysical ? "N" : "V";
  const std::string response_units = rs.empty() ? "m/s^2" : response_unit_name(rs[0]);
  REDMILL_TRY(records->write(
      "force_sensitivity_v_per_n",
      column<double>(rs, [](auto& x) { return x.force_sensitivity_v_per_n; }), r, "V/N"));
  REDMILL_TRY(
      records->write("response_sensitivity",
                     column<double>(rs, [](auto& x) { return x.response_sensitivity_v_per_si; }), r,
                     sensitivity_unit_name(rs.empty() ? ResponseQuantity::kAcceleration
                                                      : rs[0].response_quantity)));
  REDMILL_TRY(records->write(
      "force_range", column<double>(rs, [](auto& x) { return x.force_range; }), r, force_units));
  REDMILL_TRY(records->write("response_range",
                             column<double>(rs, [](auto& x) { return x.response_range; }), r,
                             response_units));
  REDMILL_TRY(records->write("force_step", column<double>(rs, [](auto& x) { return x.force_step; }),
                             r, force_units));
  REDMILL_TRY(records->write("response_step",
                             column<double>(rs, [](auto& x) { return x.response_step; }), r,
                             response_units));
  REDMILL_TRY(records->write(
      "sample_count",
      column<std::int32_t>(rs, [](auto& x) { return static_cast<std::int32_t>(x.force.size()); }),
      r, "1"));
  REDMILL_TRY(write_channel(*records, "force", rs, true, force_units));
  REDMILL_TRY(write_channel(*records, "response", rs, false, response_units));

  if (!c.hit_assessments.empty()) {
    auto hits = root->create_group("hits");
    if (!hits) return tl::unexpected(hits.error());
    const auto& hs = c.hit_assessments;
    const Dims h{hs.size()};
    REDMILL_TRY(hits->write("accepted",
                            column<std::uint8_t>(hs, [](auto& x) { return x.accepted; }), h, "1"));
    REDMILL_TRY(
        hits->write_strings("reason", column<std::string>(hs, [](auto& x) { return x.reason; })));
    REDMILL_TRY(hits->write("peak_force_n",
                            column<double>(hs, [](auto& x) { return x.peak_force_n; }), h, "N"));
  }

  if (!c.frfs.empty()) {
    auto frfs = root->create_group("frfs");
    if (!frfs) return tl::unexpected(frfs.error());
    const auto& fs = c.frfs;
    std::size_t bins = 0;
    for (const auto& x : fs) bins = std::max(bins, static_cast<std::size_t>(x.frf.f_hz.size()));
    const Dims f{fs.size()};
    const Dims grid{fs.size(), bins};
    // Rows shorter than the longest grid are padded with NaN (frequency, value and coherence).
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> f_hz(fs.size() * bins, nan), coherence(fs.size() * bins, nan);
    std::vector<std::complex<double>> values(fs.size() * bins, {nan, nan});
    for (std::size_t k = 0; k < fs.size(); ++k) {
      const Frf& x = fs[k].frf;
      const auto at = static_cast<std::ptrdiff_t>(k * bins);
      std::copy(x.f_hz.begin(), x.f_hz.end(), f_hz.begin() + at);
      std::copy(x.values.begin(), x.values.end(), values.begin() + at);
      if (x.coherence.size() == x.f_hz.size()) {
        std::copy(x.coherence.begin(), x.coherence.end(), coherence.begin() + at);
      }
    }
    REDMILL_TRY(
        frfs->write("bin_count",
                    column<std::int32_t>(
                        fs, [](auto& x) { return static_cast<std::int32_t>(x.frf.f_hz.size()); }),
                    f, "1"));
    const std::string form = std::string(to_string(fs[0].frf.form));
    REDMILL_TRY(frfs->set_attribute("form", std::string_view(form)));
    REDMILL_TRY(frfs->set_attribute("direction_codes", std::string_view("0=x,1=y,2=z")));
    REDMILL_TRY(frfs->set_attribute("estimator_codes", std::string_view("0=H1,1=H2,2=Hv")));
    REDMILL_TRY(frfs->write("posture_index",
                            column<std::int32_t>(fs, [](auto& x) { return x.posture_index; }), f,
                            "1"));
    REDMILL_TRY(
        frfs->write("excitation_direction",
                    column<std::int8_t>(
                        fs, [](auto& x) { return static_cast<int>(x.frf.excitation_direction); }),
                    f, "1"));
    REDMILL_TRY(frfs->write(
        "response_direction",
        column<std::int8_t>(fs, [](auto& x) { return static_cast<int>(x.frf.response_direction); }),
        f, "1"));
    REDMILL_TRY(frfs->write(
        "estimator",
        column<std::int8_t>(fs, [](auto& x) { return static_cast<int>(x.frf.estimator); }), f,
        "1"));
    REDMILL_TRY(frfs->write(
        "averages", column<std::int32_t>(fs, [](auto& x) { return x.frf.averages; }), f, "1"));
    REDMILL_TRY(frfs->write(
        "force_window_fraction",
        column<double>(fs, [](auto& x) { return x.frf.windows.force_window_fraction; }), f, "1"));
    REDMILL_TRY(frfs->write(
        "exp_window_final_value",
        column<double>(fs, [](auto& x) { return x.frf.windows.exp_window_final_value; }), f, "1"));
    REDMILL_TRY(frfs->write(
        "exp_window_decay_per_s",
        column<double>(fs, [](auto& x) { return x.frf.windows.exp_window_decay_per_s; }), f,
        "1/s"));
    REDMILL_TRY(frfs->write("f_hz", f_hz, grid, "Hz"));
    REDMILL_TRY(frfs->write("values", values, grid, std::string(si_unit(fs[0].frf.form))));
    REDMILL_TRY(frfs->write("coherence", coherence, grid, "1"));
  }
  if (!c.modes.empty()) {
    REDMILL_TRY(write_mode_sets(*root, "modes", c.modes));
    if (!c.modes_processing.empty()) {
      auto modes = root->open_group("modes");
      if (!modes) return tl::unexpected(modes.error());
      REDMILL_TRY(modes->set_attribute("processing", std::string_view(c.modes_processing)));
    }
  }
  if (!c.ground_truth.empty()) REDMILL_TRY(write_mode_sets(*root, "ground_truth", c.ground_truth));
  if (!c.oriented_modes.empty()) {
    REDMILL_TRY(write_shaped_mode_sets(*root, "oriented_modes", c.oriented_modes));
  }
  if (!c.oriented_ground_truth.empty()) {
    REDMILL_TRY(write_shaped_mode_sets(*root, "oriented_ground_truth", c.oriented_ground_truth));
  }
  return root->close();
}

// ---- reading -------------------------------------------------------------------------------

Expected<void> expect_length(const h5::Node& group, const std::string& name, std::uint64_t found,
                             std::uint64_t expected) {
  if (found != expected) {
    return fail(group.where(name) + "expected " + std::to_string(expected) + " rows, found " +
                std::to_string(found));
  }
  return {};
}

template <class T>
Expected<std::vector<T>> read_column(const h5::Node& group, const std::string& name,
                                     std::uint64_t rows, const std::vector<std::string>& units) {
  auto array = group.read<T>(name, 1, units);
  if (!array) return tl::unexpected(array.error());
  REDMILL_TRY(expect_length(group, name, array->dims[0], rows));
  return std::move(array->values);
}

// The per-mode columns of a mode-set group whose sets hold `count` modes each.
Expected<ModeColumns> read_mode_columns(const h5::Node& group,
                                        const std::vector<std::int32_t>& count) {
  std::uint64_t total = 0;
  for (std::size_t k = 0; k < count.size(); ++k) {
    if (count[k] < 0) {
      return fail(group.where("set_mode_count") + "row " + std::to_string(k) + ": negative count");
    }
    total += static_cast<std::uint64_t>(count[k]);
  }
  REDMILL_TRY(f_hz, read_column<double>(group, "natural_frequency_hz", total, {"Hz"}));
  REDMILL_TRY(zeta, read_column<double>(group, "damping_ratio", total, {"1"}));
  REDMILL_TRY(mass, read_column<double>(group, "modal_mass_kg", total, {"kg"}));
  REDMILL_TRY(stiffness, read_column<double>(group, "stiffness_n_per_m", total, {"N/m"}));
  REDMILL_TRY(residue, read_column<std::complex<double>>(group, "residue", total, {"m/(N*s)"}));
  return ModeColumns{std::move(f_hz), std::move(zeta), std::move(mass), std::move(stiffness),
                     std::move(residue)};
}

Expected<Direction> direction_code(const h5::Node& group, const std::string& name, std::size_t row,
                                   int code) {
  if (code < 0 || code > 2) {
    return fail(group.where(name) + "row " + std::to_string(row) + ": direction code " +
                std::to_string(code) + " is not 0 (x), 1 (y) or 2 (z)");
  }
  return static_cast<Direction>(code);
}

Expected<std::vector<PostureModes>> read_mode_sets(const h5::Node& root, const std::string& name) {
  auto group = root.open_group(name);
  if (!group) return tl::unexpected(group.error());
  auto set_dims = group->dims_of("set_posture_index");
  if (!set_dims) return tl::unexpected(set_dims.error());
  if (set_dims->size() != 1) return fail(group->where("set_posture_index") + "expected rank 1");
  const std::uint64_t sets = (*set_dims)[0];
  auto posture = read_column<std::int32_t>(*group, "set_posture_index", sets, {"1"});
  if (!posture) return tl::unexpected(posture.error());
  auto direction = read_column<std::int8_t>(*group, "set_direction", sets, {"1"});
  if (!direction) return tl::unexpected(direction.error());
  auto count = read_column<std::int32_t>(*group, "set_mode_count", sets, {"1"});
  if (!count) return tl::unexpected(count.error());
  auto columns = read_mode_columns(*group, *count);
  if (!columns) return tl::unexpected(columns.error());
  std::vector<PostureModes> result(sets);
  std::size_t next = 0;
  for (std::size_t s = 0; s < sets; ++s) {
    result[s].posture_index = (*posture)[s];
    auto dir = direction_code(*group, "set_direction", s, (*direction)[s]);
    if (!dir) return tl::unexpected(dir.error());
    result[s].direction = *dir;
    for (int k = 0; k < (*count)[s]; ++k, ++next) result[s].modes.push_back(columns->mode(next));
  }
  return result;
}

Expected<std::vector<PostureShapedModes>> read_shaped_mode_sets(const h5::Node& root,
                                                                const std::string& name) {
  auto group = root.open_group(name);
  if (!group) return tl::unexpected(group.error());
  auto frame = group->string_attribute("frame");
  if (!frame) return tl::unexpected(frame.error());
  if (*frame != "base") {
    return fail(group->where() + "attribute 'frame': '" + *frame + "', expected 'base'");
  }
  auto set_dims = group->dims_of("set_posture_index");
  if (!set_dims) return tl::unexpected(set_dims.error());
  if (set_dims->size() != 1) return fail(group->where("set_posture_index") + "expected rank 1");
  const std::uint64_t sets = (*set_dims)[0];
  auto posture = read_column<std::int32_t>(*group, "set_posture_index", sets, {"1"});
  if (!posture) return tl::unexpected(posture.error());
  auto count = read_column<std::int32_t>(*group, "set_mode_count", sets, {"1"});
  if (!count) return tl::unexpected(count.error());
  auto columns = read_mode_columns(*group, *count);
  if (!columns) return tl::unexpected(columns.error());
  auto shape = group->read<double>("shape", 2, {"1"});
  if (!shape) return tl::unexpected(shape.error());
  const std::size_t total = columns->f_hz.size();
  if (shape->dims[0] != total || shape->dims[1] != 3) {
    return fail(group->where("shape") + "expected " + std::to_string(total) + " x 3, found " +
                std::to_string(shape->dims[0]) + " x " + std::to_string(shape->dims[1]));
  }
  std::vector<PostureShapedModes> result(sets);
  std::size_t next = 0;
  for (std::size_t s = 0; s < sets; ++s) {
    result[s].posture_index = (*posture)[s];
    for (int k = 0; k < (*count)[s]; ++k, ++next) {
      ShapedMode m;
      m.mode = columns->mode(next);
      m.shape = Eigen::Vector3d(shape->values[3 * next], shape->values[3 * next + 1],
                                shape->values[3 * next + 2]);
      if (!m.shape.allFinite() || !(m.shape.norm() > 0.0)) {
        return fail(group->where("shape") + "row " + std::to_string(next) +
                    ": not finite or of zero length");
      }
      result[s].modes.push_back(m);
    }
  }
  return result;
}

Expected<void> read_records(const h5::Node& root, Campaign& c) {
  auto group = root.open_group("records");
  if (!group) return tl::unexpected(group.error());
  auto quantity_text = group->string_attribute("response_quantity");
  if (!quantity_text) return tl::unexpected(quantity_text.error());
  const auto quantity = parse_response_quantity(*quantity_text);
  if (!quantity) {
    return fail(group->where() + "attribute 'response_quantity': '" + *quantity_text +
                "' is not acceleration, velocity or displacement");
  }
  auto force = group->read<double>("force", 2, {"V", "N"});
  if (!force) return tl::unexpected(force.error());
  const std::string si = std::string(si_unit(*quantity));
  auto response = group->read<double>("response", 2, {"V", si});
  if (!response) return tl::unexpected(response.error());
  const std::uint64_t rows = force->dims[0];
  const std::uint64_t n = force->dims[1];
  if (response->dims != force->dims) {
    return fail(group->where("response") + "shape differs from /records/force");
  }
  auto posture = read_column<std::int32_t>(*group, "posture_index", rows, {"1"});
  if (!posture) return tl::unexpected(posture.error());
  auto hit = read_column<std::int32_t>(*group, "hit_index", rows, {"1"});
  if (!hit) return tl::unexpected(hit.error());
  auto excitation = read_column<std::int8_t>(*group, "excitation_direction", rows, {"1"});
  if (!excitation) return tl::unexpected(excitation.error());
  auto response_dir = read_column<std::int8_t>(*group, "response_direction", rows, {"1"});
  if (!response_dir) return tl::unexpected(response_dir.error());
  auto rate = read_column<double>(*group, "sample_rate_hz", rows, {"Hz"});
  if (!rate) return tl::unexpected(rate.error());
  auto pretrigger = read_column<std::int32_t>(*group, "pretrigger_samples", rows, {"1"});
  if (!pretrigger) return tl::unexpected(pretrigger.error());
  auto force_sens = read_column<double>(*group, "force_sensitivity_v_per_n", rows, {"V/N"});
  if (!force_sens) return tl::unexpected(force_sens.error());
  auto response_sens =
      read_column<double>(*group, "response_sensitivity", rows, {sensitivity_unit_name(*quantity)});
  if (!response_sens) return tl::unexpected(response_sens.error());
  auto force_range = read_column<double>(*group, "force_range", rows, {force->units});
  if (!force_range) return tl::unexpected(force_range.error());
  auto response_range = read_column<double>(*group, "response_range", rows, {response->units});
  if (!response_range) return tl::unexpected(response_range.error());
  auto force_step = read_column<double>(*group, "force_step", rows, {force->units});
  if (!force_step) return tl::unexpected(force_step.error());
  auto response_step = read_column<double>(*group, "response_step", rows, {response->units});
  if (!response_step) return tl::unexpected(response_step.error());
  std::vector<std::int32_t> lengths(rows, static_cast<std::int32_t>(n));
  if (group->has("sample_count")) {
    auto counts = read_column<std::int32_t>(*group, "sample_count", rows, {"1"});
    if (!counts) return tl::unexpected(counts.error());
    lengths = std::move(*counts);
    for (std::size_t k = 0; k < rows; ++k) {
      if (lengths[k] < 0 || static_cast<std::uint64_t>(lengths[k]) > n) {
        return fail(group->where("sample_count") + "row " + std::to_string(k) + ": " +
                    std::to_string(lengths[k]) + " is not in 0.." + std::to_string(n));
      }
    }
  }
  // int16 datasets hold ADC counts: scale them back by the step.
  const bool force_counts = group->is_integer_dataset("force");
  const bool response_counts = group->is_integer_dataset("response");

  c.records.resize(rows);
  for (std::size_t k = 0; k < rows; ++k) {
    ImpactRecord& r = c.records[k];
    r.posture_index = (*posture)[k];
    r.hit_index = (*hit)[k];
    auto e = direction_code(*group, "excitation_direction", k, (*excitation)[k]);
    if (!e) return tl::unexpected(e.error());
    auto d = direction_code(*group, "response_direction", k, (*response_dir)[k]);
    if (!d) return tl::unexpected(d.error());
    r.excitation_direction = *e;
    r.response_direction = *d;
    r.sample_rate_hz = (*rate)[k];
    r.pretrigger_samples = (*pretrigger)[k];
    r.force_unit = force->units == "V" ? ChannelUnit::kVolt : ChannelUnit::kPhysical;
    r.response_unit = response->units == "V" ? ChannelUnit::kVolt : ChannelUnit::kPhysical;
    r.response_quantity = *quantity;
    r.force_sensitivity_v_per_n = (*force_sens)[k];
    r.response_sensitivity_v_per_si = (*response_sens)[k];
    r.force_range = (*force_range)[k];
    r.response_range = (*response_range)[k];
    r.force_step = (*force_step)[k];
    r.response_step = (*response_step)[k];
    const double force_scale = force_counts ? r.force_step : 1.0;
    const double response_scale = response_counts ? r.response_step : 1.0;
    if ((force_counts && !(force_scale > 0.0)) || (response_counts && !(response_scale > 0.0))) {
      return fail(group->where(force_counts ? "force_step" : "response_step") + "row " +
                  std::to_string(k) + ": integer samples need a positive step");
    }
    const auto length = static_cast<std::size_t>(lengths[k]);
    r.force.resize(static_cast<Eigen::Index>(length));
    r.response.resize(static_cast<Eigen::Index>(length));
    for (std::size_t j = 0; j < length; ++j) {
      r.force[static_cast<Eigen::Index>(j)] = force->values[k * n + j] * force_scale;
      r.response[static_cast<Eigen::Index>(j)] = response->values[k * n + j] * response_scale;
    }
  }
  return {};
}

Expected<void> read_frfs(const h5::Node& root, Campaign& c) {
  auto group = root.open_group("frfs");
  if (!group) return tl::unexpected(group.error());
  auto form_text = group->string_attribute("form");
  if (!form_text) return tl::unexpected(form_text.error());
  const auto form = parse_frf_form(*form_text);
  if (!form) {
    return fail(group->where() + "attribute 'form': '" + *form_text +
                "' is not receptance, mobility or accelerance");
  }
  auto f_hz = group->read<double>("f_hz", 2, {"Hz"});
  if (!f_hz) return tl::unexpected(f_hz.error());
  const std::uint64_t rows = f_hz->dims[0];
  const std::uint64_t bins = f_hz->dims[1];
  auto values = group->read<std::complex<double>>("values", 2, {std::string(si_unit(*form))});
  if (!values) return tl::unexpected(values.error());
  auto coherence = group->read<double>("coherence", 2, {"1"});
  if (!coherence) return tl::unexpected(coherence.error());
  if (values->dims != f_hz->dims || coherence->dims != f_hz->dims) {
    return fail(group->where("values") + "shape differs from /frfs/f_hz");
  }
  auto posture = read_column<std::int32_t>(*group, "posture_index", rows, {"1"});
  if (!posture) return tl::unexpected(posture.error());
  auto excitation = read_column<std::int8_t>(*group, "excitation_direction", rows, {"1"});
  if (!excitation) return tl::unexpected(excitation.error());
  auto response = read_column<std::int8_t>(*group, "response_direction", rows, {"1"});
  if (!response) return tl::unexpected(response.error());
  auto estimator = read_column<std::int8_t>(*group, "estimator", rows, {"1"});
  if (!estimator) return tl::unexpected(estimator.error());
  auto averages = read_column<std::int32_t>(*group, "averages", rows, {"1"});
  if (!averages) return tl::unexpected(averages.error());
  auto fraction = read_column<double>(*group, "force_window_fraction", rows, {"1"});
  if (!fraction) return tl::unexpected(fraction.error());
  auto final_value = read_column<double>(*group, "exp_window_final_value", rows, {"1"});
  if (!final_value) return tl::unexpected(final_value.error());
  auto decay = read_column<double>(*group, "exp_window_decay_per_s", rows, {"1/s"});
  if (!decay) return tl::unexpected(decay.error());
  std::vector<std::int32_t> bin_counts(rows, static_cast<std::int32_t>(bins));
  if (group->has("bin_count")) {
    auto counts = read_column<std::int32_t>(*group, "bin_count", rows, {"1"});
    if (!counts) return tl::unexpected(counts.error());
    bin_counts = std::move(*counts);
    for (std::size_t k = 0; k < rows; ++k) {
      if (bin_counts[k] < 0 || static_cast<std::uint64_t>(bin_counts[k]) > bins) {
        return fail(group->where("bin_count") + "row " + std::to_string(k) + ": " +
                    std::to_string(bin_counts[k]) + " is not in 0.." + std::to_string(bins));
      }
    }
  }
  c.frfs.resize(rows);
  for (std::size_t k = 0; k < rows; ++k) {
    PostureFrf& p = c.frfs[k];
    p.posture_index = (*posture)[k];
    auto e = direction_code(*group, "excitation_direction", k, (*excitation)[k]);
    if (!e) return tl::unexpected(e.error());
    auto d = direction_code(*group, "response_direction", k, (*response)[k]);
    if (!d) return tl::unexpected(d.error());
    if ((*estimator)[k] < 0 || (*estimator)[k] > 2) {
      return fail(group->where("estimator") + "row " + std::to_string(k) + ": code " +
                  std::to_string((*estimator)[k]) + " is not 0 (H1), 1 (H2) or 2 (Hv)");
    }
    p.frf.form = *form;
    p.frf.excitation_direction = *e;
    p.frf.response_direction = *d;
    p.frf.estimator = static_cast<FrfEstimator>((*estimator)[k]);
    p.frf.averages = (*averages)[k];
    p.frf.windows = {(*fraction)[k], (*final_value)[k], (*decay)[k]};
    const auto b = static_cast<Eigen::Index>(bin_counts[k]);
    p.frf.f_hz = Eigen::Map<const Eigen::VectorXd>(f_hz->values.data() + k * bins, b);
    p.frf.values = Eigen::Map<const Eigen::VectorXcd>(values->values.data() + k * bins, b);
    p.frf.coherence = Eigen::Map<const Eigen::VectorXd>(coherence->values.data() + k * bins, b);
    if (p.frf.coherence.size() > 0 && std::isnan(p.frf.coherence[0])) p.frf.coherence.resize(0);
  }
  return {};
}

Expected<void> read_contents(const h5::Node& root, Campaign& c) {
  auto schema = root.string_attribute("schema");
  if (!schema) return tl::unexpected(schema.error());
  if (*schema != kCampaignSchema) {
    return fail(root.where() + "attribute 'schema': '" + *schema + "', expected '" +
                kCampaignSchema + "'");
  }
  auto schema_version = root.int_attribute("schema_version");
  if (!schema_version) return tl::unexpected(schema_version.error());
  if (*schema_version != kCampaignSchemaVersion &&
      *schema_version != kCampaignSchemaVersionPadded) {
    return fail(root.where() + "attribute 'schema_version': " + std::to_string(*schema_version) +
                ", this redmill reads versions " + std::to_string(kCampaignSchemaVersion) +
                " and " + std::to_string(kCampaignSchemaVersionPadded));
  }
  auto software_version = root.string_attribute("software_version");
  if (!software_version) return tl::unexpected(software_version.error());
  auto created = root.string_attribute("created_utc");
  if (!created) return tl::unexpected(created.error());
  auto title = root.string_attribute("title");
  if (!title) return tl::unexpected(title.error());
  auto description = root.string_attribute("description");
  if (!description) return tl::unexpected(description.error());
  auto synthetic = root.int_attribute("synthetic");
  if (!synthetic) return tl::unexpected(synthetic.error());
  c.info = {*title, *description, *synthetic != 0, *software_version, *created};

  auto robot = root.open_group("robot");
  if (!robot) return tl::unexpected(robot.error());
  auto name = robot->string_attribute("name");
  if (!name) return tl::unexpected(name.error());
  auto format = robot->string_attribute("format");
  if (!format) return tl::unexpected(format.error());
  auto text = robot->string_attribute("text");
  if (!text) return tl::unexpected(text.error());
  c.robot = {*name, *format, *text};

  auto postures = root.open_group("postures");
  if (!postures) return tl::unexpected(postures.error());
  auto q = postures->read<double>("q_deg", 2, {"deg"});
  if (!q) return tl::unexpected(q.error());
  if (q->dims[1] != 6) {
    return fail(postures->where("q_deg") + "expected 6 columns, found " +
                std::to_string(q->dims[1]));
  }
  const std::uint64_t count = q->dims[0];
  auto tcp = postures->read<double>("tcp_position_mm", 2, {"mm"});
  if (!tcp) return tl::unexpected(tcp.error());
  if (tcp->dims != Dims{count, 3}) {
    return fail(postures->where("tcp_position_mm") + "expected shape (" + std::to_string(count) +
                ", 3)");
  }
  auto point = read_column<std::int32_t>(*postures, "point_id", count, {"1"});
  if (!point) return tl::unexpected(point.error());
  auto gamma = read_column<double>(*postures, "gamma_deg", count, {"deg"});
  if (!gamma) return tl::unexpected(gamma.error());
  // A file edited by another tool has no digest: its joint angles are range-checked here.
  for (std::size_t k = 0; k < q->values.size(); ++k) {
    if (!std::isfinite(q->values[k])) {
      return fail(postures->where("q_deg") + "posture " + std::to_string(k / 6) + ", q" +
                  std::to_string(k % 6 + 1) + "_deg = " + std::to_string(q->values[k]) +
                  ": not a finite joint angle");
    }
  }
  for (std::size_t k = 0; k < tcp->values.size(); ++k) {
    if (!std::isfinite(tcp->values[k])) {
      return fail(postures->where("tcp_position_mm") + "posture " + std::to_string(k / 3) + ": " +
                  std::to_string(tcp->values[k]) + " is not a finite position");
    }
  }
  for (std::size_t k = 0; k < count; ++k) {
    if (!std::isfinite((*gamma)[k])) {
      return fail(postures->where("gamma_deg") + "posture " + std::to_string(k) + ": " +
                  std::to_string((*gamma)[k]) + " is not a finite angle");
    }
  }
  c.postures.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    Posture& p = c.postures[k];
    p.point_id = (*point)[k];
    for (int j = 0; j < 6; ++j) p.q_rad[j] = q->values[k * 6 + j] / kDegPerRad;
    for (int j = 0; j < 3; ++j) p.tcp_position_m[j] = tcp->values[k * 3 + j] / kMmPerM;
    p.gamma_rad = (*gamma)[k] / kDegPerRad;
  }

  REDMILL_TRY(read_records(root, c));

  if (root.has("hits")) {
    auto hits = root.open_group("hits");
    if (!hits) return tl::unexpected(hits.error());
    const std::uint64_t rows = c.records.size();
    auto accepted = read_column<std::uint8_t>(*hits, "accepted", rows, {"1"});
    if (!accepted) return tl::unexpected(accepted.error());
    auto reason = hits->read_strings("reason");
    if (!reason) return tl::unexpected(reason.error());
    REDMILL_TRY(expect_length(*hits, "reason", reason->size(), rows));
    auto peak = read_column<double>(*hits, "peak_force_n", rows, {"N"});
    if (!peak) return tl::unexpected(peak.error());
    c.hit_assessments.resize(rows);
    for (std::size_t k = 0; k < rows; ++k) {
      c.hit_assessments[k] = {(*accepted)[k] != 0, (*reason)[k], (*peak)[k]};
    }
  }
  if (root.has("frfs")) REDMILL_TRY(read_frfs(root, c));
  if (root.has("modes")) {
    auto sets = read_mode_sets(root, "modes");
    if (!sets) return tl::unexpected(sets.error());
    c.modes = std::move(*sets);
    auto modes = root.open_group("modes");
    if (!modes) return tl::unexpected(modes.error());
    if (modes->has_attribute("processing")) {
      auto processing = modes->string_attribute("processing");
      if (!processing) return tl::unexpected(processing.error());
      c.modes_processing = *processing;
    }
  }
  if (root.has("ground_truth")) {
    auto sets = read_mode_sets(root, "ground_truth");
    if (!sets) return tl::unexpected(sets.error());
    c.ground_truth = std::move(*sets);
  }
  if (root.has("oriented_modes")) {
    auto sets = read_shaped_mode_sets(root, "oriented_modes");
    if (!sets) return tl::unexpected(sets.error());
    c.oriented_modes = std::move(*sets);
  }
  if (root.has("oriented_ground_truth")) {
    auto sets = read_shaped_mode_sets(root, "oriented_ground_truth");
    if (!sets) return tl::unexpected(sets.error());
    c.oriented_ground_truth = std::move(*sets);
  }
  return validate_campaign(c).map_error(
      [&root](Error e) { return with_context(root.file() + ": ", std::move(e)); });
}

}  // namespace

Expected<void> validate_campaign(const Campaign& c) {
  const auto posture_count = static_cast<int>(c.postures.size());
  for (std::size_t k = 0; k < c.postures.size(); ++k) {
    const Posture& p = c.postures[k];
    const bool finite = p.q_rad.allFinite() && std::isfinite(p.gamma_rad) &&
                        std::isfinite(p.tcp_position_m[0]) && std::isfinite(p.tcp_position_m[1]) &&
                        std::isfinite(p.tcp_position_m[2]);
    if (!finite) {
      return fail("posture " + std::to_string(k) +
                  ": joint angles, gamma and TCP position must be finite numbers");
    }
  }
  for (std::size_t k = 0; k < c.records.size(); ++k) {
    const ImpactRecord& r = c.records[k];
    const std::string where = "record " + std::to_string(k) + ": ";
    if (r.posture_index < 0 || r.posture_index >= posture_count) {
      return fail(where + "posture_index " + std::to_string(r.posture_index) +
                  " is not a posture (campaign has " + std::to_string(posture_count) + ")");
    }
    if (!(r.sample_rate_hz > 0.0) || !std::isfinite(r.sample_rate_hz)) {
      return fail(where + "sample_rate_hz " + std::to_string(r.sample_rate_hz) +
                  " must be positive");
    }
    if (r.force.size() != r.response.size()) {
      return fail(where + "force has " + std::to_string(r.force.size()) + " samples, response " +
                  std::to_string(r.response.size()));
    }
    if (r.force_unit != c.records[0].force_unit || r.response_unit != c.records[0].response_unit ||
        r.response_quantity != c.records[0].response_quantity) {
      return fail(where + "channel units or response quantity differ from record 0");
    }
    if (r.force_unit == ChannelUnit::kVolt && !(r.force_sensitivity_v_per_n > 0.0)) {
      return fail(where + "force_sensitivity_v_per_n must be positive for a force in volts");
    }
    if (r.response_unit == ChannelUnit::kVolt && !(r.response_sensitivity_v_per_si > 0.0)) {
      return fail(where + "response_sensitivity must be positive for a response in volts");
    }
  }
  if (!c.hit_assessments.empty() && c.hit_assessments.size() != c.records.size()) {
    return fail("hits: " + std::to_string(c.hit_assessments.size()) + " assessments for " +
                std::to_string(c.records.size()) + " records");
  }
  for (std::size_t k = 0; k < c.frfs.size(); ++k) {
    const PostureFrf& p = c.frfs[k];
    const std::string where = "frf " + std::to_string(k) + ": ";
    if (p.posture_index < 0 || p.posture_index >= posture_count) {
      return fail(where + "posture_index " + std::to_string(p.posture_index) + " is not a posture");
    }
    if (p.frf.values.size() != p.frf.f_hz.size()) {
      return fail(where + "frequency grid and values differ in length");
    }
    if (p.frf.form != c.frfs[0].frf.form) return fail(where + "form differs from frf 0");
    if (p.frf.coherence.size() != 0 && p.frf.coherence.size() != p.frf.f_hz.size()) {
      return fail(where + "coherence length differs from the frequency grid");
    }
  }
  for (const auto* sets : {&c.modes, &c.ground_truth}) {
    for (const auto& s : *sets) {
      if (s.posture_index < 0 || s.posture_index >= posture_count) {
        return fail("modes: posture_index " + std::to_string(s.posture_index) +
                    " is not a posture");
      }
    }
  }
  for (const auto* sets : {&c.oriented_modes, &c.oriented_ground_truth}) {
    for (const auto& s : *sets) {
      if (s.posture_index < 0 || s.posture_index >= posture_count) {
        return fail("oriented modes: posture_index " + std::to_string(s.posture_index) +
                    " is not a posture");
      }
    }
  }
  return {};
}

Expected<void> write_campaign(const std::filesystem::path& path, const Campaign& campaign,
                              const AtomicWriteOptions& options) {
  if (auto valid = validate_campaign(campaign); !valid) {
    return tl::unexpected(with_context(path.string() + ": ", valid.error()));
  }
  return write_atomically(
      path,
      [&](const std::filesystem::path& temporary) -> Expected<void> {
        REDMILL_TRY(write_contents(temporary, path.string(), campaign));
        return h5::verify_written(temporary);  // read back whole before it replaces the target
      },
      options);
}

Expected<Campaign> read_campaign(const std::filesystem::path& path) {
  auto root = h5::open_file(path);
  if (!root) return tl::unexpected(root.error());
  Campaign campaign;
  if (auto read = read_contents(*root, campaign); !read) return tl::unexpected(read.error());
  return campaign;
}

CampaignSummary summarize(const Campaign& c) {
  CampaignSummary s;
  s.title = c.info.title;
  s.synthetic = c.info.synthetic;
  s.postures = c.postures.size();
  s.records = c.records.size();
  s.robot_name = c.robot.name;
  s.software_version = c.info.software_version;
  s.created_utc = c.info.created_utc;
  // A hit is (posture, excitation direction, hit_index): its response channels are one record
  // each.
  std::map<std::pair<int, int>, std::set<int>> hits;
  std::set<int> directions;
  for (const auto& r : c.records) {
    hits[{r.posture_index, static_cast<int>(r.excitation_direction)}].insert(r.hit_index);
    directions.insert(static_cast<int>(r.excitation_direction));
  }
  for (int d : directions) s.directions.emplace_back(to_string(static_cast<Direction>(d)));
  if (!hits.empty()) {
    s.min_hits_per_direction = std::numeric_limits<std::size_t>::max();
    for (const auto& [key, indices] : hits) {
      s.min_hits_per_direction = std::min(s.min_hits_per_direction, indices.size());
      s.max_hits_per_direction = std::max(s.max_hits_per_direction, indices.size());
    }
  }
  if (!c.records.empty()) {
    s.sample_rate_hz = c.records[0].sample_rate_hz;
    s.samples_per_record = static_cast<std::size_t>(c.records[0].force.size());
    s.record_length_s = static_cast<double>(s.samples_per_record) / s.sample_rate_hz;
  }
  s.frfs = c.frfs.size();
  s.mode_sets = c.modes.size();
  s.ground_truth_sets = c.ground_truth.size();
  s.hits_assessed = c.hit_assessments.size();
  for (const auto& h : c.hit_assessments) s.hits_rejected += h.accepted ? 0 : 1;
  return s;
}

}  // namespace redmill
