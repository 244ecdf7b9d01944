#include "stability/dynamic_response_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace redmill::stability {

std::vector<int> peak_indices(const std::vector<double>& s) {
  std::vector<int> peaks;
  for (std::size_t i = 1; i + 1 < s.size(); ++i) {
    if (s[i] > s[i - 1] && s[i] >= s[i + 1]) peaks.push_back(static_cast<int>(i));
  }
  return peaks;
}

double dri_literal(const std::vector<double>& p, const std::vector<double>& y) {
  const std::size_t count = std::min(p.size(), y.size());
  if (count < 2) return 0.0;
  double sum = 0.0;
  for (std::size_t l = 0; l + 1 < count; ++l) sum += (p[l + 1] - p[l]) * (y[l + 1] - y[l]);
  return sum / static_cast<double>(count);
}

double dri_literal_of_signal(const std::vector<double>& signal, double position_step) {
  double sum = 0.0;
  int count = 0;
  int previous = -1;
  for (std::size_t i = 1; i + 1 < signal.size(); ++i) {
    if (!(signal[i] > signal[i - 1] && signal[i] >= signal[i + 1])) continue;
    if (previous >= 0) {
      sum += (static_cast<double>(i) - previous) * position_step *
             (signal[i] - signal[static_cast<std::size_t>(previous)]);
    }
    previous = static_cast<int>(i);
    ++count;
  }
  return count < 2 ? 0.0 : sum / count;
}

double mean_peak_to_valley_m(const SteadyState& steady) {
  const int periods = std::max(1, steady.tooth_periods);
  const int per = steady.samples() / periods;
  double total = 0.0;
  for (int p = 0; p < periods; ++p) {
    // One tooth period [p T, (p + 1) T]: samples p*per .. (p+1)*per (the end sample wraps).
    double hi = -std::numeric_limits<double>::infinity();
    double lo = std::numeric_limits<double>::infinity();
    for (int i = p * per; i <= (p + 1) * per; ++i) {
      const double y = steady.displacement_m(1, i % steady.samples());
      hi = std::max(hi, y);
      lo = std::min(lo, y);
    }
    total += hi - lo;
  }
  return total / periods;
}

Expected<void> check(const DynamicResponseOptions& options) {
  if (auto ok = check(options.forced); !ok) return ok;
  if (auto ok = check(options.surface); !ok) return ok;
  if (!(options.roughness.cutoff_m > 0.0)) return fail("roughness.cutoff_mm: must be positive");
  if (options.roughness.sections < 1) return fail("roughness.sections: must be >= 1");
  if (options.literal_tooth_periods < 0) {
    return fail("dri.literal_tooth_periods = " + std::to_string(options.literal_tooth_periods) +
                ": must be >= 0");
  }
  return {};
}

namespace {

Expected<DynamicResponseSummary> summarize(const MillingJob& job,
                                           const DynamicResponseOptions& options,
                                           DynamicResponseWorkspace& ws) {
  const SteadyState& steady = ws.steady;
  if (auto ok =
          machined_walls(job, steady, options.forced.runout, options.surface, ws.surface, ws.walls);
      !ok) {
    return tl::unexpected(ok.error());
  }
  DynamicResponseSummary s;
  s.definition = options.definition;
  s.harmonics_dropped = steady.harmonics_dropped;
  const Eigen::Vector2d mean = steady.mean_displacement_m();
  s.mean_deflection_um[0] = mean.x() * 1e6;
  s.mean_deflection_um[1] = mean.y() * 1e6;
  s.dri_um = mean_peak_to_valley_m(steady) * 1e6;

  // Literal formula over whole tooth periods of the (periodic) steady state, y in um.
  const int periods = options.literal_tooth_periods > 0
                          ? options.literal_tooth_periods
                          : options.surface.revolutions * job.tool.teeth;
  const int per = steady.samples() / steady.tooth_periods;
  const int count = periods * per + 1;
  ws.signal.resize(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    ws.signal[static_cast<std::size_t>(i)] = steady.displacement_m(1, i % steady.samples()) * 1e6;
  }
  s.dri_literal = dri_literal_of_signal(ws.signal, 1.0 / per);
  s.dri = options.definition == DriDefinition::kLiteral ? s.dri_literal : s.dri_um;

  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.sle_up_um = s.sle_down_um = nan;
  s.ra_um = s.rq_um = s.rz_um = s.rt_um = 0.0;
  auto one_wall = [&](const WallProfile& wall, Roughness& r, double& sle_um) -> Expected<void> {
    if (!wall.machined) return {};
    auto rough = roughness(wall.x_m, wall.height_m, options.roughness);
    if (!rough) return tl::unexpected(rough.error());
    r = *rough;
    sle_um = wall.location_error_m * 1e6;
    s.ra_um = std::max(s.ra_um, r.ra_m * 1e6);
    s.rq_um = std::max(s.rq_um, r.rq_m * 1e6);
    s.rz_um = std::max(s.rz_um, r.rz_m * 1e6);
    s.rt_um = std::max(s.rt_um, r.rt_m * 1e6);
    return {};
  };
  s.up_machined = ws.walls.up.machined;
  s.down_machined = ws.walls.down.machined;
  if (auto ok = one_wall(ws.walls.up, s.up, s.sle_up_um); !ok) return tl::unexpected(ok.error());
  if (auto ok = one_wall(ws.walls.down, s.down, s.sle_down_um); !ok) {
    return tl::unexpected(ok.error());
  }
  return s;
}

}  // namespace

Expected<DynamicResponseSummary> dynamic_response(const MillingJob& job_in,
                                                  const DynamicResponseOptions& options,
                                                  DynamicResponseWorkspace& workspace) {
  auto job = validated(job_in);
  if (!job) return tl::unexpected(job.error());
  if (auto ok = check(options); !ok) return tl::unexpected(ok.error());
  if (auto ok = forced_response(*job, options.forced, workspace.forced, workspace.steady); !ok) {
    return tl::unexpected(ok.error());
  }
  return summarize(*job, options, workspace);
}

Expected<DynamicResponseSummary> dynamic_response(const MillingJob& job,
                                                  const DynamicResponseOptions& options) {
  DynamicResponseWorkspace workspace;
  return dynamic_response(job, options, workspace);
}

Expected<DynamicResponseSummary> dynamic_response(const MillingJob& job_in,
                                                  const SampledToolTipFrf& frf,
                                                  const DynamicResponseOptions& options,
                                                  DynamicResponseWorkspace& workspace) {
  auto job = validated(job_in);
  if (!job) return tl::unexpected(job.error());
  if (auto ok = check(options); !ok) return tl::unexpected(ok.error());
  if (auto ok = forced_response(*job, frf, options.forced, workspace.forced, workspace.steady);
      !ok) {
    return tl::unexpected(ok.error());
  }
  return summarize(*job, options, workspace);
}

}  // namespace redmill::stability
