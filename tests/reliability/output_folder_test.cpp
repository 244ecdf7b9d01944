// optimize's output folder is one unit: a kill or a full disk at any point leaves the previous
// run's folder byte for byte (or, once swapped in, the new one) and no temporary.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tests/reliability/run_redmill.hpp"
#include "tests/reliability/slot_job.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::reliability {
namespace {

namespace fs = std::filesystem;
using redmill::testing::datasets_dir;
using redmill::testing::TemporaryFolder;

const std::string kJob = slot_cut(
                             "radial_depth_mm = 6.0\nspindle_rpm = 5000\naxial_depth_mm = "
                             "1.0\nfeed_per_tooth_mm = 0.008\n") +
                         R"([sdm]
order = 1
steps = 20
[path]
cl_file = "path.csv"
[gamma]
min_deg = -30
max_deg = 30
step_deg = 30
objective = "dri"
smooth = true
)";

std::map<std::string, std::string> contents(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(folder)) {
    files[e.path().filename().string()] = slurp(e.path());
  }
  return files;
}

class OutputFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    const fs::path d = dir_.path();
    const ProgramRun map = run_redmill(
        d, {"map", "build", "--campaign", (datasets_dir() / "paper_cell/campaign.h5").string(),
            "--out", "MAP.h5", "--use-ground-truth"});
    ASSERT_EQ(map.exit_code, 0) << describe(map);
    write_file(d / "path.csv", "x_mm,y_mm,z_mm,i,j,k\n935.0,-95.0,121.2,0,0,1\n");
    write_file(d / "job.toml", "robot = \"" + (datasets_dir() / "paper_cell/robot.toml").string() +
                                   "\"\nmap = \"MAP.h5\"\n" + kJob);
    const ProgramRun first = run_redmill(d, args_);
    ASSERT_EQ(first.exit_code, 0) << describe(first);
    previous_ = contents(d / "out");
    ASSERT_TRUE(previous_.count("summary.json"));
    ASSERT_TRUE(previous_.count("result.h5"));
  }
  TemporaryFolder dir_;
  std::vector<std::string> args_ = {"optimize", "--job", "job.toml", "--out", "out", "--no-plots"};
  std::map<std::string, std::string> previous_;
};

TEST_F(OutputFolder, AKillAtAnyWriteLeavesTheWholePreviousFolder) {
  if (!have_strace()) GTEST_SKIP() << "strace not installed";
  int cases = 0;
  for (const char* syscall : {"pwrite64", "rename"}) {
    for (int n : {1, 2, 3, 4}) {
      const ProgramRun r = run_redmill(
          dir_.path(), args_,
          {"-e", std::string("trace=") + syscall, "-e",
           std::string("inject=") + syscall + ":signal=SIGTERM:when=" + std::to_string(n)});
      SCOPED_TRACE(std::string("SIGTERM at ") + syscall + " number " + std::to_string(n));
      EXPECT_TRUE(r.signal == SIGTERM || r.exit_code == 0) << describe(r);
      EXPECT_TRUE(temporaries_in(dir_.path()).empty()) << describe(r);
      if (r.signal == SIGTERM) {
        EXPECT_EQ(contents(dir_ / "out"), previous_) << "output folder is a mix or lost";
      }
      ++cases;
    }
  }
  EXPECT_EQ(cases, 8);
}

TEST_F(OutputFolder, AFullDiskLeavesTheWholePreviousFolder) {
  if (!have_strace()) GTEST_SKIP() << "strace not installed";
  for (int n : {1, 3, 6, 10}) {
    const ProgramRun r = run_redmill(
        dir_.path(), args_,
        {"-e", "trace=pwrite64", "-e", "inject=pwrite64:error=ENOSPC:when=" + std::to_string(n)});
    SCOPED_TRACE("pwrite64 number " + std::to_string(n) + " fails");
    EXPECT_EQ(r.signal, 0) << describe(r);
    EXPECT_TRUE(temporaries_in(dir_.path()).empty()) << describe(r);
    if (r.exit_code != 0) {
      EXPECT_TRUE(is_one_line_naming(r.err, "result.h5")) << describe(r);
      EXPECT_EQ(contents(dir_ / "out"), previous_) << "output folder is a mix or lost";
    }
  }
}

TEST_F(OutputFolder, AFolderOfOtherFilesIsNeverReplaced) {
  fs::create_directory(dir_ / "mine");
  write_file(dir_ / "mine" / "thesis.tex", "precious");
  std::vector<std::string> args = args_;
  args[4] = "mine";
  const ProgramRun r = run_redmill(dir_.path(), args);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_TRUE(is_one_line_naming(r.err, "mine")) << describe(r);
  EXPECT_EQ(slurp(dir_ / "mine" / "thesis.tex"), "precious");
}

}  // namespace
}  // namespace redmill::reliability
