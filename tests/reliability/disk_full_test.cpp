// Full disk: the N-th pwrite64 of a writer fails with ENOSPC (strace fault injection). Every
// outcome must be either a complete new file (exit 0) or the previous file byte for byte, no
// temporary, and one line naming the file and saying "disk full".
#include <gtest/gtest.h>

#include <algorithm>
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

int count_pwrites(const fs::path& dir, const std::vector<std::string>& args) {
  const fs::path trace = dir / ".trace";
  run_redmill(dir, args, {"-e", "trace=pwrite64", "-o", trace.string()});
  const std::string text = slurp(trace);
  fs::remove(trace);
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

struct Tally {
  int new_file = 0, kept_previous = 0;
};

// Runs `args` (which write `output` in `dir`) with the n-th pwrite64 failing, for each n.
Tally sweep(const fs::path& dir, const std::vector<std::string>& args, const std::string& output,
            const std::vector<int>& failing_calls, const std::vector<std::string>& check_args) {
  Tally tally;
  const std::string previous = slurp(dir / output);
  for (int n : failing_calls) {
    SCOPED_TRACE("pwrite64 number " + std::to_string(n) + " fails");
    const ProgramRun r = run_redmill(
        dir, args,
        {"-e", "trace=pwrite64", "-e", "inject=pwrite64:error=ENOSPC:when=" + std::to_string(n)});
    EXPECT_EQ(r.signal, 0) << describe(r);
    EXPECT_TRUE(temporaries_in(dir).empty()) << describe(r);
    if (r.exit_code == 0) {
      // HDF5 rewrote the block later, and the read-back verified it: a complete new file.
      const ProgramRun check = run_redmill(dir, check_args);
      EXPECT_EQ(check.exit_code, 0) << "new file accepted but unreadable: " << describe(check);
      ++tally.new_file;
    } else {
      EXPECT_TRUE(is_one_line_naming(r.err, output)) << describe(r);
      EXPECT_NE(r.err.find("disk full"), std::string::npos) << describe(r);  // the reason
      EXPECT_EQ(slurp(dir / output), previous) << "previous " << output << " lost";
      ++tally.kept_previous;
    }
    write_file(dir / output, previous);
  }
  return tally;
}

std::vector<int> spread(int total) {
  std::vector<int> calls;
  for (int n : {1, 2, 3, total / 4, total / 2, (3 * total) / 4, total - 1, total}) {
    if (n >= 1 && n <= total && std::find(calls.begin(), calls.end(), n) == calls.end()) {
      calls.push_back(n);
    }
  }
  return calls;
}

TEST(DiskFull, CampaignWriteKeepsThePreviousFileOrWritesAVerifiedOne) {
  if (!have_strace()) GTEST_SKIP() << "strace not installed";
  TemporaryFolder dir;
  ASSERT_EQ(run_redmill(dir.path(), kTwoPointGenerate).exit_code, 0);
  const int total = count_pwrites(dir.path(), kTwoPointGenerate);
  ASSERT_GT(total, 10);
  const Tally tally =
      sweep(dir.path(), kTwoPointGenerate, "c.h5", spread(total), {"campaign", "summary", "c.h5"});
  // The last writes (superblock, metadata at flush/close) cannot be made up for later.
  EXPECT_GE(tally.kept_previous, 2);
}

TEST(DiskFull, MapWriteKeepsThePreviousFileOrWritesAVerifiedOne) {
  if (!have_strace()) GTEST_SKIP() << "strace not installed";
  TemporaryFolder dir;
  ASSERT_EQ(run_redmill(dir.path(), kTwoPointGenerate).exit_code, 0);
  const std::vector<std::string> build = {"map",   "build", "--campaign",        "c.h5",
                                          "--out", "m.h5",  "--use-ground-truth"};
  const ProgramRun first = run_redmill(dir.path(), build);
  ASSERT_EQ(first.exit_code, 0) << describe(first);
  const int total = count_pwrites(dir.path(), build);
  ASSERT_GT(total, 5);
  const Tally tally = sweep(dir.path(), build, "m.h5", spread(total),
                            {"map", "predict", "--map", "m.h5", "--q-deg", "0,10,10,0,30,0"});
  EXPECT_GE(tally.kept_previous, 2);
}

}  // namespace
}  // namespace redmill::reliability
