// The block scans of estimate_frf / assess_hit (modal/internal/block_scan.hpp) against scalar
// scans of the same definitions, on lengths that are not a multiple of the block, with ties
// across blocks and searches starting inside a block.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "modal/internal/block_scan.hpp"

namespace redmill {
namespace {

Eigen::VectorXd noise(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd v(n);
  for (Eigen::Index k = 0; k < n; ++k) v[k] = normal(rng);
  return v;
}

TEST(BlockScan, BlockExtremaAndSumEqualScalarScans) {
  for (Eigen::Index n : {1, 63, 64, 65, 1000, 4096}) {
    const Eigen::VectorXd v = noise(n, static_cast<unsigned>(n));
    BlockExtrema e;
    const double sum = scan_blocks(v.data(), n, e);
    ASSERT_EQ(e.blocks(), static_cast<std::size_t>((n + kScanBlock - 1) / kScanBlock));
    double abs_max = 0.0;
    for (std::size_t b = 0; b < e.blocks(); ++b) {
      double mx = -std::numeric_limits<double>::infinity();
      double mn = std::numeric_limits<double>::infinity();
      for (Eigen::Index k = static_cast<Eigen::Index>(b) * kScanBlock;
           k < std::min(n, static_cast<Eigen::Index>(b + 1) * kScanBlock); ++k) {
        mx = std::max(mx, v[k]);
        mn = std::min(mn, v[k]);
        abs_max = std::max(abs_max, std::abs(v[k]));
      }
      EXPECT_EQ(e.max[b], mx) << "n " << n << " block " << b;
      EXPECT_EQ(e.min[b], mn) << "n " << n << " block " << b;
    }
    EXPECT_EQ(e.abs_max(), abs_max) << "n " << n;
    EXPECT_NEAR(sum, v.sum(), 1e-12 * v.cwiseAbs().sum()) << "n " << n;
  }
  Eigen::VectorXd bad = noise(300, 1);
  bad[217] = std::numeric_limits<double>::quiet_NaN();
  BlockExtrema e;
  EXPECT_FALSE(std::isfinite(scan_blocks(bad.data(), bad.size(), e)));
}

TEST(BlockScan, WindowedProductAndItsPeakEqualScalarOnes) {
  for (Eigen::Index n : {5, 64, 129, 2000}) {
    const Eigen::VectorXd v = noise(n, 11);
    Eigen::VectorXd window(n);
    for (Eigen::Index k = 0; k < n; ++k) window[k] = std::exp(-3.0 * k / n);
    Eigen::VectorXd out(n);
    BlockExtrema e;
    const double peak = window_and_scan(v.data(), window.data(), n, out.data(), e);
    double expected_peak = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) {
      ASSERT_EQ(out[k], v[k] * window[k]) << "n " << n << " sample " << k;
      expected_peak = std::max(expected_peak, std::abs(v[k] * window[k]));
    }
    EXPECT_EQ(peak, expected_peak);
    BlockExtrema plain;
    scan_blocks(v.data(), n, plain);
    EXPECT_EQ(e.max, plain.max);
    EXPECT_EQ(e.min, plain.min);
  }
}

TEST(BlockScan, FirstSampleAndSignedMaximaFindTheFirstOfTies) {
  const Eigen::Index n = 700;
  Eigen::VectorXd v = 0.1 * noise(n, 5);
  v[130] = -4.0;  // |x| ties at 130 (negative) and 300, 301: the first one is 130
  v[300] = 4.0;
  v[301] = -4.0;
  v[450] = 2.5;  // same-sign maxima tie at 450 and 690
  v[690] = 2.5;
  v[200] = -3.0;
  BlockExtrema e;
  scan_blocks(v.data(), n, e);
  EXPECT_EQ(first_abs_equal(v.data(), n, e, 4.0), 130);
  EXPECT_EQ(first_abs_equal(v.data(), n, e, 4.0, 131), 300);
  EXPECT_EQ(first_abs_equal(v.data(), n, e, 4.0, 302), n);  // none left
  for (Eigen::Index begin : {0, 131, 199, 301, 302, 451, 640, 691}) {
    for (double sign : {1.0, -1.0}) {
      double best = -std::numeric_limits<double>::infinity();
      Eigen::Index index = begin;
      for (Eigen::Index k = begin; k < n; ++k) {
        if (sign * v[k] > best) {
          best = sign * v[k];
          index = k;
        }
      }
      const SignedMax found = signed_max_from(v.data(), n, e, sign, begin);
      EXPECT_EQ(found.value, best) << "begin " << begin << " sign " << sign;
      EXPECT_EQ(found.index, index) << "begin " << begin << " sign " << sign;
    }
  }
}

}  // namespace
}  // namespace redmill
