// The optimizer's job reader (planner/optimizer_job.hpp) and the map it loads from a campaign
// (planner/posture_map_source.hpp): every key, the modes policy, kinematics-only jobs, errors that
// name file, key and value, and a processed campaign used as processed.
#include "planner/optimizer_job.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

#include "modal/campaign_io.hpp"
#include "planner/posture_map_source.hpp"
#include "tests/support/schema_doc.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::planner {
namespace {

using redmill::testing::datasets_dir;
using redmill::testing::TemporaryFolder;

constexpr double kDeg = std::numbers::pi / 180.0;

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

const char* const kCut = R"(
[tool]
teeth = 3
diameter_mm = 6.0

[material]
kt_n_per_mm2 = 1661.8
kr_n_per_mm2 = 1240.8

[cut]
milling = "slot"
spindle_rpm = 5000
axial_depth_mm = 1.0
feed_mm_per_min = 120

[dri]
definition = "literal"

[sdm]
steps = 30
)";

// Every optimizer key, with values that differ from the defaults.
std::string every_key_job() {
  const auto data = datasets_dir() / "paper_cell";
  return "robot = \"" + (data / "robot.toml").string() + "\"\nmap = \"maps/map.h5\"\n" + kCut +
         "\n[path]\ncl_file = \"" + (data / "slots.csv").string() +
         "\"\n\n[gamma]\nmin_deg = -30\nmax_deg = 20\nstep_deg = 2.5\nobjective = \"ra\"\n"
         "smooth = false\njoint_jump_weight_per_deg = 0.5\nmax_joint_jump_deg = 12\n"
         "threads = 3\ndynamics = true\nwarm_start = true\nreuse_tolerance = 2e-5\n"
         "adaptive_stride = 6\nadaptive_rho_tolerance = 0.004\nadaptive_dri_tolerance = 0.03\n";
}

Expected<OptimizerJob> parse(const std::string& text, bool map_elsewhere = false) {
  auto document = TomlDocument::parse(text, "job.toml");
  if (!document) return tl::unexpected(document.error());
  return parse_optimizer_job(*document, map_elsewhere);
}

std::string error_of(const std::string& text) {
  auto job = parse(text);
  EXPECT_FALSE(job) << "accepted:\n" << text;
  return job ? std::string() : job.error().message;
}

TEST(OptimizerJob, ReadsEveryKey) {
  auto job = parse(every_key_job());
  ASSERT_TRUE(job) << job.error().message;
  EXPECT_TRUE(job->has_cut);
  EXPECT_EQ(job->map_kind, MapSourceKind::kMapFile);
  EXPECT_EQ(job->map_file, std::filesystem::path("maps/map.h5"));  // parsed text: no folder
  EXPECT_EQ(job->path.size(), 15u);
  EXPECT_EQ(job->path.front().id, 1);
  const auto& o = job->options;
  EXPECT_NEAR(o.gamma_min_rad, -30 * kDeg, 1e-15);
  EXPECT_NEAR(o.gamma_max_rad, 20 * kDeg, 1e-15);
  EXPECT_NEAR(o.gamma_step_rad, 2.5 * kDeg, 1e-15);
  EXPECT_EQ(o.objective, Objective::kRa);
  EXPECT_FALSE(o.smooth);
  EXPECT_NEAR(o.joint_jump_weight_per_rad, 0.5 / kDeg, 1e-9);
  EXPECT_NEAR(o.max_joint_jump_rad, 12 * kDeg, 1e-15);
  EXPECT_EQ(o.threads, 3);
  EXPECT_TRUE(o.dynamics);
  // The cut tables, [dri] and [sdm] included, are those of the stability job.
  EXPECT_EQ(job->cut.job.tool.teeth, 3);
  EXPECT_EQ(job->cut.response.definition, stability::DriDefinition::kLiteral);
  EXPECT_EQ(o.sdm.steps, 30);
  EXPECT_TRUE(job->cut.job.modes.x.empty() && job->cut.job.modes.y.empty());
  // The path shortcuts ([gamma], kept beside the [sdm] table's settings).
  EXPECT_TRUE(o.sdm.warm_start);
  EXPECT_EQ(o.sdm.reuse_tolerance, 2e-5);
  EXPECT_EQ(o.adaptive_stride, 6);
  EXPECT_EQ(o.adaptive_rho_tolerance, 0.004);
  EXPECT_EQ(o.adaptive_dri_tolerance, 0.03);
}

TEST(OptimizerJob, PathsAreRelativeToTheJobFile) {
  TemporaryFolder folder;
  std::filesystem::create_directories(folder / "sub");
  std::filesystem::copy_file(datasets_dir() / "paper_cell" / "slots.csv", folder / "sub" / "p.csv");
  std::string text =
      replaced(every_key_job(), "cl_file = \"" + (datasets_dir() / "paper_cell/slots.csv").string(),
               "cl_file = \"sub/p.csv");
  std::ofstream(folder / "job.toml") << text;
  auto job = read_optimizer_job(folder / "job.toml");
  ASSERT_TRUE(job) << job.error().message;
  EXPECT_EQ(job->cl_file, folder.path() / "sub" / "p.csv");
  EXPECT_EQ(job->map_file, folder.path() / "maps" / "map.h5");
}

TEST(OptimizerJob, ErrorsNameFileKeyAndValue) {
  const std::string t = every_key_job();
  EXPECT_EQ(error_of(replaced(t, "step_deg = 2.5", "step_deg = 0")),
            "job.toml: gamma.step_deg = 0: must lie in (0, 360]");
  EXPECT_EQ(error_of(replaced(t, "objective = \"ra\"", "objective = \"chatter\"")),
            "job.toml: gamma.objective = \"chatter\": must be \"dri\", \"ra\" or \"sle\"");
  EXPECT_EQ(
      error_of(replaced(t, "threads = 3", "treads = 3")),
      "job.toml: gamma.treads = 3: unknown key (valid keys of [gamma]: min_deg, max_deg, "
      "step_deg, objective, smooth, joint_jump_weight_per_deg, max_joint_jump_deg, threads, "
      "extrapolation, max_map_relative_sd, sample_box_margin_deg, hull_margin, uncertainty_draws, "
      "min_stability_probability, objective_quantile, dynamics, warm_start, reuse_tolerance, "
      "adaptive_stride, "
      "adaptive_rho_tolerance, adaptive_dri_tolerance)");
  EXPECT_EQ(error_of(replaced(t, "adaptive_stride = 6", "adaptive_stride = 0")),
            "job.toml: gamma.adaptive_stride = 0: must lie in [1, 1024]");
  EXPECT_EQ(error_of(replaced(t, "reuse_tolerance = 2e-5", "reuse_tolerance = 0.5")),
            "job.toml: gamma.reuse_tolerance = 0.5: must lie in [0, 0.01]");
  EXPECT_EQ(
      error_of(replaced(t, "[path]\ncl_file", "[path]\nfile")).rfind("job.toml: path.file = ", 0),
      0u);
  EXPECT_EQ(
      error_of(replaced(t, "map = ", "mapp = ")),
      "job.toml: mapp = \"maps/map.h5\": unknown key (valid keys of the top level: robot, "
      "map, campaign, map_method, path, gamma, tool, material, cut, modes, modes_file, lobes, "
      "sdm, dri, runout)");
  EXPECT_EQ(
      error_of(replaced(t, "map = \"maps/map.h5\"", "map = \"maps/map.h5\"\ncampaign = \"c.h5\"")),
      "job.toml: map and campaign: give one of them, not both");
  EXPECT_EQ(error_of(replaced(t, "map = \"maps/map.h5\"", "")),
            "job.toml: map / campaign: missing (give one of them, or gamma.dynamics = false)");
  EXPECT_TRUE(parse(replaced(t, "map = \"maps/map.h5\"", ""), /*map_elsewhere=*/true));
  EXPECT_NE(error_of(replaced(t, "robot = \"", "robot = \"nowhere/")).find("job.toml: robot: "),
            std::string::npos);
}

TEST(OptimizerJob, UncertaintyKeysAreReadAndCheckedNamingFileKeyAndValue) {
  const std::string t = every_key_job();
  auto job = parse(replaced(t, "threads = 3",
                            "threads = 3\nuncertainty_draws = 64\nmin_stability_probability = "
                            "0.9\nobjective_quantile = 0.8"));
  ASSERT_TRUE(job) << job.error().message;
  EXPECT_EQ(job->options.uncertainty_draws, 64);
  EXPECT_EQ(job->options.min_stability_probability, 0.9);
  EXPECT_EQ(job->options.objective_quantile, 0.8);
  auto defaults = parse(t);
  ASSERT_TRUE(defaults);
  EXPECT_EQ(defaults->options.uncertainty_draws, 32);
  EXPECT_EQ(defaults->options.min_stability_probability, 0.95);
  EXPECT_EQ(defaults->options.objective_quantile, 0.0);
  for (const char* bad : {"0", "1", "1.5", "-0.1"}) {
    EXPECT_EQ(
        error_of(replaced(t, "threads = 3",
                          std::string("threads = 3\nmin_stability_probability = ") + bad)),
        std::string("job.toml: gamma.min_stability_probability = ") + bad + ": must be in (0, 1)");
  }
  EXPECT_EQ(error_of(replaced(t, "threads = 3", "threads = 3\nsample_box_margin_deg = -1")),
            "job.toml: gamma.sample_box_margin_deg = -1: must not be negative");
  auto margin = parse(replaced(t, "threads = 3", "threads = 3\nsample_box_margin_deg = 3"));
  ASSERT_TRUE(margin) << margin.error().message;
  EXPECT_NEAR(margin->options.sample_box_margin_rad, deg_to_rad(3.0), 1e-15);
  EXPECT_NEAR(defaults->options.sample_box_margin_rad, deg_to_rad(360.0), 1e-15);
  EXPECT_TRUE(defaults->options.hull_margin);
  auto no_margin = parse(replaced(t, "threads = 3", "threads = 3\nhull_margin = false"));
  ASSERT_TRUE(no_margin) << no_margin.error().message;
  EXPECT_FALSE(no_margin->options.hull_margin);
  EXPECT_EQ(error_of(replaced(t, "threads = 3", "threads = 3\nhull_margin = 1")),
            "job.toml: gamma.hull_margin = 1: must be true or false");
  EXPECT_EQ(error_of(replaced(t, "threads = 3", "threads = 3\nobjective_quantile = 0.2")),
            "job.toml: gamma.objective_quantile = 0.2: must be 0 (the mean) or in [0.5, 1)");
  EXPECT_EQ(error_of(replaced(t, "threads = 3", "threads = 3\nuncertainty_draws = 1")),
            "job.toml: gamma.uncertainty_draws = 1: must be 0 (off) or in [2, 1024]");
}

TEST(OptimizerJob, ModesAreForbidden) {
  const std::string with_modes = every_key_job() +
                                 "\n[[modes.x]]\nf_hz = 300.0\nzeta = 0.04\n"
                                 "stiffness_n_per_m = 1.0e7\n";
  EXPECT_EQ(error_of(with_modes),
            "job.toml: modes = (table): not allowed here (in an optimizer job the map predicts "
            "the tool-tip modes at every posture)");
}

TEST(OptimizerJob, KinematicsOnlyNeedsNoMapAndNoCut) {
  const auto data = datasets_dir() / "paper_cell";
  const std::string text = "robot = \"" + (data / "robot.toml").string() +
                           "\"\n[path]\ncl_file = \"" + (data / "slots.csv").string() +
                           "\"\n[gamma]\ndynamics = false\n";
  auto job = parse(text);
  ASSERT_TRUE(job) << job.error().message;
  EXPECT_FALSE(job->has_cut);
  EXPECT_EQ(job->map_kind, MapSourceKind::kNone);
  EXPECT_FALSE(job->options.dynamics);
  // With dynamics the cut tables are required again.
  EXPECT_EQ(error_of(replaced(text, "dynamics = false", "dynamics = true")),
            "job.toml: tool: missing (required)");
}

TEST(OptimizerJob, EveryKeyIsDocumentedInTheInterfaceDoc) {
  redmill::testing::expect_schema_documented(optimizer_job_schema(), "Optimizer keys (top level)");
}

// A campaign that holds modes is used as processed: its stored modes and the options recorded
// with them, even though its raw records are still in the file (processing them again would take
// seconds and give other modes).
TEST(PostureMapSource, ProcessedCampaignIsUsedAsProcessed) {
  auto campaign = read_campaign(datasets_dir() / "paper_cell" / "campaign.h5");
  ASSERT_TRUE(campaign) << campaign.error().message;
  ASSERT_FALSE(campaign->records.empty());
  campaign->modes = campaign->ground_truth;  // as if identified exactly
  // With shapes too, when the campaign has them (the bundled oriented cell): a map of shapes.
  campaign->oriented_modes = campaign->oriented_ground_truth;
  campaign->modes_processing = "estimator H1, test options";
  TemporaryFolder folder;
  ASSERT_TRUE(write_campaign(folder / "processed.h5", *campaign));

  CampaignMapOptions paper;  // the paper's IDW, exact at the samples
  paper.method = {false, idw::MapMethod::kIdw};
  auto loaded = map_from_campaign(folder / "processed.h5", paper);
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_NE(loaded->description.find("stored modes (made with estimator H1, test options)"),
            std::string::npos)
      << loaded->description;
  EXPECT_EQ(loaded->description.find("processed on the fly"), std::string::npos);
  // IDW power 1 over all samples reproduces a sample's own modes at its posture.
  const auto& sample = loaded->map.samples().at(7);
  const auto prediction = loaded->map.predict(sample.q_rad);
  ASSERT_FALSE(prediction.modes[0].empty());
  EXPECT_NEAR(prediction.modes[0][0].mode.stiffness_n_per_m / sample.modes[0][0].stiffness_n_per_m,
              1.0, 1e-9);
}

}  // namespace
}  // namespace redmill::planner
