// The harmonic forced response (the DRI's) with modes of oblique shapes: the full in-plane
// receptance matrix, against the independent SDM fixed point and the diagonal special case.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "modal/modal_model.hpp"
#include "stability/forced_response.hpp"
#include "stability/forced_response_sdm.hpp"
#include "tests/stability/stability_fixtures.hpp"

namespace redmill::stability {
namespace {

constexpr double kPi = std::numbers::pi;

MillingJob down_cut() {
  MillingJob job = testing::benchmark_material_cut(3, 0.012, MillingKind::kDown, 0.4, 7000.0);
  job.cut.axial_depth_m = 0.5e-3;
  job.cut.feed_per_tooth_m = 0.1e-3;
  return job;
}

TEST(OrientedForcedResponse, CoupledModelAgreesWithTheSdmFixedPoint) {
  MillingJob job = down_cut();
  const double a = 30.0 * kPi / 180.0, b = 100.0 * kPi / 180.0;
  job.modes.oriented = {{mode_from_stiffness(650.0, 0.03, 4e6), {std::cos(a), std::sin(a), 0.0}},
                        {mode_from_stiffness(820.0, 0.04, 7e6), {std::cos(b), std::sin(b), 0.3}}};
  const auto harmonic = forced_response(job);
  ASSERT_TRUE(harmonic) << harmonic.error().message;
  SdmForcedResponseOptions options;
  options.steps = 192;
  const auto sdm = sdm_forced_response(job, options);
  ASSERT_TRUE(sdm) << sdm.error().message;
  const Eigen::Vector2d mean = harmonic->mean_displacement_m();
  double scale = 0.0, worst = 0.0;
  for (int i = 0; i < options.steps; ++i) {
    const Eigen::Vector2d x = harmonic->displacement_at(i * sdm->step_s);
    scale = std::max(scale, (x - mean).cwiseAbs().maxCoeff());
    worst = std::max(worst, (sdm->displacement_m.col(i) - x).norm());
  }
  // Second order in the step (forced_response_test: ~1e-3 at 192 steps); a response that
  // ignored the cross receptance is off by tens of percent.
  EXPECT_LT(worst / scale, 1e-2);
  MillingJob uncoupled = job;  // the same modes with the cross terms dropped
  uncoupled.modes.oriented.clear();
  for (const auto& m : job.modes.oriented) {
    const Eigen::Vector3d u = m.shape.normalized();
    uncoupled.modes.x.push_back(m.mode);
    uncoupled.modes.x.back().stiffness_n_per_m /= u.x() * u.x();
    uncoupled.modes.y.push_back(m.mode);
    uncoupled.modes.y.back().stiffness_n_per_m /= u.y() * u.y();
  }
  const auto diagonal_only = forced_response(uncoupled);
  ASSERT_TRUE(diagonal_only);
  double off = 0.0;
  for (int i = 0; i < options.steps; ++i) {
    off = std::max(
        off, (sdm->displacement_m.col(i) - diagonal_only->displacement_at(i * sdm->step_s)).norm());
  }
  EXPECT_GT(off / scale, 0.05);
}

TEST(OrientedForcedResponse, AxisShapesGiveTheDiagonalResponse) {
  MillingJob diagonal = down_cut();
  diagonal.modes.x = {mode_from_stiffness(650.0, 0.03, 4e6)};
  diagonal.modes.y = {mode_from_stiffness(820.0, 0.04, 7e6)};
  MillingJob oriented = down_cut();
  oriented.modes.oriented =
      modal_model_from_directions(diagonal.modes.x, diagonal.modes.y, {}, "milling").modes;
  const auto a = forced_response(diagonal), b = forced_response(oriented);
  ASSERT_TRUE(a && b) << (a ? b.error().message : a.error().message);
  EXPECT_LT((a->displacement_m - b->displacement_m).cwiseAbs().maxCoeff(),
            1e-12 * a->displacement_m.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace redmill::stability
