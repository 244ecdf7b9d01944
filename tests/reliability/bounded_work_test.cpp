// Sizes that multiply the work have caps: beyond one the command stops before it starts, with
// one line naming the size, the estimated time, the cap and --allow-large (exit 2); with
// --allow-large it runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/reliability/run_redmill.hpp"
#include "tests/reliability/slot_job.hpp"
#include "tests/reliability/small_campaign.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::reliability {
namespace {

namespace fs = std::filesystem;
using redmill::testing::TemporaryFolder;

constexpr const char* kCut =
    "feed_per_tooth_mm = 0.008\nspindle_rpm = 5000\naxial_depth_mm = 1.0\n";
const std::string kLobesJob = two_mode_job(kCut,
                                           "[lobes]\nrpm_min = 4000\nrpm_max = 16000\n"
                                           "depth_max_mm = 8.0\nrpm_points = 1000000\n"
                                           "[dri]\nrevolutions = 5000\n");

void expect_capped(const ProgramRun& r, const std::string& named, const std::string& limit) {
  EXPECT_EQ(r.signal, 0) << describe(r);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_TRUE(is_one_line_naming(r.err, named)) << describe(r);
  EXPECT_NE(r.err.find("would take about"), std::string::npos) << describe(r);
  EXPECT_NE(r.err.find("the limit is " + limit), std::string::npos) << describe(r);
  EXPECT_NE(r.err.find("--allow-large"), std::string::npos) << describe(r);
}

TEST(BoundedWork, SizesBeyondTheirCapStopBeforeStartingWithTheEstimatedCost) {
  TemporaryFolder dir;
  write_file(dir / "job.toml", kLobesJob);
  const ProgramRun lobes =
      run_redmill(dir.path(), {"lobes", "--job", "job.toml", "--out", "l.csv"});
  expect_capped(lobes, "job.toml: lobes.rpm_points = 1 000 000", "20 000");
  // 1e6 speeds at 11 ms each: about 3 h.
  EXPECT_NE(lobes.err.find("about 3 h"), std::string::npos) << describe(lobes);
  EXPECT_FALSE(fs::exists(dir / "l.csv"));

  expect_capped(run_redmill(dir.path(), {"dri", "--job", "job.toml"}),
                "job.toml: dri.revolutions = 5 000", "1 000");
  expect_capped(run_redmill(dir.path(), {"dri", "--job", "job.toml", "--revolutions", "5000"}),
                "--revolutions = 5 000", "1 000");
  expect_capped(
      run_redmill(dir.path(), {"campaign", "generate", "--out", "c.h5", "--hits", "1000000"}),
      "--hits = 1 000 000", "1 000");
  EXPECT_FALSE(fs::exists(dir / "c.h5"));
  EXPECT_TRUE(temporaries_in(dir.path()).empty());
}

TEST(BoundedWork, MapAndFitCapsAndAllowLarge) {
  TemporaryFolder dir;
  ASSERT_TRUE(small_processed_campaign(dir.path(), "20"));
  const std::vector<std::string> gp = {"map",   "build",    "--campaign", "p.h5",         "--out",
                                       "gp.h5", "--method", "gp",         "--gp-restarts"};
  auto with = [](std::vector<std::string> args, std::vector<std::string> more) {
    args.insert(args.end(), more.begin(), more.end());
    return args;
  };
  expect_capped(run_redmill(dir.path(), with(gp, {"1000000"})), "--gp-restarts = 1 000 000", "50");
  EXPECT_FALSE(fs::exists(dir / "gp.h5"));
  const ProgramRun allowed = run_redmill(dir.path(), with(gp, {"60", "--allow-large"}));
  EXPECT_EQ(allowed.exit_code, 0) << describe(allowed);
  EXPECT_TRUE(fs::exists(dir / "gp.h5"));

  const ProgramRun fine = run_redmill(
      dir.path(), {"map", "gamma-plot", "--map", "gp.h5", "--robot",
                   (redmill::testing::datasets_dir() / "paper_cell" / "robot.toml").string(),
                   "--point-mm", "935,-95,121.2", "--gamma-step-deg", "1e-4", "--out", "g.csv"});
  expect_capped(fine, "gamma values = 900 001", "100 000");
  EXPECT_FALSE(fs::exists(dir / "g.csv"));

  std::string csv = "f_hz,re,im,coherence\n";
  for (int n = 0; n < 400; ++n) csv += std::to_string(100 + 2 * n) + ",1e-7,-1e-7,1\n";
  write_file(dir / "frf.csv", csv);
  expect_capped(
      run_redmill(dir.path(), {"fit", "--frf", "frf.csv", "--out", "m.json", "--max-order", "400"}),
      "--max-order = 400", "120");
  EXPECT_FALSE(fs::exists(dir / "m.json"));
}

// The SDM's steps per tooth period: explicit (a dense solve of 3 000 steps: about a day) and
// automatic (a lobe sweep from 1 000 rpm on two 50 kHz modes: 20 000 steps at every speed), in
// every command that reaches the SDM; a single quick Krylov solve at many steps still runs.
TEST(BoundedWork, SdmStepsBeyondTheirCapStopEveryCommandThatSolves) {
  TemporaryFolder dir;
  const std::string cut = two_mode_job(kCut);
  write_file(dir / "dense.toml", cut + "[sdm]\nsteps = 3000\nsolver = \"dense\"\n");
  for (const std::string command : {"stability", "dri"}) {
    const ProgramRun r =
        run_redmill(dir.path(), {command, "--job", "dense.toml", "--out", "r.json"});
    expect_capped(r, "dense.toml: sdm.steps (dense solver) = 3 000", "300");
    // 1e-9 s x 3000^4: about 22 h.
    EXPECT_NE(r.err.find("about 2"), std::string::npos) << describe(r);
    EXPECT_NE(r.err.find(" h;"), std::string::npos) << describe(r);
    EXPECT_FALSE(fs::exists(dir / "r.json"));
  }
  std::string high = cut;
  for (std::size_t at = high.find("f_hz = 250.0"); at != std::string::npos;
       at = high.find("f_hz = 250.0")) {
    high.replace(at, 12, "f_hz = 50000.0");
  }
  write_file(dir / "high.toml",
             high + "[lobes]\nrpm_min = 1000\nrpm_max = 16000\nrpm_points = 400\n");
  const ProgramRun lobes =
      run_redmill(dir.path(), {"lobes", "--job", "high.toml", "--out", "l.csv"});
  expect_capped(lobes,
                "high.toml: sdm steps (automatic, for the 50000 Hz mode at lobes.rpm_min = 1000) "
                "= 20 000",
                "2 000");
  EXPECT_FALSE(fs::exists(dir / "l.csv"));
  // One solve at the same automatic steps is quick: it runs.
  const ProgramRun one = run_redmill(dir.path(), {"stability", "--job", "high.toml"});
  EXPECT_EQ(one.exit_code, 0) << describe(one);
  // optimize and placement: the steps at every (point, gamma) node, from the map's modes.
  ASSERT_TRUE(small_processed_campaign(dir.path(), "20", "m.h5"));
  const fs::path cell = redmill::testing::datasets_dir() / "paper_cell";
  write_file(dir / "opt.toml", "robot = \"" + (cell / "robot.toml").string() +
                                   "\"\nmap = \"m.h5\"\n[path]\ncl_file = \"" +
                                   (cell / "slots.csv").string() + "\"\n" + slot_cut(kCut) +
                                   "[gamma]\nmin_deg = -40\nmax_deg = 40\nstep_deg = 10\n"
                                   "[sdm]\nsteps = 20000\n");
  expect_capped(run_redmill(dir.path(), {"optimize", "--job", "opt.toml", "--out", "o"}),
                "opt.toml: sdm.steps = 20 000", "2 000");
  EXPECT_FALSE(fs::exists(dir / "o"));
  expect_capped(run_redmill(dir.path(),
                            {"placement", "--job", "opt.toml", "--out", "pl", "--x-mm", "0:10:3"}),
                "opt.toml: sdm.steps = 20 000", "2 000");
  EXPECT_FALSE(fs::exists(dir / "pl"));

  // campaign process --max-order, as fit's.
  expect_capped(run_redmill(dir.path(),
                            {"campaign", "process", "c.h5", "--out", "q.h5", "--max-order", "300"}),
                "--max-order = 300", "120");
  EXPECT_FALSE(fs::exists(dir / "q.h5"));
  EXPECT_TRUE(temporaries_in(dir.path()).empty());
}

}  // namespace
}  // namespace redmill::reliability
