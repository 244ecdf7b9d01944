// Runs that would do nothing, or compute nothing meaningful, end with exit 2 and one line naming
// the input: a campaign whose every hit is rejected, NaN joint angles in a campaign edited by
// another tool, a NaN joint angle on the command line; an overflowing IDW power is the
// nearest-sample rule instead of null modes.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <limits>
#include <regex>
#include <string>
#include <vector>

#include "tests/reliability/run_redmill.hpp"
#include "tests/reliability/slot_job.hpp"
#include "tests/reliability/small_campaign.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::reliability {
namespace {

namespace fs = std::filesystem;
using redmill::testing::TemporaryFolder;

const std::vector<std::string> kGenerateOnePosture = {
    "campaign",        "generate", "--out",  "c.h5", "--points",        "1", "--gamma-min-deg", "0",
    "--gamma-max-deg", "0",        "--hits", "1",    "--bad-hit-every", "0"};

// Replaces every `from` by `to` in the text of `path`.
void replace_in_file(const fs::path& path, const std::string& from, const std::string& to) {
  std::string text = slurp(path);
  std::size_t at = 0;
  int count = 0;
  while ((at = text.find(from, at)) != std::string::npos) {
    text.replace(at, from.size(), to);
    at += to.size();
    ++count;
  }
  ASSERT_GT(count, 0) << from << " not in " << path;
  write_file(path, text);
}

// What a foreign tool (h5py, MATLAB) leaves after editing a joint angle: no content digest.
void set_joint_angle_without_digest(const fs::path& path, double value) {
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  hid_t dataset = H5Dopen2(file, "/postures/q_deg", H5P_DEFAULT);
  ASSERT_GE(dataset, 0);
  hid_t space = H5Dget_space(dataset);
  std::vector<double> q(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  ASSERT_GE(H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, q.data()), 0);
  q.at(2) = value;
  ASSERT_GE(H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, q.data()), 0);
  H5Sclose(space);
  H5Dclose(dataset);
  H5Adelete(file, "content_digest");
  H5Fclose(file);
}

TEST(NothingDone, CampaignWhoseEveryHitIsRejectedIsAnError) {
  TemporaryFolder dir;
  ASSERT_EQ(run_redmill(dir.path(), kGenerateOnePosture).exit_code, 0);
  const ProgramRun exported = run_redmill(dir.path(), {"campaign", "export", "c.h5", "--out", "x"});
  ASSERT_EQ(exported.exit_code, 0) << describe(exported);
  // The records hold 1024 samples; a pretrigger of 1000 leaves no room for the impulse, so the
  // hit check rejects every hit (weak_hit) although the manifest is valid.
  replace_in_file(dir / "x" / "manifest.csv", ",8192,100,", ",8192,1000,");
  const ProgramRun imported =
      run_redmill(dir.path(), {"campaign", "import", "--manifest", "x/manifest.csv", "--robot",
                               "x/robot.toml", "--out", "late.h5"});
  ASSERT_EQ(imported.exit_code, 0) << describe(imported);
  const ProgramRun r = run_redmill(dir.path(), {"campaign", "process", "late.h5", "--out", "p.h5"});
  EXPECT_EQ(r.signal, 0) << describe(r);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_TRUE(is_one_line_naming(r.err, "late.h5")) << describe(r);
  EXPECT_NE(r.err.find("every hit was rejected"), std::string::npos) << describe(r);
  EXPECT_NE(r.err.find("weak_hit"), std::string::npos) << describe(r);
  EXPECT_FALSE(fs::exists(dir / "p.h5"));
  EXPECT_TRUE(temporaries_in(dir.path()).empty());
  // The same campaign with its pretrigger as recorded is processed (the check above can fail).
  const ProgramRun good = run_redmill(dir.path(), {"campaign", "process", "c.h5", "--out", "p.h5"});
  EXPECT_EQ(good.exit_code, 0) << describe(good);
}

TEST(NothingDone, NanJointAnglesInACampaignAreRefusedBySummaryAndProcess) {
  TemporaryFolder dir;
  ASSERT_EQ(run_redmill(dir.path(), kGenerateOnePosture).exit_code, 0);
  set_joint_angle_without_digest(dir / "c.h5", std::numeric_limits<double>::quiet_NaN());
  const std::vector<std::vector<std::string>> commands = {
      {"campaign", "summary", "c.h5"}, {"campaign", "process", "c.h5", "--out", "p.h5"}};
  for (const auto& args : commands) {
    const ProgramRun r = run_redmill(dir.path(), args);
    SCOPED_TRACE(args[1]);
    EXPECT_EQ(r.signal, 0) << describe(r);
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_TRUE(is_one_line_naming(r.err, "c.h5")) << describe(r);
    EXPECT_NE(r.err.find("q_deg"), std::string::npos) << describe(r);
    EXPECT_NE(r.err.find("q3_deg"), std::string::npos) << describe(r);
  }
  EXPECT_FALSE(fs::exists(dir / "p.h5"));
  // A finite edit of the same angle (no digest either) is read: the NaN is what was refused.
  set_joint_angle_without_digest(dir / "c.h5", 12.5);
  EXPECT_EQ(run_redmill(dir.path(), {"campaign", "summary", "c.h5"}).exit_code, 0);
}

// The f_hz values of the x modes in a `map predict` output.
std::vector<double> x_frequencies(const std::string& json) {
  std::vector<double> f;
  const auto x = json.find("\"x\"");
  const auto y = json.find("\"y\"");
  const std::regex number("\"f_hz\": ([-+0-9.eE]+)");
  const std::string part = json.substr(x, y - x);
  for (auto it = std::sregex_iterator(part.begin(), part.end(), number);
       it != std::sregex_iterator(); ++it) {
    f.push_back(std::stod((*it)[1]));
  }
  return f;
}

TEST(NothingDone, MapPredictRefusesNanAndAHugeIdwPowerIsTheNearestSample) {
  TemporaryFolder dir;
  ASSERT_TRUE(small_processed_campaign(dir.path(), "10"));
  for (const char* power : {"1", "1e300"}) {
    const ProgramRun built = run_redmill(
        dir.path(), {"map", "build", "--campaign", "p.h5", "--out",
                     std::string("m") + power + ".h5", "--method", "idw", "--power", power});
    ASSERT_EQ(built.exit_code, 0) << describe(built);
  }
  const ProgramRun nan_q =
      run_redmill(dir.path(), {"map", "predict", "--map", "m1.h5", "--q-deg", "0,0,nan,0,0,0"});
  EXPECT_EQ(nan_q.signal, 0) << describe(nan_q);
  EXPECT_EQ(nan_q.exit_code, 2) << describe(nan_q);
  EXPECT_TRUE(is_one_line_naming(nan_q.err, "--q-deg")) << describe(nan_q);
  EXPECT_TRUE(nan_q.out.empty());

  // Sample 0 of the map is posture 0 (its joint angles from an export: the first manifest row);
  // a query 2 deg from it on joint 6 (the other samples are 10 deg of gamma away) with p = 1e300
  // gives exactly sample 0's modes, and p = 1 a blend.
  ASSERT_EQ(run_redmill(dir.path(), {"campaign", "export", "c.h5", "--out", "x"}).exit_code, 0);
  const std::string manifest = slurp(dir / "x" / "manifest.csv");
  const std::string row = manifest.substr(manifest.find('\n') + 1);
  std::vector<std::string> cells;
  for (std::size_t at = 0, next; cells.size() < 8; at = next + 1) {
    next = row.find(',', at);
    cells.push_back(row.substr(at, next - at));
  }
  std::string exact, near;
  for (int j = 0; j < 6; ++j) {
    const double q = std::stod(cells[2 + j]);  // after posture, point_id
    exact += (j > 0 ? "," : "") + std::to_string(q);
    near += (j > 0 ? "," : "") + std::to_string(j == 5 ? q + 2.0 : q);
  }
  const ProgramRun sample0 =
      run_redmill(dir.path(), {"map", "predict", "--map", "m1.h5", "--q-deg", exact});
  const ProgramRun huge =
      run_redmill(dir.path(), {"map", "predict", "--map", "m1e300.h5", "--q-deg", near});
  const ProgramRun blend =
      run_redmill(dir.path(), {"map", "predict", "--map", "m1.h5", "--q-deg", near});
  for (const ProgramRun* r : {&sample0, &huge, &blend}) {
    ASSERT_EQ(r->exit_code, 0) << describe(*r);
    EXPECT_EQ(r->out.find("null"), std::string::npos) << r->out;
  }
  const auto f0 = x_frequencies(sample0.out);
  const auto f_huge = x_frequencies(huge.out);
  const auto f_blend = x_frequencies(blend.out);
  ASSERT_FALSE(f0.empty());
  ASSERT_EQ(f_huge.size(), f0.size());
  ASSERT_EQ(f_blend.size(), f0.size());
  // (outputs carry 10 significant digits; the "exact" query is rounded to 1e-6 deg)
  for (std::size_t k = 0; k < f0.size(); ++k) EXPECT_NEAR(f_huge[k], f0[k], 1e-8 * f0[k]);
  EXPECT_GT(std::abs(f_blend[0] - f0[0]), 1e-6 * f0[0]) << "the blend equals sample 0";
}

TEST(NothingDone, HugeFeedRateIsRefused) {
  TemporaryFolder dir;
  write_file(dir / "job.toml",
             two_mode_job("spindle_rpm = 5000\naxial_depth_mm = 1.0\nfeed_mm_per_min = 1e300\n"));
  for (const char* command : {"stability", "dri"}) {
    const ProgramRun r = run_redmill(dir.path(), {command, "--job", "job.toml"});
    SCOPED_TRACE(command);
    EXPECT_EQ(r.signal, 0) << describe(r);
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_TRUE(is_one_line_naming(r.err, "job.toml")) << describe(r);
    EXPECT_NE(r.err.find("feed_mm_per_min"), std::string::npos) << describe(r);
  }
}

}  // namespace
}  // namespace redmill::reliability
