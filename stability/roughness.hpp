#pragma once
// Profile roughness parameters of ISO 21920-2 on a profile z(x) given as points (x increasing,
// possibly non-uniform; straight lines between them, so the integrals are exact for the
// piecewise-linear profile):
//   Ra = (1/l) int |z| dx, Rq = sqrt((1/l) int z^2 dx), Rp = max z, Rv = -min z, Rt = Rp + Rv over
//   the evaluation length l, and Rz = the mean over `sections` equal sections of (max - min).
// z is measured from the mean line. The mean line is the ISO 16610-21 Gaussian filter with cut-off
// lambda_c when the profile is at least 2 lambda_c long (evaluation length = profile minus
// lambda_c / 2 at each end); a shorter profile, as a simulated one of a few feed marks usually is,
// uses the least-squares straight line over the whole profile instead.
#include <vector>

#include "modal/error.hpp"

namespace redmill::stability {

struct RoughnessOptions {
  double cutoff_m = 0.8e-3;  // lambda_c (ISO 21920-3 default for Ra 0.1 .. 2 um); > 0
  int sections = 5;          // sampling lengths for Rz, >= 1
};

struct Roughness {
  double ra_m = 0.0;
  double rq_m = 0.0;
  double rz_m = 0.0;
  double rt_m = 0.0;
  double rp_m = 0.0;
  double rv_m = 0.0;
  double evaluation_length_m = 0.0;
  bool gaussian_mean_line = false;  // false: least-squares line
};

Expected<Roughness> roughness(const std::vector<double>& x_m, const std::vector<double>& z_m,
                              const RoughnessOptions& options = {});

}  // namespace redmill::stability
