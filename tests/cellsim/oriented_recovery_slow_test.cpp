// A triaxial campaign of the ORIENTED synthetic cell, processed as `redmill campaign process`
// does: every posture's poly-reference modes with shapes recover its ground truth (frequency,
// damping, stiffness along the shape, shape MAC), and its map's oriented modes are tracked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cellsim/paper_campaign.hpp"
#include "fitting/campaign_processing.hpp"
#include "idw/posture_map.hpp"
#include "modal/campaign_io.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::cellsim {
namespace {

struct Worst {
  double f = 0.0, zeta = 0.0, k = 0.0, mac = 1.0;
};

// The identified set against the truth, mode by mode (the identified mode of largest MAC with
// the truth's shape among those within 5 % in frequency).
void compare(const std::vector<ShapedMode>& truth, const std::vector<ShapedMode>& found,
             int posture, Worst& worst) {
  EXPECT_EQ(found.size(), truth.size()) << "posture " << posture;
  for (std::size_t r = 0; r < truth.size(); ++r) {
    const ShapedMode* best = nullptr;
    double best_mac = -1.0;
    for (const auto& m : found) {
      const double df =
          std::abs(m.mode.natural_frequency_hz / truth[r].mode.natural_frequency_hz - 1.0);
      const double mac = idw::real_mac(m.shape, truth[r].shape);
      if (df < 0.05 && mac > best_mac) {
        best_mac = mac;
        best = &m;
      }
    }
    ASSERT_NE(best, nullptr) << "posture " << posture << ": no mode near "
                             << truth[r].mode.natural_frequency_hz << " Hz";
    const Mode& t = truth[r].mode;
    worst.f =
        std::max(worst.f, std::abs(best->mode.natural_frequency_hz / t.natural_frequency_hz - 1.0));
    worst.zeta = std::max(worst.zeta, std::abs(best->mode.damping_ratio / t.damping_ratio - 1.0));
    worst.k = std::max(worst.k, std::abs(best->mode.stiffness_n_per_m / t.stiffness_n_per_m - 1.0));
    worst.mac = std::min(worst.mac, best_mac);
  }
}

TEST(OrientedCampaignRecovery, PolyReferenceModesWithShapesRecoverEveryPosturesTruth) {
  PaperCell cell = paper_cell();
  cell.dynamics.model = CellModel::kOriented;
  PaperCampaignOptions options;
  options.point_ids = {1, 8, 15};
  options.gamma_min_deg = -40.0;
  options.gamma_max_deg = 40.0;
  options.gamma_step_deg = 20.0;
  options.triaxial = true;  // the cross FRFs fix the shapes' relative signs
  auto generated = generate_paper_campaign(cell, options);
  ASSERT_TRUE(generated) << generated.error().message;
  Campaign& c = generated->campaign;
  auto processed = fitting::process_campaign(c);
  ASSERT_TRUE(processed) << processed.error().message;
  ASSERT_EQ(c.oriented_modes.size(), c.postures.size())
      << (processed->shape_failures.empty() ? std::string()
                                            : processed->shape_failures.front().summary.message);
  Worst worst;
  for (std::size_t p = 0; p < c.postures.size(); ++p) {
    ASSERT_EQ(c.oriented_modes[p].posture_index, static_cast<int>(p));
    compare(c.oriented_ground_truth[p].modes, c.oriented_modes[p].modes, static_cast<int>(p),
            worst);
  }
  std::printf(
      "oriented recovery over %zu postures: worst f %.4f %%, zeta %.3f %%, k %.3f %%, "
      "shape MAC %.6f\n",
      c.postures.size(), 100.0 * worst.f, 100.0 * worst.zeta, 100.0 * worst.k, worst.mac);
  EXPECT_LT(worst.f, 0.005);
  EXPECT_LT(worst.zeta, 0.10);
  EXPECT_LT(worst.k, 0.05);
  EXPECT_GT(worst.mac, 0.99);

  // The map of the identified modes: oriented, tracked without ambiguity (the wrist and spindle
  // modes stay apart in frequency and shape between neighbouring postures of one point).
  auto samples = idw::samples_from_campaign(c, false);
  ASSERT_TRUE(samples) << samples.error().message;
  ASSERT_EQ(samples->size(), c.postures.size());
  EXPECT_TRUE(samples->front().oriented());
  auto map = idw::PostureMap::build(*samples, idw::MapSettings{});
  ASSERT_TRUE(map) << map.error().message;
  EXPECT_TRUE(map->oriented());
  for (const auto& line : map->tracking_ambiguities()) ADD_FAILURE() << line;
}

// The must-show of the bundled campaign (datasets/paper_cell, the oriented triaxial cell): every
// one of its 135 postures processed as `campaign process` does recovers the cell's truth,
// computed here from cellsim at the posture's stored joint angles.
TEST(OrientedCampaignRecovery, BundledCampaignRecoversEveryPosturesTruth) {
  auto read = read_campaign(testing::datasets_dir() / "paper_cell" / "campaign.h5");
  ASSERT_TRUE(read) << read.error().message;
  Campaign& c = *read;
  ASSERT_EQ(c.postures.size(), 135u);
  auto processed = fitting::process_campaign(c);
  ASSERT_TRUE(processed) << processed.error().message;
  EXPECT_TRUE(processed->ok());
  ASSERT_EQ(c.oriented_modes.size(), c.postures.size())
      << (processed->shape_failures.empty() ? std::string()
                                            : processed->shape_failures.front().summary.message);
  const PaperCell cell = bundled_paper_cell();
  Worst worst;
  for (std::size_t p = 0; p < c.postures.size(); ++p) {
    ASSERT_EQ(c.oriented_modes[p].posture_index, static_cast<int>(p));
    robot::JointVector q;
    for (int j = 0; j < 6; ++j) q[j] = c.postures[p].q_rad[j];
    compare(oriented_ground_truth_modes(cell, q), c.oriented_modes[p].modes, static_cast<int>(p),
            worst);
  }
  std::printf(
      "bundled campaign, %zu postures: worst f %.4f %%, zeta %.3f %%, k %.3f %%, shape MAC "
      "%.6f; %d hits rejected, %.1f s\n",
      c.postures.size(), 100.0 * worst.f, 100.0 * worst.zeta, 100.0 * worst.k, worst.mac,
      processed->frfs.hits_rejected, processed->seconds);
  EXPECT_LT(worst.f, 0.005);
  EXPECT_LT(worst.zeta, 0.10);
  EXPECT_LT(worst.k, 0.05);
  EXPECT_GT(worst.mac, 0.99);
}

}  // namespace
}  // namespace redmill::cellsim
