// A long run reports progress on stderr also when stderr is not a terminal (a log, a pipe): one
// plain line every few seconds.
#include <gtest/gtest.h>

#include <string>

#include "tests/reliability/run_redmill.hpp"
#include "tests/reliability/slot_job.hpp"
#include "tests/reliability/small_campaign.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::reliability {
namespace {

TEST(ProgressLines, ALongLobeRunPrintsProgressLinesOutsideATerminal) {
  redmill::testing::TemporaryFolder dir;
  // About 15 s of work at 3 ms per spindle speed: more than the 5 s between progress lines.
  write_file(dir / "job.toml",
             two_mode_job("feed_per_tooth_mm = 0.008\n",
                          "[lobes]\nrpm_min = 4000\nrpm_max = 16000\n"
                          "depth_max_mm = 8.0\nrpm_points = 5000\nthreads = 1\n"));
  const ProgramRun r = run_redmill(dir.path(), {"lobes", "--job", "job.toml", "--out", "l.csv"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.err.find("redmill: lobes: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/5000 ("), std::string::npos) << r.err;
}

// Computations that report no progress themselves (one SDM solve, dri's forced response and
// walls) get a line every few seconds with the elapsed and the estimated time; gamma-plot counts
// its gamma values.
TEST(ProgressLines, LongStabilityDriAndGammaPlotRunsPrintProgressLines) {
  redmill::testing::TemporaryFolder dir;
  const std::string job =
      two_mode_job("feed_per_tooth_mm = 0.008\nspindle_rpm = 5000\naxial_depth_mm = 0.2\n");
  // A dense solve of 300 steps: about 8 s.
  write_file(dir / "dense.toml", job + "[sdm]\nsteps = 300\nsolver = \"dense\"\n");
  const ProgramRun solve = run_redmill(dir.path(), {"stability", "--job", "dense.toml"});
  ASSERT_EQ(solve.exit_code, 0) << describe(solve);
  EXPECT_NE(solve.err.find("redmill: stability: sdm solve, 300 steps per tooth period (dense): "),
            std::string::npos)
      << solve.err;
  EXPECT_NE(solve.err.find(" in all\n"), std::string::npos) << solve.err;

  // 1 500 revolutions of wall profile: about 5 s.
  write_file(dir / "dri.toml", job);
  const ProgramRun dri = run_redmill(
      dir.path(), {"dri", "--job", "dri.toml", "--revolutions", "1500", "--allow-large"});
  ASSERT_EQ(dri.exit_code, 0) << describe(dri);
  EXPECT_NE(dri.err.find("redmill: dri: forced response and walls, 1500 revolutions: "),
            std::string::npos)
      << dri.err;

  // 900 001 gamma values: about 15 s.
  ASSERT_TRUE(small_processed_campaign(dir.path(), "20", "m.h5"));
  const ProgramRun curve = run_redmill(
      dir.path(),
      {"map", "gamma-plot", "--map", "m.h5", "--robot",
       (redmill::testing::datasets_dir() / "paper_cell" / "robot.toml").string(), "--point-mm",
       "935,-95,121.2", "--gamma-step-deg", "1e-4", "--out", "g.csv", "--allow-large"});
  ASSERT_EQ(curve.exit_code, 0) << describe(curve);
  EXPECT_NE(curve.err.find("redmill: gamma-plot: "), std::string::npos) << curve.err;
  EXPECT_NE(curve.err.find("/1800002 ("), std::string::npos) << curve.err;
}

}  // namespace
}  // namespace redmill::reliability
