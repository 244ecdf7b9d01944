#pragma once
// Shared helpers of the robot tests: the bundled robots and their KDL reference CSVs.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "robot/robot_io.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::robot::testing {

// A measured figure for RecordProperty (std::to_string would print 0.000000).
inline std::string sci(double value) {
  std::ostringstream out;
  out.precision(3);
  out << std::scientific << value;
  return out.str();
}

inline const std::vector<std::string>& bundled_robots() {
  static const std::vector<std::string> names{"abb_irb2400", "abb_irb6640_185_280",
                                              "kuka_kr6r700sixx"};
  return names;
}

inline std::string robot_dir(const std::string& name) {
  return (redmill::testing::datasets_dir() / "robots" / name).string();
}

inline Robot load_bundled(const std::string& name) {
  auto robot = read_robot_toml(robot_dir(name) + "/robot.toml");
  if (!robot) ADD_FAILURE() << robot.error().message;
  return robot ? *robot : Robot{};
}

// The reference rows: q1..q6, 12 pose elements, manipulability, n_ik_finite, n_ik_in_limits.
inline std::vector<std::vector<double>> read_reference(const std::string& name) {
  std::ifstream in(robot_dir(name) + "/fk_reference_kdl.csv");
  EXPECT_TRUE(in.good()) << "cannot open the reference CSV of " << name;
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    EXPECT_EQ(row.size(), 21u) << line;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace redmill::robot::testing
