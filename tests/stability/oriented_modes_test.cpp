// Modes with arbitrary shapes (the modal matrix U) in SDM and the zero-order solution: rotation
// invariance, the diagonal special case, and coupled zero-order vs SDM at full immersion.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "modal/modal_model.hpp"
#include "stability/forced_response_sdm.hpp"
#include "stability/lobes.hpp"
#include "stability/sdm.hpp"
#include "tests/stability/stability_fixtures.hpp"

namespace redmill::stability {
namespace {

using testing::benchmark_material_cut;
using testing::coupled_model;
using testing::stiffness_mode;
using testing::with_model;

constexpr double kPi = std::numbers::pi;

double rho(const MillingJob& job, double depth_m, SdmOrder order) {
  MillingJob j = job;
  j.cut.axial_depth_m = depth_m;
  SdmOptions o;
  o.order = order;
  o.steps = 60;
  auto r = sdm_stability(j, o);
  EXPECT_TRUE(r) << r.error().message;
  return r ? r->spectral_radius : 0.0;
}

// The base-frame model turned by theta about z together with the feed direction: the cut sees
// the same model, so the same multipliers and zero-order limit, for any theta.
TEST(OrientedModes, RotatingModelAndFeedTogetherChangesNothing) {
  const MillingJob cut = benchmark_material_cut(2, 0.02, MillingKind::kDown, 0.5, 11000.0);
  const ModalModel base = coupled_model();
  const ModalModel reference =
      in_milling_frame(base, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY());
  const MillingJob ref_job = with_model(cut, reference);
  const double ref_rho0 = rho(ref_job, 1.5e-3, SdmOrder::kZeroth);
  const double ref_rho1 = rho(ref_job, 1.5e-3, SdmOrder::kFirst);
  const auto ref_zoa = zero_order_depth_limit(ref_job);
  ASSERT_TRUE(ref_zoa && ref_zoa->found);
  for (const double theta_deg : {17.0, 90.0, 143.0, 270.0, -61.0}) {
    SCOPED_TRACE(theta_deg);
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(theta_deg * kPi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const ModalModel turned = rotated(base, turn, "base");
    const MillingJob job = with_model(cut, in_milling_frame(turned, turn * Eigen::Vector3d::UnitX(),
                                                            turn * Eigen::Vector3d::UnitY()));
    EXPECT_NEAR(rho(job, 1.5e-3, SdmOrder::kZeroth), ref_rho0, 1e-10 * ref_rho0);
    EXPECT_NEAR(rho(job, 1.5e-3, SdmOrder::kFirst), ref_rho1, 1e-10 * ref_rho1);
    const auto zoa = zero_order_depth_limit(job);
    ASSERT_TRUE(zoa && zoa->found);
    EXPECT_NEAR(zoa->depth_limit_m, ref_zoa->depth_limit_m, 1e-9 * ref_zoa->depth_limit_m);
  }
  // The same model fed along another direction is a different cut (the test can fail).
  const Eigen::Vector3d feed(std::cos(0.7), std::sin(0.7), 0.0);
  const MillingJob other =
      with_model(cut, in_milling_frame(base, feed, Eigen::Vector3d::UnitZ().cross(feed)));
  EXPECT_GT(std::abs(rho(other, 1.5e-3, SdmOrder::kFirst) - ref_rho1), 1e-3);
}

// Shapes along x and y are today's per-direction model: identical multipliers, zero-order limit
// and SDM forced response.
TEST(OrientedModes, AxisShapesReproduceTheDiagonalModel) {
  MillingJob diagonal = benchmark_material_cut(3, 0.02, MillingKind::kUp, 0.3, 9000.0);
  diagonal.modes.x = {stiffness_mode(922.0, 0.011, 1.34e6)};
  diagonal.modes.y = {stiffness_mode(1100.0, 0.015, 2.0e6), stiffness_mode(1900.0, 0.02, 6.0e6)};
  diagonal.cut.feed_per_tooth_m = 0.1e-3;
  diagonal = *validated(diagonal);
  MillingJob oriented = testing::with_modes_as_shapes(diagonal);
  for (const SdmOrder order : {SdmOrder::kZeroth, SdmOrder::kFirst}) {
    for (const double depth : {0.5e-3, 2e-3}) {
      EXPECT_NEAR(rho(oriented, depth, order), rho(diagonal, depth, order), 1e-13);
    }
  }
  const auto a = zero_order_depth_limit(diagonal), b = zero_order_depth_limit(oriented);
  ASSERT_TRUE(a && b && a->found && b->found);
  EXPECT_NEAR(b->depth_limit_m, a->depth_limit_m, 1e-12 * a->depth_limit_m);
  diagonal.cut.axial_depth_m = oriented.cut.axial_depth_m = 1e-3;
  const auto fa = sdm_forced_response(diagonal), fb = sdm_forced_response(oriented);
  ASSERT_TRUE(fa && fb);
  EXPECT_LT((fa->displacement_m - fb->displacement_m).cwiseAbs().maxCoeff(),
            1e-12 * fa->displacement_m.cwiseAbs().maxCoeff());
}

// Coupled 2 x 2 model at full immersion with 8 teeth (H(t) nearly constant): the zero-order
// lobe minimum, with the full FRF matrix, within 1 % of SDM's.
TEST(OrientedModes, CoupledZeroOrderMatchesSdmAtFullImmersion) {
  MillingJob job = benchmark_material_cut(8, 0.02, MillingKind::kSlot, 1.0, 2500.0);
  job = with_model(job, coupled_model());
  double zoa_min = 1e9, sdm_min = 1e9;
  LobeOptions lobes;
  lobes.depth_max_m = 10e-3;
  // Around the second lobe of the dominant mode: N Omega / 60 = f_c / 2.
  const double centre = 930.0 * 60.0 / 8.0 / 2.0;
  for (int i = -12; i <= 12; ++i) {
    job.cut.spindle_rpm = centre * (1 + 0.004 * i);
    auto p = critical_depth(job, lobes);
    ASSERT_TRUE(p) << p.error().message;
    zoa_min = std::min(zoa_min, p->zero_order_depth_m);
    sdm_min = std::min(sdm_min, p->depth_limit_m);
  }
  EXPECT_NEAR(sdm_min, zoa_min, 0.01 * zoa_min);
  // (A slot's averaged directional matrix is isotropic, so there the lobes do not depend on
  // the shapes' angle; in half-immersion down milling they do.) The coupling matters: the same
  // modes put on the axes give another zero-order limit.
  MillingJob half = with_model(benchmark_material_cut(2, 0.02, MillingKind::kDown, 0.5, 11000.0),
                               coupled_model());
  MillingJob axes = benchmark_material_cut(2, 0.02, MillingKind::kDown, 0.5, 11000.0);
  axes.modes.x = {half.modes.oriented[0].mode};
  axes.modes.y = {half.modes.oriented[1].mode};
  const auto coupled = zero_order_depth_limit(half), diagonal = zero_order_depth_limit(axes);
  ASSERT_TRUE(coupled && diagonal && coupled->found && diagonal->found);
  EXPECT_GT(std::abs(coupled->depth_limit_m - diagonal->depth_limit_m),
            0.02 * diagonal->depth_limit_m);
}

TEST(OrientedModes, BadShapesNameTheField) {
  MillingJob job = benchmark_material_cut(2, 0.02, MillingKind::kSlot, 1.0, 5000.0);
  job.modes.oriented = {{stiffness_mode(900.0, 0.01, 1e6), Eigen::Vector3d::Zero()}};
  auto v = validated(job);
  ASSERT_FALSE(v);
  EXPECT_NE(v.error().message.find("modes.oriented[0].shape"), std::string::npos)
      << v.error().message;
  // A mode along the tool axis alone cannot chatter in the plane: no in-plane mode left.
  job.modes.oriented = {{stiffness_mode(900.0, 0.01, 1e6), Eigen::Vector3d::UnitZ()}};
  job.cut.axial_depth_m = 1e-3;
  auto r = sdm_stability(job);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("no mode in x or y"), std::string::npos);
}

}  // namespace
}  // namespace redmill::stability
