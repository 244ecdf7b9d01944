#include "modal/internal/block_scan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace redmill {
namespace {

using Block = Eigen::Matrix<double, kScanBlock, 1>;

Eigen::Index block_count(Eigen::Index n) { return (n + kScanBlock - 1) / kScanBlock; }

}  // namespace

double BlockExtrema::abs_max() const {
  double m = 0.0;
  for (std::size_t b = 0; b < blocks(); ++b) m = std::max(m, abs_max(b));
  return m;
}

double scan_blocks(const double* values, Eigen::Index n, BlockExtrema& out) {
  const Eigen::Index blocks = block_count(n);
  out.max.resize(static_cast<std::size_t>(blocks));
  out.min.resize(static_cast<std::size_t>(blocks));
  double sum = 0.0;
  for (Eigen::Index b = 0; b < blocks; ++b) {
    const Eigen::Index start = b * kScanBlock;
    const auto u = static_cast<std::size_t>(b);
    if (start + kScanBlock <= n) {
      const Eigen::Map<const Block> block(values + start);
      out.max[u] = block.maxCoeff();
      out.min[u] = block.minCoeff();
      sum += block.sum();
    } else {
      const Eigen::Map<const Eigen::VectorXd> block(values + start, n - start);
      out.max[u] = block.maxCoeff();
      out.min[u] = block.minCoeff();
      sum += block.sum();
    }
  }
  return sum;
}

double window_and_scan(const double* values, const double* window, Eigen::Index n, double* out,
                       BlockExtrema& values_extrema) {
  const Eigen::Index blocks = block_count(n);
  values_extrema.max.resize(static_cast<std::size_t>(blocks));
  values_extrema.min.resize(static_cast<std::size_t>(blocks));
  double out_abs_max = 0.0;
  for (Eigen::Index b = 0; b < blocks; ++b) {
    const Eigen::Index start = b * kScanBlock;
    const auto u = static_cast<std::size_t>(b);
    if (start + kScanBlock <= n) {
      const Eigen::Map<const Block> in(values + start);
      Eigen::Map<Block> windowed(out + start);
      windowed = in.cwiseProduct(Eigen::Map<const Block>(window + start));
      values_extrema.max[u] = in.maxCoeff();
      values_extrema.min[u] = in.minCoeff();
      out_abs_max = std::max(out_abs_max, windowed.cwiseAbs().maxCoeff());
    } else {
      const Eigen::Index length = n - start;
      const Eigen::Map<const Eigen::VectorXd> in(values + start, length);
      Eigen::Map<Eigen::VectorXd> windowed(out + start, length);
      windowed = in.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(window + start, length));
      values_extrema.max[u] = in.maxCoeff();
      values_extrema.min[u] = in.minCoeff();
      out_abs_max = std::max(out_abs_max, windowed.cwiseAbs().maxCoeff());
    }
  }
  return out_abs_max;
}

Eigen::Index first_abs_equal(const double* values, Eigen::Index n, const BlockExtrema& extrema,
                             double level, Eigen::Index begin) {
  for (Eigen::Index b = begin / kScanBlock; b < block_count(n); ++b) {
    if (extrema.abs_max(static_cast<std::size_t>(b)) < level) continue;
    const Eigen::Index stop = std::min(n, (b + 1) * kScanBlock);
    for (Eigen::Index k = std::max(begin, b * kScanBlock); k < stop; ++k) {
      if (std::abs(values[k]) == level) return k;
    }
  }
  return n;
}

SignedMax signed_max_from(const double* values, Eigen::Index n, const BlockExtrema& extrema,
                          double sign, Eigen::Index begin) {
  SignedMax best{-std::numeric_limits<double>::infinity(), begin};
  const Eigen::Index first_block = begin / kScanBlock;
  const Eigen::Index first_stop = std::min(n, (first_block + 1) * kScanBlock);
  for (Eigen::Index k = begin; k < first_stop; ++k) {
    if (sign * values[k] > best.value) best = {sign * values[k], k};
  }
  Eigen::Index best_block = -1;
  for (Eigen::Index b = first_block + 1; b < block_count(n); ++b) {
    const auto u = static_cast<std::size_t>(b);
    const double block_best = sign > 0.0 ? extrema.max[u] : -extrema.min[u];
    if (block_best > best.value) {
      best.value = block_best;
      best_block = b;
    }
  }
  if (best_block >= 0) {
    Eigen::Index k = best_block * kScanBlock;
    while (!(sign * values[k] == best.value)) ++k;
    best.index = k;
  }
  return best;
}

}  // namespace redmill
