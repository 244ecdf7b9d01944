#include "modal/channel_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "modal/internal/csv_columns.hpp"
#include "modal/internal/npy_array.hpp"
#include "modal/internal/text_fields.hpp"
#include "modal/text_file.hpp"
#include "modal/uff58.hpp"

namespace redmill {
namespace {

// A rate within `relative` of a whole number of Hz is taken as that number: time stamps and
// abscissa increments carry the rounding of their storage (float32 stamps about 1e-7; a UFF 58
// increment is written E13.5, six digits, so about 5e-6).
double snap_to_whole_hz(double rate, double relative) {
  const double whole = std::nearbyint(rate);
  return std::abs(rate - whole) <= relative * rate ? whole : rate;
}

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

Expected<ChannelFile> read_npy(const std::filesystem::path& path) {
  const std::string file = path.string();
  auto content = read_text_file(path);
  if (!content) return tl::unexpected(content.error());
  const std::string& bytes = *content;
  auto header = npy::read_header(bytes, file, true);
  if (!header) return tl::unexpected(header.error());
  const bool fortran = header->fortran_order;
  const int width = header->value_bytes;
  const std::string& shape = header->shape;
  long rows = 0;
  long columns = 0;
  if (std::sscanf(shape.c_str(), "(%ld, %ld)", &rows, &columns) != 2) {
    columns = 1;
    if (std::sscanf(shape.c_str(), "(%ld,)", &rows) != 1) {
      return fail(file + ": NPY header: shape " + shape +
                  " must be (channels, n) or (n, channels)");
    }
    std::swap(rows, columns);  // a 1-D array: one channel of n samples
  }
  if (rows < 1 || columns < 1) return fail(file + ": NPY header: shape " + shape + " is empty");
  const std::size_t total = static_cast<std::size_t>(rows) * static_cast<std::size_t>(columns);
  const std::size_t data_start = header->data_start;
  if (bytes.size() - data_start < total * static_cast<std::size_t>(width)) {
    return fail(file + ": NPY data truncated: " + std::to_string(bytes.size() - data_start) +
                " bytes for " + std::to_string(total) + " values");
  }
  // The shorter dimension holds the channels.
  const bool channels_are_rows = rows <= columns;
  const long channel_count = channels_are_rows ? rows : columns;
  const long n = channels_are_rows ? columns : rows;
  ChannelFile result;
  for (long c = 0; c < channel_count; ++c) {
    Eigen::VectorXd samples(n);
    for (long k = 0; k < n; ++k) {
      const long row = channels_are_rows ? c : k;
      const long column = channels_are_rows ? k : c;
      const std::size_t index = fortran ? static_cast<std::size_t>(column * rows + row)
                                        : static_cast<std::size_t>(row * columns + column);
      const double v = npy::value(bytes, *header, index);
      if (!std::isfinite(v)) {
        return fail(file + ": channel " + std::to_string(c) + ", sample " + std::to_string(k) +
                    ": value " + number(v) + " is not finite");
      }
      samples[k] = v;
    }
    result.channels.push_back(std::move(samples));
    result.names.push_back((channels_are_rows ? "row " : "column ") + std::to_string(c));
    result.unusable.emplace_back();
    result.sample_rate_hz.push_back(0.0);
  }
  return result;
}

Expected<ChannelFile> read_csv(const std::filesystem::path& path) {
  const std::string file = path.string();
  auto content = read_text_file(path);
  if (!content) return tl::unexpected(content.error());
  std::istringstream in(*content);
  std::string line;
  if (!std::getline(in, line) || text::trim(line).empty()) {
    return fail(file + ": line 1: expected a header of column names");
  }
  const auto header = text::split(text::trim(line));
  for (std::size_t c = 0; c < header.size(); ++c) {
    double ignored = 0.0;
    if (header[c].empty() || text::parse_double(header[c], ignored)) {
      return fail(file + ": line 1, column " + std::to_string(c) + ": '" + header[c] +
                  "' is not a column name (the first line must be a header)");
    }
  }
  int line_number = 1;
  auto rows = read_csv_columns(in, line_number, file, header,
                               {" fields, the header has " + std::to_string(header.size()), false});
  if (!rows) return tl::unexpected(rows.error());
  auto& columns = rows->values;
  ChannelFile result;
  double rate = 0.0;
  for (std::size_t c = 0; c < header.size(); ++c) {
    result.channels.push_back(Eigen::Map<const Eigen::VectorXd>(
        columns[c].data(), static_cast<Eigen::Index>(columns[c].size())));
    result.names.push_back(header[c]);
    result.unusable.emplace_back();
  }
  if (header[0] == "time_s") {
    auto fs = sample_rate_from_time(result.channels[0], file + ": column time_s");
    if (!fs) return tl::unexpected(fs.error());
    rate = *fs;
  }
  result.sample_rate_hz.assign(header.size(), rate);
  return result;
}

Expected<ChannelFile> read_uff(const std::filesystem::path& path) {
  auto functions = read_uff58(path);
  if (!functions) return tl::unexpected(functions.error());
  ChannelFile result;
  for (const auto& f : *functions) {
    std::string why;
    if (f.function_type != uff::kTimeResponse) {
      why = "function type " + std::to_string(f.function_type) + ", not a time history (1)";
    } else if (!f.even_spacing || !(f.abscissa_increment > 0.0)) {
      why = "a time history without an even, positive abscissa increment";
    } else if (f.complex_ordinate) {
      why = "a time history with complex ordinates";
    }
    result.channels.push_back(f.values.real());
    result.names.push_back(f.id_line1);
    result.unusable.push_back(why);
    result.sample_rate_hz.push_back(why.empty() ? snap_to_whole_hz(1.0 / f.abscissa_increment, 1e-5)
                                                : 0.0);
  }
  if (result.channels.empty()) return fail(path.string() + ": no dataset 58 in the file");
  return result;
}

}  // namespace

Expected<double> sample_rate_from_time(const Eigen::VectorXd& time, const std::string& what) {
  const Eigen::Index n = time.size();
  if (n < 2) return fail(what + ": " + std::to_string(n) + " samples (need at least 2)");
  const double step = (time[n - 1] - time[0]) / static_cast<double>(n - 1);
  if (!(step > 0.0)) return fail(what + ": time stamps do not increase");
  for (Eigen::Index k = 0; k < n; ++k) {
    const double expected = time[0] + static_cast<double>(k) * step;
    if (std::abs(time[k] - expected) > 0.01 * step) {
      return fail(what + ": sample " + std::to_string(k) + ": time stamp " + number(time[k]) +
                  " s is off the uniform grid (expected " + number(expected) + " s)");
    }
  }
  return snap_to_whole_hz(1.0 / step, 1e-6);
}

Expected<ChannelFile> read_channel_file(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".npy") return read_npy(path);
  if (extension == ".csv") return read_csv(path);
  if (extension == ".uff" || extension == ".unv") return read_uff(path);
  return fail(path.string() + ": unknown extension '" + extension +
              "' (record files are .npy, .csv, .uff or .unv)");
}

}  // namespace redmill
