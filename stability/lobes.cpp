#include "stability/lobes.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <thread>

#include <Eigen/Dense>

#include "modal/constants.hpp"
#include "stability/internal/sdm_grid.hpp"

namespace redmill::stability {
namespace {
std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

// The natural frequency of the mode with the largest peak compliance 1 / (2 zeta k).
double dominant_mode_hz(const MillingJob& job) {
  double best = -1.0;
  double f = 0.0;
  for (const auto& m : planar_modes(job.modes).modes) {
    const double c = 1.0 / (2.0 * m.damping_ratio * m.stiffness_n_per_m);
    if (c > best) {
      best = c;
      f = m.natural_frequency_hz;
    }
  }
  return f;
}

// Chatter frequency of multiplier mu: (+-arg(mu) / 2 pi + j) / T nearest to the dominant mode.
double chatter_frequency(std::complex<double> mu, double period_s, double mode_hz) {
  const double theta = std::abs(std::arg(mu)) / kTwoPi;  // in [0, 1/2]
  const double x = mode_hz * period_s;                   // mode frequency in units of 1/T
  double best = std::numeric_limits<double>::infinity();
  double f = 0.0;
  for (double sign : {1.0, -1.0}) {
    const double j = std::round(x - sign * theta);
    for (double jj : {j - 1, j, j + 1}) {
      const double c = jj + sign * theta;
      if (c < 0) continue;
      if (std::abs(c - x) < best) {
        best = std::abs(c - x);
        f = c / period_s;
      }
    }
  }
  return f;
}

Bifurcation classify(std::complex<double> mu) {
  if (std::abs(mu.imag()) > 1e-9 * std::abs(mu)) return Bifurcation::kHopf;
  return mu.real() < 0.0 ? Bifurcation::kPeriodDoubling : Bifurcation::kFold;
}

// Depth search at one spindle speed; `job` is a validated working copy whose depth is changed.
class DepthSearch {
 public:
  DepthSearch(MillingJob& job, const LobeOptions& lo, SdmWorkspace& workspace, LobePoint& point,
              int& max_steps)
      : job_(job), lo_(lo), workspace_(workspace), point_(point), max_steps_(max_steps) {}

  double rho_minus_one(double depth, const SdmOptions& so) {
    job_.cut.axial_depth_m = depth;
    last_ = sdm_stability_unchecked(job_, so, workspace_);
    max_steps_ = std::max(max_steps_, last_.steps);
    point_.steps = std::max(point_.steps, last_.steps);
    ++point_.evaluations;
    return last_.spectral_radius - 1.0;
  }

  // Coarse upward scan from 0: the first unstable depth brackets the lowest unstable one.
  bool scan(const SdmOptions& so) {
    a_lo_ = 0.0;
    f_lo_ = rho_minus_one(0.0, so);
    const double step = lo_.depth_max_m / lo_.depth_scan_points;
    for (int j = 1; j <= lo_.depth_scan_points; ++j) {
      const double a = j == lo_.depth_scan_points ? lo_.depth_max_m : j * step;
      const double f = rho_minus_one(a, so);
      if (f >= 0.0) {
        a_hi_ = a;
        f_hi_ = f;
        mu_hi_ = last_.critical_multiplier;
        return true;
      }
      a_lo_ = a;
      f_lo_ = f;
    }
    return false;
  }

  // Bracket around a previous estimate, widening until stable below and unstable above.
  bool bracket_near(double guess, double spread, const SdmOptions& so) {
    double width = spread;
    double lo = guess * (1.0 - width);
    double f_lo = rho_minus_one(lo, so);
    bool have_hi = false;
    double hi = 0.0;
    double f_hi = 0.0;
    while (f_lo >= 0.0 && lo > 0.0) {
      hi = lo;
      f_hi = f_lo;
      mu_hi_ = last_.critical_multiplier;
      have_hi = true;
      width *= 2.0;
      lo = width >= 0.9 ? 0.0 : guess * (1.0 - width);
      f_lo = rho_minus_one(lo, so);  // rho(0) < 1: the free vibration decays
    }
    if (!have_hi) {
      width = spread;
      hi = std::min(guess * (1.0 + width), lo_.depth_max_m);
      f_hi = rho_minus_one(hi, so);
      while (f_hi < 0.0) {
        if (hi >= lo_.depth_max_m) return false;
        lo = hi;
        f_lo = f_hi;
        width *= 2.0;
        hi = std::min(guess * (1.0 + width), lo_.depth_max_m);
        f_hi = rho_minus_one(hi, so);
      }
      mu_hi_ = last_.critical_multiplier;
    }
    a_lo_ = lo;
    f_lo_ = f_lo;
    a_hi_ = hi;
    f_hi_ = f_hi;
    return true;
  }

  // Illinois regula falsi with a bisection safeguard on rho(a) - 1; returns the midpoint.
  double refine(const SdmOptions& so) {
    int side = 0;
    while (a_hi_ - a_lo_ > lo_.depth_tolerance * a_hi_) {
      const double width = a_hi_ - a_lo_;
      double a = a_hi_ - f_hi_ * (a_hi_ - a_lo_) / (f_hi_ - f_lo_);
      if (!(a > a_lo_ + 0.02 * width && a < a_hi_ - 0.02 * width)) a = 0.5 * (a_lo_ + a_hi_);
      const double f = rho_minus_one(a, so);
      if (f >= 0.0) {
        a_hi_ = a;
        f_hi_ = f;
        mu_hi_ = last_.critical_multiplier;
        if (side == 1) f_lo_ *= 0.5;
        side = 1;
      } else {
        a_lo_ = a;
        f_lo_ = f;
        if (side == -1) f_hi_ *= 0.5;
        side = -1;
      }
    }
    return 0.5 * (a_lo_ + a_hi_);
  }

  std::complex<double> critical_multiplier() const { return mu_hi_; }
  int cutting_steps() const { return last_.cutting_steps; }

 private:
  MillingJob& job_;
  const LobeOptions& lo_;
  SdmWorkspace& workspace_;
  LobePoint& point_;
  int& max_steps_;
  SdmResult last_;
  double a_lo_ = 0.0, f_lo_ = 0.0, a_hi_ = 0.0, f_hi_ = 0.0;
  std::complex<double> mu_hi_{0.0, 0.0};
};

LobePoint search_depth(MillingJob& job, const LobeOptions& lo, const SdmOptions& so,
                       SdmWorkspace& workspace, int& max_steps) {
  LobePoint point;
  point.spindle_rpm = job.cut.spindle_rpm;
  DepthSearch search(job, lo, workspace, point, max_steps);
  if (!search.scan(so)) {
    point.depth_limit_m = lo.depth_max_m;
    point.unstable_found = false;
    point.bifurcation = Bifurcation::kNone;
    return point;
  }
  double depth = search.refine(so);
  std::complex<double> mu = search.critical_multiplier();
  if (so.steps == 0) {
    // Automatic discretization: double the steps until two levels agree.
    point.converged = false;
    double previous = depth;
    int previous_steps = search.cutting_steps();
    double spread = 0.05;
    SdmOptions level = so;
    for (int r = 1; r <= lo.max_refinements; ++r) {
      level.steps_per_mode_period *= 2.0;
      level.min_cutting_steps *= 2;
      if (!search.bracket_near(previous, spread, level)) break;  // stable to depth_max here
      const double current = search.refine(level);
      const int steps = search.cutting_steps();
      point.refinements = r;
      mu = search.critical_multiplier();
      const double ratio = double(steps) / std::max(1, previous_steps);
      const double change = current - previous;
      depth = ratio > 1.0 ? current + change / (ratio * ratio - 1.0) : current;
      if (std::abs(change) <= 3.0 * lo.accuracy * current) {
        point.converged = true;
        break;
      }
      spread = std::min(0.5, std::max(0.02, 2.0 * std::abs(change) / current));
      previous = current;
      previous_steps = steps;
    }
  }
  point.depth_limit_m = std::min(depth, lo.depth_max_m);
  point.unstable_found = true;
  point.critical_multiplier = mu;
  point.bifurcation = classify(mu);
  point.chatter_frequency_hz = chatter_frequency(mu, tooth_period_s(job), dominant_mode_hz(job));
  return point;
}

void add_zero_order(const MillingJob& job, LobePoint& point) {
  auto zoa = zero_order_depth_limit(job);
  if (zoa && zoa->found) {
    point.zero_order_depth_m = zoa->depth_limit_m;
    point.zero_order_chatter_hz = zoa->chatter_frequency_hz;
  } else {
    point.zero_order_depth_m = std::numeric_limits<double>::quiet_NaN();
    point.zero_order_chatter_hz = std::numeric_limits<double>::quiet_NaN();
  }
}

// The first level of the depth search (automatic discretization: search_density of the point
// density; explicit steps are used as given).
SdmOptions search_level(const LobeOptions& lo, const SdmOptions& so) {
  SdmOptions level = so;
  if (so.steps == 0) {
    level.steps_per_mode_period = so.steps_per_mode_period * lo.search_density;
    level.min_cutting_steps =
        std::max(1, int(std::lround(so.min_cutting_steps * lo.search_density)));
  }
  return level;
}

Expected<MillingJob> prepared(const MillingJob& job, const LobeOptions& lo, const SdmOptions& so) {
  if (auto ok = check(lo); !ok) return tl::unexpected(ok.error());
  if (auto ok = check(so); !ok) return tl::unexpected(ok.error());
  auto checked = validated(job);
  if (!checked) return tl::unexpected(checked.error());
  if (planar_modes(checked->modes).modes.empty()) {
    return fail("modes: no mode in x or y (a rigid tool has no stability limit)");
  }
  return checked;
}

}  // namespace

const char* to_string(Bifurcation kind) {
  switch (kind) {
    case Bifurcation::kNone:
      return "none";
    case Bifurcation::kHopf:
      return "hopf";
    case Bifurcation::kPeriodDoubling:
      return "period_doubling";
    case Bifurcation::kFold:
      return "fold";
  }
  return "none";
}

Expected<void> check(const LobeOptions& o) {
  if (!(o.rpm_min > 0.0) || !std::isfinite(o.rpm_min)) {
    return fail("lobes.rpm_min = " + number(o.rpm_min) + ": must be positive");
  }
  if (!(o.rpm_max >= o.rpm_min) || !std::isfinite(o.rpm_max)) {
    return fail("lobes.rpm_max = " + number(o.rpm_max) +
                ": must be >= lobes.rpm_min = " + number(o.rpm_min));
  }
  if (o.rpm_points < 1 || o.rpm_points > 10000000) {
    return fail("lobes.rpm_points = " + std::to_string(o.rpm_points) + ": must be >= 1");
  }
  if (!(o.depth_max_m > 0.0) || !std::isfinite(o.depth_max_m)) {
    return fail("lobes.depth_max_mm = " + number(o.depth_max_m * 1e3) + ": must be positive");
  }
  if (o.depth_scan_points < 1 || o.depth_scan_points > 100000) {
    return fail("lobes.depth_scan_points = " + std::to_string(o.depth_scan_points) +
                ": must be >= 1");
  }
  if (!(o.depth_tolerance > 1e-12 && o.depth_tolerance < 0.5)) {
    return fail("lobes.depth_tolerance = " + number(o.depth_tolerance) +
                ": must lie in (1e-12, 0.5)");
  }
  if (!(o.accuracy > 0.0 && o.accuracy < 0.5)) {
    return fail("lobes.accuracy = " + number(o.accuracy) + ": must lie in (0, 0.5)");
  }
  if (o.max_refinements < 0 || o.max_refinements > 8) {
    return fail("lobes.max_refinements = " + std::to_string(o.max_refinements) +
                ": must lie in [0, 8]");
  }
  if (!(o.search_density > 0.0 && o.search_density <= 1.0)) {
    return fail("lobes.search_density = " + number(o.search_density) + ": must lie in (0, 1]");
  }
  if (o.threads < 0 || o.threads > 4096) {
    return fail("lobes.threads = " + std::to_string(o.threads) + ": must be >= 0 (0 = all cores)");
  }
  return {};
}

Expected<LobePoint> critical_depth(const MillingJob& job, const LobeOptions& lobe_options,
                                   const SdmOptions& sdm_options) {
  auto checked = prepared(job, lobe_options, sdm_options);
  if (!checked) return tl::unexpected(checked.error());
  MillingJob work = *checked;
  SdmWorkspace workspace;
  int max_steps = 0;
  LobePoint point = search_depth(work, lobe_options, search_level(lobe_options, sdm_options),
                                 workspace, max_steps);
  if (lobe_options.zero_order) add_zero_order(*checked, point);
  return point;
}

Expected<LobeResult> stability_lobes(const MillingJob& job, const LobeOptions& lobe_options,
                                     const SdmOptions& sdm_options,
                                     const ProgressCallback& progress) {
  auto checked = prepared(job, lobe_options, sdm_options);
  if (!checked) return tl::unexpected(checked.error());
  const int count = lobe_options.rpm_points;
  LobeResult result;
  result.points.resize(count);
  {
    SdmResult probe;
    probe.order = sdm_options.order;
    probe.eigen_solver = sdm_options.eigen_solver;
    result.method = probe.method();
  }
  int threads = lobe_options.threads;
  if (threads == 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, count);
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::atomic<bool> stop{false};
  std::mutex progress_mutex;
  std::vector<int> steps(threads, 0);
  const SdmOptions search = search_level(lobe_options, sdm_options);
  auto worker = [&](int id) {
    MillingJob work = *checked;
    SdmWorkspace workspace;
    while (!stop.load()) {
      const int i = next.fetch_add(1);
      if (i >= count) break;
      const double rpm = count == 1
                             ? lobe_options.rpm_min
                             : lobe_options.rpm_min +
                                   (lobe_options.rpm_max - lobe_options.rpm_min) * i / (count - 1);
      work.cut.spindle_rpm = rpm;
      LobePoint point = search_depth(work, lobe_options, search, workspace, steps[id]);
      if (lobe_options.zero_order) add_zero_order(work, point);
      result.points[i] = point;
      const int finished = done.fetch_add(1) + 1;
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        if (!report(progress, {"lobes", std::size_t(finished), std::size_t(count)})) {
          stop.store(true);
        }
      }
    }
  };
  if (threads <= 1) {
    worker(0);
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker, t);
    for (auto& t : pool) t.join();
  }
  result.cancelled = stop.load();
  result.max_steps = *std::max_element(steps.begin(), steps.end());
  return result;
}

Eigen::Matrix2d average_directional_matrix(const MillingJob& job) {
  std::vector<CutSegment> segments;
  cut_segments(job, segments);
  Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
  const double period = tooth_period_s(job);
  for (const auto& s : segments) {
    if (!s.cutting) continue;
    // 8 sub-intervals of 3-point Gauss per smooth segment.
    const int pieces = 8;
    const double dt = (s.t1_s - s.t0_s) / pieces;
    for (int p = 0; p < pieces; ++p) {
      sum += mean_directional_matrix(job, s.t0_s + p * dt, s.t0_s + (p + 1) * dt) * dt;
    }
  }
  return sum / period;
}

namespace {

// The zero-order search over chatter frequencies in [w_lo, w_hi] (rad/s) with the in-plane
// receptance matrix `receptance(w)` over the flexible directions `dirs` (job: prepared, helix 0).
template <class Receptance>
ZeroOrderResult zero_order_search(const MillingJob& job, const std::vector<int>& dirs, double w_lo,
                                  double w_hi, const Receptance& receptance) {
  const Eigen::Matrix2d h0 = average_directional_matrix(job);
  const int d = int(dirs.size());
  const double period = tooth_period_s(job);
  using C = std::complex<double>;
  // r_b(w) = (-1 / lambda_b) / (1 - e^{-i w T}); a_p = r when it is real and positive.
  auto branch = [&](double w, int b) {
    const Eigen::Matrix2cd g = receptance(w);
    Eigen::Matrix2cd gh = Eigen::Matrix2cd::Zero();
    for (int i = 0; i < d; ++i) {
      for (int j = 0; j < d; ++j) {
        for (int k = 0; k < d; ++k) gh(i, j) += g(dirs[i], dirs[k]) * h0(dirs[k], dirs[j]);
      }
    }
    C lambda;
    if (d == 1) {
      lambda = gh(0, 0);
    } else {
      const C tr = gh(0, 0) + gh(1, 1);
      const C det = gh(0, 0) * gh(1, 1) - gh(0, 1) * gh(1, 0);
      const C disc = std::sqrt(tr * tr - 4.0 * det);
      const C l1 = 0.5 * (tr + disc);
      const C l2 = 0.5 * (tr - disc);
      // Order the branches by real part so that each is continuous away from crossings.
      lambda = (b == 0) == (l1.real() <= l2.real()) ? l1 : l2;
    }
    if (std::abs(lambda) == 0.0) return C(std::numeric_limits<double>::infinity(), 0.0);
    return (-1.0 / lambda) / (1.0 - std::exp(C(0.0, -w * period)));
  };
  const double dw = std::min((w_hi - w_lo) / 4000.0, kTwoPi / (20.0 * period));
  const int points = int(std::min(2.0e6, std::ceil((w_hi - w_lo) / dw)));
  ZeroOrderResult best;
  for (int b = 0; b < d; ++b) {
    C prev = branch(w_lo, b);
    double w_prev = w_lo;
    for (int i = 1; i <= points; ++i) {
      const double w = w_lo + (w_hi - w_lo) * i / points;
      const C cur = branch(w, b);
      if (std::isfinite(prev.imag()) && std::isfinite(cur.imag()) &&
          (prev.imag() < 0.0) != (cur.imag() < 0.0)) {
        double a = w_prev;
        double c = w;
        double fa = prev.imag();
        C r = cur;
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (a + c);
          r = branch(mid, b);
          if ((r.imag() < 0.0) == (fa < 0.0)) {
            a = mid;
            fa = r.imag();
          } else {
            c = mid;
          }
        }
        r = branch(0.5 * (a + c), b);
        if (std::abs(r.imag()) <= 1e-6 * std::abs(r) && r.real() > 0.0 &&
            (!best.found || r.real() < best.depth_limit_m)) {
          best.found = true;
          best.depth_limit_m = r.real();
          best.chatter_frequency_hz = 0.5 * (a + c) / kTwoPi;
        }
      }
      prev = cur;
      w_prev = w;
    }
  }
  return best;
}

// The job without modes, validated, helix and slices off (the zero-order solution averages over
// the flute).
Expected<MillingJob> zero_order_job(const MillingJob& job_in, bool keep_modes) {
  MillingJob stripped = job_in;
  if (!keep_modes) stripped.modes = {};
  auto checked = validated(stripped);
  if (!checked) return tl::unexpected(checked.error());
  checked->tool.helix_rad = 0.0;
  checked->axial_slices = 1;
  return checked;
}

// The band of a receptance's grid above 0 Hz, as [lo, hi] in Hz.
std::pair<double, double> positive_band(const Frf& frf) {
  const auto n = frf.f_hz.size();
  const double lo = frf.f_hz[0] > 0.0 ? frf.f_hz[0] : (n > 1 ? frf.f_hz[1] : 0.0);
  return {lo, frf.f_hz[n - 1]};
}

}  // namespace

Expected<ZeroOrderResult> zero_order_depth_limit(const MillingJob& job_in) {
  auto job = zero_order_job(job_in, true);
  if (!job) return tl::unexpected(job.error());
  const PlanarModes planar = planar_modes(job->modes);
  if (planar.modes.empty()) {
    return fail("modes: no mode in x or y (a rigid tool has no stability limit)");
  }
  double f_min = std::numeric_limits<double>::infinity();
  double f_max = 0.0;
  for (const auto& m : planar.modes) {
    f_min = std::min(f_min, m.natural_frequency_hz);
    f_max = std::max(f_max, m.natural_frequency_hz);
  }
  return zero_order_search(*job, planar.flexible_directions(), kTwoPi * 0.2 * f_min,
                           kTwoPi * 3.0 * f_max,
                           [&](double w) { return planar_receptance(planar, w); });
}

Expected<ZeroOrderResult> zero_order_depth_limit(const MillingJob& job_in,
                                                 const SampledToolTipFrf& frf) {
  auto job = zero_order_job(job_in, false);
  if (!job) return tl::unexpected(job.error());
  std::vector<int> dirs;
  double lo = 0.0;
  double hi = std::numeric_limits<double>::infinity();
  // Cross FRFs (one stands for both, reciprocity) couple x and y: the full 2 x 2 matrix.
  const Frf& xy = frf.xy.f_hz.size() > 0 ? frf.xy : frf.yx;
  const Frf& yx = frf.yx.f_hz.size() > 0 ? frf.yx : frf.xy;
  const std::pair<const Frf*, const char*> given[4] = {
      {&frf.xx, "frf.xx"}, {&frf.yy, "frf.yy"}, {&frf.xy, "frf.xy"}, {&frf.yx, "frf.yx"}};
  for (int d = 0; d < 4; ++d) {
    const Frf& h = *given[d].first;
    const std::string name = given[d].second;
    if (h.f_hz.size() == 0) continue;
    if (h.form != FrfForm::kReceptance) {
      return fail(name + ": the FRF is " + std::string(to_string(h.form)) +
                  ", the zero-order solution needs a receptance");
    }
    if (h.f_hz.size() < 2 || h.values.size() != h.f_hz.size()) {
      return fail(name + ": needs at least 2 frequencies, one value each");
    }
    const auto [l, u] = positive_band(h);
    lo = std::max(lo, l);
    hi = std::min(hi, u);
    if (d < 2) dirs.push_back(d);
  }
  if (dirs.empty()) return fail("frf: no FRF in x or y (a rigid tool has no stability limit)");
  if (frf.has_cross_terms() && dirs.size() < 2) {
    return fail("frf.xy: cross FRFs need both driving-point FRFs (xx and yy)");
  }
  if (!(hi > lo)) return fail("frf: the FRFs share no frequency band above 0 Hz");
  return zero_order_search(*job, dirs, kTwoPi * lo, kTwoPi * hi, [&](double w) {
    Eigen::Matrix2cd g = Eigen::Matrix2cd::Zero();
    for (int d : dirs) g(d, d) = interpolate_receptance(d == 0 ? frf.xx : frf.yy, w / kTwoPi);
    if (frf.has_cross_terms()) {
      g(0, 1) = interpolate_receptance(xy, w / kTwoPi);
      g(1, 0) = interpolate_receptance(yx, w / kTwoPi);
    }
    return g;
  });
}

Expected<LobeResult> zero_order_lobes(const MillingJob& job, const LobeOptions& options,
                                      const SampledToolTipFrf& frf) {
  if (auto ok = check(options); !ok) return tl::unexpected(ok.error());
  LobeResult result;
  result.method = "zero-order-frf";
  for (int i = 0; i < options.rpm_points; ++i) {
    MillingJob at = job;
    at.cut.spindle_rpm =
        options.rpm_points == 1
            ? options.rpm_min
            : options.rpm_min + (options.rpm_max - options.rpm_min) * i / (options.rpm_points - 1);
    auto z = zero_order_depth_limit(at, frf);
    if (!z) return tl::unexpected(z.error());
    LobePoint p;
    p.spindle_rpm = at.cut.spindle_rpm;
    p.unstable_found = z->found && z->depth_limit_m <= options.depth_max_m;
    p.zero_order_depth_m = p.unstable_found ? z->depth_limit_m : options.depth_max_m;
    p.zero_order_chatter_hz = z->found ? z->chatter_frequency_hz : 0.0;
    p.depth_limit_m = p.zero_order_depth_m;
    p.chatter_frequency_hz = p.zero_order_chatter_hz;
    p.steps = 0;
    result.points.push_back(p);
  }
  return result;
}

}  // namespace redmill::stability
