#include "stability/internal/sdm_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "modal/constants.hpp"
#include "stability/sdm_steps.hpp"

namespace redmill::stability {
namespace {
bool any_in_cut(const MillingJob& job, const Engagement& arc, double t_s) {
  const int slices = std::max(1, job.axial_slices);
  const double lag_per_m = 2.0 * std::tan(job.tool.helix_rad) / job.tool.diameter_m;
  for (int s = 0; s < slices; ++s) {
    const double z = job.cut.axial_depth_m * (s + 0.5) / slices;
    for (int j = 0; j < job.tool.teeth; ++j) {
      if (in_cut(arc, tooth_angle_rad(job, j, t_s) - z * lag_per_m)) return true;
    }
  }
  return false;
}

}  // namespace

void cut_segments(const MillingJob& job, std::vector<CutSegment>& out) {
  const double period = tooth_period_s(job);
  const double spindle_rad_per_s = kTwoPi * job.cut.spindle_rpm / 60.0;
  const Engagement arc = engagement(job.cut.milling, job.cut.radial_immersion);
  const int slices = std::max(1, job.axial_slices);
  const double lag_per_m = 2.0 * std::tan(job.tool.helix_rad) / job.tool.diameter_m;
  // Breakpoints: every tooth reaches the same entry/exit instants modulo T, so one tooth and
  // each slice suffice. Reuse `out` as storage for the sorted instants.
  out.clear();
  auto add = [&](double angle) {
    double t = std::fmod(angle / spindle_rad_per_s, period);
    if (t < 0.0) t += period;
    out.push_back({t, 0.0, false});
  };
  out.push_back({0.0, 0.0, false});
  for (int s = 0; s < slices; ++s) {
    const double z = job.cut.axial_depth_m * (s + 0.5) / slices;
    add(arc.entry_rad + z * lag_per_m);
    add(arc.exit_rad + z * lag_per_m);
  }
  std::sort(out.begin(), out.end(),
            [](const CutSegment& a, const CutSegment& b) { return a.t0_s < b.t0_s; });
  // Drop duplicates (slot milling: exit of one tooth = entry of the next) and near-duplicates.
  const double merge = 1e-10 * period;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (kept > 0 && out[i].t0_s - out[kept - 1].t0_s <= merge) continue;
    if (period - out[i].t0_s <= merge) continue;
    out[kept++] = out[i];
  }
  out.resize(kept);
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].t1_s = i + 1 < out.size() ? out[i + 1].t0_s : period;
    out[i].cutting = any_in_cut(job, arc, 0.5 * (out[i].t0_s + out[i].t1_s));
  }
}

Eigen::Matrix2d mean_directional_matrix(const MillingJob& job, double t0_s, double t1_s) {
  // Gauss-Legendre, 3 points on [-1, 1]: 0 (8/9), +-sqrt(3/5) (5/9).
  const double mid = 0.5 * (t0_s + t1_s);
  const double half = 0.5 * (t1_s - t0_s);
  const double x = std::sqrt(0.6);
  return (8.0 / 9.0 * directional_matrix(job, mid) +
          5.0 / 9.0 * directional_matrix(job, mid - half * x) +
          5.0 / 9.0 * directional_matrix(job, mid + half * x)) *
         0.5;
}

int StepGrid::cutting_steps() const {
  return int(std::count(cutting.begin(), cutting.end(), char(1)));
}

int automatic_cutting_steps(const MillingJob& job, const SdmOptions& options,
                            double cutting_time_s) {
  const double wanted =
      options.steps_per_mode_period * highest_mode_frequency_hz(job) * cutting_time_s;
  // Capped so that absurd inputs (a mode at 1e9 Hz) cannot overflow or exhaust memory.
  constexpr double kMaxSteps = 20000.0;
  return std::max(options.min_cutting_steps, int(std::ceil(std::min(wanted, kMaxSteps))));
}

void build_step_grid(const MillingJob& job, const SdmOptions& options, StepGrid& grid) {
  cut_segments(job, grid.segments);
  const auto& segments = grid.segments;
  double cutting_time = 0.0;
  int cutting_segments = 0;
  for (const auto& s : segments) {
    if (!s.cutting) continue;
    cutting_time += s.t1_s - s.t0_s;
    ++cutting_segments;
  }
  const int free_segments = int(segments.size()) - cutting_segments;
  int budget = 0;
  if (options.steps == 0) {
    budget = automatic_cutting_steps(job, options, cutting_time);
  } else {
    budget = options.steps - free_segments;
  }
  budget = std::max(budget, cutting_segments);

  grid.node_s.clear();
  grid.cutting.clear();
  grid.h_mean.clear();
  grid.node_s.push_back(0.0);
  // Largest-remainder apportionment of `budget` steps to the cutting segments, at least 1 each.
  int assigned = 0;
  double carried = 0.0;
  int seen = 0;
  for (const auto& s : segments) {
    if (!s.cutting) {
      grid.node_s.push_back(s.t1_s);
      grid.cutting.push_back(0);
      grid.h_mean.push_back(Eigen::Matrix2d::Zero());
      continue;
    }
    ++seen;
    int n = 0;
    if (seen == cutting_segments) {
      n = budget - assigned;
    } else {
      carried += budget * (s.t1_s - s.t0_s) / cutting_time;
      n = int(std::lround(carried)) - assigned;
      // Leave at least one step for each remaining cutting segment.
      n = std::min(n, budget - assigned - (cutting_segments - seen));
    }
    n = std::max(n, 1);
    assigned += n;
    const double dt = (s.t1_s - s.t0_s) / n;
    for (int i = 0; i < n; ++i) {
      const double a = s.t0_s + i * dt;
      const double b = i + 1 == n ? s.t1_s : s.t0_s + (i + 1) * dt;
      grid.node_s.push_back(b);
      grid.cutting.push_back(1);
      grid.h_mean.push_back(mean_directional_matrix(job, a, b));
    }
  }
}

}  // namespace redmill::stability
