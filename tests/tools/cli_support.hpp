#pragma once
// Support of the CLI tests: the runner of the built `redmill` (tests/support/program_run.hpp),
// files in and out, its CSV output, and the small stability job of the plot and output-format
// tests.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/example_job.hpp"
#include "tests/support/program_run.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::testing {

inline bool have_gnuplot() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::istringstream folders(path);
  for (std::string folder; std::getline(folders, folder, ':');) {
    if (!folder.empty() &&
        ::access((std::filesystem::path(folder) / "gnuplot").c_str(), X_OK) == 0) {
      return true;
    }
  }
  return false;
}

inline std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

// The example job's slot (tests/support/example_job.hpp) 0.2 mm deep on its two 250 Hz modes;
// lobes.depth_max_mm = 0.6 mm is below the 1.3 mm lobe peak near 4900 rpm, so some speeds are
// stable up to the cap. kStabilityJob: the cut tables; kModes: the modes and [lobes].
inline const std::string kStabilityJob = example_cut_tables("0.2");
inline const std::string kModes = std::string(kExampleModes) + R"(
[lobes]
rpm_min = 2000
rpm_max = 12000
rpm_points = 24
depth_max_mm = 0.6
)";
inline constexpr double kDepthCapMm = 0.6;

}  // namespace redmill::testing
