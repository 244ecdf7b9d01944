// Unit slips, overflowing cuts, unbounded sizes and bad flags from the catalogue: each is refused
// with exit 2 and one line naming the input, never a crash and never a number-less exit 0.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/reliability/run_redmill.hpp"
#include "tests/reliability/slot_job.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::reliability {
namespace {

using redmill::testing::TemporaryFolder;

const std::string kJob = two_mode_job(
    "radial_depth_mm = 6.0\nspindle_rpm = 5000\naxial_depth_mm = 1.0\nfeed_per_tooth_mm = 0.008\n",
    "[sdm]\norder = 1\nsteps = 40\n");

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

struct Case {
  const char* command;
  const char* from;
  const char* to;
  const char* named;  // the key the message must name
};

TEST(HostileJobs, UnitSlipsOverflowsAndHugeSizesAreOneLineErrors) {
  const Case cases[] = {
      {"stability", "stiffness_n_per_m = 5.0e6", "stiffness_n_per_m = 5.0", "N/um"},
      {"stability", "kt_n_per_mm2 = 1661.8", "kt_n_per_mm2 = 1.6618e9", "kt_n_per_mm2"},
      {"stability", "axial_depth_mm = 1.0", "axial_depth_mm = 1e6", "axial_depth_mm"},
      {"stability", "spindle_rpm = 5000", "spindle_rpm = 1e300", "spindle_rpm"},
      {"stability", "feed_per_tooth_mm = 0.008", "feed_per_tooth_mm = 1e300", "feed_per_tooth_mm"},
      {"stability", "f_hz = 250.0", "f_hz = 1e300", "f_hz"},
      // Within every range, but the map overflows: an error naming the cut, not a null.
      {"stability", "stiffness_n_per_m = 5.0e6\n[[modes.y]]",
       "stiffness_n_per_m = 1e3\n[[modes.y]]", ""},
      {"dri", "diameter_mm = 6.0", "diameter_mm = inf", "diameter_mm"},
      {"dri", "spindle_rpm = 5000", "spindle_rpm = 1e-300", "spindle_rpm"},
      {"dri", "steps = 40", "steps = 40\n[dri]\nrevolutions = 1000000000", "revolutions"},
      {"dri", "steps = 40", "steps = 40\n[dri]\nsamples_per_tooth_period = 1000000000",
       "samples_per_tooth_period"},
  };
  int refused = 0;
  for (const Case& c : cases) {
    TemporaryFolder dir;
    std::string job = replaced(kJob, c.from, c.to);
    if (std::string(c.named).empty()) {
      job = replaced(replaced(job, "kt_n_per_mm2 = 1661.8", "kt_n_per_mm2 = 1e5"),
                     "axial_depth_mm = 1.0", "axial_depth_mm = 1000");
    }
    write_file(dir / "job.toml", job);
    const ProgramRun r = run_redmill(dir.path(), {c.command, "--job", "job.toml"});
    SCOPED_TRACE(std::string(c.command) + " with " + c.to);
    EXPECT_EQ(r.signal, 0) << describe(r);
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_TRUE(is_one_line_naming(r.err, "job.toml")) << describe(r);
    EXPECT_NE(r.err.find(c.named), std::string::npos) << describe(r);
    refused += r.exit_code == 2 ? 1 : 0;
  }
  EXPECT_EQ(refused, 11);
}

TEST(HostileFlags, ParseErrorsAndReinterpretedOptionsAreOneLineExit2) {
  TemporaryFolder dir;
  const std::vector<std::vector<std::string>> cases = {
      {"campaign", "generate", "--out", "c.h5", "--seed", "-5"},
      {"campaign", "generate", "--out", "c.h5", "--no-such-flag"},
      {"campaign", "generate"},
      {"frf", "--input", "a.csv", "--out", "frf.xlsx"},
      {"map", "build", "--campaign", "c.h5", "--out", "m.h5", "--method", "kriging"},
  };
  for (const auto& args : cases) {
    const ProgramRun r = run_redmill(dir.path(), args);
    SCOPED_TRACE(args.back());
    EXPECT_EQ(r.signal, 0) << describe(r);
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_TRUE(is_one_line_naming(r.err, "redmill: ")) << describe(r);
  }
  EXPECT_TRUE(temporaries_in(dir.path()).empty());
}

}  // namespace
}  // namespace redmill::reliability
