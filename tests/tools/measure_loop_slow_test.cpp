// The measuring loop of docs/posture-map.md (examples/measure_loop/run.sh) with the real binary:
// 8 maximin postures, then two rounds of 6 chosen by variance, each round simulated, processed,
// mapped (GP) and planned. The decision sd of each round's map, and the plan's changes between
// rounds, are printed (the table of the docs).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <map>
#include <sstream>
#include <string>

#include "tests/tools/cli_support.hpp"
#include "tests/tools/example_runner.hpp"

namespace redmill::testing {
namespace {

nlohmann::json read_json(const std::filesystem::path& file) {
  return nlohmann::json::parse(slurp(file));
}

// gamma_deg per point_id of a plan.csv.
std::map<int, double> planned_gamma(const std::filesystem::path& file) {
  std::istringstream in(slurp(file));
  std::string line;
  std::getline(in, line);  // header: point_id,gamma_deg,...
  std::map<int, double> out;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string id, gamma;
    std::getline(cells, id, ',');
    std::getline(cells, gamma, ',');
    out[std::stoi(id)] = std::stod(gamma);
  }
  return out;
}

TEST(MeasureLoop, EachVarianceRoundLowersTheDecisionSdAndThePlanSettles) {
  TemporaryFolder logs, out;
  const auto script = source_dir() / "examples" / "measure_loop" / "run.sh";
  // It runs beside the output folder (as run_example): the folder holds only the loop's files.
  const auto loop =
      run_program(logs.path(), "/bin/sh", {script.string(), REDMILL_EXE, out.path().string()});
  ASSERT_EQ(loop.exit_code, 0) << script << "\n" << describe(loop);

  const auto first = read_json(out / "design_0.json");
  EXPECT_EQ(first["design"], "maximin");  // no map yet
  EXPECT_EQ(first["postures"], 8);
  std::vector<double> sd;  // the decision sd of the map of rounds 0..r
  for (int r = 1; r <= 3; ++r) {
    const auto design = read_json(out / ("design_" + std::to_string(r) + ".json"));
    ASSERT_EQ(design["design"], "variance") << r;
    EXPECT_EQ(design["measured"], r == 1 ? 8 : r == 2 ? 14 : 20);
    EXPECT_LT(design["decision_sd_after"].get<double>(),
              design["decision_sd_before"].get<double>());
    sd.push_back(design["decision_sd_before"].get<double>());
  }
  // The truth's plan: the same job on the cell's ground truth at every node (a dense campaign
  // on the job's grid, its ground-truth modes, IDW: exact at the nodes).
  const std::string job = (source_dir() / "examples" / "measure_loop" / "job.toml").string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"campaign", "generate", "--gamma-min-deg", "-40",
                                 "--gamma-max-deg", "40", "--gamma-step-deg", "5", "--hits", "1",
                                 "--bad-hit-every", "0", "--out", "dense.h5"},
        std::vector<std::string>{"map", "build", "--campaign", "dense.h5", "--use-ground-truth",
                                 "--method", "idw", "--out", "truth.h5"},
        std::vector<std::string>{"optimize", "--job", job, "--map", "truth.h5", "--out", "truth",
                                 "--no-plots"}}) {
    const auto run = run_redmill(out.path(), args);
    ASSERT_EQ(run.exit_code, 0) << describe(run);
  }
  const auto truth = planned_gamma(out / "truth" / "plan.csv");
  std::printf(
      "round | postures | decision sd of its map | points whose gamma is not the truth's\n");
  std::vector<int> wrong;
  for (int r = 0; r <= 2; ++r) {
    const auto dir = out / ("plan_" + std::to_string(r));
    EXPECT_TRUE(read_json(dir / "summary.json")["success"].get<bool>()) << r;
    const auto gamma = planned_gamma(dir / "plan.csv");
    ASSERT_EQ(gamma.size(), truth.size());
    int differ = 0;
    for (const auto& [id, g] : gamma) differ += truth.at(id) != g ? 1 : 0;
    wrong.push_back(differ);
    std::printf("%d | %d | %.4f | %d of %zu\n", r, 8 + 6 * r, sd[static_cast<std::size_t>(r)],
                differ, truth.size());
  }
  // The rounds converge: the 20-posture map's decision is far less uncertain than the 8-posture
  // one's, and its plan is the truth's but at a point or two (a tie within the map's error).
  EXPECT_LT(sd[2], 0.5 * sd[0]);
  EXPECT_LE(wrong[2], 2);
  EXPECT_LE(wrong[2], wrong[0]);
}

}  // namespace
}  // namespace redmill::testing
