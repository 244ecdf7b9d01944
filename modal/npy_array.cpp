#include "modal/internal/npy_array.hpp"

#include <cstdint>
#include <cstring>

#include "modal/internal/text_fields.hpp"

namespace redmill::npy {
namespace {

// Value of `key` in the header dictionary ("'descr': '<f8', ..."), raw text.
std::string header_value(const std::string& header, const std::string& key) {
  const std::size_t at = header.find("'" + key + "'");
  if (at == std::string::npos) return {};
  std::size_t p = header.find(':', at);
  if (p == std::string::npos) return {};
  ++p;
  while (p < header.size() && header[p] == ' ') ++p;
  if (p >= header.size()) return {};
  if (header[p] == '(') return header.substr(p, header.find(')', p) - p + 1);
  if (header[p] == '\'') return header.substr(p + 1, header.find('\'', p + 1) - p - 1);
  const std::size_t end = header.find_first_of(",}", p);
  return text::trim(header.substr(p, end - p));
}

}  // namespace

Expected<Header> read_header(const std::string& bytes, const std::string& file, bool float32_too) {
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) {
    return fail(file + ": not an NPY file (no \\x93NUMPY magic at byte 0)");
  }
  const auto* raw = reinterpret_cast<const unsigned char*>(bytes.data());
  const int major = raw[6];
  std::size_t header_length = 0;
  std::size_t header_start = 0;
  if (major == 1) {
    header_length = raw[8] | (static_cast<std::size_t>(raw[9]) << 8);
    header_start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) return fail(file + ": NPY header truncated");
    header_length = raw[8] | (static_cast<std::size_t>(raw[9]) << 8) |
                    (static_cast<std::size_t>(raw[10]) << 16) |
                    (static_cast<std::size_t>(raw[11]) << 24);
    header_start = 12;
  } else {
    return fail(file + ": NPY version " + std::to_string(major) + " is not supported (1, 2, 3)");
  }
  if (header_start + header_length > bytes.size()) return fail(file + ": NPY header truncated");
  const std::string header = bytes.substr(header_start, header_length);
  Header result;
  const std::string descr = header_value(header, "descr");
  if (descr == "<f8" || descr == "=f8" || descr == "f8") {
    result.value_bytes = 8;
  } else if (float32_too && (descr == "<f4" || descr == "=f4" || descr == "f4")) {
    result.value_bytes = 4;
  } else if (float32_too) {
    return fail(file + ": NPY header: descr '" + descr +
                "' must be '<f8' or '<f4' (little-endian float64 or float32)");
  } else {
    return fail(file + ": NPY header: descr '" + descr + "' must be '<f8' (little-endian float64)");
  }
  const std::string order = header_value(header, "fortran_order");
  if (order != "False" && order != "True") {
    return fail(file + ": NPY header: fortran_order '" + order + "' must be False or True");
  }
  result.fortran_order = order == "True";
  result.shape = header_value(header, "shape");
  result.data_start = header_start + header_length;
  return result;
}

double value(const std::string& bytes, const Header& header, std::size_t index) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + header.data_start +
                  static_cast<std::size_t>(header.value_bytes) * index;
  std::uint64_t bits = 0;
  for (int b = header.value_bytes - 1; b >= 0; --b) bits = (bits << 8) | p[b];
  if (header.value_bytes == 8) {
    double v = 0.0;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  const auto narrow = static_cast<std::uint32_t>(bits);
  float v = 0.0f;
  std::memcpy(&v, &narrow, sizeof v);
  return static_cast<double>(v);
}

std::string float64_header(std::size_t rows, std::size_t n) {
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" +
                       std::to_string(rows) + ", " + std::to_string(n) + "), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string bytes = "\x93NUMPY";
  bytes.push_back('\x01');
  bytes.push_back('\x00');
  bytes.push_back(static_cast<char>(header.size() & 0xffu));
  bytes.push_back(static_cast<char>((header.size() >> 8) & 0xffu));
  return bytes + header;
}

void append_float64(std::string& bytes, double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  for (int b = 0; b < 8; ++b) bytes.push_back(static_cast<char>((bits >> (8 * b)) & 0xffu));
}

}  // namespace redmill::npy
