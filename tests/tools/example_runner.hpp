#pragma once
// Runs an example of examples/ (its run.sh) with the real `redmill` binary and checks what it
// wrote: the listed files exist, and every number in every JSON and CSV output is finite.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/program_run.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::testing {

// Counts the numbers of a JSON value; a null (what a non-finite number becomes) fails unless
// `allow_null` (a kinematics-only plan has no spectral radius: "not computed").
inline void expect_finite_json(const nlohmann::json& j, const std::string& where, int& numbers,
                               bool allow_null) {
  if (j.is_number()) {
    ++numbers;
    EXPECT_TRUE(std::isfinite(j.get<double>())) << where;
  } else if (j.is_null()) {
    if (!allow_null) ADD_FAILURE() << where << " is null";
  } else if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      expect_finite_json(value, where + "." + key, numbers, allow_null);
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      expect_finite_json(j[i], where + "[" + std::to_string(i) + "]", numbers, allow_null);
    }
  }
}

// No cell reads nan or inf; at least one cell is a number.
inline void expect_finite_csv(const std::string& text, const std::string& where) {
  std::istringstream in(text);
  std::string line;
  int numbers = 0;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) {
      for (const char* bad : {"nan", "NaN", "inf", "Inf"}) {
        EXPECT_EQ(cell.find(bad), std::string::npos) << where << ": " << line;
      }
      char* end = nullptr;
      std::strtod(cell.c_str(), &end);
      if (!cell.empty() && *end == '\0') ++numbers;
    }
  }
  EXPECT_GT(numbers, 0) << where << " holds no number";
}

// Runs examples/<name>/run.sh into a fresh folder and checks `outputs` (relative to it), then
// `check` (when given) on the folder.
inline void run_example(const std::string& name, const std::vector<std::string>& outputs,
                        bool allow_null = false,
                        const std::function<void(const std::filesystem::path&)>& check = {}) {
  TemporaryFolder logs, out;
  const auto script = source_dir() / "examples" / name / "run.sh";
  ASSERT_TRUE(std::filesystem::exists(script)) << script;
  // It runs beside the output folder: `optimize --out` refuses a folder holding other files.
  const auto run =
      run_program(logs.path(), "/bin/sh", {script.string(), REDMILL_EXE, out.path().string()});
  ASSERT_EQ(run.exit_code, 0) << script << "\n" << describe(run);
  for (const auto& file : outputs) {
    const auto path = out / file;
    ASSERT_TRUE(std::filesystem::exists(path)) << name << ": " << file << " not written";
    const std::string text = slurp(path);
    if (path.extension() == ".json") {
      const auto j = nlohmann::json::parse(text, nullptr, false);
      ASSERT_FALSE(j.is_discarded()) << file << " is not JSON";
      int numbers = 0;
      expect_finite_json(j, name + "/" + file, numbers, allow_null);
      EXPECT_GT(numbers, 0) << file << " holds no number";
    } else if (path.extension() == ".csv") {
      expect_finite_csv(text, name + "/" + file);
    } else {
      EXPECT_FALSE(text.empty()) << file;
    }
  }
  if (check) check(out.path());
}

}  // namespace redmill::testing
