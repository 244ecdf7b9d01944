// docs/interface.md against what the commands really write: every JSON key (at any depth) and
// every CSV column of a command's outputs must be named, in backticks, in that command's section.
// The commands run on the bundled data and small jobs, as a user would run them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/program_run.hpp"
#include "tests/support/test_support.hpp"
#include "tests/tools/interface_doc.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using redmill::testing::ProgramRun;
using redmill::testing::run_redmill;
using redmill::testing::slurp;
using redmill::testing::TemporaryFolder;

// The identifiers inside the backtick spans of a text.
std::set<std::string> code_words(const std::string& markdown) {
  std::set<std::string> words;
  static const std::regex kFence("```[^\n]*");  // fence lines would pair backticks wrongly
  static const std::regex kSpan("`[^`]+`");
  static const std::regex kWord("[A-Za-z0-9_]+");
  const std::string text = std::regex_replace(markdown, kFence, "");
  for (std::sregex_iterator s(text.begin(), text.end(), kSpan), end; s != end; ++s) {
    const std::string span = s->str();
    for (std::sregex_iterator w(span.begin(), span.end(), kWord); w != end; ++w) {
      words.insert(w->str());
    }
  }
  return words;
}

void collect_keys(const json& j, std::set<std::string>& keys) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      keys.insert(key);
      collect_keys(value, keys);
    }
  } else if (j.is_array()) {
    for (const auto& value : j) collect_keys(value, keys);
  }
}

class InterfaceOutputs : public ::testing::Test {
 protected:
  void SetUp() override {
    doc_ = slurp((redmill::testing::source_dir() / "docs" / "interface.md").string());
    ASSERT_FALSE(doc_.empty()) << "docs/interface.md missing";
  }

  // Every key of `json_text` is named in the section of `command`.
  void expect_json_documented(const std::string& command, const std::string& what,
                              const std::string& json_text) {
    const json j = json::parse(json_text, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << command << " " << what << ": not JSON: " << json_text;
    std::set<std::string> keys;
    collect_keys(j, keys);
    ASSERT_FALSE(keys.empty()) << command << " " << what;
    expect_documented(command, what, keys);
  }

  // Every column of the CSV's header line is named in the section of `command`.
  void expect_csv_documented(const std::string& command, const std::string& what,
                             const std::string& csv_text) {
    std::size_t begin = 0;  // `#` lines (FRF CSV: form, units, windows) come before the header
    while (csv_text.compare(begin, 1, "#") == 0) begin = csv_text.find('\n', begin) + 1;
    const std::string header = csv_text.substr(begin, csv_text.find('\n', begin) - begin);
    std::set<std::string> columns;
    std::stringstream in(header);
    for (std::string c; std::getline(in, c, ',');) columns.insert(c);
    ASSERT_GT(columns.size(), 1u) << command << " " << what << ": no CSV header in: " << csv_text;
    expect_documented(command, what, columns);
  }

  void expect_documented(const std::string& command, const std::string& what,
                         const std::set<std::string>& names) {
    const std::string section = redmill::testing::section_text(doc_, command);
    ASSERT_FALSE(section.empty()) << "docs/interface.md: no section for " << command;
    const auto words = code_words(section);
    for (const auto& name : names) {
      EXPECT_TRUE(words.count(name)) << "docs/interface.md: section '" << command
                                     << "' does not name `" << name << "` (" << what << ")";
    }
  }

  std::string doc_;
  TemporaryFolder tmp_;
};

std::string ds(const std::string& relative) {
  return (redmill::testing::datasets_dir() / relative).string();
}

const char* kJob = R"(
[tool]
teeth = 3
diameter_mm = 6.0
[material]
kt_n_per_mm2 = 1661.8
kr_n_per_mm2 = 1240.8
[cut]
milling = "down"
radial_depth_mm = 3.0
spindle_rpm = 5000
axial_depth_mm = 0.5
feed_per_tooth_mm = 0.008
[[modes.x]]
f_hz = 250.0
zeta = 0.04
stiffness_n_per_m = 5.0e6
[[modes.y]]
f_hz = 300.0
zeta = 0.04
stiffness_n_per_m = 6.0e6
[lobes]
rpm_min = 4000
rpm_max = 6000
rpm_points = 3
[sdm]
order = 1
steps = 30
)";

TEST_F(InterfaceOutputs, MillingCommands) {
  const fs::path job = tmp_ / "job.toml";
  std::ofstream(job) << kJob;
  const ProgramRun stability = run_redmill(tmp_.path(), {"stability", "--job", job.string()});
  ASSERT_EQ(stability.exit_code, 0) << stability.err;
  expect_json_documented("redmill stability", "result JSON", stability.out);

  const ProgramRun lobes =
      run_redmill(tmp_.path(), {"lobes", "--job", job.string(), "--out", "lobes.csv"});
  ASSERT_EQ(lobes.exit_code, 0) << lobes.err;
  expect_csv_documented("redmill lobes", "LOBES.csv", slurp((tmp_ / "lobes.csv").string()));

  const ProgramRun dri =
      run_redmill(tmp_.path(), {"dri", "--job", job.string(), "--profile", "p.csv"});
  ASSERT_EQ(dri.exit_code, 0) << dri.err;
  expect_json_documented("redmill dri", "result JSON", dri.out);
  expect_csv_documented("redmill dri", "PROFILE.csv", slurp((tmp_ / "p.csv").string()));
}

TEST_F(InterfaceOutputs, KinematicsCommands) {
  const std::string robot = ds("robots/abb_irb2400/robot_with_bracket.toml");
  const ProgramRun fk =
      run_redmill(tmp_.path(), {"kin", "fk", "--robot", robot, "--q-deg", "10,20,-30,40,50,60"});
  ASSERT_EQ(fk.exit_code, 0) << fk.err;
  expect_json_documented("redmill kin fk", "result JSON", fk.out);

  std::string pose;
  const json fk_json = json::parse(fk.out);
  for (const auto& v : fk_json.at("pose")) pose += (pose.empty() ? "" : ",") + v.dump();
  const ProgramRun ik = run_redmill(tmp_.path(), {"kin", "ik", "--robot", robot, "--pose", pose});
  ASSERT_EQ(ik.exit_code, 0) << ik.err;
  expect_json_documented("redmill kin ik", "result JSON", ik.out);
  const ProgramRun unreachable = run_redmill(
      tmp_.path(), {"kin", "ik", "--robot", robot, "--pose", "1,0,0,9000,0,1,0,0,0,0,1,0,0,0,0,1"});
  ASSERT_EQ(unreachable.exit_code, 0) << unreachable.err;
  expect_json_documented("redmill kin ik", "result JSON, unreachable pose", unreachable.out);

  for (const std::string format : {"csv", "json"}) {
    const ProgramRun sweep =
        run_redmill(tmp_.path(), {"kin", "sweep", "--robot", robot, "--point", "950,0,550,0,0,1",
                                  "--gamma-step-deg", "15", "--all", "--format", format});
    ASSERT_EQ(sweep.exit_code, 0) << sweep.err;
    if (format == "csv") {
      expect_csv_documented("redmill kin sweep", "CSV", sweep.out);
    } else {
      expect_json_documented("redmill kin sweep", "JSON", sweep.out);
    }
  }
}

TEST_F(InterfaceOutputs, CampaignAndMapCommands) {
  const std::string campaign = ds("paper_cell/campaign.h5");
  const ProgramRun summary = run_redmill(tmp_.path(), {"campaign", "summary", campaign});
  ASSERT_EQ(summary.exit_code, 0) << summary.err;
  expect_json_documented("redmill campaign summary", "summary JSON", summary.out);

  const ProgramRun build = run_redmill(tmp_.path(), {"map", "build", "--campaign", campaign,
                                                     "--use-ground-truth", "--out", "map.h5"});
  ASSERT_EQ(build.exit_code, 0) << build.err;
  expect_json_documented("redmill map build", "standard output", build.out);

  const ProgramRun predict =
      run_redmill(tmp_.path(), {"map", "predict", "--map", "map.h5", "--q-deg", "0,10,10,0,30,0"});
  ASSERT_EQ(predict.exit_code, 0) << predict.err;
  expect_json_documented("redmill map predict", "result JSON", predict.out);

  const ProgramRun validate =
      run_redmill(tmp_.path(), {"map", "validate", "--map", "map.h5", "--folds", "5"});
  ASSERT_EQ(validate.exit_code, 0) << validate.err;
  expect_json_documented("redmill map validate", "result JSON", validate.out);

  const ProgramRun curve = run_redmill(
      tmp_.path(), {"map", "gamma-plot", "--map", "map.h5", "--robot", ds("paper_cell/robot.toml"),
                    "--point-mm", "910,-65,121.2", "--gamma-step-deg", "15"});
  ASSERT_EQ(curve.exit_code, 0) << curve.err;
  expect_csv_documented("redmill map gamma-plot", "CSV", curve.out);

  // The optimizer on two points of the bundled cell with that map.
  std::ofstream(tmp_ / "path.csv") << "x_mm,y_mm,z_mm,i,j,k\n910,-65,121.2,0,0,1\n"
                                      "885,-65,121.2,0,0,1\n";
  std::ofstream(tmp_ / "optimize.toml")
      << "robot = " << json(ds("paper_cell/robot.toml")).dump() << "\nmap = \"map.h5\"\n"
      << "[path]\ncl_file = \"path.csv\"\n"
         "[gamma]\nmin_deg = -10\nmax_deg = 10\nstep_deg = 10\n"
         "[tool]\nteeth = 3\ndiameter_mm = 6.0\n"
         "[material]\nkt_n_per_mm2 = 1661.8\nkr_n_per_mm2 = 1240.8\n"
         "[cut]\nmilling = \"slot\"\nspindle_rpm = 5000\naxial_depth_mm = 1.0\n"
         "feed_mm_per_min = 120\n";
  const ProgramRun optimize = run_redmill(
      tmp_.path(),
      {"optimize", "--job", "optimize.toml", "--out", "o", "--no-plots", "--threads", "1"});
  ASSERT_EQ(optimize.exit_code, 0) << optimize.out << optimize.err;
  expect_json_documented("redmill optimize", "summary.json",
                         slurp((tmp_ / "o" / "summary.json").string()));
  expect_csv_documented("redmill optimize", "gamma_sweep.csv",
                        slurp((tmp_ / "o" / "gamma_sweep.csv").string()));
  expect_csv_documented("redmill optimize", "plan.csv", slurp((tmp_ / "o" / "plan.csv").string()));
}

TEST_F(InterfaceOutputs, OrientedCampaignAndMap) {
  const ProgramRun generate =
      run_redmill(tmp_.path(), {"campaign", "generate", "--out", "c.h5", "--cell-model", "oriented",
                                "--triaxial", "--points", "2,7", "--gamma-step-deg", "40", "--hits",
                                "3", "--ground-truth", "gt.json"});
  ASSERT_EQ(generate.exit_code, 0) << generate.err;
  expect_json_documented("redmill campaign generate", "standard output", generate.out);
  expect_json_documented("redmill campaign generate", "ground truth",
                         slurp((tmp_ / "gt.json").string()));
  const ProgramRun process =
      run_redmill(tmp_.path(), {"campaign", "process", "c.h5", "--out", "p.h5", "--threads", "1"});
  ASSERT_EQ(process.exit_code, 0) << process.err;
  expect_json_documented("redmill campaign process", "report", process.out);
  EXPECT_EQ(json::parse(process.out)["oriented_mode_sets"], 6);
  const ProgramRun build = run_redmill(
      tmp_.path(), {"map", "build", "--campaign", "p.h5", "--method", "idw", "--out", "map.h5"});
  ASSERT_EQ(build.exit_code, 0) << build.err;
  expect_json_documented("redmill map build", "standard output", build.out);
  EXPECT_EQ(json::parse(build.out)["mode_model"], "oriented");
  const ProgramRun predict =
      run_redmill(tmp_.path(), {"map", "predict", "--map", "map.h5", "--q-deg", "0,10,10,0,30,0"});
  ASSERT_EQ(predict.exit_code, 0) << predict.err;
  expect_json_documented("redmill map predict", "result JSON", predict.out);
  EXPECT_EQ(json::parse(predict.out)["oriented_modes"].size(), 4u);
  // Cross-validation names oriented modes by frequency and shape, not by a direction.
  const ProgramRun validate = run_redmill(tmp_.path(), {"map", "validate", "--map", "map.h5"});
  ASSERT_EQ(validate.exit_code, 0) << validate.err;
  expect_json_documented("redmill map validate", "result JSON", validate.out);
  const json validated = json::parse(validate.out);  // kept alive for the loop
  for (const auto& e : validated.at("errors")) {
    EXPECT_EQ(e["direction"], "oriented");
    const std::string label = e["mode_label"];
    EXPECT_EQ(label.rfind("mode " + std::to_string(e["mode"].get<int>()) + " (", 0), 0u) << label;
    EXPECT_NE(label.find(" Hz, shape ("), std::string::npos) << label;
    ASSERT_EQ(e["shape"].size(), 3u);
    const double norm = std::hypot(e["shape"][0].get<double>(), e["shape"][1].get<double>(),
                                   e["shape"][2].get<double>());
    EXPECT_NEAR(norm, 1.0, 1e-9);  // unit shapes, written with 10 significant digits
  }
}

TEST_F(InterfaceOutputs, CampaignGenerateProcessFrfAndFit) {
  const ProgramRun generate = run_redmill(
      tmp_.path(), {"campaign", "generate", "--out", "c.h5", "--points", "2", "--gamma-min-deg",
                    "0", "--gamma-max-deg", "0", "--hits", "3", "--ground-truth", "gt.json"});
  ASSERT_EQ(generate.exit_code, 0) << generate.err;
  expect_json_documented("redmill campaign generate", "standard output", generate.out);
  expect_json_documented("redmill campaign generate", "ground truth",
                         slurp((tmp_ / "gt.json").string()));

  const ProgramRun process =
      run_redmill(tmp_.path(), {"campaign", "process", "c.h5", "--out", "p.h5", "--threads", "1"});
  ASSERT_EQ(process.exit_code, 0) << process.err;
  expect_json_documented("redmill campaign process", "report", process.out);

  const ProgramRun frf =
      run_redmill(tmp_.path(), {"frf", "--input", "p.h5", "--posture", "0", "--direction", "x",
                                "--out", "frf.csv", "--report", "r.json"});
  ASSERT_EQ(frf.exit_code, 0) << frf.err;
  expect_json_documented("redmill frf", "report", slurp((tmp_ / "r.json").string()));
  expect_csv_documented("redmill frf", "FRF CSV", slurp((tmp_ / "frf.csv").string()));

  const ProgramRun fit =
      run_redmill(tmp_.path(), {"fit", "--frf", "frf.csv", "--band-hz", "150:1600"});
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  expect_json_documented("redmill fit", "MODES.json", fit.out);

  const ProgramRun import =
      run_redmill(tmp_.path(), {"campaign", "import", "--input",
                                ds("pyfrf_impact_5hits/measurements_1.npy"), "--out", "i.h5"});
  ASSERT_EQ(import.exit_code, 0) << import.err;
  expect_json_documented("redmill campaign import", "standard output", import.out);
}

}  // namespace
