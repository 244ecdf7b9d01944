// `redmill optimize` on APT paths as a user writes them: RAPID and FEDRAT reach the outputs, the
// path columns and point_id are the same in every run, and a path without a feed direction is a
// one-line error naming the file and the line. Kinematics only (no map needed).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/support/test_support.hpp"
#include "tests/tools/cli_support.hpp"

namespace redmill::testing {
namespace {

std::string job_text(const std::string& path_file, double step_deg) {
  return "robot = \"" + (datasets_dir() / "paper_cell" / "robot.toml").string() +
         "\"\n[path]\ncl_file = \"" + path_file + "\"\n[gamma]\nmin_deg = -20\nmax_deg = 20\n" +
         "step_deg = " + std::to_string(step_deg) + "\ndynamics = false\n";
}

// Two slots along x joined by a RAPID; the second at its own FEDRAT (1200 mm/min = 20 mm/s).
constexpr const char* kTwoSlots =
    "PARTNO/TWO SLOTS\n"
    "GOTO/935,-95,121.2,0,0,1\n"
    "GOTO/910,-95,121.2\n"
    "RAPID\n"
    "GOTO/935,-65,121.2\n"
    "FEDRAT/MMPM,1200\n"
    "GOTO/910,-65,121.2\n";

// The index of column `name` in the header row.
int column(const std::vector<std::vector<std::string>>& rows, const std::string& name) {
  for (std::size_t c = 0; c < rows[0].size(); ++c) {
    if (rows[0][c] == name) return static_cast<int>(c);
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(OptimizePathCli, RapidFedratAndSourceLinesReachThePlan) {
  TemporaryFolder tmp;
  write_file(tmp / "slots.cl", kTwoSlots);
  write_file(tmp / "job.toml", job_text("slots.cl", 10.0));
  write_file(tmp / "fine.toml", job_text("slots.cl", 5.0));
  for (const char* job : {"job.toml", "fine.toml"}) {
    const ProgramRun run =
        run_redmill(tmp.path(), {"optimize", "--job", job, "--out", std::string("out_") + job});
    ASSERT_EQ(run.exit_code, 0) << describe(run);
  }
  const auto rows = csv_rows(slurp(tmp / "out_job.toml" / "plan.csv"));
  ASSERT_EQ(rows.size(), 5u);
  // The columns added at the end, after the existing ones.
  EXPECT_EQ(column(rows, "per_point_best_gamma_deg") + 1, column(rows, "x_mm"));
  const int id = column(rows, "point_id"), x = column(rows, "x_mm"),
            fx = column(rows, "feed_dir_x"), fy = column(rows, "feed_dir_y"),
            rapid = column(rows, "rapid"), line = column(rows, "source_line"),
            feed = column(rows, "feed_mm_per_s");
  const std::vector<std::string> lines{"2", "3", "5", "7"};
  const std::vector<std::string> rapids{"false", "false", "true", "false"};
  const std::vector<std::string> feeds{"", "", "", "20"};
  for (int p = 0; p < 4; ++p) {
    const auto& row = rows[p + 1];
    EXPECT_EQ(row[id], std::to_string(p + 1));
    EXPECT_EQ(row[line], lines[p]);
    EXPECT_EQ(row[rapid], rapids[p]);
    EXPECT_EQ(row[feed], feeds[p]);
    EXPECT_EQ(row[x], p % 2 == 0 ? "935" : "910");
    if (p == 2) {
      EXPECT_EQ(row[fx], "");  // a non-cutting point has no feed direction
    } else {
      EXPECT_EQ(row[fx], "-1");  // both slots run along -x
      EXPECT_EQ(row[fy], "0");
    }
  }
  // gamma_sweep.csv carries the same columns per (point, gamma); point_id is the same whatever
  // the grid.
  for (const char* job : {"job.toml", "fine.toml"}) {
    const auto sweep = csv_rows(slurp(tmp / (std::string("out_") + job) / "gamma_sweep.csv"));
    const int sid = column(sweep, "point_id"), sline = column(sweep, "source_line");
    EXPECT_EQ(column(sweep, "branch") + 1, column(sweep, "x_mm"));
    for (std::size_t r = 1; r < sweep.size(); ++r) {
      const int point = std::stoi(sweep[r][sid]);
      ASSERT_GE(point, 1);
      ASSERT_LE(point, 4);
      EXPECT_EQ(sweep[r][sline], lines[point - 1]) << job << " row " << r;
    }
  }
}

TEST(OptimizePathCli, PathWithoutAFeedDirectionIsAOneLineErrorNamingTheLine) {
  TemporaryFolder tmp;
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases{
      {"GOTO/935,-95,121.2\nGOTO/910,-95,121.2\nGOTO/910,-95,121.2\n",
       "repeated.cl:3: point 3 repeats the point before it (line 2)"},
      {"GOTO/935,-95,131.2\nGOTO/935,-95,121.2\nGOTO/910,-95,121.2\n",
       "plunge.cl:1: point 1: the feed direction (0, 0, -1) is along the tool axis (0, 0, 1)"},
  };
  for (const auto& c : cases) {
    const std::string name = c.expected.substr(0, c.expected.find(':'));
    write_file(tmp / name, c.text);
    write_file(tmp / "job.toml", job_text(name, 10.0));
    const ProgramRun run =
        run_redmill(tmp.path(), {"optimize", "--job", "job.toml", "--out", "out"});
    EXPECT_EQ(run.exit_code, 2) << describe(run);
    EXPECT_NE(run.err.find(c.expected), std::string::npos) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_FALSE(std::filesystem::exists(tmp / "out"));
  }
}

}  // namespace
}  // namespace redmill::testing
