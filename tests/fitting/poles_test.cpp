// Pole estimators (one shared conformance suite for LSCE and LSCF) and the stabilization diagram.
#include "fitting/poles.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "fitting/stabilization.hpp"
#include "tests/fitting/synthetic.hpp"

namespace redmill::fitting {
namespace {

using testing::kTwoModes;
using testing::make_frf;

// The pole of the highest order nearest to f_hz.
const Pole* nearest(const PoleSweep& sweep, double f_hz) {
  const Pole* best = nullptr;
  for (const auto& p : sweep.poles.back()) {
    if (!best ||
        std::abs(p.natural_frequency_hz() - f_hz) < std::abs(best->natural_frequency_hz() - f_hz)) {
      best = &p;
    }
  }
  return best;
}

struct Case {
  const char* name;
  double f0;
  double df;
  int n;
  double lo_hz;
  double hi_hz;
};

class PoleEstimator : public ::testing::TestWithParam<PoleMethod> {};

// Clean data: the poles themselves, before LSFD and refinement, are accurate for every grid:
// from 0 Hz, a band starting above 0 (LSCE must use the band's own interval), and a grid whose
// first bin is not a multiple of the spacing (0.25 + 0.5 k: a 0.25 Hz offset would give 2e-3).
TEST_P(PoleEstimator, RecoversPolesOnEveryGrid) {
  const Case cases[] = {{"from 0 Hz", 0.0, 0.5, 2001, 0.0, 0.0},
                        {"band 50-1000 Hz", 0.0, 0.5, 2001, 50.0, 1000.0},
                        {"band 300-460 Hz", 0.0, 0.5, 2001, 300.0, 460.0},
                        {"offset grid 0.25 + 0.5 k", 0.25, 0.5, 2000, 0.0, 0.0},
                        {"offset band 0.3 + 0.7 k, 90-700 Hz", 0.3, 0.7, 1400, 90.0, 700.0}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Frf frf = make_frf(kTwoModes, FrfForm::kReceptance, c.f0, c.df, c.n);
    auto band = select_band({frf}, c.lo_hz, c.hi_hz);
    ASSERT_TRUE(band) << band.error().message;
    PoleSweepOptions options;
    options.method = GetParam();
    options.max_order = 30;
    auto sweep = estimate_poles(*band, options);
    ASSERT_TRUE(sweep) << sweep.error().message;
    for (const auto& mode : kTwoModes) {
      if (mode.f_hz < band->f_hz(0) || mode.f_hz > band->f_hz(band->bins() - 1)) continue;
      const Pole* p = nearest(*sweep, mode.f_hz);
      ASSERT_NE(p, nullptr);
      EXPECT_NEAR(p->natural_frequency_hz(), mode.f_hz, 1e-5 * mode.f_hz) << mode.f_hz;
      EXPECT_NEAR(p->damping_ratio(), mode.zeta, 1e-3 * mode.zeta) << mode.f_hz;
    }
  }
}

TEST_P(PoleEstimator, StabilizationDiagramFindsBothModes) {
  const Frf frf = make_frf(kTwoModes, FrfForm::kReceptance, 0.0, 0.5, 2001, 1e-3, 11);
  auto band = select_band({frf}, 0.0, 0.0);
  ASSERT_TRUE(band);
  PoleSweepOptions options;
  options.method = GetParam();
  auto sweep = estimate_poles(*band, options);
  ASSERT_TRUE(sweep);
  const StabilizationDiagram diagram = build_stabilization_diagram(*band, *sweep);
  EXPECT_EQ(diagram.orders.size(), sweep->orders.size());
  const PoleSelection selection = select_poles(diagram);
  ASSERT_TRUE(selection.ok());
  ASSERT_EQ(selection.poles.size(), 2u);
  EXPECT_NEAR(selection.poles[0].natural_frequency_hz(), 120.0, 0.5);
  EXPECT_NEAR(selection.poles[1].natural_frequency_hz(), 380.0, 0.5);
  for (int size : selection.cluster_sizes) EXPECT_GE(size, 3);
}

TEST_P(PoleEstimator, RejectsTooHighOrderForTheBand) {
  const Frf frf = make_frf(kTwoModes, FrfForm::kReceptance, 0.0, 0.5, 2001);
  auto band = select_band({frf}, 370.0, 390.0);
  ASSERT_TRUE(band);
  PoleSweepOptions options;
  options.method = GetParam();
  options.max_order = 60;
  auto sweep = estimate_poles(*band, options);
  ASSERT_FALSE(sweep);
  EXPECT_NE(sweep.error().message.find("order 60"), std::string::npos) << sweep.error().message;
}

INSTANTIATE_TEST_SUITE_P(Methods, PoleEstimator,
                         ::testing::Values(PoleMethod::kLsce, PoleMethod::kLscf),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(SelectBand, RejectsNonUniformGrid) {
  Frf frf = make_frf(kTwoModes, FrfForm::kReceptance, 0.0, 0.5, 101);
  frf.f_hz(50) += 0.1;
  auto band = select_band({frf}, 0.0, 0.0);
  ASSERT_FALSE(band);
  EXPECT_NE(band.error().message.find("not uniform"), std::string::npos);
}

TEST(SelectBand, RejectsFrfsOnDifferentGrids) {
  const Frf a = make_frf(kTwoModes, FrfForm::kReceptance, 0.0, 0.5, 101);
  const Frf b = make_frf(kTwoModes, FrfForm::kReceptance, 0.0, 1.0, 101);
  auto band = select_band({a, b}, 0.0, 0.0);
  ASSERT_FALSE(band);
  EXPECT_NE(band.error().message.find("FRF 1"), std::string::npos);
}

}  // namespace
}  // namespace redmill::fitting
