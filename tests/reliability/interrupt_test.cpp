// Kills at several points of a write (strace delivers the signal on the N-th pwrite64 or rename):
// SIGTERM and SIGINT remove the temporaries and leave the previous output; after SIGKILL, which
// nothing can catch, the next run removes the dead process's temporaries.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/reliability/run_redmill.hpp"
#include "tests/reliability/small_campaign.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::reliability {
namespace {

namespace fs = std::filesystem;
using redmill::testing::TemporaryFolder;

std::vector<std::string> kill_at(const std::string& syscall, int n, const char* signal_name) {
  return {"-e", "trace=" + syscall, "-e",
          "inject=" + syscall + ":signal=" + signal_name + ":when=" + std::to_string(n)};
}

TEST(Interrupt, TermAndIntDuringACampaignWriteLeaveThePreviousFileAndNoTemporary) {
  if (!have_strace()) GTEST_SKIP() << "strace not installed";
  TemporaryFolder dir;
  ASSERT_EQ(run_redmill(dir.path(), kTwoPointGenerate).exit_code, 0);
  const std::string previous = slurp(dir / "c.h5");
  int cases = 0;
  for (const char* signal_name : {"SIGTERM", "SIGINT"}) {
    for (int n : {1, 5, 20, 40}) {
      SCOPED_TRACE(std::string(signal_name) + " at pwrite64 number " + std::to_string(n));
      const ProgramRun r =
          run_redmill(dir.path(), kTwoPointGenerate, kill_at("pwrite64", n, signal_name));
      EXPECT_TRUE(r.signal == SIGTERM || r.signal == SIGINT) << describe(r);
      EXPECT_TRUE(temporaries_in(dir.path()).empty()) << describe(r);
      EXPECT_EQ(slurp(dir / "c.h5"), previous) << "previous campaign lost";
      ++cases;
    }
  }
  EXPECT_EQ(cases, 8);
}

TEST(Interrupt, TheNextRunRemovesTheTemporariesOfAKilledProcess) {
  if (!have_strace()) GTEST_SKIP() << "strace not installed";
  TemporaryFolder dir;
  ASSERT_EQ(run_redmill(dir.path(), kTwoPointGenerate).exit_code, 0);
  const std::string previous = slurp(dir / "c.h5");
  const ProgramRun killed =
      run_redmill(dir.path(), kTwoPointGenerate, kill_at("pwrite64", 20, "SIGKILL"));
  EXPECT_EQ(killed.signal, SIGKILL) << describe(killed);
  EXPECT_EQ(slurp(dir / "c.h5"), previous);
  ASSERT_EQ(temporaries_in(dir.path()).size(), 1u) << "SIGKILL leaves its temporary";
  const ProgramRun next = run_redmill(dir.path(), kTwoPointGenerate);
  EXPECT_EQ(next.exit_code, 0) << describe(next);
  EXPECT_TRUE(temporaries_in(dir.path()).empty());
}

}  // namespace
}  // namespace redmill::reliability
