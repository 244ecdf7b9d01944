// `redmill map build` records the campaign's robot; `redmill optimize` refuses the map for a job
// on another arm with one line naming both robots (exit 2).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>

#include "tests/support/test_support.hpp"
#include "tests/tools/cli_support.hpp"

namespace redmill::testing {
namespace {

TEST(MapRobotCli, AnIrb2400MapOnAKr6JobIsRefusedNamingBothRobots) {
  TemporaryFolder tmp;
  const auto datasets = datasets_dir();
  const ProgramRun build = run_redmill(
      tmp.path(), {"map", "build", "--campaign", (datasets / "paper_cell" / "campaign.h5").string(),
                   "--out", "irb.h5", "--method", "idw", "--use-ground-truth"});
  ASSERT_EQ(build.exit_code, 0) << build.err;
  const auto summary = nlohmann::json::parse(build.out);
  const std::string irb_name = summary.at("map_robot").at("name").get<std::string>();
  EXPECT_NE(irb_name.find("IRB 2400"), std::string::npos) << irb_name;
  EXPECT_FALSE(summary.contains("map_selection"));  // --method idw: not chosen by CV
  EXPECT_EQ(summary.at("map_joint_min_deg").size(), 6u);

  std::ofstream(tmp / "path.csv") << "x_mm,y_mm,z_mm,i,j,k\n400,0,300,0,0,1\n";
  std::ofstream(tmp / "job.toml")
      << "robot = \"" << (datasets / "robots" / "kuka_kr6r700sixx" / "robot.toml").string()
      << "\"\nmap = \"irb.h5\"\n[path]\ncl_file = \"path.csv\"\n[tool]\nteeth = 3\ndiameter_mm = "
         "6.0\n[material]\nkt_n_per_mm2 = 1661.8\nkr_n_per_mm2 = 1240.8\n[cut]\nmilling = "
         "\"slot\"\nspindle_rpm = 5000\naxial_depth_mm = 1.0\nfeed_mm_per_min = 120\n";
  const ProgramRun r =
      run_redmill(tmp.path(), {"optimize", "--job", "job.toml", "--out", "o", "--no-plots"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("irb.h5: the map was built for robot '" + irb_name + "'"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("KR 6"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "o"));
}

}  // namespace
}  // namespace redmill::testing
