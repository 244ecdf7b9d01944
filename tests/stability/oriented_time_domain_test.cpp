// The time-domain simulation with oriented modes (modal superposition with the shapes): rotation
// invariance, the diagonal special case, the stability verdict against the SDM across a lobe, and
// the settled motion against the frequency-domain forced response of a coupled model.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "modal/modal_model.hpp"
#include "stability/forced_response.hpp"
#include "stability/sdm.hpp"
#include "stability/time_domain.hpp"
#include "tests/stability/stability_fixtures.hpp"

namespace redmill::stability {
namespace {

using testing::coupled_cut;
using testing::coupled_model;
using testing::stiffness_mode;
using testing::with_model;

constexpr double kPi = std::numbers::pi;

double largest(const Eigen::Matrix2Xd& m) { return m.cwiseAbs().maxCoeff(); }

TimeDomainResult simulate(const MillingJob& job, const TimeDomainOptions& options) {
  auto run = simulate_regenerative(job, options);
  EXPECT_TRUE(run) << run.error().message;
  return run ? *run : TimeDomainResult{};
}

double spectral_radius(const MillingJob& job, double depth_m) {
  MillingJob j = job;
  j.cut.axial_depth_m = depth_m;
  SdmOptions o;
  o.steps = 200;
  auto r = sdm_stability(j, o);
  EXPECT_TRUE(r) << r.error().message;
  return r ? r->spectral_radius : 0.0;
}

// The base-frame model turned by theta about z together with the feed: the cut sees the same
// model, so the same motion in the cutting frame (x feed, y normal), for any theta.
TEST(OrientedTimeDomain, RotatingModelAndFeedTogetherGivesTheSameMotion) {
  const MillingJob cut = coupled_cut(1.0e-3);
  const ModalModel base = coupled_model();
  TimeDomainOptions options;
  options.steps_per_tooth_period = 128;
  options.tooth_periods = 30;
  const TimeDomainResult reference = simulate(
      with_model(cut, in_milling_frame(base, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY())),
      options);
  const double scale = largest(reference.displacement_m);
  ASSERT_GT(scale, 0.0);
  for (const double theta_deg : {17.0, 90.0, 143.0, -61.0}) {
    SCOPED_TRACE(theta_deg);
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(theta_deg * kPi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const ModalModel turned = rotated(base, turn, "base");
    const TimeDomainResult run =
        simulate(with_model(cut, in_milling_frame(turned, turn * Eigen::Vector3d::UnitX(),
                                                  turn * Eigen::Vector3d::UnitY())),
                 options);
    EXPECT_LT(largest(run.displacement_m - reference.displacement_m), 1e-10 * scale);
  }
  // Fed along another direction, the same model is another cut (the test can fail).
  const Eigen::Vector3d feed(std::cos(0.7), std::sin(0.7), 0.0);
  const TimeDomainResult other = simulate(
      with_model(cut, in_milling_frame(base, feed, Eigen::Vector3d::UnitZ().cross(feed))), options);
  EXPECT_GT(largest(other.displacement_m - reference.displacement_m), 0.05 * scale);
}

// Shapes along x and y are the per-direction model: the same motion to the last bits, also for
// a free response from an initial displacement.
TEST(OrientedTimeDomain, AxisShapesReproduceTheDiagonalModel) {
  MillingJob diagonal = coupled_cut(1.2e-3);
  diagonal.modes.x = {stiffness_mode(922.0, 0.011, 1.34e6)};
  diagonal.modes.y = {stiffness_mode(1100.0, 0.015, 2.0e6), stiffness_mode(1900.0, 0.02, 6.0e6)};
  diagonal = *validated(diagonal);
  const MillingJob oriented = testing::with_modes_as_shapes(diagonal);
  for (const bool forced : {true, false}) {
    SCOPED_TRACE(forced);
    TimeDomainOptions options;
    options.tooth_periods = 40;
    options.stationary_force = forced;
    if (!forced) options.initial_displacement_m = {2e-6, -1e-6};
    const TimeDomainResult a = simulate(diagonal, options);
    const TimeDomainResult b = simulate(oriented, options);
    ASSERT_EQ(a.displacement_m.cols(), b.displacement_m.cols());
    EXPECT_LE(largest(a.displacement_m - b.displacement_m), 1e-14 * largest(a.displacement_m));
    EXPECT_LE(largest(a.velocity_m_per_s - b.velocity_m_per_s),
              1e-14 * largest(a.velocity_m_per_s));
    EXPECT_EQ(a.growth_per_period, b.growth_per_period);
    if (!forced) {
      EXPECT_EQ(b.displacement_m.col(0), Eigen::Vector2d(2e-6, -1e-6));
    }
  }
}

// The coupled model on both sides of its stability limit at 11 000 rpm (found by bisection on
// the SDM's spectral radius): the time-domain growth per period is the Floquet spectral radius
// and the verdicts agree.
TEST(OrientedTimeDomain, VerdictAgreesWithSdmOnBothSidesOfTheLimit) {
  const MillingJob job = with_model(coupled_cut(0.0), coupled_model());
  double stable = 0.1e-3, unstable = 10e-3;
  ASSERT_LT(spectral_radius(job, stable), 1.0);
  ASSERT_GT(spectral_radius(job, unstable), 1.0);
  while (unstable - stable > 1e-3 * stable) {
    const double mid = 0.5 * (stable + unstable);
    (spectral_radius(job, mid) < 1.0 ? stable : unstable) = mid;
  }
  for (const double factor : {0.85, 1.15}) {
    SCOPED_TRACE(factor);
    MillingJob cut = job;
    cut.cut.axial_depth_m = factor * stable;
    const double rho = spectral_radius(job, cut.cut.axial_depth_m);
    TimeDomainOptions options;
    options.tooth_periods = 100;
    options.growth_window = 20;
    const TimeDomainResult run = simulate(cut, options);
    EXPECT_NEAR(run.growth_per_period, rho, 0.01 * rho);
    EXPECT_EQ(run.grows, rho > 1.0);
  }
}

// A stable coupled cut from rest settles on the periodic forced response X_k = G(k w) F_k of the
// full in-plane receptance matrix.
TEST(OrientedTimeDomain, SettledMotionIsTheCoupledForcedResponse) {
  const MillingJob job = with_model(coupled_cut(0.3e-3), coupled_model());
  TimeDomainOptions options;
  options.tooth_periods = 150;
  // The force jump at the entry costs RK4 an order (2e-7 here, 1.3e-5 at 256 steps).
  options.steps_per_tooth_period = 1024;
  const TimeDomainResult run = simulate(job, options);
  EXPECT_FALSE(run.grows);
  // Down milling enters at full chip thickness: the force jumps, its harmonics fall as 1/k, so
  // many are kept.
  ForcedResponseOptions harmonics;
  harmonics.samples_per_tooth_period = 4096;
  auto ss = forced_response(job, harmonics);
  ASSERT_TRUE(ss) << ss.error().message;
  const int last = static_cast<int>(run.displacement_m.cols()) - 1;
  double worst = 0.0;
  for (int i = last - options.steps_per_tooth_period; i <= last; ++i) {
    worst =
        std::max(worst, (run.displacement_m.col(i) - ss->displacement_at(i * run.step_s)).norm());
  }
  const double scale = largest(ss->displacement_m);
  EXPECT_LT(worst, 1e-6 * scale) << "scale " << scale;
  // The coupling matters: the modes on the axes settle elsewhere.
  MillingJob axes = coupled_cut(0.3e-3);
  axes.modes.x = {job.modes.oriented[0].mode};
  axes.modes.y = {job.modes.oriented[1].mode};
  auto diagonal = forced_response(axes);
  ASSERT_TRUE(diagonal);
  // Compared at the simulation's times: the two steady states may hold different sample counts.
  double apart = 0.0;
  for (int i = last - options.steps_per_tooth_period; i <= last; ++i) {
    const double t = i * run.step_s;
    apart = std::max(apart, (diagonal->displacement_at(t) - ss->displacement_at(t)).norm());
  }
  EXPECT_GT(apart, 0.05 * scale);
}

// A mode whose shape lies along the tool axis is left out (the cut cannot excite it); with no
// in-plane mode left the simulation says so.
TEST(OrientedTimeDomain, ModeAlongTheToolAxisIsLeftOut) {
  const MillingJob job = with_model(coupled_cut(0.5e-3), coupled_model());
  MillingJob with_axial = job;
  with_axial.modes.oriented.push_back({stiffness_mode(700.0, 0.02, 1e6), Eigen::Vector3d::UnitZ()});
  with_axial = *validated(with_axial);
  TimeDomainOptions options;
  options.tooth_periods = 10;
  const TimeDomainResult a = simulate(job, options);
  const TimeDomainResult b = simulate(with_axial, options);
  EXPECT_EQ(largest(a.displacement_m - b.displacement_m), 0.0);
  MillingJob axial_only = coupled_cut(0.5e-3);
  axial_only.modes.oriented = {{stiffness_mode(700.0, 0.02, 1e6), Eigen::Vector3d::UnitZ()}};
  auto none = simulate_regenerative(axial_only, options);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("modes.oriented"), std::string::npos) << none.error().message;
}

}  // namespace
}  // namespace redmill::stability
