// The stabilization diagram's fast residue fit per order (fitting/internal/lsfd_gram.hpp, Gram
// matrix by partial fractions) against the straightforward one (estimate_residues, a QR of the
// basis over every bin), on every order of LSCE and LSCF sweeps (orders 2 ... 40, 1200 bins): same
// residues to a tight tolerance, and the same diagram (every pole's stability flags).
#include <gtest/gtest.h>

#include <numbers>

#include "fitting/internal/lsfd_gram.hpp"
#include "fitting/lsfd.hpp"
#include "fitting/poles.hpp"
#include "fitting/stabilization.hpp"
#include "tests/fitting/synthetic.hpp"

namespace redmill::fitting {
namespace {

PoleSweepOptions twenty_orders(PoleMethod method) {
  PoleSweepOptions o;
  o.method = method;
  o.min_order = 2;
  o.max_order = 40;
  o.order_step = 2;
  o.model_residues = false;
  return o;
}

using Case = testing::SweepCase;

FrfBand band_of(const Case& c) {
  auto band = select_band(c.frfs, 0.0, 0.0);
  EXPECT_TRUE(band) << band.error().message;
  band->exp_window_decay_per_s = c.window_sigma;
  return *band;
}

TEST(LsfdGram, ResiduesEqualTheQrOnesOnEveryOrder) {
  for (const Case& c : testing::sweep_cases(1200)) {
    const FrfBand band = band_of(c);
    for (PoleMethod method : {PoleMethod::kLsce, PoleMethod::kLscf}) {
      const auto sweep = estimate_poles(band, twenty_orders(method));
      ASSERT_TRUE(sweep) << sweep.error().message;
      int compared = 0;
      for (std::size_t i = 0; i < sweep->poles.size(); ++i) {
        const auto& poles = sweep->poles[i];
        if (poles.empty()) continue;
        const auto fast = internal::estimate_residues_gram(band, poles);
        const auto reference = estimate_residues(band, poles);
        ASSERT_TRUE(reference) << reference.error().message;
        if (!fast) continue;
        ++compared;
        for (Eigen::Index o = 0; o < band.frfs(); ++o) {
          const auto& f = (*fast)[static_cast<std::size_t>(o)];
          const auto& r = (*reference)[static_cast<std::size_t>(o)];
          double scale = 0.0;
          for (const auto& a : r.residues) scale = std::max(scale, std::abs(a));
          for (std::size_t j = 0; j < poles.size(); ++j) {
            EXPECT_LE(std::abs(f.residues[j] - r.residues[j]), 1e-7 * scale)
                << c.name << " " << to_string(method) << " order " << sweep->orders[i] << " pole "
                << poles[j].natural_frequency_hz() << " Hz";
          }
          EXPECT_NEAR(f.upper_residual, r.upper_residual,
                      1e-7 * std::abs(r.upper_residual) + 1e-12 * scale)
              << c.name << " order " << sweep->orders[i];
        }
      }
      // The fast path must carry most orders (else this compares nothing).
      EXPECT_GE(compared, 15) << c.name << " " << to_string(method);
    }
  }
}

TEST(LsfdGram, OtherFormsAndWeightingAreLeftToTheQr) {
  const auto frf =
      testing::make_frf(testing::kTwoModes, FrfForm::kAccelerance, 0.5, 0.5, 2000, 1e-3, 3);
  const auto band = select_band({frf}, 0.0, 0.0);
  ASSERT_TRUE(band);
  const std::vector<Pole> poles = {{{-15.0, 754.0}}, {{-83.0, 2386.0}}};
  EXPECT_FALSE(internal::estimate_residues_gram(*band, poles));
  const auto receptance = select_band(
      {testing::make_frf(testing::kTwoModes, FrfForm::kReceptance, 0.5, 0.5, 2000)}, 0.0, 0.0);
  ASSERT_TRUE(receptance);
  LsfdOptions weighted;
  weighted.coherence_weighting = true;
  EXPECT_FALSE(internal::estimate_residues_gram(*receptance, poles, weighted));
  EXPECT_TRUE(internal::estimate_residues_gram(*receptance, poles));
}

TEST(Stabilization, FastDiagramEqualsTheStraightforwardOne) {
  for (const Case& c : testing::sweep_cases(1200)) {
    const FrfBand band = band_of(c);
    for (PoleMethod method : {PoleMethod::kLsce, PoleMethod::kLscf}) {
      const auto sweep = estimate_poles(band, twenty_orders(method));
      ASSERT_TRUE(sweep);
      StabilizationOptions fast_options, reference_options;
      fast_options.residue_source = ResidueSource::kLsfd;
      reference_options.residue_source = ResidueSource::kLsfd;
      reference_options.lsfd_gram = false;
      const auto fast = build_stabilization_diagram(band, *sweep, fast_options);
      const auto reference = build_stabilization_diagram(band, *sweep, reference_options);
      ASSERT_EQ(fast.orders, reference.orders);
      ASSERT_EQ(fast.poles.size(), reference.poles.size());
      std::size_t stable = 0;
      for (std::size_t i = 0; i < fast.poles.size(); ++i) {
        ASSERT_EQ(fast.poles[i].size(), reference.poles[i].size());
        for (std::size_t j = 0; j < fast.poles[i].size(); ++j) {
          const DiagramPole& f = fast.poles[i][j];
          const DiagramPole& r = reference.poles[i][j];
          const std::string where = std::string(c.name) + " " + std::string(to_string(method)) +
                                    " order " + std::to_string(fast.orders[i]) + " pole " +
                                    std::to_string(r.pole.natural_frequency_hz());
          EXPECT_EQ(f.pole.s, r.pole.s) << where;
          EXPECT_EQ(f.frequency_stable, r.frequency_stable) << where;
          EXPECT_EQ(f.damping_stable, r.damping_stable) << where;
          EXPECT_EQ(f.residue_stable, r.residue_stable) << where;
          if (r.stable()) {
            ++stable;
            EXPECT_LE((f.residues - r.residues).norm(), 1e-8 * r.residues.norm()) << where;
          }
        }
      }
      EXPECT_GT(stable, 15u) << c.name << " " << to_string(method);
      const auto fast_pick = select_poles(fast);
      const auto reference_pick = select_poles(reference);
      ASSERT_EQ(fast_pick.poles.size(), reference_pick.poles.size()) << c.name;
      for (std::size_t r = 0; r < fast_pick.poles.size(); ++r) {
        EXPECT_EQ(fast_pick.poles[r].s, reference_pick.poles[r].s) << c.name;
      }
    }
  }
}

}  // namespace
}  // namespace redmill::fitting
