// The round trip of issue 14: `campaign export` of the bundled campaign, `campaign import
// --manifest` of that export, then `campaign process` of both gives the same modes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "modal/campaign_io.hpp"
#include "tests/support/test_support.hpp"
#include "tests/tools/cli_support.hpp"

namespace redmill {
namespace {

TEST(CampaignExportRoundTrip, BundledCampaignProcessesToTheSameModes) {
  testing::TemporaryFolder folder;
  const auto bundled = (testing::datasets_dir() / "paper_cell" / "campaign.h5").string();
  auto run = [&](const std::vector<std::string>& args) {
    const auto r = testing::run_redmill(folder.path(), args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0;
  };
  ASSERT_TRUE(run({"campaign", "export", bundled, "--out", "export"}));
  ASSERT_TRUE(run({"campaign", "import", "--manifest", "export/manifest.csv", "--robot",
                   "export/robot.toml", "--out", "imported.h5"}));
  ASSERT_TRUE(run({"campaign", "process", "imported.h5", "--out", "a.h5", "--report", "a.json"}));
  ASSERT_TRUE(run({"campaign", "process", bundled, "--out", "b.h5", "--report", "b.json"}));
  auto a = read_campaign(folder / "a.h5");
  auto b = read_campaign(folder / "b.h5");
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->records.size(), b->records.size());
  ASSERT_EQ(a->modes.size(), b->modes.size());
  ASSERT_GT(a->modes.size(), 200u);
  double worst = 0.0;
  auto relative = [](double x, double y) {
    return std::abs(x - y) / std::max(std::abs(y), 1e-300);
  };
  for (std::size_t s = 0; s < a->modes.size(); ++s) {
    ASSERT_EQ(a->modes[s].posture_index, b->modes[s].posture_index);
    ASSERT_EQ(a->modes[s].direction, b->modes[s].direction);
    ASSERT_EQ(a->modes[s].modes.size(), b->modes[s].modes.size()) << "set " << s;
    for (std::size_t m = 0; m < a->modes[s].modes.size(); ++m) {
      const Mode& x = a->modes[s].modes[m];
      const Mode& y = b->modes[s].modes[m];
      worst = std::max({worst, relative(x.natural_frequency_hz, y.natural_frequency_hz),
                        relative(x.damping_ratio, y.damping_ratio),
                        relative(x.stiffness_n_per_m, y.stiffness_n_per_m),
                        std::abs(x.residue - y.residue) / std::abs(y.residue)});
    }
  }
  EXPECT_LE(worst, 1e-12);
  for (std::size_t k = 0; k < a->hit_assessments.size(); ++k) {
    EXPECT_EQ(a->hit_assessments[k].accepted, b->hit_assessments[k].accepted) << k;
  }
}

}  // namespace
}  // namespace redmill
