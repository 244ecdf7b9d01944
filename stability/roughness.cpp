#include "stability/roughness.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace redmill::stability {

Expected<Roughness> roughness(const std::vector<double>& x, const std::vector<double>& z,
                              const RoughnessOptions& options) {
  const std::size_t n = x.size();
  if (z.size() != n) return fail("roughness: x and z have different lengths");
  if (n < 3)
    return fail("roughness: the profile needs at least 3 points, got " + std::to_string(n));
  if (!(options.cutoff_m > 0.0)) return fail("roughness.cutoff_mm: must be positive");
  if (options.sections < 1) {
    return fail("roughness.sections = " + std::to_string(options.sections) + ": must be >= 1");
  }
  for (std::size_t i = 1; i < n; ++i) {
    if (!(x[i] > x[i - 1]))
      return fail("roughness: x must increase (index " + std::to_string(i) + ")");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(z[i])) return fail("roughness: z[" + std::to_string(i) + "] is not finite");
  }
  Roughness out;
  const double length = x[n - 1] - x[0];
  std::vector<double> xs, r;  // evaluation points and heights from the mean line
  xs.reserve(n);
  r.reserve(n);
  auto weight = [&](std::size_t i) {
    const double left = i > 0 ? x[i] - x[i - 1] : 0.0;
    const double right = i + 1 < n ? x[i + 1] - x[i] : 0.0;
    return 0.5 * (left + right);
  };
  if (length >= 2.0 * options.cutoff_m) {
    out.gaussian_mean_line = true;
    const double lc = options.cutoff_m;
    const double width = std::sqrt(std::log(2.0) / std::numbers::pi) * lc;
    std::size_t lo = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (x[i] < x[0] + 0.5 * lc || x[i] > x[n - 1] - 0.5 * lc) continue;
      while (x[lo] < x[i] - lc) ++lo;
      double num = 0.0, den = 0.0;
      for (std::size_t j = lo; j < n && x[j] <= x[i] + lc; ++j) {
        const double u = (x[j] - x[i]) / width;
        const double w = weight(j) * std::exp(-std::numbers::pi * u * u);
        num += w * z[j];
        den += w;
      }
      xs.push_back(x[i]);
      r.push_back(z[i] - num / den);
    }
  } else {
    // Least-squares line z = a + b (x - xm), trapezoid weights.
    double sw = 0.0, sx = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      sw += weight(i);
      sx += weight(i) * x[i];
    }
    const double xm = sx / sw;
    double sz = 0.0, sxx = 0.0, sxz = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double w = weight(i), u = x[i] - xm;
      sz += w * z[i];
      sxx += w * u * u;
      sxz += w * u * z[i];
    }
    const double a = sz / sw, b = sxz / sxx;
    for (std::size_t i = 0; i < n; ++i) {
      xs.push_back(x[i]);
      r.push_back(z[i] - a - b * (x[i] - xm));
    }
  }
  const std::size_t m = xs.size();
  if (m < 3) return fail("roughness: fewer than 3 points in the evaluation length");
  const double l = xs[m - 1] - xs[0];
  out.evaluation_length_m = l;
  double abs_area = 0.0, sq_area = 0.0;
  for (std::size_t i = 1; i < m; ++i) {
    const double h = xs[i] - xs[i - 1], a = r[i - 1], b = r[i];
    sq_area += h * (a * a + a * b + b * b) / 3.0;
    if ((a >= 0.0) == (b >= 0.0)) {
      abs_area += 0.5 * h * std::abs(a + b);
    } else {
      const double f = a / (a - b);  // zero crossing
      abs_area += 0.5 * h * (f * std::abs(a) + (1.0 - f) * std::abs(b));
    }
  }
  out.ra_m = abs_area / l;
  out.rq_m = std::sqrt(sq_area / l);
  out.rp_m = *std::max_element(r.begin(), r.end());
  out.rv_m = -*std::min_element(r.begin(), r.end());
  out.rt_m = out.rp_m + out.rv_m;
  // Rz: per section, max - min including the interpolated heights at the section ends.
  auto height_at = [&](double xq) {
    const auto it = std::upper_bound(xs.begin(), xs.end(), xq);
    if (it == xs.begin()) return r.front();
    if (it == xs.end()) return r.back();
    const std::size_t j = static_cast<std::size_t>(it - xs.begin());
    const double f = (xq - xs[j - 1]) / (xs[j] - xs[j - 1]);
    return (1.0 - f) * r[j - 1] + f * r[j];
  };
  double rz = 0.0;
  std::size_t i = 0;
  for (int s = 0; s < options.sections; ++s) {
    const double a = xs[0] + l * s / options.sections;
    const double b = xs[0] + l * (s + 1) / options.sections;
    double hi = std::max(height_at(a), height_at(b));
    double lo = std::min(height_at(a), height_at(b));
    while (i < m && xs[i] < a) ++i;
    for (std::size_t j = i; j < m && xs[j] <= b; ++j) {
      hi = std::max(hi, r[j]);
      lo = std::min(lo, r[j]);
    }
    rz += hi - lo;
  }
  out.rz_m = rz / options.sections;
  return out;
}

}  // namespace redmill::stability
