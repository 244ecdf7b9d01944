#include "stability/time_domain.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace redmill::stability {
namespace {

struct Oscillator {
  Eigen::Vector2d shape;  // in-plane part (u_x, u_y) of the unit shape
  double mass = 0.0;
  double damping = 0.0;
  double stiffness = 0.0;
};

// Modal coordinates with U^T q = p for the initial displacement p: the first mode with an
// in-plane shape and the first one whose shape is independent of it (the first x and y modes of
// a per-direction model, which gives p exactly); with all shapes parallel, the projection on the
// first one.
Eigen::VectorXd initial_modal_displacement(const std::vector<Oscillator>& modes,
                                           const Eigen::Vector2d& p) {
  const int count = static_cast<int>(modes.size());
  Eigen::VectorXd modal = Eigen::VectorXd::Zero(count);
  if (p.isZero() || count == 0) return modal;
  const Eigen::Vector2d& u0 = modes[0].shape;
  for (int r = 1; r < count; ++r) {
    const Eigen::Vector2d& u1 = modes[r].shape;
    const double det = u0.x() * u1.y() - u0.y() * u1.x();
    if (std::abs(det) > 1e-6 * u0.norm() * u1.norm()) {
      modal[0] = (p.x() * u1.y() - p.y() * u1.x()) / det;
      modal[r] = (u0.x() * p.y() - u0.y() * p.x()) / det;
      return modal;
    }
  }
  modal[0] = u0.dot(p) / u0.squaredNorm();
  return modal;
}

}  // namespace

Expected<TimeDomainResult> simulate_regenerative(const MillingJob& job_in,
                                                 const TimeDomainOptions& options) {
  auto checked = validated(job_in);
  if (!checked) return tl::unexpected(checked.error());
  const MillingJob& job = *checked;
  if (options.steps_per_tooth_period < 2) {
    return fail("time_domain.steps_per_tooth_period = " +
                std::to_string(options.steps_per_tooth_period) + ": must be >= 2");
  }
  if (options.tooth_periods < 2) {
    return fail("time_domain.tooth_periods = " + std::to_string(options.tooth_periods) +
                ": must be >= 2");
  }
  // Every mode with its in-plane shape: x modes (1, 0), y modes (0, 1), oriented ones (u_x, u_y);
  // a shape without in-plane part cannot be excited by the cut and is left out.
  const PlanarModes planar = planar_modes(job.modes);
  std::vector<Oscillator> modes;
  for (std::size_t r = 0; r < planar.modes.size(); ++r) {
    const Mode& mode = planar.modes[r];
    const double c =
        2.0 * mode.damping_ratio * std::sqrt(mode.stiffness_n_per_m * mode.modal_mass_kg);
    modes.push_back({planar.shapes.col(static_cast<Eigen::Index>(r)), mode.modal_mass_kg, c,
                     mode.stiffness_n_per_m});
  }
  if (modes.empty()) {
    return fail(job.modes.oriented.empty()
                    ? "modes: the time-domain simulation needs at least one mode"
                    : "modes.oriented: no mode has a shape component in the cutting plane (x, y)");
  }
  const int n = static_cast<int>(modes.size());

  const int k = options.steps_per_tooth_period;
  const double period = tooth_period_s(job);
  const double h = period / k;
  const int steps = k * options.tooth_periods;
  const double ap = job.cut.axial_depth_m;

  TimeDomainResult result;
  result.step_s = h;
  result.tooth_period_s = period;
  result.steps_per_tooth_period = k;
  result.displacement_m.setZero(2, steps + 1);
  result.velocity_m_per_s.setZero(2, steps + 1);

  Eigen::VectorXd q = initial_modal_displacement(modes, options.initial_displacement_m);
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(n);
  // Tool-tip displacement p = U^T q.
  auto physical = [&](const Eigen::VectorXd& modal) {
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    for (int r = 0; r < n; ++r) p += modal[r] * modes[r].shape;
    return p;
  };
  result.displacement_m.col(0) = physical(q);
  result.velocity_m_per_s.col(0) = physical(qd);

  // Delayed position at t_i - T + c h (c in [0, 1]); zero before t = 0.
  auto delayed = [&](int i, double c) -> Eigen::Vector2d {
    const int j = i - k;
    if (j < 0) return Eigen::Vector2d::Zero();
    if (c == 0.0) return result.displacement_m.col(j);
    if (c == 1.0) return result.displacement_m.col(j + 1);
    const double s = c;
    const double s2 = s * s;
    const double s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * result.displacement_m.col(j) +
           (s3 - 2 * s2 + s) * h * result.velocity_m_per_s.col(j) +
           (-2 * s3 + 3 * s2) * result.displacement_m.col(j + 1) +
           (s3 - s2) * h * result.velocity_m_per_s.col(j + 1);
  };
  const double inset = 1e-9 * h;
  auto derivative = [&](double t, const Eigen::Vector2d& past, const Eigen::VectorXd& qs,
                        const Eigen::VectorXd& qds, Eigen::VectorXd& dq, Eigen::VectorXd& dqd) {
    const Eigen::Vector2d p = physical(qs);
    Eigen::Vector2d force = -ap * directional_matrix(job, t) * (p - past);
    if (options.stationary_force) force += stationary_force(job, t);
    for (int r = 0; r < n; ++r) {
      dq[r] = qds[r];
      // Modal force u_r^T F.
      const double modal_force = modes[r].shape.dot(force);
      dqd[r] =
          (modal_force - modes[r].damping * qds[r] - modes[r].stiffness * qs[r]) / modes[r].mass;
    }
  };

  Eigen::VectorXd k1q(n), k1v(n), k2q(n), k2v(n), k3q(n), k3v(n), k4q(n), k4v(n), tq(n), tv(n);
  double deviation = 0.0;
  double largest = 0.0;  // largest |x| so far
  std::vector<double> largest_at;
  for (int i = 0; i < steps; ++i) {
    const double t = i * h;
    const Eigen::Vector2d d0 = delayed(i, 0.0);
    const Eigen::Vector2d dh = delayed(i, 0.5);
    const Eigen::Vector2d d1 = delayed(i, 1.0);
    derivative(t + inset, d0, q, qd, k1q, k1v);
    tq = q + 0.5 * h * k1q;
    tv = qd + 0.5 * h * k1v;
    derivative(t + 0.5 * h, dh, tq, tv, k2q, k2v);
    tq = q + 0.5 * h * k2q;
    tv = qd + 0.5 * h * k2v;
    derivative(t + 0.5 * h, dh, tq, tv, k3q, k3v);
    tq = q + h * k3q;
    tv = qd + h * k3v;
    derivative(t + h - inset, d1, tq, tv, k4q, k4v);
    q += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
    qd += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    result.displacement_m.col(i + 1) = physical(q);
    result.velocity_m_per_s.col(i + 1) = physical(qd);

    largest = std::max(largest, result.displacement_m.col(i + 1).norm());
    if (i + 1 > k) {
      deviation = std::max(
          deviation,
          (result.displacement_m.col(i + 1) - result.displacement_m.col(i + 1 - k)).norm());
    }
    if ((i + 1) % k == 0) {
      const int period_index = (i + 1) / k;
      if (period_index >= 2) {
        result.period_deviation_m.push_back(deviation);
        largest_at.push_back(largest);
      }
      deviation = 0.0;
      if (!report(options.progress,
                  {"time-domain simulation", static_cast<std::size_t>(period_index),
                   static_cast<std::size_t>(options.tooth_periods)})) {
        result.cancelled = true;
        break;
      }
    }
  }

  // Growth: over the last `growth_window` periods before the deviation sank into the rounding
  // floor (a decaying run reaches ~1e-16 of the motion and then stays there).
  const auto& dev = result.period_deviation_m;
  int end = static_cast<int>(dev.size()) - 1;
  for (int i = 0; i < static_cast<int>(dev.size()); ++i) {
    if (!(dev[i] > 1e-11 * largest_at[i]) || !std::isfinite(dev[i])) {
      end = i - 1;
      break;
    }
  }
  const int window = std::min(std::max(1, options.growth_window), end);
  if (window >= 1 && dev[end] > 0.0 && dev[end - window] > 0.0) {
    result.growth_per_period = std::pow(dev[end] / dev[end - window], 1.0 / window);
  }
  result.grows = result.growth_per_period > 1.0;
  return result;
}

}  // namespace redmill::stability
