// `mpirun --oversubscribe -np 2 redmill optimize|placement` writes the files of a single-process
// run: byte-identical CSV, JSON identical but for the timing fields (docs/mpi.md), the same
// result.h5 content. Errors: one line from rank 0 and exit 2.
#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/test_support.hpp"
#include "tests/tools/cli_support.hpp"

namespace redmill::testing {
namespace {

#define SKIP_WITHOUT_MPI()                                                      \
  if (!REDMILL_MPI_BUILT) {                                                     \
    GTEST_SKIP() << "redmill is built without MPI (REDMILL_MPI=OFF): no ranks"; \
  }

// mpirun's arguments before the redmill ones; -q: no launcher summary of a non-zero exit.
std::vector<std::string> mpirun(int ranks, const std::vector<std::string>& args) {
  std::vector<std::string> all{"-q", "--oversubscribe", "-np", std::to_string(ranks)};
  if (::geteuid() == 0) all.emplace_back("--allow-run-as-root");
  all.emplace_back(REDMILL_EXE);
  all.insert(all.end(), args.begin(), args.end());
  return all;
}

// The bundled cell's robot, its campaign's ground-truth map (quick to build) and a 45-point
// slot through the measured region: 3 chunks of 16 points, so both ranks get work.
struct Job {
  TemporaryFolder tmp;
  std::filesystem::path file = tmp / "job.toml";

  Job() {
    const auto data = datasets_dir() / "paper_cell";
    const auto map =
        run_redmill(tmp.path(), {"map", "build", "--campaign", (data / "campaign.h5").string(),
                                 "--use-ground-truth", "--method", "idw", "--out", "map.h5"});
    EXPECT_EQ(map.exit_code, 0) << describe(map);
    std::ofstream path(tmp / "path.csv");
    path << "x_mm,y_mm,z_mm,i,j,k\n";
    for (int i = 0; i < 45; ++i) path << 910 - 0.5 * i << ',' << -95 + 2 * i << ",121.2,0,0,1\n";
    path.close();
    std::ofstream job(file);
    job << "robot = \"" << (data / "robot.toml").string() << "\"\nmap = \""
        << (tmp / "map.h5").string() << "\"\n[path]\ncl_file = \"" << (tmp / "path.csv").string()
        << "\"\n[tool]\nteeth = 3\ndiameter_mm = 6.0\n[material]\nkt_n_per_mm2 = 1661.8\n"
           "kr_n_per_mm2 = 1240.8\n[cut]\nmilling = \"slot\"\nspindle_rpm = 5000\n"
           "axial_depth_mm = 1.0\nfeed_mm_per_min = 120\n[gamma]\nmin_deg = -40\nmax_deg = 40\n"
           "step_deg = 20\n";
  }
};

// The JSON without the fields that say how the run went, not what it found.
nlohmann::json without_timing(nlohmann::json document) {
  for (const char* key : {"seconds", "threads", "ranks"}) document.erase(key);
  return document;
}

// The CSV without its `seconds` column (placements.csv), when it has one.
std::string without_seconds_column(const std::string& csv) {
  const auto rows = csv_rows(csv);
  if (rows.empty()) return csv;
  const auto& header = rows.front();
  const auto column = std::find(header.begin(), header.end(), "seconds") - header.begin();
  std::string out;
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (static_cast<std::ptrdiff_t>(c) != column) out += row[c] + ",";
    }
    out += "\n";
  }
  return out;
}

// result.h5 holds object times (HDF5 default), so two runs differ in bytes: compared as h5dump
// prints it, without the file name.
std::string h5_content(const std::filesystem::path& file) {
  TemporaryFolder tmp;
  const auto r = run_program(tmp.path(), "/usr/bin/h5dump", {file.string()});
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  return r.out.substr(r.out.find('\n'));
}

void expect_same_outputs(const std::filesystem::path& serial, const std::filesystem::path& ranks) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(serial)) {
    if (entry.is_regular_file()) files.push_back(std::filesystem::relative(entry.path(), serial));
  }
  ASSERT_FALSE(files.empty());
  for (const auto& file : files) {
    const auto a = serial / file;
    const auto b = ranks / file;
    ASSERT_TRUE(std::filesystem::exists(b)) << file << " missing from the run over ranks";
    if (file.extension() == ".json") {
      const auto ja = nlohmann::json::parse(slurp(a));
      const auto jb = nlohmann::json::parse(slurp(b));
      EXPECT_EQ(without_timing(ja), without_timing(jb)) << file;
      if (!jb.contains("ranks")) continue;
      EXPECT_EQ(ja["ranks"], 1) << file;
      EXPECT_TRUE(jb["ranks"] == 2 || jb["ranks"] == 1) << file;  // best/: one placement's plan
    } else if (file.extension() == ".h5") {
      if (::access("/usr/bin/h5dump", X_OK) == 0) {
        EXPECT_EQ(h5_content(a), h5_content(b)) << file;
      }
    } else if (file.filename() == "placements.csv") {
      EXPECT_EQ(without_seconds_column(slurp(a)), without_seconds_column(slurp(b))) << file;
    } else {
      EXPECT_EQ(slurp(a), slurp(b)) << file << " differs";
    }
  }
  std::size_t ranks_files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(ranks)) {
    ranks_files += entry.is_regular_file() ? 1 : 0;
  }
  EXPECT_EQ(ranks_files, files.size()) << "the run over ranks wrote other files";
}

TEST(MpiCli, OptimizeOverTwoRanksWritesTheFilesOfASingleProcess) {
  SKIP_WITHOUT_MPI();
  Job job;
  const std::vector<std::string> args{"optimize", "--job", job.file.string(), "--no-plots",
                                      "--out"};
  auto serial_args = args;
  serial_args.emplace_back("serial");
  const auto serial = run_redmill(job.tmp.path(), serial_args);
  ASSERT_EQ(serial.exit_code, 0) << describe(serial);
  auto ranks_args = args;
  ranks_args.emplace_back("ranks");
  const auto ranks = run_program(job.tmp.path(), REDMILL_MPIEXEC, mpirun(2, ranks_args));
  ASSERT_EQ(ranks.exit_code, 0) << describe(ranks);
  const auto summary = nlohmann::json::parse(slurp(job.tmp / "ranks" / "summary.json"));
  EXPECT_EQ(summary["ranks"], 2);
  EXPECT_EQ(summary["points"], 45);
  expect_same_outputs(job.tmp / "serial", job.tmp / "ranks");
  // Rank 0 alone prints: the plan's table once.
  const auto count = [](const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(ranks.out, "gamma plan:"), 1u) << ranks.out;
}

TEST(MpiCli, PlacementOverTwoRanksWritesTheFilesOfASingleProcess) {
  SKIP_WITHOUT_MPI();
  Job job;
  const std::vector<std::string> args{"placement", "--job",      job.file.string(),
                                      "--x-mm",    "-50:50:3",   "--y-mm",
                                      "-50:0:2",   "--no-plots", "--out"};
  auto serial_args = args;
  serial_args.emplace_back("serial");
  const auto serial = run_redmill(job.tmp.path(), serial_args);
  ASSERT_EQ(serial.exit_code, 0) << describe(serial);
  auto ranks_args = args;
  ranks_args.emplace_back("ranks");
  const auto ranks = run_program(job.tmp.path(), REDMILL_MPIEXEC, mpirun(2, ranks_args));
  ASSERT_EQ(ranks.exit_code, 0) << describe(ranks);
  EXPECT_EQ(nlohmann::json::parse(slurp(job.tmp / "ranks" / "summary.json"))["ranks"], 2);
  expect_same_outputs(job.tmp / "serial", job.tmp / "ranks");
}

TEST(MpiCli, ErrorsAreOneLineFromRankZeroAndExitTwoOnEveryRank) {
  SKIP_WITHOUT_MPI();
  TemporaryFolder tmp;
  const auto expect_one_line = [](const ProgramRun& r, const std::string& says) {
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  };
  // Bad input: every rank finds it, rank 0 says it.
  expect_one_line(run_program(tmp.path(), REDMILL_MPIEXEC,
                              mpirun(2, {"optimize", "--job", "no-such.toml", "--out", "out"})),
                  "no-such.toml");
  expect_one_line(run_program(tmp.path(), REDMILL_MPIEXEC,
                              mpirun(2, {"placement", "--job", "no-such.toml", "--x-mm", "1:2:0",
                                         "--out", "out"})),
                  "--x-mm");
  // A command that does not share its work is refused over several ranks.
  expect_one_line(run_program(tmp.path(), REDMILL_MPIEXEC, mpirun(2, {"kin", "--help"})),
                  "runs as one process");
  EXPECT_FALSE(std::filesystem::exists(tmp / "out"));
}

}  // namespace
}  // namespace redmill::testing
