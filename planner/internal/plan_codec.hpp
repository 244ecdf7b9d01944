#pragma once
// Compact binary form of the planner's results, for the processes of a ProcessGroup
// (planner/process_group.hpp): every field of a node, a plan and a placement outcome, so that the
// root's outputs are those of a single-process run. Bytes as in memory (one machine type).
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "modal/error.hpp"
#include "planner/gamma_planner.hpp"
#include "planner/placement.hpp"

namespace redmill::planner {

class ByteWriter {
 public:
  template <class T>
  requires std::is_trivially_copyable_v<T>
  void put(const T& value) { bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T)); }
  void put_doubles(const double* values, std::size_t count) {
    bytes_.append(reinterpret_cast<const char*>(values), count * sizeof(double));
  }
  void put(const std::string& text) {
    put(static_cast<std::uint64_t>(text.size()));
    bytes_.append(text);
  }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  requires std::is_trivially_copyable_v<T>
  void get(T& value) {
    if (!take(sizeof(T))) return;
    std::memcpy(&value, bytes_.data() + at_ - sizeof(T), sizeof(T));
  }
  void get_doubles(double* values, std::size_t count) {
    if (!take(count * sizeof(double))) return;
    std::memcpy(values, bytes_.data() + at_ - count * sizeof(double), count * sizeof(double));
  }
  void get(std::string& text) {
    std::uint64_t size = 0;
    get(size);
    if (!take(size)) return;
    text.assign(bytes_.data() + at_ - size, size);
  }
  // Everything read was there and nothing is left over.
  bool complete() const { return ok_ && at_ == bytes_.size(); }
  bool ok() const { return ok_; }

 private:
  bool take(std::uint64_t size) {
    ok_ = ok_ && size <= bytes_.size() - at_;
    if (ok_) at_ += size;
    return ok_;
  }
  const std::string& bytes_;
  std::size_t at_ = 0;
  bool ok_ = true;
};

void put(ByteWriter& out, const GammaCandidate& candidate);
void get(ByteReader& in, GammaCandidate& candidate);
void put(ByteWriter& out, const GammaPlan& plan);
void get(ByteReader& in, GammaPlan& plan);
void put(ByteWriter& out, const PlacementOutcome& outcome);
void get(ByteReader& in, PlacementOutcome& outcome);

}  // namespace redmill::planner
