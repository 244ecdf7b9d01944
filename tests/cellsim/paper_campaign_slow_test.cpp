// Regenerating the shipped campaign from its seed reproduces its data exactly.
#include <gtest/gtest.h>

#include <filesystem>

#include "cellsim/paper_campaign.hpp"
#include "modal/campaign_io.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::cellsim {
namespace {

TEST(PaperCampaignRegeneration, SeedReproducesTheShippedFileExactly) {
  const auto shipped_path = testing::datasets_dir() / "paper_cell" / "campaign.h5";
  const auto shipped = read_campaign(shipped_path);
  ASSERT_TRUE(shipped.has_value()) << shipped.error().message;
  // The README's command: redmill campaign generate --seed 2024 --cell-model oriented --triaxial
  // (all other options at their defaults).
  const auto generated = generate_paper_campaign(bundled_paper_cell(), bundled_campaign_options());
  ASSERT_TRUE(generated.has_value()) << generated.error().message;
  testing::TemporaryFolder folder;
  ASSERT_TRUE(write_campaign(folder / "regenerated.h5", generated->campaign).has_value());
  const auto again = read_campaign(folder / "regenerated.h5");
  ASSERT_TRUE(again.has_value()) << again.error().message;
  const Campaign& a = *shipped;
  const Campaign& b = *again;
  EXPECT_EQ(a.info.title, b.info.title);
  EXPECT_EQ(a.info.description, b.info.description);
  EXPECT_EQ(a.info.synthetic, b.info.synthetic);
  EXPECT_EQ(a.robot.text, b.robot.text);
  ASSERT_EQ(a.postures.size(), b.postures.size());
  for (std::size_t i = 0; i < a.postures.size(); ++i) {
    EXPECT_EQ(a.postures[i].point_id, b.postures[i].point_id);
    EXPECT_EQ(a.postures[i].q_rad, b.postures[i].q_rad);
    EXPECT_EQ(a.postures[i].tcp_position_m, b.postures[i].tcp_position_m);
    EXPECT_EQ(a.postures[i].gamma_rad, b.postures[i].gamma_rad);
  }
  ASSERT_EQ(a.records.size(), b.records.size());
  for (std::size_t k = 0; k < a.records.size(); ++k) {
    const ImpactRecord& x = a.records[k];
    const ImpactRecord& y = b.records[k];
    ASSERT_EQ(x.posture_index, y.posture_index) << k;
    ASSERT_EQ(x.hit_index, y.hit_index) << k;
    ASSERT_EQ(x.excitation_direction, y.excitation_direction) << k;
    ASSERT_EQ(x.response_direction, y.response_direction) << k;
    ASSERT_EQ(x.force_step, y.force_step) << k;
    ASSERT_EQ(x.response_step, y.response_step) << k;
    ASSERT_EQ(x.force, y.force) << "record " << k;
    ASSERT_EQ(x.response, y.response) << "record " << k;
  }
  ASSERT_EQ(a.ground_truth.size(), b.ground_truth.size());
  for (std::size_t s = 0; s < a.ground_truth.size(); ++s) {
    ASSERT_EQ(a.ground_truth[s].modes.size(), b.ground_truth[s].modes.size());
    for (std::size_t m = 0; m < a.ground_truth[s].modes.size(); ++m) {
      EXPECT_EQ(a.ground_truth[s].modes[m].stiffness_n_per_m,
                b.ground_truth[s].modes[m].stiffness_n_per_m);
      EXPECT_EQ(a.ground_truth[s].modes[m].natural_frequency_hz,
                b.ground_truth[s].modes[m].natural_frequency_hz);
      EXPECT_EQ(a.ground_truth[s].modes[m].residue, b.ground_truth[s].modes[m].residue);
    }
  }
  ASSERT_EQ(a.oriented_ground_truth.size(), b.oriented_ground_truth.size());
  ASSERT_EQ(a.oriented_ground_truth.size(), a.postures.size());
  for (std::size_t s = 0; s < a.oriented_ground_truth.size(); ++s) {
    const auto& x = a.oriented_ground_truth[s].modes;
    const auto& y = b.oriented_ground_truth[s].modes;
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t m = 0; m < x.size(); ++m) {
      EXPECT_EQ(x[m].mode.stiffness_n_per_m, y[m].mode.stiffness_n_per_m);
      EXPECT_EQ(x[m].mode.natural_frequency_hz, y[m].mode.natural_frequency_hz);
      EXPECT_EQ(x[m].shape, y[m].shape);
    }
  }
}

}  // namespace
}  // namespace redmill::cellsim
