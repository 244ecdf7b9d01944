#include "modal/record_io.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "modal/internal/csv_columns.hpp"
#include "modal/internal/npy_array.hpp"
#include "modal/internal/text_fields.hpp"
#include "modal/number_format.hpp"
#include "modal/text_file.hpp"
#include "modal/uff58.hpp"

namespace redmill {
namespace {

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

// Sample rate from uniform time stamps; `where(k)` names sample k in messages.
template <class Where>
Expected<double> sample_rate(const std::vector<double>& time, const std::string& file,
                             Where where) {
  const std::size_t n = time.size();
  if (n < 2) return fail(file + ": " + std::to_string(n) + " samples (need at least 2)");
  const double step = (time[n - 1] - time[0]) / static_cast<double>(n - 1);
  if (!(step > 0.0)) {
    return fail(file + ": time stamps do not increase (first " + number(time[0]) + ", last " +
                number(time[n - 1]) + " s)");
  }
  for (std::size_t k = 0; k < n; ++k) {
    const double expected = time[0] + static_cast<double>(k) * step;
    if (std::abs(time[k] - expected) > kTimeStampTolerance * step) {
      return fail(file + ": " + where(k) + ": time stamp " + number(time[k]) +
                  " s is off the uniform grid (expected " + number(expected) + " s, step " +
                  number(step) + " s)");
    }
  }
  // Stamps printed or stored in binary carry rounding: a rate within 1e-9 of a whole number of
  // Hz is taken as that number.
  const double rate = 1.0 / step;
  const double whole = std::nearbyint(rate);
  return std::abs(rate - whole) <= 1e-9 * rate ? whole : rate;
}

Expected<void> check_force_not_zero(const ImpactRecord& record, const std::string& file) {
  if (record.force.size() == 0 || record.force.cwiseAbs().maxCoeff() == 0.0) {
    return fail(file + ": column force_N is zero in every sample");
  }
  return {};
}

ImpactRecord physical_record(const ImpactRecord& record) {
  ImpactRecord r = record;
  if (r.force_unit == ChannelUnit::kVolt && r.force_sensitivity_v_per_n > 0.0) {
    r.force = r.force / r.force_sensitivity_v_per_n;
  }
  if (r.response_unit == ChannelUnit::kVolt && r.response_sensitivity_v_per_si > 0.0) {
    r.response = r.response / r.response_sensitivity_v_per_si;
  }
  r.force_unit = ChannelUnit::kPhysical;
  r.response_unit = ChannelUnit::kPhysical;
  return r;
}

}  // namespace

Expected<ImpactRecord> read_record_csv(const std::filesystem::path& path,
                                       ResponseQuantity quantity) {
  const std::string file = path.string();
  auto content = read_text_file(path);
  if (!content) return tl::unexpected(content.error());
  std::istringstream in(*content);
  std::string line;
  int line_number = 0;
  static const char* kColumns[3] = {"time_s", "force_N", "response"};
  if (!std::getline(in, line))
    return fail(file + ": empty file (expected header time_s,force_N,response)");
  ++line_number;
  const auto header = text::split(text::trim(line));
  if (header.size() != 3 || header[0] != kColumns[0] || header[1] != kColumns[1] ||
      header[2] != kColumns[2]) {
    return fail(file + ": line 1: header '" + text::trim(line) +
                "' must be exactly time_s,force_N,response");
  }
  auto rows = read_csv_columns(in, line_number, file, {kColumns[0], kColumns[1], kColumns[2]},
                               {" columns, expected 3 (time_s,force_N,response): channels must "
                                "have equal lengths",
                                true});
  if (!rows) return tl::unexpected(rows.error());
  const std::vector<double>& time = rows->values[0];
  const std::vector<double>& force = rows->values[1];
  const std::vector<double>& response = rows->values[2];
  const std::vector<int>& lines = rows->lines;
  auto fs = sample_rate(time, file, [&lines](std::size_t k) {
    return "line " + std::to_string(lines[k]) + ", column time_s";
  });
  if (!fs) return tl::unexpected(fs.error());
  ImpactRecord record;
  record.sample_rate_hz = *fs;
  record.response_quantity = quantity;
  record.force =
      Eigen::Map<const Eigen::VectorXd>(force.data(), static_cast<Eigen::Index>(force.size()));
  record.response = Eigen::Map<const Eigen::VectorXd>(response.data(),
                                                      static_cast<Eigen::Index>(response.size()));
  if (auto ok = check_force_not_zero(record, file); !ok) return tl::unexpected(ok.error());
  return record;
}

Expected<ImpactRecord> read_record_npy(const std::filesystem::path& path,
                                       ResponseQuantity quantity) {
  const std::string file = path.string();
  auto content = read_text_file(path);
  if (!content) return tl::unexpected(content.error());
  const std::string& bytes = *content;
  auto header = npy::read_header(bytes, file, false);
  if (!header) return tl::unexpected(header.error());
  const bool fortran = header->fortran_order;
  const std::string& shape = header->shape;
  long rows = 0;
  long columns = 0;
  if (std::sscanf(shape.c_str(), "(%ld, %ld)", &rows, &columns) != 2 || rows != 3 || columns < 2) {
    return fail(file + ": NPY header: shape " + shape +
                " must be (3, n): rows time s, force N, response (channels of equal length)");
  }
  const std::size_t data_start = header->data_start;
  const std::size_t n = static_cast<std::size_t>(columns);
  if (bytes.size() - data_start < 3 * n * 8) {
    return fail(file + ": NPY data truncated: " + std::to_string(bytes.size() - data_start) +
                " bytes for " + std::to_string(3 * n) + " float64 values");
  }
  static const char* kRows[3] = {"row 0 (time_s)", "row 1 (force_N)", "row 2 (response)"};
  std::vector<double> values[3];
  for (std::size_t r = 0; r < 3; ++r) {
    values[r].resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t index = fortran ? k * 3 + r : r * n + k;
      const double v = npy::value(bytes, *header, index);
      if (!std::isfinite(v)) {
        return fail(file + ": " + kRows[r] + ", column " + std::to_string(k) + ": value " +
                    number(v) + " is not finite");
      }
      values[r][k] = v;
    }
  }
  auto fs = sample_rate(
      values[0], file, [](std::size_t k) { return "row 0 (time_s), column " + std::to_string(k); });
  if (!fs) return tl::unexpected(fs.error());
  ImpactRecord record;
  record.sample_rate_hz = *fs;
  record.response_quantity = quantity;
  record.force = Eigen::Map<const Eigen::VectorXd>(values[1].data(), columns);
  record.response = Eigen::Map<const Eigen::VectorXd>(values[2].data(), columns);
  if (auto ok = check_force_not_zero(record, file); !ok) return tl::unexpected(ok.error());
  return record;
}

Expected<std::vector<ImpactRecord>> read_records(const std::filesystem::path& path,
                                                 ResponseQuantity quantity) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".csv" || extension == ".npy") {
    auto record =
        extension == ".csv" ? read_record_csv(path, quantity) : read_record_npy(path, quantity);
    if (!record) return tl::unexpected(record.error());
    return std::vector<ImpactRecord>{std::move(*record)};
  }
  if (extension == ".uff" || extension == ".unv") {
    auto functions = read_uff58(path);
    if (!functions) return tl::unexpected(functions.error());
    auto records = records_from_uff_functions(*functions, quantity, path.string());
    if (!records) return tl::unexpected(records.error());
    for (const auto& r : *records) {
      if (auto ok = check_force_not_zero(r, path.string()); !ok) return tl::unexpected(ok.error());
    }
    return records;
  }
  return fail(path.string() + ": unknown extension '" + extension +
              "' (records are .csv, .npy, .uff or .unv; .h5 campaigns need --posture and "
              "--direction)");
}

Expected<void> write_record_csv(const std::filesystem::path& path, const ImpactRecord& record,
                                const AtomicWriteOptions& options) {
  const ImpactRecord r = physical_record(record);
  std::string text = "time_s,force_N,response\n";
  char buffer[96];
  for (Eigen::Index k = 0; k < r.force.size(); ++k) {
    std::snprintf(buffer, sizeof buffer, "%.17g,%.17g,%.17g\n",
                  static_cast<double>(k) / r.sample_rate_hz, r.force[k], r.response[k]);
    text += buffer;
  }
  return write_text_atomically(path, text, options);
}

Expected<void> write_record_npy(const std::filesystem::path& path, const ImpactRecord& record,
                                const AtomicWriteOptions& options) {
  const ImpactRecord r = physical_record(record);
  const Eigen::Index n = r.force.size();
  std::string bytes = npy::float64_header(3, static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) {
    npy::append_float64(bytes, static_cast<double>(k) / r.sample_rate_hz);
  }
  for (double v : r.force) npy::append_float64(bytes, v);
  for (double v : r.response) npy::append_float64(bytes, v);
  return write_text_atomically(path, bytes, options);
}

Expected<void> write_frf_csv(const std::filesystem::path& path, const Frf& frf,
                             const AtomicWriteOptions& options) {
  std::string text = "# redmill FRF\n";
  text += "# form = " + std::string(to_string(frf.form)) + '\n';
  text += "# units = " + std::string(si_unit(frf.form)) + '\n';
  text += "# estimator = " + std::string(to_string(frf.estimator)) + '\n';
  text += "# averages = " + std::to_string(frf.averages) + '\n';
  text += "# force_window_fraction = " + format_number(frf.windows.force_window_fraction) + '\n';
  text += "# exp_window_final_value = " + format_number(frf.windows.exp_window_final_value) + '\n';
  text += "# exp_window_decay_per_s = " + format_number(frf.windows.exp_window_decay_per_s) + '\n';
  text += "f_hz,re,im,coherence\n";
  for (Eigen::Index k = 0; k < frf.f_hz.size(); ++k) {
    const double coherence = frf.coherence.size() == frf.f_hz.size() ? frf.coherence[k] : 1.0;
    text += format_number(frf.f_hz[k]) + ',' + format_number(frf.values[k].real()) + ',' +
            format_number(frf.values[k].imag()) + ',' + format_number(coherence) + '\n';
  }
  return write_text_atomically(path, text, options);
}

namespace {

// One `# key = value` line of an FRF CSV into `out`; unknown keys and lines without `=` are
// comments.
Expected<void> read_frf_header_line(const std::string& line, const std::string& where, FrfFile& out,
                                    std::string& units) {
  const std::size_t equals = line.find('=');
  if (equals == std::string::npos) return {};
  const std::string key = text::trim(line.substr(1, equals - 1));
  const std::string value = text::trim(line.substr(equals + 1));
  const auto number_value = [&](double& target, double lo, double hi) -> Expected<void> {
    double v = 0.0;
    if (!text::parse_double(value, v) || !std::isfinite(v) || v < lo || v > hi) {
      return fail(where + ": " + key + " = '" + value + "' is not a number in [" +
                  format_number(lo) + ", " + format_number(hi) + "]");
    }
    target = v;
    return {};
  };
  if (key == "form") {
    const auto form = parse_frf_form(value);
    if (!form) {
      return fail(where + ": form = '" + value +
                  "' is not an FRF form redmill uses (receptance, mobility or accelerance)");
    }
    out.frf.form = *form;
    out.form_stated = true;
  } else if (key == "units") {
    units = value;
  } else if (key == "estimator") {
    const auto estimator = parse_frf_estimator(value);
    if (!estimator) return fail(where + ": estimator = '" + value + "' is not H1, H2 or Hv");
    out.frf.estimator = *estimator;
  } else if (key == "averages") {
    double v = 0.0;
    if (auto ok = number_value(v, 0.0, 1e9); !ok) return ok;
    out.frf.averages = static_cast<int>(v);
  } else if (key == "force_window_fraction") {
    return number_value(out.frf.windows.force_window_fraction, 0.0, 1.0);
  } else if (key == "exp_window_final_value") {
    return number_value(out.frf.windows.exp_window_final_value, 0.0, 1.0);
  } else if (key == "exp_window_decay_per_s") {
    out.exp_window_decay_stated = true;
    return number_value(out.frf.windows.exp_window_decay_per_s, 0.0, 1e12);
  }
  return {};
}

}  // namespace

Expected<FrfFile> read_frf_csv_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  auto content = read_text_file(path);
  if (!content) return tl::unexpected(content.error());
  std::istringstream in(*content);
  std::string line;
  static const char* kColumns[4] = {"f_hz", "re", "im", "coherence"};
  FrfFile out;
  std::string units;
  int units_line = 0;
  int line_number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string text = text::trim(line);
    if (!text.empty() && text[0] == '#') {
      const bool had_units = !units.empty();
      if (auto ok = read_frf_header_line(text, file + ": line " + std::to_string(line_number), out,
                                         units);
          !ok) {
        return tl::unexpected(ok.error());
      }
      if (!had_units && !units.empty()) units_line = line_number;
      continue;
    }
    if (text != "f_hz,re,im,coherence") {
      return fail(file + ": line " + std::to_string(line_number) +
                  ": header must be f_hz,re,im,coherence");
    }
    header = true;
    break;
  }
  if (!header) return fail(file + ": no header line f_hz,re,im,coherence");
  if (!units.empty() && units != si_unit(out.frf.form)) {
    return fail(file + ": line " + std::to_string(units_line) + ": units = '" + units +
                "' are not the SI units of " + std::string(to_string(out.frf.form)) + " (" +
                std::string(si_unit(out.frf.form)) + ")");
  }
  auto rows =
      read_csv_columns(in, line_number, file, {kColumns[0], kColumns[1], kColumns[2], kColumns[3]},
                       {" columns, expected 4", false});
  if (!rows) return tl::unexpected(rows.error());
  const auto& columns = rows->values;
  Frf& frf = out.frf;
  const auto n = static_cast<Eigen::Index>(columns[0].size());
  frf.f_hz = Eigen::Map<const Eigen::VectorXd>(columns[0].data(), n);
  frf.values.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    frf.values[k] = {columns[1][static_cast<std::size_t>(k)],
                     columns[2][static_cast<std::size_t>(k)]};
  }
  frf.coherence = Eigen::Map<const Eigen::VectorXd>(columns[3].data(), n);
  return out;
}

Expected<Frf> read_frf_csv(const std::filesystem::path& path, FrfForm form) {
  auto file = read_frf_csv_file(path);
  if (!file) return tl::unexpected(file.error());
  if (!file->form_stated) file->frf.form = form;
  return std::move(file->frf);
}

}  // namespace redmill
