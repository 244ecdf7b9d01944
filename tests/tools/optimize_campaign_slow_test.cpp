// `redmill optimize` with a campaign: a processed campaign is used as processed (its stored modes
// and the options recorded with them), a raw one is processed on the fly; summary.json says which.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <string>

#include "tests/support/program_run.hpp"
#include "tests/support/test_support.hpp"
#include "tests/tools/example_runner.hpp"

namespace redmill::testing {
namespace {

std::string optimize_with_campaign(const TemporaryFolder& tmp, const std::string& name,
                                   const std::filesystem::path& campaign) {
  const auto data = datasets_dir() / "paper_cell";
  {
    std::ofstream job(tmp / (name + ".toml"));
    job << "robot = \"" << (data / "robot.toml").string() << "\"\ncampaign = \""
        << campaign.string() << "\"\n[path]\ncl_file = \"" << (data / "slots.csv").string()
        << "\"\n[tool]\nteeth = 3\ndiameter_mm = 6.0\n[material]\nkt_n_per_mm2 = 1661.8\n"
           "kr_n_per_mm2 = 1240.8\n[cut]\nmilling = \"slot\"\nspindle_rpm = 5000\n"
           "axial_depth_mm = 1.0\nfeed_mm_per_min = 120\n[gamma]\nmin_deg = -40\nmax_deg = 40\n"
           "step_deg = 40\n";
  }
  const auto out = tmp / name;
  const auto optimized =
      run_redmill(tmp.path(), {"optimize", "--no-plots", "--job", (tmp / (name + ".toml")).string(),
                               "--out", out.string()});
  EXPECT_EQ(optimized.exit_code, 0) << describe(optimized);
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"), nullptr, false);
  EXPECT_TRUE(summary.is_object());
  return summary.is_object() ? summary.value("map_source", std::string()) : std::string();
}

TEST(OptimizeCampaign, ProcessedCampaignIsUsedAsProcessedAndARawOneIsProcessed) {
  TemporaryFolder tmp;
  const auto raw = datasets_dir() / "paper_cell" / "campaign.h5";
  const auto processed_run = run_redmill(
      tmp.path(), {"campaign", "process", raw.string(), "--band-hz", "100:1500", "--out",
                   (tmp / "processed.h5").string(), "--report", (tmp / "process.json").string()});
  ASSERT_EQ(processed_run.exit_code, 0) << describe(processed_run);

  const std::string processed = optimize_with_campaign(tmp, "processed", tmp / "processed.h5");
  EXPECT_NE(processed.find("stored modes (made with estimator H1"), std::string::npos) << processed;
  EXPECT_NE(processed.find("band 100..1500 Hz"), std::string::npos) << processed;
  EXPECT_EQ(processed.find("processed on the fly"), std::string::npos) << processed;

  const std::string on_the_fly = optimize_with_campaign(tmp, "raw", raw);
  EXPECT_NE(on_the_fly.find("processed on the fly with estimator H1"), std::string::npos)
      << on_the_fly;
  EXPECT_NE(on_the_fly.find("band 150..1600 Hz"), std::string::npos) << on_the_fly;
}

}  // namespace
}  // namespace redmill::testing
