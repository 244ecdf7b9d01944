#pragma once
// The small synthetic campaigns the reliability cases run the tools on.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/reliability/run_redmill.hpp"

namespace redmill::reliability {

// `campaign generate` of points 1 and 2 every 40 deg of gamma, one hit per posture, to c.h5: a
// file of a few dozen writes for the fault-injection cases to interrupt.
inline const std::vector<std::string> kTwoPointGenerate = {
    "campaign", "generate",         "--out", "c.h5",   "--points", "1",
    "2",        "--gamma-step-deg", "40",    "--hits", "1"};

// In `dir`: c.h5, point 1 with gamma from -gamma_deg to gamma_deg (the generator's step), one hit
// per posture and no bad hit; p.h5, c.h5 processed; and, with `map` not empty, p.h5 mapped with
// the default method to `map`. A failure describes the run that failed.
inline ::testing::AssertionResult small_processed_campaign(const std::filesystem::path& dir,
                                                           const std::string& gamma_deg,
                                                           const std::string& map = "") {
  std::vector<std::vector<std::string>> steps = {
      {"campaign", "generate", "--out", "c.h5", "--points", "1", "--gamma-min-deg", "-" + gamma_deg,
       "--gamma-max-deg", gamma_deg, "--hits", "1", "--bad-hit-every", "0"},
      {"campaign", "process", "c.h5", "--out", "p.h5"}};
  if (!map.empty()) steps.push_back({"map", "build", "--campaign", "p.h5", "--out", map});
  for (const auto& args : steps) {
    const ProgramRun run = run_redmill(dir, args);
    if (run.exit_code != 0) return ::testing::AssertionFailure() << describe(run);
  }
  return ::testing::AssertionSuccess();
}

}  // namespace redmill::reliability
