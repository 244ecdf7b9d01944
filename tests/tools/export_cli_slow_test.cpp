// The bundled demo end to end: `redmill optimize --out DIR` (the synthetic paper cell) and
// `redmill export` of its plan to RAPID and KRL with the robot the plan records.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/robotprog/program_reader.hpp"
#include "tests/support/test_support.hpp"
#include "tests/tools/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using redmill::testing::describe;
using redmill::testing::run_redmill;
using redmill::testing::slurp;

TEST(ExportDemo, BundledDemoExportsRapidAndKrl) {
  redmill::testing::TemporaryFolder tmp;
  const auto optimized = run_redmill(tmp.path(), {"optimize", "--out", "demo", "--no-plots"});
  ASSERT_EQ(optimized.exit_code, 0) << describe(optimized);
  const auto rapid_export = run_redmill(tmp.path(), {"export", "--plan", "demo", "--format",
                                                     "rapid", "--out", "demo.mod", "--zone", "z1"});
  ASSERT_EQ(rapid_export.exit_code, 0) << describe(rapid_export);
  const auto krl_export = run_redmill(tmp.path(), {"export", "--plan", "demo/result.h5", "--format",
                                                   "krl", "--out", "demo_cut.src"});
  ASSERT_EQ(krl_export.exit_code, 0) << describe(krl_export);
  const auto rapid = redmill::testing::read_rapid(slurp(tmp / "demo.mod"));
  const auto krl =
      redmill::testing::read_krl(slurp(tmp / "demo_cut.src"), slurp(tmp / "demo_cut.dat"));
  for (const auto* program : {&rapid, &krl}) {
    // The 30 points of the bundled path (slots.apt): the 15 slot points and the RAPID approach
    // and retract moves between slots, which the robot makes too.
    ASSERT_EQ(program->moves.size(), 30u);
    EXPECT_EQ(program->targets.size(), 30u);
    // At least the safe joint move to the path's start.
    EXPECT_GE(program->joint_targets_deg.size(), 1u);
  }
  // The ABB program moves to each of the 15 RAPID points by a joint move.
  EXPECT_EQ(rapid.joint_targets_deg.size(), 15u);
  // The feed of the bundled job (FEDRAT/120,MMPM): 2 mm/s on the cut into slot 1 (move 2, after
  // the two RAPID moves of its approach).
  EXPECT_EQ(rapid.moves[2].speed, "v2_0");
  EXPECT_DOUBLE_EQ(rapid.speeds_mm_per_s.at("v2_0"), 2.0);
  EXPECT_DOUBLE_EQ(krl.moves[2].velocity_m_per_s, 0.002);
  // The spindle bracket is the tool of both programs.
  EXPECT_NEAR(rapid.tool.position_mm.z(), krl.tool.position_mm.z(), 1e-6);
  EXPECT_GT(rapid.tool.position_mm.norm(), 100.0);
}

}  // namespace
