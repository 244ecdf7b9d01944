// Output a user can show (docs/interface.md "Number format" and "Plots"): every plotting command
// leaves IMAGE.dat and IMAGE.gp beside IMAGE and the script redraws it; without gnuplot the main
// outputs are still written; numbers carry no float noise; booleans are true/false everywhere.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "tests/support/test_support.hpp"
#include "tests/tools/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using redmill::testing::csv_rows;
using redmill::testing::datasets_dir;
using redmill::testing::describe;
using redmill::testing::have_gnuplot;
using redmill::testing::kDepthCapMm;
using redmill::testing::kModes;
using redmill::testing::kStabilityJob;
using redmill::testing::ProgramRun;
using redmill::testing::run_program;
using redmill::testing::run_redmill;
using redmill::testing::slurp;
using redmill::testing::TemporaryFolder;
using redmill::testing::write_file;

std::string ds(const std::string& rel) { return (datasets_dir() / rel).string(); }

// Receptance of two modes (f, zeta, m) sampled every 0.5 Hz, written at full precision.
void write_two_mode_frf(const fs::path& path) {
  std::ostringstream s;
  s.precision(17);
  s << "f_hz,re,im,coherence\n";
  for (double f = 1.0; f <= 800.0; f += 0.5) {
    const double w = 2 * std::numbers::pi * f;
    std::complex<double> h = 0;
    for (const auto& [fn, zeta, mass] : {std::tuple{180.0, 0.03, 1.5}, {420.0, 0.02, 0.8}}) {
      const double wn = 2 * std::numbers::pi * fn;
      h += 1.0 / (mass * std::complex<double>(wn * wn - w * w, 2 * zeta * wn * w));
    }
    s << f << "," << h.real() << "," << h.imag() << ",1\n";
  }
  write_file(path, s.str());
}

// Runs every plotting command once (and kin sweep) in one folder shared by the tests below.
class OutputFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new TemporaryFolder;
    runs_ = new std::map<std::string, ProgramRun>;
    const fs::path dir = folder_->path();
    write_file(dir / "job.toml", std::string(kStabilityJob) + kModes);
    write_two_mode_frf(dir / "two_modes.csv");
    auto& r = *runs_;
    r["lobes"] = run_redmill(
        dir, {"lobes", "--job", "job.toml", "--out", "lobes.csv", "--plot", "lobes.png"});
    r["dri"] =
        run_redmill(dir, {"dri", "--job", "job.toml", "--out", "dri.json", "--plot", "dri.svg"});
    std::vector<std::string> frf = {"frf"};
    for (int i = 1; i <= 2; ++i) {
      frf.push_back("--input");
      frf.push_back(ds("pyfrf_impact_5hits/measurements_" + std::to_string(i) + ".npy"));
    }
    frf.insert(frf.end(), {"--out", "frf.csv", "--report", "frf.json", "--plot", "frf.png"});
    r["frf"] = run_redmill(dir, frf);
    r["fit"] = run_redmill(
        dir, {"fit", "--frf", "two_modes.csv", "--out", "modes.json", "--band-hz", "50:600",
              "--stabilization", "stabilization.png", "--overlay", "overlay.png"});
    r["map"] = run_redmill(dir, {"map", "build", "--campaign", ds("paper_cell/campaign.h5"),
                                 "--out", "map.h5", "--use-ground-truth"});
    r["gamma-plot"] =
        run_redmill(dir, {"map", "gamma-plot", "--map", "map.h5", "--robot",
                          ds("paper_cell/robot.toml"), "--point-mm", "935,-95,121.2",
                          "--gamma-step-deg", "5", "--out", "gamma.csv", "--plot", "gamma.png"});
    r["kin"] = run_redmill(dir, {"kin", "sweep", "--robot", ds("paper_cell/robot.toml"), "--point",
                                 "935,-95,121.2,0,0,1", "--gamma-min-deg", "-10", "--gamma-max-deg",
                                 "20", "--gamma-step-deg", "10", "--out", "kin.csv"});
    r["kin-json"] =
        run_redmill(dir, {"kin", "sweep", "--robot", ds("paper_cell/robot.toml"), "--point",
                          "935,-95,121.2,0,0,1", "--gamma-min-deg", "-10", "--gamma-max-deg", "20",
                          "--gamma-step-deg", "10", "--format", "json", "--out", "kin.json"});
    // gamma -10..20 by 10 deg: the grid's last node, built in radians, is 19.999999999999996.
    write_file(dir / "path.csv",
               "x_mm,y_mm,z_mm,i,j,k\n935,-95,121.2,0,0,1\n935,-65,121.2,0,0,1\n");
    write_file(dir / "optimize.toml",
               "robot = \"" + ds("paper_cell/robot.toml") + "\"\nmap = \"map.h5\"\n" +
                   kStabilityJob +
                   "\n[lobes]\nrpm_min = 2000\nrpm_max = 12000\nrpm_points = 16\n"
                   "[sdm]\norder = 1\nsteps = 20\n\n[path]\ncl_file = \"path.csv\"\n\n"
                   "[gamma]\nmin_deg = -10\nmax_deg = 20\nstep_deg = 10\n");
    r["optimize"] = run_redmill(dir, {"optimize", "--job", "optimize.toml", "--out", "opt"});
  }
  static void TearDownTestSuite() {
    delete runs_;
    delete folder_;
  }
  static const fs::path& dir() { return folder_->path(); }
  static const ProgramRun& run(const std::string& name) { return runs_->at(name); }
  static TemporaryFolder* folder_;
  static std::map<std::string, ProgramRun>* runs_;
};
TemporaryFolder* OutputFiles::folder_ = nullptr;
std::map<std::string, ProgramRun>* OutputFiles::runs_ = nullptr;

const std::vector<std::string> kCommands = {"lobes",      "dri", "frf",      "fit",     "map",
                                            "gamma-plot", "kin", "kin-json", "optimize"};

TEST_F(OutputFiles, EveryCommandSucceeds) {
  for (const auto& name : kCommands)
    EXPECT_EQ(run(name).exit_code, 0) << name << describe(run(name));
}

const std::vector<std::string> kImages = {"lobes.png",
                                          "dri.svg",
                                          "frf.png",
                                          "stabilization.png",
                                          "overlay.png",
                                          "gamma.png",
                                          "opt/objective_vs_gamma.png",
                                          "opt/spectral_radius_vs_gamma.png",
                                          "opt/stiffness_vs_gamma.png",
                                          "opt/lobes_point1.png"};

TEST_F(OutputFiles, EveryPlotHasItsDataAndScriptBesideIt) {
  for (const auto& image : kImages) {
    const fs::path data = dir() / (image + ".dat"), script = dir() / (image + ".gp");
    ASSERT_TRUE(fs::exists(data)) << data;
    ASSERT_TRUE(fs::exists(script)) << script;
    const std::string data_text = slurp(data), script_text = slurp(script);
    EXPECT_NE(script_text.find("data_file = '" + fs::path(image).filename().string() + ".dat'"),
              std::string::npos)
        << script_text;
    EXPECT_NE(script_text.find("plot data_file"), std::string::npos) << script_text;
    // Rows are numbers in the output format: no nan/inf text, at least one row.
    int rows = 0;
    std::istringstream lines(data_text);
    for (std::string line; std::getline(lines, line);) {
      if (line.empty() || line[0] == '#') continue;
      if (line == "NaN NaN") continue;  // the placeholder of an empty block
      ++rows;
      EXPECT_EQ(line.find("nan"), std::string::npos) << image << ": " << line;
      EXPECT_EQ(line.find("inf"), std::string::npos) << image << ": " << line;
    }
    EXPECT_GT(rows, 0) << image;
  }
}

TEST_F(OutputFiles, EveryPlotIsDrawnAndItsScriptRedrawsIt) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  for (const auto& image : kImages) {
    const fs::path path = dir() / image;
    ASSERT_TRUE(fs::exists(path)) << path;
    const auto size = fs::file_size(path);
    EXPECT_GT(size, 1000u) << path;
    // The user's restyle loop: gnuplot IMAGE.gp in the image's folder writes IMAGE again.
    fs::remove(path);
    const auto redraw =
        run_program(path.parent_path(), "gnuplot", {path.filename().string() + ".gp"});
    EXPECT_EQ(redraw.exit_code, 0) << path << ".gp: " << describe(redraw);
    ASSERT_TRUE(fs::exists(path)) << path;
    EXPECT_GT(fs::file_size(path), size / 2) << path;
  }
  for (const auto& e : fs::recursive_directory_iterator(dir())) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
}

// Every JSON float is already at 10 significant digits (round-tripping through "%.10g" leaves it
// unchanged).
void expect_rounded(const json& j, const std::string& where) {
  if (j.is_number_float()) {
    const double v = j.get<double>();
    char text[40];
    std::snprintf(text, sizeof text, "%.10g", v);
    EXPECT_EQ(std::strtod(text, nullptr), v) << where << ": " << j.dump();
  } else if (j.is_object()) {
    for (const auto& [key, value] : j.items()) expect_rounded(value, where + "." + key);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      expect_rounded(j[i], where + "[" + std::to_string(i) + "]");
    }
  }
}

TEST_F(OutputFiles, JsonCarriesNoFloatNoise) {
  for (const char* file : {"dri.json", "frf.json", "modes.json", "kin.json", "opt/summary.json"}) {
    const std::string text = slurp(dir() / file);
    const json j = json::parse(text, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << file << ": " << text;
    expect_rounded(j, file);
    EXPECT_EQ(text.find("19.999999999999996"), std::string::npos) << file;
  }
  // 20 deg on a grid built in radians is exactly 20 in the files.
  const json kin = json::parse(slurp(dir() / "kin.json"));
  ASSERT_EQ(kin.at("rows").size(), 4u);
  EXPECT_EQ(kin.at("rows")[3].at("gamma_deg").get<double>(), 20.0);
  const json summary = json::parse(slurp(dir() / "opt/summary.json"));
  EXPECT_EQ(summary.at("gamma_max_deg").get<double>(), 20.0);
  bool seen_twenty = false;
  for (const auto& row : csv_rows(slurp(dir() / "opt/gamma_sweep.csv"))) {
    seen_twenty = seen_twenty || row[1] == "20";
  }
  EXPECT_TRUE(seen_twenty) << slurp(dir() / "opt/gamma_sweep.csv");
}

// Every numeric CSV cell has at most 10 significant digits.
int significant_digits(const std::string& cell) {
  std::string mantissa = cell.substr(0, cell.find_first_of("eE"));
  std::string digits;
  for (char c : mantissa) {
    if (c >= '0' && c <= '9') digits += c;
  }
  const auto first = digits.find_first_not_of('0');
  if (first == std::string::npos) return 1;
  digits = digits.substr(first);
  if (mantissa.find('.') != std::string::npos) {
    while (!digits.empty() && digits.back() == '0') digits.pop_back();
  }
  return static_cast<int>(digits.size());
}

TEST_F(OutputFiles, CsvNumbersAndBooleansFollowTheOneFormat) {
  const std::map<std::string, std::vector<std::string>> booleans = {
      {"kin.csv", {"feasible", "followed", "in_limits", "singular"}},
      {"lobes.csv", {"unstable_found", "converged"}},
      {"gamma.csv", {"feasible", "far"}},
      {"opt/gamma_sweep.csv", {"feasible", "stable"}},
  };
  for (const char* file : {"kin.csv", "lobes.csv", "gamma.csv", "opt/gamma_sweep.csv",
                           "opt/plan.csv", "opt/lobes_point1.csv", "frf.csv"}) {
    const auto rows = csv_rows(slurp(dir() / file));
    ASSERT_GT(rows.size(), 1u) << file;
    std::vector<bool> is_boolean(rows[0].size(), false);
    if (booleans.count(file)) {
      for (const auto& name : booleans.at(file)) {
        const auto it = std::find(rows[0].begin(), rows[0].end(), name);
        ASSERT_NE(it, rows[0].end()) << file << ": no column " << name;
        is_boolean[static_cast<std::size_t>(it - rows[0].begin())] = true;
      }
    }
    int trues = 0;
    for (std::size_t r = 1; r < rows.size(); ++r) {
      for (std::size_t c = 0; c < rows[r].size(); ++c) {
        const std::string& cell = rows[r][c];
        if (c < is_boolean.size() && is_boolean[c]) {
          EXPECT_TRUE(cell == "true" || cell == "false" || cell.empty())
              << file << " row " << r << " " << rows[0][c] << " = " << cell;
          trues += cell == "true" ? 1 : 0;
          continue;
        }
        char* end = nullptr;
        std::strtod(cell.c_str(), &end);
        if (cell.empty() || *end != '\0') continue;  // text, or an empty (not computed) cell
        EXPECT_LE(significant_digits(cell), 10) << file << " row " << r << " " << rows[0][c];
        EXPECT_EQ(cell.find_first_of("nN"), std::string::npos) << file << ": " << cell;
      }
    }
    if (booleans.count(file)) {
      EXPECT_GT(trues, 0) << file;
    }
  }
}

}  // namespace
