#pragma once
// Time-domain simulation of the regenerative milling equation from rest (a cross-check of the
// forced response and of the stability verdict):
//   M x'' + C x' + K x = -a_p H(t) [x(t) - x(t - T)] + f0(t),   x(t) = 0 for t <= 0,
// with H and f0 of milling_model.hpp and the job's modes by modal superposition: one 1-DOF
// oscillator per mode, m_r q_r'' + c_r q_r' + k_r q_r = u_r^T F, tool tip p = sum_r u_r q_r, with
// u_r the in-plane part (u_x, u_y) of the mode's unit shape (PlanarModes of milling_model.hpp:
// x modes (1, 0), y modes (0, 1), oriented modes their shape; a shape with no in-plane part is
// left out, a direction no mode moves in is rigid). Classical 4th-order
// Runge-Kutta with a step T / steps; the delayed position at the half step comes from the cubic
// Hermite interpolant of the stored positions and velocities one period earlier (4th order too).
// H and f0 are evaluated just inside each step, so a tooth entry or exit that falls on a step
// node (slot with an even number of steps, for instance) does not degrade the order.
//
// A stable cut converges to the periodic forced response; an unstable one grows: the deviation
// from periodicity max_t |x(t) - x(t - T)| over successive tooth periods shrinks or grows by about
// the spectral radius of the Floquet map per period.
#include <vector>

#include <Eigen/Core>

#include "modal/error.hpp"
#include "modal/progress.hpp"
#include "stability/milling_model.hpp"

namespace redmill::stability {

struct TimeDomainOptions {
  int steps_per_tooth_period = 256;  // >= 2
  int tooth_periods = 200;           // simulated length, >= 2
  bool stationary_force = true;      // false: no f0 (only initial_displacement_m excites)
  // Initial tool-tip displacement (m) at t = 0 (history before t = 0 stays 0): a disturbance for
  // free-response runs. It is put into the first mode and the first mode whose shape is
  // independent of it (the first x and y modes of a per-direction model); with all shapes
  // parallel, only its component along them is kept.
  Eigen::Vector2d initial_displacement_m = Eigen::Vector2d::Zero();
  // Tooth periods at the end over which the growth factor is averaged.
  int growth_window = 10;
  ProgressCallback progress;
};

struct TimeDomainResult {
  double step_s = 0.0;
  double tooth_period_s = 0.0;
  int steps_per_tooth_period = 0;
  // Tool-tip displacement and velocity at t_i = i step_s, i = 0 .. steps in all.
  Eigen::Matrix2Xd displacement_m;
  Eigen::Matrix2Xd velocity_m_per_s;
  // For tooth period n = 1, 2, ...: max over the period of |x(t) - x(t - T)| (m).
  std::vector<double> period_deviation_m;
  // Geometric mean of period_deviation[n] / period_deviation[n - 1] over the last
  // `growth_window` periods before the deviation reached the rounding floor (1e-11 of the
  // largest displacement so far): about the spectral radius once the transient has settled.
  double growth_per_period = 0.0;
  bool grows = false;  // growth_per_period > 1: chatter
  bool cancelled = false;
};

// The job is validated first (errors name the key); it needs at least one mode.
Expected<TimeDomainResult> simulate_regenerative(const MillingJob& job,
                                                 const TimeDomainOptions& options = {});

}  // namespace redmill::stability
