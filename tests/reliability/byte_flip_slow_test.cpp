// Byte flips over a small campaign, a processed campaign and a map: 1, 10 and 100 random bytes
// for each seed. A reader must never end with a signal, and may exit 0 only when what it reports
// is exactly what it reports for the intact file (a flip in unused space); otherwise it must exit
// non-zero with one line naming the file. So a changed metadata value is never accepted silently.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "tests/reliability/run_redmill.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::reliability {
namespace {

namespace fs = std::filesystem;
using redmill::testing::TemporaryFolder;

struct Counts {
  int runs = 0, rejected = 0, identical = 0;
};

std::string flipped(const std::string& bytes, std::mt19937_64& random, int count) {
  std::string copy = bytes;
  std::uniform_int_distribution<std::size_t> where(0, copy.size() - 1);
  std::uniform_int_distribution<int> mask(1, 255);
  for (int k = 0; k < count; ++k) copy[where(random)] ^= static_cast<char>(mask(random));
  return copy;
}

// `reader` reads the file "x.h5" in `dir`.
Counts sweep(const fs::path& dir, const std::string& original,
             const std::vector<std::string>& reader) {
  Counts counts;
  write_file(dir / "x.h5", original);
  const ProgramRun baseline = run_redmill(dir, reader);
  EXPECT_EQ(baseline.exit_code, 0) << describe(baseline);
  const int seeds = redmill::testing::test_count(20);
  for (int seed = 0; seed < seeds; ++seed) {
    for (int bytes : {1, 10, 100}) {
      std::mt19937_64 random(redmill::testing::test_seed(7) * 1000003u + seed * 131u + bytes);
      write_file(dir / "x.h5", flipped(original, random, bytes));
      const ProgramRun r = run_redmill(dir, reader);
      SCOPED_TRACE("seed " + std::to_string(seed) + ", " + std::to_string(bytes) + " bytes");
      ++counts.runs;
      EXPECT_EQ(r.signal, 0) << describe(r);
      if (r.exit_code == 0) {
        EXPECT_EQ(r.out, baseline.out) << "a damaged file was read as different data";
        ++counts.identical;
      } else {
        EXPECT_TRUE(is_one_line_naming(r.err, "x.h5")) << describe(r);
        ++counts.rejected;
      }
    }
  }
  std::printf("byte flips: %d runs, %d rejected, %d read as the intact file\n", counts.runs,
              counts.rejected, counts.identical);
  return counts;
}

class ByteFlips : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new TemporaryFolder;
    const fs::path d = folder_->path();
    ok_ = run_redmill(d, {"campaign", "generate", "--out", "c.h5", "--points", "1",
                          "--gamma-step-deg", "80", "--hits", "1"})
                  .exit_code == 0 &&
          run_redmill(d, {"campaign", "process", "c.h5", "--out", "p.h5", "--report", "r.json"})
                  .exit_code == 0 &&
          run_redmill(d,
                      {"map", "build", "--campaign", "c.h5", "--out", "m.h5", "--use-ground-truth"})
                  .exit_code == 0;
  }
  static void TearDownTestSuite() { delete folder_; }
  static TemporaryFolder* folder_;
  static bool ok_;
};
TemporaryFolder* ByteFlips::folder_ = nullptr;
bool ByteFlips::ok_ = false;

TEST_F(ByteFlips, SmallCampaign) {
  ASSERT_TRUE(ok_);
  TemporaryFolder dir;
  const Counts c =
      sweep(dir.path(), slurp(folder_->path() / "c.h5"), {"campaign", "summary", "x.h5"});
  EXPECT_GT(c.rejected, c.runs / 2);
}

TEST_F(ByteFlips, ProcessedCampaign) {
  ASSERT_TRUE(ok_);
  TemporaryFolder dir;
  const Counts c =
      sweep(dir.path(), slurp(folder_->path() / "p.h5"), {"campaign", "summary", "x.h5"});
  EXPECT_GT(c.rejected, c.runs / 2);
}

TEST_F(ByteFlips, Map) {
  ASSERT_TRUE(ok_);
  TemporaryFolder dir;
  const Counts c = sweep(dir.path(), slurp(folder_->path() / "m.h5"),
                         {"map", "predict", "--map", "x.h5", "--q-deg", "0,10,10,0,30,0"});
  EXPECT_GT(c.rejected, c.runs / 2);
}

}  // namespace
}  // namespace redmill::reliability
