// Options that were silently reinterpreted are errors now (exit 2, one line naming the key or
// flag): runout lists of the wrong length, a NaN eccentricity, a negative window decay, a pose
// matrix whose bottom row is not 0 0 0 1. And `kin ik` on a robot without [limits] returns each
// IK branch once.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/reliability/run_redmill.hpp"
#include "tests/reliability/slot_job.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::reliability {
namespace {

namespace fs = std::filesystem;
using redmill::testing::TemporaryFolder;

const std::string kDriJob =
    two_mode_job("spindle_rpm = 5000\naxial_depth_mm = 1.0\nfeed_per_tooth_mm = 0.008\n",
                 "[dri]\nrevolutions = 3\n[runout]\n");

void expect_refused(const ProgramRun& r, const std::string& named) {
  EXPECT_EQ(r.signal, 0) << describe(r);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_TRUE(is_one_line_naming(r.err, named)) << describe(r);
}

TEST(ReinterpretedOptions, RunoutListsMustHaveOneOffsetPerToothAndFiniteEccentricity) {
  TemporaryFolder dir;
  struct Case {
    const char* runout;
    bool accepted;
    const char* named;
  };
  const Case cases[] = {
      {"radius_offsets_um = [0.0, 2.0]", false, "radius_offsets_um"},
      {"radius_offsets_um = [0.0, 2.0, -1.0, 4.0]", false, "radius_offsets_um"},
      {"eccentricity_um = nan", false, "eccentricity_um"},
      {"radius_offsets_um = [0.0, 2.0, -1.0]", true, ""},
      {"eccentricity_um = 3.0", true, ""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.runout);
    write_file(dir / "job.toml", kDriJob + c.runout + "\n");
    const ProgramRun r = run_redmill(dir.path(), {"dri", "--job", "job.toml"});
    if (c.accepted) {
      EXPECT_EQ(r.exit_code, 0) << describe(r);
    } else {
      expect_refused(r, "job.toml");
      EXPECT_NE(r.err.find(c.named), std::string::npos) << describe(r);
    }
  }
}

TEST(ReinterpretedOptions, ANegativeWindowDecayIsAnErrorNotTheFileValue) {
  TemporaryFolder dir;
  // One mode, 400 Hz, zeta 0.03, k 1e6 N/m: a clean receptance the fit identifies.
  std::string csv = "f_hz,re,im,coherence\n";
  for (int n = 0; n <= 400; ++n) {
    const double f = 100.0 + 2.0 * n;
    const double r = f / 400.0;
    const std::complex<double> h = 1.0 / (1e6 * std::complex<double>(1.0 - r * r, 2.0 * 0.03 * r));
    csv += std::to_string(f) + "," + std::to_string(h.real() * 1e6) + "e-6," +
           std::to_string(h.imag() * 1e6) + "e-6,1\n";
  }
  write_file(dir / "frf.csv", csv);
  for (const char* decay : {"-5", "nan"}) {
    SCOPED_TRACE(decay);
    const ProgramRun r = run_redmill(dir.path(), {"fit", "--frf", "frf.csv", "--out", "m.json",
                                                  "--exp-window-decay-per-s", decay});
    expect_refused(r, "--exp-window-decay-per-s");
    EXPECT_FALSE(fs::exists(dir / "m.json"));
  }
  const ProgramRun ok = run_redmill(
      dir.path(), {"fit", "--frf", "frf.csv", "--out", "m.json", "--exp-window-decay-per-s", "0"});
  EXPECT_EQ(ok.exit_code, 0) << describe(ok);
}

// The TCP pose of q = (10, 20, -10, 30, 40, 50) deg of the bundled IRB 2400 (`kin fk`), row-major.
const std::string kPoseRows =
    "-0.5660941709,0.5737114266,0.5919396834,1141.576955,"
    "0.8238305017,0.3684803429,0.4307267595,229.0307226,"
    "0.02899472611,0.7314898741,-0.6812355466,1221.422949,";

std::size_t count_solutions(const std::string& json) {
  std::size_t n = 0;
  for (std::size_t at = 0; (at = json.find("\"branch\"", at)) != std::string::npos; ++at) ++n;
  return n;
}

TEST(ReinterpretedOptions, IkRefusesABadBottomRowAndGivesEachBranchOnceWithoutLimits) {
  TemporaryFolder dir;
  const fs::path bundled =
      redmill::testing::datasets_dir() / "robots" / "abb_irb2400" / "robot.toml";
  std::string robot = slurp(bundled);
  const ProgramRun limited = run_redmill(
      dir.path(), {"kin", "ik", "--robot", bundled.string(), "--pose", kPoseRows + "0,0,0,1"});
  ASSERT_EQ(limited.exit_code, 0) << describe(limited);
  for (const char* bottom : {"0,0,0,2", "0.1,0,0,1", "0,0,0,0"}) {
    SCOPED_TRACE(bottom);
    const ProgramRun r = run_redmill(
        dir.path(), {"kin", "ik", "--robot", bundled.string(), "--pose", kPoseRows + bottom});
    expect_refused(r, "--pose");
    EXPECT_NE(r.err.find("bottom row"), std::string::npos) << describe(r);
  }
  // Every joint free: 8 branches, each once (was 941 192 solutions, 482 MB of JSON).
  const auto limits = robot.find("[limits]");
  const auto tool = robot.find("[tool]");
  ASSERT_NE(limits, std::string::npos);
  ASSERT_NE(tool, std::string::npos);
  robot.erase(limits, tool - limits);
  write_file(dir / "free.toml", robot);
  const ProgramRun free = run_redmill(
      dir.path(), {"kin", "ik", "--robot", "free.toml", "--pose", kPoseRows + "0,0,0,1"});
  ASSERT_EQ(free.exit_code, 0) << describe(free);
  EXPECT_EQ(count_solutions(free.out), 8u);
  // With the bundled limits joint 6 (+-400 deg) adds its turn variants.
  EXPECT_GT(count_solutions(limited.out), 8u);
}

}  // namespace
}  // namespace redmill::reliability
