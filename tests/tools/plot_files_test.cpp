// The plot files of one plotting command (docs/interface.md "Plots"), without the need for
// gnuplot: the lobes plot's data leaves out the depth cap and its script clips the zero-order
// curve; without gnuplot the main output, data and script are written and the image skipped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "tests/support/test_support.hpp"
#include "tests/tools/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using redmill::testing::csv_rows;
using redmill::testing::describe;
using redmill::testing::kDepthCapMm;
using redmill::testing::kModes;
using redmill::testing::kStabilityJob;
using redmill::testing::ProgramRun;
using redmill::testing::run_redmill;
using redmill::testing::slurp;
using redmill::testing::TemporaryFolder;
using redmill::testing::write_file;

// The lobes plot breaks its curve at speeds stable up to the search cap instead of drawing the
// cap, and clips the zero-order curve to the semi-discretization lobes' range.
TEST(PlotFiles, LobesPlotLeavesOutTheDepthCapAndClipsTheZeroOrderCurve) {
  TemporaryFolder tmp;
  write_file(tmp / "job.toml", std::string(kStabilityJob) + kModes);
  // Without gnuplot on PATH: the data and the script are written all the same.
  const ProgramRun r = run_redmill(
      tmp.path(), {"lobes", "--job", "job.toml", "--out", "lobes.csv", "--plot", "lobes.png"},
      {.env = {"PATH=" + (tmp / "no-such-folder").string()}});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const fs::path dir = tmp.path();
  const auto table = csv_rows(slurp(dir / "lobes.csv"));
  ASSERT_GT(table.size(), 2u);
  int capped = 0;
  double sdm_max_mm = 0.0;
  for (std::size_t i = 1; i < table.size(); ++i) {
    if (table[i][4] == "false") {
      ++capped;
      EXPECT_DOUBLE_EQ(std::stod(table[i][1]), kDepthCapMm);  // the CSV keeps the cap
    } else {
      sdm_max_mm = std::max(sdm_max_mm, std::stod(table[i][1]));
    }
  }
  ASSERT_GT(capped, 0) << "no speed reached lobes.depth_max_mm: the test needs one";
  const std::string data = slurp(dir / "lobes.png.dat");
  const std::string sdm_block = data.substr(0, data.find("\n\n\n"));
  int rows = 0, breaks = 0;
  std::istringstream lines(sdm_block);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) {
      ++breaks;
      continue;
    }
    if (line[0] == '#') continue;
    ++rows;
    double rpm = 0, depth = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf %lf", &rpm, &depth), 2) << line;
    EXPECT_LT(depth, kDepthCapMm) << line;
  }
  EXPECT_EQ(rows + capped, static_cast<int>(table.size()) - 1);
  EXPECT_GE(breaks, 1);
  const std::string script = slurp(dir / "lobes.png.gp");
  const auto at = script.find("set yrange [0:");
  ASSERT_NE(at, std::string::npos) << script;
  const double top = std::stod(script.substr(at + 14));
  EXPECT_GE(top, sdm_max_mm);
  EXPECT_LE(top, 1.2 * sdm_max_mm);
}

// Without gnuplot the main output, the data and the script are written, the image is not, and
// one note says why; the exit code is that of a run with the plot.
TEST(PlotFiles, WithoutGnuplotTheMainOutputIsWrittenAndThePlotSkippedWithANote) {
  TemporaryFolder tmp;
  write_file(tmp / "job.toml", std::string(kStabilityJob) + kModes);
  const ProgramRun r = run_redmill(
      tmp.path(), {"lobes", "--job", "job.toml", "--out", "lobes.csv", "--plot", "lobes.png"},
      {.env = {"PATH=" + (tmp / "no-such-folder").string()}});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_TRUE(fs::exists(tmp / "lobes.csv"));
  EXPECT_TRUE(fs::exists(tmp / "lobes.png.dat"));
  EXPECT_TRUE(fs::exists(tmp / "lobes.png.gp"));
  EXPECT_FALSE(fs::exists(tmp / "lobes.png"));
  EXPECT_NE(r.err.find("gnuplot is not installed"), std::string::npos) << r.err;
  // A wrong extension is an error before any computing, with or without gnuplot.
  const ProgramRun bad = run_redmill(
      tmp.path(), {"lobes", "--job", "job.toml", "--out", "x.csv", "--plot", "lobes.jpg"});
  EXPECT_EQ(bad.exit_code, 2) << describe(bad);
  EXPECT_NE(bad.err.find("lobes.jpg"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(tmp / "x.csv"));
}

}  // namespace
