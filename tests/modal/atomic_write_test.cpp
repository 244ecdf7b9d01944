#include "modal/atomic_write.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "modal/campaign_io.hpp"
#include "tests/support/test_support.hpp"

namespace redmill {
namespace {

namespace fs = std::filesystem;
using redmill::testing::slurp;

std::size_t entries_in(const fs::path& folder) {
  std::size_t n = 0;
  for (auto& e : fs::directory_iterator(folder)) {
    (void)e;
    ++n;
  }
  return n;
}

TEST(AtomicWrite, ReplacesTheTargetWhole) {
  testing::TemporaryFolder folder;
  ASSERT_TRUE(write_text_atomically(folder / "a.txt", "old"));
  ASSERT_TRUE(write_text_atomically(folder / "a.txt", "new content"));
  EXPECT_EQ(slurp(folder / "a.txt"), "new content");
  EXPECT_EQ(entries_in(folder.path()), 1u);
}

TEST(AtomicWrite, InjectedFailureBeforeRenameKeepsOldFileAndLeavesNoTemporary) {
  testing::TemporaryFolder folder;
  ASSERT_TRUE(write_text_atomically(folder / "a.txt", "old"));
  AtomicWriteOptions options;
  options.inject_failure_before_rename = true;
  auto result = write_text_atomically(folder / "a.txt", "new", options);
  ASSERT_FALSE(result);
  EXPECT_NE(result.error().message.find("a.txt"), std::string::npos);
  EXPECT_EQ(slurp(folder / "a.txt"), "old");
  EXPECT_EQ(entries_in(folder.path()), 1u);
}

TEST(AtomicWrite, FailingWriterKeepsOldFile) {
  testing::TemporaryFolder folder;
  ASSERT_TRUE(write_text_atomically(folder / "a.txt", "old"));
  auto result = write_atomically(folder / "a.txt", [](const fs::path& temporary) -> Expected<void> {
    std::ofstream(temporary) << "half";
    return fail("disk full (simulated)");
  });
  ASSERT_FALSE(result);
  EXPECT_NE(result.error().message.find("disk full"), std::string::npos);
  EXPECT_EQ(slurp(folder / "a.txt"), "old");
  EXPECT_EQ(entries_in(folder.path()), 1u);
}

TEST(AtomicWrite, MissingFolderIsNamed) {
  testing::TemporaryFolder folder;
  auto result = write_text_atomically(folder / "no" / "a.txt", "x");
  ASSERT_FALSE(result);
  EXPECT_NE(result.error().message.find("does not exist"), std::string::npos);
}

TEST(AtomicWrite, InterruptedCampaignWriteLeavesPreviousCampaign) {
  testing::TemporaryFolder folder;
  Campaign first;
  first.info.title = "first";
  ASSERT_TRUE(write_campaign(folder / "c.h5", first));
  Campaign second;
  second.info.title = "second";
  AtomicWriteOptions options;
  options.inject_failure_before_rename = true;
  ASSERT_FALSE(write_campaign(folder / "c.h5", second, options));
  auto read = read_campaign(folder / "c.h5");
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(read->info.title, "first");
  EXPECT_EQ(entries_in(folder.path()), 1u);
}

}  // namespace
}  // namespace redmill
