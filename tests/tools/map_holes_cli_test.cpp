// `map build` and `map predict` on an oriented campaign in which some postures lost a mode (the
// bundled cell's ground truth with its 1300 Hz mode deleted at 15 postures): the map is built,
// its summary counts the samples of each mode, a prediction at such a posture says the mode is
// missing there and interpolates it from the postures that have it, and a mode at too few
// postures is dropped with a note.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "modal/campaign_io.hpp"
#include "modal/constants.hpp"
#include "tests/support/test_support.hpp"
#include "tests/tools/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using redmill::testing::describe;
using redmill::testing::ProgramRun;
using redmill::testing::run_redmill;
using redmill::testing::TemporaryFolder;

constexpr double kWeakHz = 1300.0;
bool lost(std::size_t posture) { return posture % 9 == 4; }  // 15 of 135

// The bundled campaign's oriented ground truth without the 1300 Hz mode at the `lost` postures
// (holes), or without those postures altogether (`remove`).
redmill::Campaign edited(const redmill::Campaign& bundled, bool remove) {
  redmill::Campaign c = bundled;
  c.oriented_modes.clear();  // the ground truth only
  std::vector<redmill::PostureShapedModes> truth;
  for (auto set : c.oriented_ground_truth) {
    if (lost(static_cast<std::size_t>(set.posture_index))) {
      if (remove) continue;
      set.modes.erase(std::remove_if(set.modes.begin(), set.modes.end(),
                                     [](const redmill::ShapedMode& m) {
                                       return std::abs(m.mode.natural_frequency_hz - kWeakHz) < 1.0;
                                     }),
                      set.modes.end());
    }
    truth.push_back(set);
  }
  c.oriented_ground_truth = truth;
  return c;
}

std::string q_deg(const redmill::Posture& p) {
  std::string text;
  for (int j = 0; j < 6; ++j) {
    text += (j ? "," : "") + std::to_string(p.q_rad[j] * redmill::kDegPerRad);
  }
  return text;
}

const json* weak_mode(const json& prediction) {
  for (const auto& m : prediction.at("oriented_modes")) {
    if (std::abs(m.at("f_hz").get<double>() - kWeakHz) < 1.0) return &m;
  }
  return nullptr;
}

TEST(MapHolesCli, MapBuildTakesPosturesThatLostAModeAndSaysHowManyHaveEach) {
  TemporaryFolder tmp;
  auto bundled =
      redmill::read_campaign(redmill::testing::datasets_dir() / "paper_cell" / "campaign.h5");
  ASSERT_TRUE(bundled) << bundled.error().message;
  ASSERT_EQ(bundled->postures.size(), 135u);
  ASSERT_TRUE(redmill::write_campaign(tmp / "holes.h5", edited(*bundled, false)));
  ASSERT_TRUE(redmill::write_campaign(tmp / "fewer.h5", edited(*bundled, true)));
  const std::vector<std::string> idw = {"--use-ground-truth", "--method", "idw", "--power", "2",
                                        "--neighbours",       "6"};
  const auto build = [&](const std::string& campaign, const std::string& out,
                         std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"map", "build", "--campaign", campaign, "--out", out};
    args.insert(args.end(), idw.begin(), idw.end());
    args.insert(args.end(), extra.begin(), extra.end());
    const ProgramRun r = run_redmill(tmp.path(), args);
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    return r.exit_code == 0 ? json::parse(r.out) : json::object();
  };
  const json summary = build("holes.h5", "holes_map.h5");
  ASSERT_TRUE(summary.contains("mode_samples")) << summary.dump();
  EXPECT_EQ(summary.at("modes_x"), 4);
  EXPECT_EQ(summary.at("dropped_modes"), json::array());
  int weak = -1;
  for (const auto& m : summary.at("mode_samples")) {
    const bool is_weak =
        m.at("mode_label").get<std::string>().find("(1300 Hz") != std::string::npos;
    EXPECT_EQ(m.at("samples"), is_weak ? 120 : 135) << m.dump();
    if (is_weak) weak = m.at("mode");
  }
  ASSERT_GE(weak, 0) << summary.dump();
  build("fewer.h5", "fewer_map.h5");

  for (std::size_t p : {4u, 40u, 94u}) {
    ASSERT_TRUE(lost(p));
    const auto predict = [&](const std::string& map) {
      const ProgramRun r = run_redmill(
          tmp.path(), {"map", "predict", "--map", map, "--q-deg", q_deg(bundled->postures[p])});
      EXPECT_EQ(r.exit_code, 0) << describe(r);
      return std::pair{r.exit_code == 0 ? json::parse(r.out) : json::object(), r.err};
    };
    const auto [holes, holes_err] = predict("holes_map.h5");
    const auto [fewer, fewer_err] = predict("fewer_map.h5");
    EXPECT_EQ(holes.at("modes_missing_at_nearest"), json::array({weak}));
    EXPECT_NE(holes_err.find("is not in the nearest sample"), std::string::npos) << holes_err;
    EXPECT_EQ(fewer.at("modes_missing_at_nearest"), json::array());
    // The 1300 Hz mode comes from the postures that have it: exactly what a map of those postures
    // alone predicts there (IDW over the same samples), so the holes cost nothing beyond the
    // samples they remove.
    const json* a = weak_mode(holes);
    const json* b = weak_mode(fewer);
    ASSERT_TRUE(a != nullptr && b != nullptr) << holes.dump();
    for (const char* key : {"f_hz", "zeta", "stiffness_n_per_m"}) {
      EXPECT_NEAR(a->at(key).get<double>() / b->at(key).get<double>(), 1.0, 1e-9) << key;
    }
    double dot = 0.0;  // a shape's sign is arbitrary
    for (int c = 0; c < 3; ++c)
      dot += a->at("shape")[c].get<double>() * b->at("shape")[c].get<double>();
    EXPECT_NEAR(std::abs(dot), 1.0, 1e-9);
    // The modes the posture has: its own (IDW is exact at a sample).
    for (const auto& set : bundled->oriented_ground_truth) {
      if (set.posture_index != static_cast<int>(p)) continue;
      for (const auto& truth : set.modes) {
        if (std::abs(truth.mode.natural_frequency_hz - kWeakHz) < 1.0) continue;
        bool found = false;
        for (const auto& m : holes.at("oriented_modes")) {
          const Eigen::Vector3d u(m.at("shape")[0], m.at("shape")[1], m.at("shape")[2]);
          if (std::abs(m.at("f_hz").get<double>() / truth.mode.natural_frequency_hz - 1.0) < 1e-9 &&
              std::abs(std::abs(u.dot(truth.shape.normalized())) - 1.0) < 1e-9) {
            found = true;
          }
        }
        EXPECT_TRUE(found) << truth.mode.natural_frequency_hz << " Hz at posture " << p;
      }
    }
  }

  // At 130 samples per mode the 1300 Hz mode (120) is dropped, and the summary says so.
  const json strict = build("holes.h5", "strict.h5", {"--min-mode-samples", "130"});
  EXPECT_EQ(strict.at("modes_x"), 3);
  ASSERT_EQ(strict.at("dropped_modes").size(), 1u);
  EXPECT_NE(strict.at("dropped_modes")[0].get<std::string>().find("(1300 Hz"), std::string::npos)
      << strict.dump();
}

}  // namespace
