// The measuring loop of docs/posture-map.md on the synthetic cell: campaign design -> campaign
// generate --postures -> campaign process -> map build -> campaign design --map -> optimize.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <string>

#include "tests/support/test_support.hpp"
#include "tests/tools/cli_support.hpp"

namespace redmill::testing {
namespace {

TEST(CampaignDesignCli, DesignMeasureMapAndDesignAgainShrinksTheCoveringRadius) {
  TemporaryFolder tmp;
  const auto data = datasets_dir() / "paper_cell";
  const std::string robot = (data / "robot.toml").string();
  const std::string path = (data / "slots.csv").string();
  const std::vector<std::string> grid = {"--gamma-min-deg", "-40", "--gamma-max-deg", "40"};
  auto args = std::vector<std::string>{"campaign", "design",   "--robot", robot,   "--path",
                                       path,       "--budget", "18",      "--out", "postures.csv"};
  args.insert(args.end(), grid.begin(), grid.end());
  const auto first = run_redmill(tmp.path(), args);
  ASSERT_EQ(first.exit_code, 0) << describe(first);
  const auto first_summary = nlohmann::json::parse(first.out);
  EXPECT_EQ(first_summary["postures"], 18);
  EXPECT_FALSE(first_summary.contains("covering_radius_before_deg"));

  const auto generated = run_redmill(
      tmp.path(), {"campaign", "generate", "--postures", "postures.csv", "--out", "c18.h5"});
  ASSERT_EQ(generated.exit_code, 0) << describe(generated);
  EXPECT_EQ(nlohmann::json::parse(generated.out)["postures"], 18);
  const auto processed =
      run_redmill(tmp.path(), {"campaign", "process", "c18.h5", "--out", "p18.h5"});
  ASSERT_EQ(processed.exit_code, 0) << describe(processed);
  const auto map = run_redmill(
      tmp.path(), {"map", "build", "--campaign", "p18.h5", "--method", "gp", "--out", "m18.h5"});
  ASSERT_EQ(map.exit_code, 0) << describe(map);

  args = {"campaign", "design", "--robot",  robot, "--path", path,
          "--map",    "m18.h5", "--budget", "8",   "--out",  "next.csv"};
  args.insert(args.end(), grid.begin(), grid.end());
  const auto second = run_redmill(tmp.path(), args);
  ASSERT_EQ(second.exit_code, 0) << describe(second);
  const auto summary = nlohmann::json::parse(second.out);
  EXPECT_EQ(summary["measured"], 18);
  // The map's samples are the designed postures, so the radius before is the first design's.
  EXPECT_NEAR(summary["covering_radius_before_deg"].get<double>(),
              first_summary["covering_radius_after_deg"].get<double>(), 1e-6);
  EXPECT_LT(summary["covering_radius_after_deg"].get<double>(),
            summary["covering_radius_before_deg"].get<double>());

  // With the job and the GP map: the variance design, what each pick removes in postures.csv.
  const std::string job = (source_dir() / "examples" / "measure_loop" / "job.toml").string();
  args = {"campaign", "design", "--robot", robot,      "--path", path,    "--map",
          "m18.h5",   "--job",  job,       "--budget", "3",      "--out", "variance.csv"};
  const auto variance = run_redmill(tmp.path(), args);
  ASSERT_EQ(variance.exit_code, 0) << describe(variance);
  const auto variance_summary = nlohmann::json::parse(variance.out);
  EXPECT_EQ(variance_summary["design"], "variance");
  EXPECT_LT(variance_summary["decision_sd_after"].get<double>(),
            variance_summary["decision_sd_before"].get<double>());
  const std::string variance_csv = slurp(tmp / "variance.csv");
  EXPECT_NE(variance_csv.find(",rho_sd_sum,objective_sd_sum,decision_sd,decision_sd_reduction\n"),
            std::string::npos);

  // A map without variance: the maximin fallback with a note; optimize asked for probabilities
  // uses the point values and says so.
  const auto idw = run_redmill(
      tmp.path(), {"map", "build", "--campaign", "p18.h5", "--method", "idw", "--out", "idw.h5"});
  ASSERT_EQ(idw.exit_code, 0) << describe(idw);
  args = {"campaign", "design", "--robot", robot,      "--path", path,    "--map",
          "idw.h5",   "--job",  job,       "--budget", "3",      "--out", "fallback.csv"};
  const auto fallback = run_redmill(tmp.path(), args);
  ASSERT_EQ(fallback.exit_code, 0) << describe(fallback);
  EXPECT_EQ(nlohmann::json::parse(fallback.out)["design"], "maximin");
  EXPECT_NE(fallback.err.find("note: map method idw: no predictive variance"), std::string::npos)
      << fallback.err;
  write_file(tmp / "probable.toml", slurp(job) + "min_stability_probability = 0.99\n");
  std::string probable = slurp(tmp / "probable.toml");
  // The job's relative paths, absolute here.
  for (const std::string key : {"robot = \"", "cl_file = \""}) {
    const auto at = probable.find(key);
    probable.insert(at + key.size(), (source_dir() / "examples" / "measure_loop").string() + "/");
  }
  write_file(tmp / "probable.toml", probable);
  const auto point_values = run_redmill(
      tmp.path(), {"optimize", "--job", "probable.toml", "--map", "idw.h5", "--out", "plan"});
  ASSERT_EQ(point_values.exit_code, 0) << describe(point_values);
  EXPECT_EQ(nlohmann::json::parse(slurp(tmp / "plan" / "summary.json"))["uncertainty"], "none");
  EXPECT_NE(point_values.err.find("note: "), std::string::npos) << point_values.err;

  // Budget 0: one line naming the flag, exit 2, nothing written.
  args = {"campaign", "design",   "--robot", robot,   "--path",
          path,       "--budget", "0",       "--out", "z.csv"};
  const auto zero = run_redmill(tmp.path(), args);
  EXPECT_EQ(zero.exit_code, 2) << describe(zero);
  EXPECT_NE(zero.err.find("--budget 0: must be >= 1"), std::string::npos) << zero.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "z.csv"));

  // A postures row outside the limits: one line naming the file, the line and the joint, nothing
  // written.
  std::ofstream(tmp / "bad.csv") << "point_id,gamma_deg,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg\n"
                                    "1,0,0,40,30,0,170,0\n";
  const auto bad =
      run_redmill(tmp.path(), {"campaign", "generate", "--postures", "bad.csv", "--out", "bad.h5"});
  EXPECT_EQ(bad.exit_code, 2) << describe(bad);
  EXPECT_NE(bad.err.find("bad.csv: line 2: q5_deg = 170"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("outside the robot's limits"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "bad.h5"));
}

}  // namespace
}  // namespace redmill::testing
