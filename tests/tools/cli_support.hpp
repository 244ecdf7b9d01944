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

#include "tests/support/program_run.hpp"

namespace redmill::testing {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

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

// A 3-tooth 6 mm slot on two 250 Hz modes; lobes.depth_max_mm = 0.6 mm is below the 1.3 mm
// lobe peak near 4900 rpm, so some speeds are stable up to the cap.
inline constexpr const char* kStabilityJob = R"(
[tool]
teeth = 3
diameter_mm = 6.0
helix_deg = 0.0

[material]
kt_n_per_mm2 = 1661.8
kr_n_per_mm2 = 1240.8

[cut]
milling = "slot"
radial_depth_mm = 6.0
spindle_rpm = 5000
axial_depth_mm = 0.2
feed_per_tooth_mm = 0.008
)";
inline constexpr const char* kModes = R"(
[[modes.x]]
f_hz = 250.0
zeta = 0.04
stiffness_n_per_m = 5.0e6

[[modes.y]]
f_hz = 250.0
zeta = 0.04
stiffness_n_per_m = 5.0e6

[lobes]
rpm_min = 2000
rpm_max = 12000
rpm_points = 24
depth_max_mm = 0.6
)";
inline constexpr double kDepthCapMm = 0.6;

}  // namespace redmill::testing
