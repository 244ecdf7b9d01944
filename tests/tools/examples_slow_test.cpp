// The optimizer examples of examples/ that build a map from the bundled campaign (tens of seconds).
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/tools/example_runner.hpp"

namespace redmill::testing {
namespace {

std::vector<std::vector<std::string>> table(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> cells;
    std::istringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(std::move(cells));
  }
  return rows;
}

// The bundled job plans the APT slots (datasets/paper_cell/slots.apt): every row carries its CL
// point, feed direction and source line; the points reached by RAPID are kinematics only (no
// spectral radius, no response, objective 0) and the slot points are cut along +y_base at the
// file's FEDRAT, each on its `$$ point N` line.
void expect_apt_slots_planned(const std::filesystem::path& out) {
  std::vector<std::string> apt_lines(1);
  {
    std::istringstream in(slurp(source_dir() / "datasets" / "paper_cell" / "slots.apt"));
    for (std::string line; std::getline(in, line);) apt_lines.push_back(line);
  }
  for (const char* file : {"plan.csv", "gamma_sweep.csv"}) {
    const auto rows = table(slurp(out / file));
    ASSERT_GT(rows.size(), 1u) << file;
    std::map<std::string, std::size_t> at;
    for (std::size_t c = 0; c < rows[0].size(); ++c) at[rows[0][c]] = c;
    for (const char* column :
         {"point_id", "x_mm", "y_mm", "z_mm", "feed_dir_x", "feed_dir_y", "feed_dir_z", "rapid",
          "source_line", "feed_mm_per_s", "spectral_radius", "objective"}) {
      ASSERT_EQ(at.count(column), 1u) << file << " has no column " << column;
    }
    std::map<std::string, int> cutting_ids;
    int rapid_rows = 0;
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const auto& row = rows[r];
      ASSERT_EQ(row.size(), rows[0].size()) << file << " row " << r;
      const int line = std::stoi(row[at["source_line"]]);
      ASSERT_GT(line, 0);
      ASSERT_LT(static_cast<std::size_t>(line), apt_lines.size());
      const std::string& source = apt_lines[static_cast<std::size_t>(line)];
      ASSERT_EQ(source.rfind("GOTO/", 0), 0u) << file << " row " << r << ": line " << line;
      // The CL point is the GOTO's.
      const std::string goto_xyz = row[at["x_mm"]] + "," + row[at["y_mm"]] + "," + row[at["z_mm"]];
      EXPECT_EQ(source.find("GOTO/" + goto_xyz + ","), 0u) << source;
      const bool rapid = apt_lines[static_cast<std::size_t>(line) - 1] == "RAPID";
      EXPECT_EQ(row[at["rapid"]], rapid ? "true" : "false") << file << " line " << line;
      if (rapid) {
        ++rapid_rows;
        EXPECT_EQ(row[at["spectral_radius"]], "") << file << " line " << line;
        if (!row[at["objective"]].empty()) {
          EXPECT_EQ(std::stod(row[at["objective"]]), 0.0) << file << " line " << line;
        }
        EXPECT_EQ(row[at["feed_dir_y"]], "") << file << " line " << line;
        continue;
      }
      EXPECT_NE(source.find("$$ point "), std::string::npos) << source;
      ++cutting_ids[row[at["point_id"]]];
      EXPECT_EQ(row[at["feed_dir_x"]] + "," + row[at["feed_dir_y"]] + "," + row[at["feed_dir_z"]],
                "0,1,0")
          << file << " line " << line;
      EXPECT_NEAR(std::stod(row[at["feed_mm_per_s"]]), 2.0, 1e-9);  // FEDRAT/120,MMPM
      if (std::string(file) == "plan.csv") {                        // the chosen gamma: stable
        ASSERT_FALSE(row[at["spectral_radius"]].empty()) << "line " << line;
        EXPECT_LT(std::stod(row[at["spectral_radius"]]), 1.0) << "line " << line;
      }
    }
    EXPECT_EQ(cutting_ids.size(), 15u) << file;
    EXPECT_GT(rapid_rows, 0) << file;
  }
}

TEST(Examples, OptimizeBundledCell) {
  run_example("optimize_bundled_cell", {"plan.csv", "gamma_sweep.csv", "summary.json", "result.h5"},
              false, expect_apt_slots_planned);
}

TEST(Examples, OptimizeGpMap) {
  run_example("optimize_gp_map",
              {"map.h5", "plan/plan.csv", "plan/gamma_sweep.csv", "plan/summary.json"});
}

}  // namespace
}  // namespace redmill::testing
