#pragma once
// The NPY format of the record and channel files (implementation only): the header of version
// 1-3 files of little-endian floats, their values, and the header of the float64 files redmill
// writes.
#include <cstddef>
#include <string>

#include "modal/error.hpp"

namespace redmill::npy {

struct Header {
  int value_bytes = 8;         // 8: float64, 4: float32
  bool fortran_order = false;  // column-major storage
  std::string shape;           // as the header writes it, e.g. "(3, 1024)"
  std::size_t data_start = 0;  // byte offset of the first value
};

// The header of the NPY file `bytes`; float32 values are accepted only when `float32_too`.
// Messages name `file`.
Expected<Header> read_header(const std::string& bytes, const std::string& file, bool float32_too);

// Value `index` (in storage order) of the data of `bytes`; the caller has checked the size.
double value(const std::string& bytes, const Header& header, std::size_t index);

// The magic, version (1) and header of a C-order float64 array of shape (rows, n): the values
// follow, row after row.
std::string float64_header(std::size_t rows, std::size_t n);

void append_float64(std::string& bytes, double value);

}  // namespace redmill::npy
