#pragma once
// Single-pass statistics of a sampled channel in blocks of kScanBlock samples (the fast path of
// estimate_frf and assess_hit, issue #14 part 6). Each block's max and min are exact (maxima do
// not depend on the order of the comparisons), so every statistic found from them - the largest
// |x|, the first sample reaching it, the largest same-sign value after an index - equals what a
// scalar scan of the samples finds. Inside a block the work is on fixed-size Eigen vectors the
// compiler unrolls and vectorises for the baseline instruction set (no -march needed).
#include <vector>

#include <Eigen/Core>

namespace redmill {

inline constexpr Eigen::Index kScanBlock = 64;

struct BlockExtrema {
  std::vector<double> max, min;  // one per block; the last block may be short
  double abs_max(std::size_t b) const { return std::max(max[b], -min[b]); }
  double abs_max() const;  // of the whole channel (0 when empty)
  std::size_t blocks() const { return max.size(); }
};

// Block maxima and minima of `values` (n samples); returns the plain sum of the samples (not
// finite when a sample is not, which is all the caller uses it for).
double scan_blocks(const double* values, Eigen::Index n, BlockExtrema& out);

// out[k] = values[k] * window[k] in the same pass as the block extrema of `values`; returns the
// largest |out[k]|.
double window_and_scan(const double* values, const double* window, Eigen::Index n, double* out,
                       BlockExtrema& values_extrema);

// The first sample from `begin` on whose |x| equals `level` (n if none), searching only blocks
// whose |x| maximum reaches it.
Eigen::Index first_abs_equal(const double* values, Eigen::Index n, const BlockExtrema& extrema,
                             double level, Eigen::Index begin = 0);

// The largest sign * x over samples begin ... n - 1 (sign = +1 or -1) and the first sample
// attaining it; {0 or less, begin} semantics follow the caller: returns {largest, index}.
struct SignedMax {
  double value = 0.0;
  Eigen::Index index = 0;
};
SignedMax signed_max_from(const double* values, Eigen::Index n, const BlockExtrema& extrema,
                          double sign, Eigen::Index begin);

}  // namespace redmill
