// `redmill campaign import --manifest` and `campaign export` from the command line: IK postures
// with the bundled paper-cell robot, refusal of an existing output, one-line errors with exit 2
// and nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "modal/campaign_io.hpp"
#include "tests/support/test_support.hpp"
#include "tests/tools/cli_support.hpp"

namespace redmill {
namespace {

namespace fs = std::filesystem;
using testing::describe;
using testing::run_redmill;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

class ManifestCli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ofstream hit(folder / "hit.csv");
    hit << "time_s,hammer,acc_x,acc_y\n";
    for (int k = 0; k < 64; ++k) {
      hit << k / 1024.0 << "," << (k < 4 ? 100.0 : 0.0) << "," << std::sin(0.3 * k) << ","
          << std::cos(0.2 * k) << "\n";
    }
    fs::copy_file(testing::datasets_dir() / "paper_cell" / "robot.toml", folder / "robot.toml");
    bundled = read_campaign(testing::datasets_dir() / "paper_cell" / "campaign.h5").value();
  }
  void manifest(const std::string& rows) {
    std::ofstream(folder / "m.csv")
        << "posture,x_mm,y_mm,z_mm,i,j,k,gamma_deg,reference_q_deg,hit_direction,file,"
           "force_channel,response_channels\n"
        << rows;
  }
  testing::ProgramRun import(std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"campaign", "import",     "--manifest", "m.csv",
                                  "--robot",  "robot.toml", "--out",      "c.h5"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_redmill(folder.path(), args);
  }
  std::string reference_of(const Posture& p) {
    std::string text;
    for (int j = 0; j < 6; ++j) text += (j ? ";" : "") + std::to_string(p.q_rad[j] / kDeg);
    return text;
  }
  testing::TemporaryFolder folder;
  Campaign bundled;
};

TEST_F(ManifestCli, ClPoseIsSolvedOnTheBranchNearestTheReference) {
  // Posture 0 of the bundled campaign: point 1 (935, -95, 121.2 mm), gamma -40 deg.
  const Posture& p0 = bundled.postures[0];
  manifest("p1,935,-95,121.2,0,0,1,-40," + reference_of(p0) + ",x,hit.csv,1,x=2;y=3\n" +
           "p1,935,-95,121.2,0,0,1,-40,,y,hit.csv,1,y=3\n");
  const auto r = import();
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  auto c = read_campaign(folder / "c.h5");
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_EQ(c->postures.size(), 1u);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(c->postures[0].q_rad[j], p0.q_rad[j], 1e-6) << j;
  EXPECT_NEAR(c->postures[0].tcp_position_m[0], 0.935, 1e-9);
  EXPECT_NEAR(c->postures[0].tcp_position_m[1], -0.095, 1e-9);
  EXPECT_NEAR(c->postures[0].gamma_rad, -40 * kDeg, 1e-12);
  ASSERT_EQ(c->records.size(), 3u);  // x hit: x and y channels; y hit: y channel
  EXPECT_EQ(c->records[1].excitation_direction, Direction::kX);
  EXPECT_EQ(c->records[1].response_direction, Direction::kY);
  EXPECT_EQ(c->records[0].sample_rate_hz, 1024.0);
  EXPECT_EQ(c->robot.format, "toml");
}

TEST_F(ManifestCli, ExistingOutputIsRefusedWithoutAppendOrForce) {
  manifest("a,935,-95,121.2,0,0,1,0,,x,hit.csv,1,x=2\n");
  ASSERT_EQ(import().exit_code, 0);
  const std::string before = testing::slurp(folder / "c.h5");
  const auto refused = import();
  EXPECT_EQ(refused.exit_code, 2) << describe(refused);
  EXPECT_NE(refused.err.find("c.h5: exists"), std::string::npos) << refused.err;
  EXPECT_EQ(testing::slurp(folder / "c.h5"), before);
  const auto appended = import({"--append"});
  ASSERT_EQ(appended.exit_code, 0) << describe(appended);
  auto c = read_campaign(folder / "c.h5");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->postures.size(), 1u);  // the same pose: the same posture
  ASSERT_EQ(c->records.size(), 2u);
  EXPECT_EQ(c->records[1].hit_index, 1);
  ASSERT_EQ(import({"--force"}).exit_code, 0);
  EXPECT_EQ(read_campaign(folder / "c.h5")->records.size(), 1u);
  // The --input form refuses an existing output too.
  const auto old_form = run_redmill(folder.path(), {"campaign", "import", "--input", "hit.csv",
                                                    "--direction", "x", "--out", "c.h5"});
  EXPECT_EQ(old_form.exit_code, 2) << describe(old_form);
}

TEST_F(ManifestCli, BadRowsAreOneLineExit2AndNothingWritten) {
  const std::string good = "a,935,-95,121.2,0,0,1,0,,x,hit.csv,1,x=2\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"b,3935,-95,121.2,0,0,1,0,,x,hit.csv,1,x=2\n",
       "m.csv: line 3, column x_mm: posture 'b': the robot cannot reach it"},
      {"a,935,-95,121.2,0,0,1,0,,x,gone.csv,1,x=2\n", "m.csv: line 3, column file: 'gone.csv'"},
      {"a,935,-95,121.2,0,0,1,0,,x,hit.csv,9,x=2\n",
       "m.csv: line 3, column force_channel: channel 9 is not in hit.csv"},
      {"a,935,-95,121.2,0,0,1,0,,q,hit.csv,1,x=2\n", "m.csv: line 3, column hit_direction: 'q'"},
  };
  for (const auto& [row, message] : cases) {
    manifest(good + row);
    const auto r = import();
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    EXPECT_FALSE(fs::exists(folder / "c.h5"));
  }
}

TEST_F(ManifestCli, ExportWritesAManifestThatImportsTheSameRecords) {
  manifest("a,935,-95,121.2,0,0,1,0,,x,hit.csv,1,x=2;y=3\n");
  ASSERT_EQ(import().exit_code, 0);
  const auto exported = run_redmill(folder.path(), {"campaign", "export", "c.h5", "--out", "dir"});
  ASSERT_EQ(exported.exit_code, 0) << describe(exported);
  EXPECT_TRUE(fs::exists(folder / "dir" / "hits" / "hit_00000.npy"));
  const auto again = run_redmill(folder.path(), {"campaign", "export", "c.h5", "--out", "dir"});
  EXPECT_EQ(again.exit_code, 2) << describe(again);  // existing manifest
  const auto imported =
      run_redmill(folder.path(), {"campaign", "import", "--manifest", "dir/manifest.csv", "--robot",
                                  "dir/robot.toml", "--out", "d.h5"});
  ASSERT_EQ(imported.exit_code, 0) << describe(imported);
  auto a = read_campaign(folder / "c.h5");
  auto b = read_campaign(folder / "d.h5");
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->records.size(), 2u);
  ASSERT_EQ(b->records.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(a->records[k].force, b->records[k].force);
    EXPECT_EQ(a->records[k].response, b->records[k].response);
    EXPECT_EQ(a->records[k].response_direction, b->records[k].response_direction);
    EXPECT_EQ(a->records[k].hit_index, b->records[k].hit_index);
  }
  for (int j = 0; j < 6; ++j) {
    EXPECT_NEAR(a->postures[0].q_rad[j], b->postures[0].q_rad[j], 1e-13);
  }
}

}  // namespace
}  // namespace redmill
