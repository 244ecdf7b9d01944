// Semi-discretization core: the matrix-free Arnoldi spectral radius against the dense reference,
// the exact free-vibration map, the grid, and bad input.
#include "stability/sdm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "stability/internal/sdm_grid.hpp"
#include "stability/sdm_steps.hpp"
#include "tests/stability/stability_fixtures.hpp"

namespace redmill::stability {
namespace {

using testing::benchmark_job;

MillingJob two_direction_job() {
  MillingJob job = benchmark_job(MillingKind::kDown, 0.3, 7000.0, 1.2e-3);
  job.tool.teeth = 3;
  Mode second;
  second.natural_frequency_hz = 1400.0;
  second.damping_ratio = 0.02;
  second.stiffness_n_per_m = 4e6;
  job.modes.x.push_back(second);
  Mode y;
  y.natural_frequency_hz = 1100.0;
  y.damping_ratio = 0.015;
  y.stiffness_n_per_m = 2e6;
  job.modes.y.push_back(y);
  return *validated(job);
}

TEST(Sdm, ArnoldiMatchesTheDenseReference) {
  for (SdmOrder order : {SdmOrder::kZeroth, SdmOrder::kFirst}) {
    for (double depth : {0.3e-3, 1.2e-3, 3e-3}) {
      MillingJob job = two_direction_job();
      job.cut.axial_depth_m = depth;
      SdmOptions options;
      options.order = order;
      options.steps = 30;
      auto krylov = sdm_stability(job, options);
      options.eigen_solver = SdmEigenSolver::kDense;
      auto dense = sdm_stability(job, options);
      ASSERT_TRUE(krylov && dense);
      EXPECT_NEAR(krylov->spectral_radius, dense->spectral_radius, 1e-9 * dense->spectral_radius)
          << "depth " << depth;
      EXPECT_NEAR(std::abs(krylov->critical_multiplier - dense->critical_multiplier), 0.0,
                  1e-7 * dense->spectral_radius);
      EXPECT_EQ(krylov->map_dimension, 2 * 3 + 2 * krylov->steps);
      EXPECT_LT(krylov->krylov_dimension, krylov->map_dimension);
    }
  }
}

TEST(Sdm, FreeVibrationMapIsExact) {
  // a_p = 0: the multipliers are exp(lambda T), |mu| = exp(-zeta omega T), for any step count.
  for (int steps : {2, 7, 40}) {
    MillingJob job = benchmark_job(MillingKind::kUp, 0.05, 9000.0, 0.0);
    SdmOptions options;
    options.steps = steps;
    auto r = sdm_stability(job, options);
    ASSERT_TRUE(r);
    const double period = 60.0 / (2 * 9000.0);
    const double expected = std::exp(-0.011 * 2 * std::numbers::pi * 922.0 * period);
    EXPECT_NEAR(r->spectral_radius, expected, 1e-12);
    EXPECT_TRUE(r->stable);
    const double wd = 2 * std::numbers::pi * 922.0 * std::sqrt(1 - 0.011 * 0.011);
    EXPECT_NEAR(std::abs(std::arg(r->critical_multiplier)),
                std::abs(std::remainder(wd * period, 2 * std::numbers::pi)), 1e-9);
  }
}

TEST(Sdm, GridHasNodesOnEntryAndExit) {
  MillingJob job = benchmark_job(MillingKind::kDown, 0.05, 6000.0, 1e-3);
  StepGrid grid;
  SdmOptions options;
  options.steps = 20;
  build_step_grid(job, options, grid);
  const double period = tooth_period_s(job);
  const double omega = 2 * std::numbers::pi * 6000.0 / 60.0;
  const Engagement arc = engagement(job.cut.milling, job.cut.radial_immersion);
  ASSERT_EQ(grid.steps(), 20);
  EXPECT_EQ(grid.cutting_steps(), 19);  // one exact free-flight step
  auto has_node = [&](double t) {
    for (double n : grid.node_s) {
      if (std::abs(n - t) < 1e-12 * period) return true;
    }
    return false;
  };
  EXPECT_TRUE(has_node(arc.entry_rad / omega));
  EXPECT_TRUE(has_node(arc.exit_rad / omega));
  EXPECT_NEAR(grid.node_s.back(), period, 1e-15);
  // Automatic: cutting steps grow with the highest mode frequency times the cutting time.
  SdmOptions automatic;
  automatic.min_cutting_steps = 1;
  const double cutting = (arc.exit_rad - arc.entry_rad) / omega;
  EXPECT_EQ(automatic_cutting_steps(job, automatic, cutting),
            int(std::ceil(automatic.steps_per_mode_period * 922.0 * cutting)));
}

// The count a command caps before solving is the count the solver then uses: automatic (which
// grows with the highest mode and the cutting time) and explicit, with and without a helix.
TEST(Sdm, StepCountBeforeSolvingIsTheSolversCount) {
  MillingJob job = two_direction_job();
  EXPECT_DOUBLE_EQ(highest_mode_frequency_hz(job), 1400.0);
  for (double helix_deg : {0.0, 30.0}) {
    job.tool.helix_rad = helix_deg * std::numbers::pi / 180.0;
    job.axial_slices = helix_deg > 0.0 ? 4 : 1;
    for (int steps : {0, 37, 400}) {
      for (double rpm : {2000.0, 7000.0}) {
        job.cut.spindle_rpm = rpm;
        SdmOptions options;
        options.steps = steps;
        const auto solved = sdm_stability(job, options);
        ASSERT_TRUE(solved) << solved.error().message;
        EXPECT_EQ(sdm_steps_per_period(job, options), solved->steps)
            << "steps " << steps << " rpm " << rpm << " helix " << helix_deg;
      }
    }
  }
  // Automatic steps at a slower speed (longer cut per tooth) are more.
  job.cut.spindle_rpm = 2000.0;
  const int slow = sdm_steps_per_period(job, {});
  job.cut.spindle_rpm = 7000.0;
  EXPECT_GT(slow, sdm_steps_per_period(job, {}));
}

TEST(Sdm, BadInputNamesTheKey) {
  MillingJob job = benchmark_job(MillingKind::kDown, 0.05, 6000.0, 1e-3);
  auto message = [](const MillingJob& j, const SdmOptions& o = {}) {
    auto r = sdm_stability(j, o);
    return r ? std::string("accepted") : r.error().message;
  };
  MillingJob bad = job;
  bad.modes.x[0].stiffness_n_per_m = -1.0;
  bad.modes.x[0].modal_mass_kg = 0.0;
  EXPECT_NE(message(bad).find("modes.x[0].stiffness_n_per_m = -1"), std::string::npos);
  bad = job;
  bad.modes.x[0].damping_ratio = 0.0;
  EXPECT_NE(message(bad).find("modes.x[0].zeta = 0"), std::string::npos);
  bad = job;
  bad.tool.teeth = 0;
  EXPECT_NE(message(bad).find("tool.teeth = 0"), std::string::npos);
  bad = job;
  bad.cut.radial_immersion = 1.2;
  EXPECT_NE(message(bad).find("cut.radial_immersion = 1.2"), std::string::npos);
  bad.cut.radial_immersion = 0.0;
  EXPECT_NE(message(bad).find("cut.radial_immersion = 0"), std::string::npos);
  SdmOptions one_step;
  one_step.steps = 1;
  EXPECT_NE(message(job, one_step).find("sdm.steps = 1"), std::string::npos);
  bad = job;
  bad.modes.x.clear();
  EXPECT_NE(message(bad).find("modes"), std::string::npos);
}

TEST(Sdm, HelixWithOneSliceIsATimeShift) {
  // One axial slice only shifts the engagement in time: the Floquet multipliers are unchanged.
  // With several slices the engagement spreads and the multipliers change.
  MillingJob straight = benchmark_job(MillingKind::kDown, 0.2, 9000.0, 1.5e-3);
  straight.tool.diameter_m = 0.006;  // flute lag over the depth: 0.5 rad
  MillingJob helix = straight;
  helix.tool.helix_rad = 45.0 * std::numbers::pi / 180.0;
  SdmOptions options;
  options.steps = 40;
  const double r0 = sdm_stability(straight, options)->spectral_radius;
  // (Not exactly equal: the shifted grid splits the arc differently; measured 1e-5.)
  EXPECT_NEAR(sdm_stability(helix, options)->spectral_radius, r0, 1e-4 * r0);
  helix.axial_slices = 8;
  auto sliced = sdm_stability(helix, options);
  ASSERT_TRUE(sliced);
  EXPECT_GT(std::abs(sliced->spectral_radius - r0), 5e-4 * r0);  // measured 1.3e-3
  EXPECT_GT(sliced->cutting_steps, 8);  // entry and exit of every slice are nodes
}

TEST(Sdm, ReportsTheMethod) {
  SdmResult r;
  r.order = SdmOrder::kZeroth;
  EXPECT_EQ(r.method(), "sdm-zeroth-order");
  r.order = SdmOrder::kFirst;
  r.eigen_solver = SdmEigenSolver::kDense;
  EXPECT_EQ(r.method(), "sdm-first-order-dense");
}

TEST(Sdm, WorkspaceReuseGivesTheSameAnswer) {
  MillingJob a = two_direction_job();
  MillingJob b = benchmark_job(MillingKind::kUp, 0.5, 12000.0, 0.8e-3);
  SdmWorkspace workspace;
  const double ra = sdm_stability(a, {}, workspace)->spectral_radius;
  const double rb = sdm_stability(b, {}, workspace)->spectral_radius;
  EXPECT_DOUBLE_EQ(sdm_stability(a, {}, workspace)->spectral_radius, ra);
  EXPECT_DOUBLE_EQ(sdm_stability(b)->spectral_radius, rb);
}

}  // namespace
}  // namespace redmill::stability
