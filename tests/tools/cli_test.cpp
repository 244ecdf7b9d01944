// Tests of the `redmill` command line against docs/interface.md: the real executable is run in a
// temporary folder, with the bundled data of datasets/ and small jobs written by the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/example_job.hpp"
#include "tests/support/test_support.hpp"
#include "tests/tools/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using redmill::testing::csv_rows;
using redmill::testing::datasets_dir;
using redmill::testing::describe;
using redmill::testing::ProgramRun;
using redmill::testing::run_redmill;
using redmill::testing::slurp;
using redmill::testing::TemporaryFolder;
using redmill::testing::write_file;

json parse_json(const std::string& text) {
  json j = json::parse(text, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << "not JSON: " << text;
  return j;
}

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

// No `*.tmp.*` file left behind by the atomic writers.
void expect_no_temporaries(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
}

std::string ds(const std::string& rel) { return (datasets_dir() / rel).string(); }

// The example job (3-tooth 6 mm slot, two 250 Hz modes) with 12 lobe speeds.
const std::string kExampleJob = redmill::testing::example_job(12);

// An optimizer job for the bundled robot and `map` along path.csv: the example job's tool and cut
// tables (its modes left out: the map predicts them), [sdm] at first order and 20 steps, then
// `tables` (e.g. [lobes]), [path], and `gamma`: the [gamma] keys and any table after them.
std::string optimizer_job(const std::string& map, const std::string& tables,
                          const std::string& gamma) {
  return "robot = \"" + ds("paper_cell/robot.toml") + "\"\nmap = \"" + map + "\"\n" +
         kExampleJob.substr(0, kExampleJob.find("[[modes.x]]")) + "[sdm]\norder = 1\nsteps = 20\n" +
         tables + "\n[path]\ncl_file = \"path.csv\"\n\n[gamma]\n" + gamma;
}

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// ---------------------------------------------------------------------------------------------
TEST(Cli, VersionHelpAndUnknownSubcommand) {
  TemporaryFolder tmp;
  const ProgramRun version = run_redmill(tmp.path(), {"--version"});
  EXPECT_EQ(version.exit_code, 0) << describe(version);
  EXPECT_NE((version.out + version.err).find_first_of("0123456789"), std::string::npos);

  const ProgramRun help = run_redmill(tmp.path(), {"--help"});
  EXPECT_EQ(help.exit_code, 0) << describe(help);
  for (const char* sub :
       {"frf", "fit", "stability", "lobes", "dri", "kin", "campaign", "map", "optimize"}) {
    EXPECT_NE(help.out.find(sub), std::string::npos) << "--help does not list " << sub;
  }
  const ProgramRun sub_help = run_redmill(tmp.path(), {"frf", "--help"});
  EXPECT_EQ(sub_help.exit_code, 0) << describe(sub_help);
  EXPECT_NE(sub_help.out.find("--input"), std::string::npos);

  const ProgramRun unknown = run_redmill(tmp.path(), {"no-such-command"});
  EXPECT_NE(unknown.exit_code, 0) << describe(unknown);
  EXPECT_FALSE(unknown.err.empty());
}

TEST(Cli, UnknownSubcommandIsNamed) {
  TemporaryFolder tmp;
  const ProgramRun unknown = run_redmill(tmp.path(), {"no-such-command"});
  EXPECT_NE(unknown.exit_code, 0) << describe(unknown);
  EXPECT_NE(unknown.err.find("no-such-command"), std::string::npos) << unknown.err;
}

TEST(Cli, CampaignSummaryOfThePaperCell) {
  TemporaryFolder tmp;
  const ProgramRun r =
      run_redmill(tmp.path(), {"campaign", "summary", ds("paper_cell/campaign.h5")});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const json j = parse_json(r.out);
  EXPECT_EQ(j.at("postures").get<int>(), 135);
  EXPECT_EQ(j.at("directions"), json::array({"x", "y"}));
  EXPECT_TRUE(j.at("synthetic").get<bool>());

  const ProgramRun missing = run_redmill(tmp.path(), {"campaign", "summary", "missing.h5"});
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("missing.h5"), std::string::npos) << missing.err;
}

// ---------------------------------------------------------------------------------------------
TEST(Cli, KinFkMatchesKdlReferenceAtZero) {
  TemporaryFolder tmp;
  const ProgramRun r = run_redmill(
      tmp.path(),
      {"kin", "fk", "--robot", ds("robots/abb_irb2400/robot.toml"), "--q-deg", "0,0,0,0,0,0"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const json pose = parse_json(r.out).at("pose");
  ASSERT_EQ(pose.size(), 16u);
  // First data row of the KDL reference (q = 0): r11 r12 r13 px r21 ... pz in m.
  std::ifstream ref(datasets_dir() / "robots/abb_irb2400/fk_reference_kdl.csv");
  std::string line;
  do {
    std::getline(ref, line);
  } while (!line.empty() && line[0] == '#');
  std::vector<double> v;
  std::istringstream ls(line);
  for (std::string cell; std::getline(ls, cell, ',');) v.push_back(std::stod(cell));
  ASSERT_GE(v.size(), 18u);
  for (int i = 0; i < 6; ++i) ASSERT_EQ(v[i], 0.0);
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 4; ++col) {
      const double expected = v[6 + row * 4 + col] * (col == 3 ? 1000.0 : 1.0);
      EXPECT_NEAR(pose[row * 4 + col].get<double>(), expected, col == 3 ? 1e-6 : 1e-9)
          << "row " << row << " col " << col;
    }
  }
  const double bottom[4] = {0, 0, 0, 1};
  for (int col = 0; col < 4; ++col) EXPECT_NEAR(pose[12 + col].get<double>(), bottom[col], 1e-12);
  // The IRB 2400 at q = 0: TCP at x = 940 mm, z = 1455 mm.
  EXPECT_NEAR(pose[3].get<double>(), 940.0, 1e-6);
  EXPECT_NEAR(pose[11].get<double>(), 1455.0, 1e-6);
}

TEST(Cli, KinIkReturnsTheOriginalJoints) {
  TemporaryFolder tmp;
  const std::string robot = ds("robots/abb_irb2400/robot.toml");
  const std::vector<double> q = {10, 20, -15, 30, 40, 50};
  std::string q_text;
  for (double x : q) q_text += (q_text.empty() ? "" : ",") + std::to_string(x);
  const ProgramRun fk = run_redmill(tmp.path(), {"kin", "fk", "--robot", robot, "--q-deg", q_text});
  ASSERT_EQ(fk.exit_code, 0) << describe(fk);
  std::string pose_text;
  const json fk_json = parse_json(fk.out);
  for (const auto& x : fk_json.at("pose")) {
    std::ostringstream s;
    s.precision(17);
    s << x.get<double>();
    pose_text += (pose_text.empty() ? "" : " ") + s.str();
  }
  const ProgramRun ik =
      run_redmill(tmp.path(), {"kin", "ik", "--robot", robot, "--pose", pose_text});
  ASSERT_EQ(ik.exit_code, 0) << describe(ik) << "\npose: " << pose_text;
  const json sols = parse_json(ik.out).at("solutions");
  ASSERT_GE(sols.size(), 2u);
  bool found = false;
  for (const auto& s : sols) {
    ASSERT_TRUE(s.contains("in_limits") && s.contains("singular")) << s.dump();
    const auto& qd = s.at("q_deg");
    ASSERT_EQ(qd.size(), 6u);
    double err = 0;
    for (int i = 0; i < 6; ++i) err = std::max(err, std::abs(qd[i].get<double>() - q[i]));
    if (err < 1e-6) {
      found = true;
      EXPECT_TRUE(s.at("in_limits").get<bool>());
      EXPECT_FALSE(s.at("singular").get<bool>());
    }
  }
  EXPECT_TRUE(found) << ik.out;
}

TEST(Cli, KinMalformedJointsNameTheOptionAndValue) {
  TemporaryFolder tmp;
  const ProgramRun r = run_redmill(
      tmp.path(),
      {"kin", "fk", "--robot", ds("robots/abb_irb2400/robot.toml"), "--q-deg", "0,0,abc,0,0,0"});
  EXPECT_NE(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.err.find("--q-deg"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("abc"), std::string::npos) << r.err;

  const ProgramRun five = run_redmill(
      tmp.path(),
      {"kin", "fk", "--robot", ds("robots/abb_irb2400/robot.toml"), "--q-deg", "1,2,3,4,5"});
  EXPECT_NE(five.exit_code, 0) << describe(five);
  EXPECT_NE(five.err.find("--q-deg"), std::string::npos) << five.err;
}

TEST(Cli, KinSweepTable) {
  TemporaryFolder tmp;
  const ProgramRun r = run_redmill(
      tmp.path(), {"kin", "sweep", "--robot", ds("paper_cell/robot.toml"), "--point",
                   "935.0,-95.0,121.2,0,0,1", "--gamma-min-deg", "-30", "--gamma-max-deg", "30",
                   "--gamma-step-deg", "15", "--out", "sweep.csv"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const auto rows = csv_rows(slurp(tmp / "sweep.csv"));
  ASSERT_EQ(rows.size(), 6u);  // header + 5 gammas
  EXPECT_EQ(rows[0][0], "gamma_deg");
  EXPECT_EQ(rows[0][1], "feasible");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_NEAR(std::stod(rows[i][0]), -30.0 + 15.0 * static_cast<double>(i - 1), 1e-9);
  }
  expect_no_temporaries(tmp.path());
}

// ---------------------------------------------------------------------------------------------
TEST(Cli, FrfOfTheFivePyfrfHits) {
  TemporaryFolder tmp;
  std::vector<std::string> args = {"frf"};
  for (int i = 1; i <= 5; ++i) {
    args.push_back("--input");
    args.push_back(ds("pyfrf_impact_5hits/measurements_" + std::to_string(i) + ".npy"));
  }
  args.insert(args.end(), {"--out", "FRF.csv", "--report", "REPORT.json"});
  const ProgramRun r = run_redmill(tmp.path(), args);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  // `#` lines (form, units, windows) come before the column header.
  std::string table;
  std::istringstream lines(slurp(tmp / "FRF.csv"));
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind('#', 0) != 0) table += line + '\n';
  }
  const auto rows = csv_rows(table);
  ASSERT_GT(rows.size(), 100u);
  EXPECT_EQ(first_line(table), "f_hz,re,im,coherence");
  double previous = -1;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 4u);
    const double f = std::stod(rows[i][0]), coh = std::stod(rows[i][3]);
    EXPECT_GT(f, previous);
    previous = f;
    EXPECT_GE(coh, -1e-9);
    EXPECT_LE(coh, 1 + 1e-9);
  }
  const json report = parse_json(slurp(tmp / "REPORT.json"));
  ASSERT_EQ(report.at("records").size(), 5u);
  int accepted = 0;
  for (const auto& rec : report.at("records")) {
    EXPECT_TRUE(rec.contains("input") && rec.contains("accepted") && rec.contains("reason") &&
                rec.contains("peak_force_n"))
        << rec.dump();
    EXPECT_GT(rec.at("peak_force_n").get<double>(), 0.0);
    accepted += rec.at("accepted").get<bool>() ? 1 : 0;
  }
  EXPECT_EQ(report.at("averages").get<int>(), 5);
  EXPECT_EQ(accepted, 5);
  expect_no_temporaries(tmp.path());
}

TEST(Cli, FrfUnknownExtensionNamesTheFile) {
  TemporaryFolder tmp;
  write_file(tmp / "hit.xyz", "1 2 3\n");
  const ProgramRun r = run_redmill(tmp.path(), {"frf", "--input", "hit.xyz", "--out", "FRF.csv"});
  EXPECT_NE(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.err.find("hit.xyz"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "FRF.csv"));
}

// ---------------------------------------------------------------------------------------------
struct TestMode {
  double f_hz, zeta, mass_kg;
};
const std::vector<TestMode> kTwoModes = {{120.0, 0.02, 1.5}, {380.0, 0.035, 0.8}};

// Analytic receptance H = sum 1 / (m (w_n^2 - w^2 + 2 i zeta w_n w)) on 0.25 Hz steps.
void write_two_mode_frf(const fs::path& path) {
  std::ostringstream s;
  s.precision(17);
  s << "f_hz,re,im,coherence\n";
  for (double f = 1.0; f <= 800.0 + 1e-9; f += 0.25) {
    const double w = 2 * std::numbers::pi * f;
    std::complex<double> h = 0;
    for (const auto& m : kTwoModes) {
      const double wn = 2 * std::numbers::pi * m.f_hz;
      h += 1.0 / (m.mass_kg * std::complex<double>(wn * wn - w * w, 2 * m.zeta * wn * w));
    }
    s << f << "," << h.real() << "," << h.imag() << ",1\n";
  }
  write_file(path, s.str());
}

TEST(Cli, FitRecoversAnAnalyticTwoModeReceptance) {
  TemporaryFolder tmp;
  write_two_mode_frf(tmp / "FRF.csv");
  const ProgramRun r = run_redmill(
      tmp.path(), {"fit", "--frf", "FRF.csv", "--out", "MODES.json", "--band-hz", "50:600"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const json j = parse_json(slurp(tmp / "MODES.json"));
  ASSERT_TRUE(j.contains("fit"));
  const json& modes = j.at("modes");
  ASSERT_EQ(modes.size(), 2u) << j.dump(1);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& m = modes[i];
    const auto& t = kTwoModes[i];
    const double wn = 2 * std::numbers::pi * t.f_hz;
    const double wd = wn * std::sqrt(1 - t.zeta * t.zeta);
    EXPECT_NEAR(m.at("f_hz").get<double>() / t.f_hz, 1.0, 1e-6) << m.dump();
    EXPECT_NEAR(m.at("zeta").get<double>() / t.zeta, 1.0, 1e-6) << m.dump();
    EXPECT_NEAR(m.at("modal_mass_kg").get<double>() / t.mass_kg, 1.0, 1e-6) << m.dump();
    EXPECT_NEAR(m.at("stiffness_n_per_m").get<double>() / (t.mass_kg * wn * wn), 1.0, 1e-6)
        << m.dump();
    // A = 1 / (2 i m w_d) = -i / (2 m w_d) (Liu et al. 2024, Eqs. 7-9).
    const auto& res = m.at("residue");
    ASSERT_EQ(res.size(), 2u);
    const double a = 1.0 / (2 * t.mass_kg * wd);
    EXPECT_NEAR(res[0].get<double>() / a, 0.0, 1e-6);
    EXPECT_NEAR(res[1].get<double>() / a, -1.0, 1e-6);
  }
  expect_no_temporaries(tmp.path());
}

// The 2 x 2 receptance matrix of the two modes with shapes at 30 and 120 deg in (x, y).
void write_coupled_frfs(const fs::path& dir) {
  const double angle[2] = {std::numbers::pi / 6, 2 * std::numbers::pi / 3};
  for (int p = 0; p < 2; ++p) {
    for (int q = 0; q < 2; ++q) {
      std::ostringstream s;
      s.precision(17);
      s << "f_hz,re,im,coherence\n";
      for (double f = 1.0; f <= 800.0 + 1e-9; f += 0.25) {
        const double w = 2 * std::numbers::pi * f;
        std::complex<double> h = 0;
        for (std::size_t r = 0; r < 2; ++r) {
          const auto& m = kTwoModes[r];
          const double u[2] = {std::cos(angle[r]), std::sin(angle[r])};
          const double wn = 2 * std::numbers::pi * m.f_hz;
          h += u[p] * u[q] /
               (m.mass_kg * std::complex<double>(wn * wn - w * w, 2 * m.zeta * wn * w));
        }
        s << f << "," << h.real() << "," << h.imag() << ",1\n";
      }
      write_file(dir / (std::string("H") + "xy"[p] + "xy"[q] + ".csv"), s.str());
    }
  }
}

TEST(Cli, FitSeveralFrfsGivesTheModeShapes) {
  TemporaryFolder tmp;
  write_coupled_frfs(tmp.path());
  const ProgramRun r = run_redmill(
      tmp.path(), {"fit",   "--frf",   "Hxx.csv", "--frf", "Hxy.csv",    "--frf",     "Hyx.csv",
                   "--frf", "Hyy.csv", "--dof",   "x:x",   "--dof",      "x:y",       "--dof",
                   "y:x",   "--dof",   "y:y",     "--out", "MODES.json", "--band-hz", "50:600"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const json j = parse_json(slurp(tmp / "MODES.json"));
  ASSERT_EQ(j.at("frfs").size(), 4u);
  EXPECT_EQ(j.at("frfs")[1].at("reference_dof"), "y");
  const json& shapes = j.at("shapes");
  EXPECT_EQ(shapes.at("dofs"), json({"x", "y"}));
  ASSERT_EQ(shapes.at("modes").size(), 2u) << shapes.dump(1);
  const double angle[2] = {std::numbers::pi / 6, 2 * std::numbers::pi / 3};
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& m = shapes.at("modes")[i];
    EXPECT_TRUE(m.at("scaled").get<bool>());
    EXPECT_NEAR(m.at("modal_mass_kg").get<double>() / kTwoModes[i].mass_kg, 1.0, 1e-6);
    const auto& u = m.at("real_shape");
    const double dot =
        u[0].get<double>() * std::cos(angle[i]) + u[1].get<double>() * std::sin(angle[i]);
    EXPECT_NEAR(std::abs(dot), 1.0, 1e-6) << m.dump();
  }
  EXPECT_NEAR(shapes.at("mac")[0][1].get<double>(), 0.0, 1e-6);
  // One DOF label per FRF, or a one-line error.
  const ProgramRun bad = run_redmill(tmp.path(), {"fit", "--frf", "Hxx.csv", "--frf", "Hxy.csv",
                                                  "--dof", "x:x", "--out", "BAD.json"});
  EXPECT_EQ(bad.exit_code, 2) << describe(bad);
  EXPECT_NE(bad.err.find("--dof"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(tmp / "BAD.json"));
}

TEST(Cli, FitBandOutsideTheDataFailsClearly) {
  TemporaryFolder tmp;
  write_two_mode_frf(tmp / "FRF.csv");
  const ProgramRun r = run_redmill(
      tmp.path(), {"fit", "--frf", "FRF.csv", "--out", "MODES.json", "--band-hz", "2000:3000"});
  EXPECT_NE(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.err.find("band"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2000"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // A failed fit is still a result with a reason: MODES.json, if written, carries the message.
  if (fs::exists(tmp / "MODES.json")) {
    const json j = parse_json(slurp(tmp / "MODES.json"));
    EXPECT_TRUE(j.at("modes").empty());
    EXPECT_NE(j.at("fit").at("message").get<std::string>().find("band"), std::string::npos);
  }
}

// ---------------------------------------------------------------------------------------------
TEST(Cli, StabilityOfTheExampleJob) {
  TemporaryFolder tmp;
  write_file(tmp / "job.toml", kExampleJob);
  const ProgramRun r = run_redmill(tmp.path(), {"stability", "--job", "job.toml"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const json j = parse_json(r.out);
  for (const char* key : {"spectral_radius", "stable", "method", "steps"}) {
    EXPECT_TRUE(j.contains(key)) << key << " missing in " << r.out;
  }
  const double rho = j.at("spectral_radius").get<double>();
  EXPECT_GT(rho, 0.0);
  EXPECT_EQ(j.at("stable").get<bool>(), rho < 1.0);
  EXPECT_EQ(j.at("steps").get<int>(), 40);

  // Deeper cut at the same speed: an order of magnitude beyond the 1 mm one is chatter for this
  // flexible 5 N/um tool (the lobes' minimum lies near 1 mm), so rho must grow past 1.
  write_file(tmp / "deep.toml",
             replace_once(kExampleJob, "axial_depth_mm = 1.0", "axial_depth_mm = 10.0"));
  const ProgramRun deep = run_redmill(tmp.path(), {"stability", "--job", "deep.toml"});
  ASSERT_EQ(deep.exit_code, 0) << describe(deep);
  const json jd = parse_json(deep.out);
  EXPECT_GT(jd.at("spectral_radius").get<double>(), rho);
  EXPECT_FALSE(jd.at("stable").get<bool>());
}

TEST(Cli, StabilityJobErrorsNameTheKey) {
  TemporaryFolder tmp;
  write_file(tmp / "zero.toml", replace_once(kExampleJob, "teeth = 3", "teeth = 0"));
  const ProgramRun zero = run_redmill(tmp.path(), {"stability", "--job", "zero.toml"});
  EXPECT_NE(zero.exit_code, 0) << describe(zero);
  EXPECT_NE(zero.err.find("tool.teeth"), std::string::npos) << zero.err;

  write_file(tmp / "typo.toml", replace_once(kExampleJob, "helix_deg = 0.0", "helix_dge = 0.0"));
  const ProgramRun typo = run_redmill(tmp.path(), {"stability", "--job", "typo.toml"});
  EXPECT_NE(typo.exit_code, 0) << describe(typo);
  EXPECT_NE(typo.err.find("helix_dge"), std::string::npos) << typo.err;

  const ProgramRun missing = run_redmill(tmp.path(), {"stability", "--job", "nope.toml"});
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("nope.toml"), std::string::npos) << missing.err;
}

// The modes policy of docs/interface.md: required by stability, optional for dri (FRF files may
// replace them), forbidden in an optimizer job.
TEST(Cli, ModesPolicyPerCommand) {
  TemporaryFolder tmp;
  std::string no_modes = kExampleJob;
  no_modes =
      no_modes.substr(0, no_modes.find("[[modes.x]]")) + no_modes.substr(no_modes.find("[lobes]"));
  write_file(tmp / "rigid.toml", no_modes);
  const ProgramRun stability = run_redmill(tmp.path(), {"stability", "--job", "rigid.toml"});
  EXPECT_EQ(stability.exit_code, 2) << describe(stability);
  EXPECT_NE(stability.err.find("rigid.toml: modes: missing"), std::string::npos) << stability.err;
  const ProgramRun dri = run_redmill(tmp.path(), {"dri", "--job", "rigid.toml"});
  EXPECT_EQ(dri.exit_code, 2) << describe(dri);
  EXPECT_NE(dri.err.find("--frf-x"), std::string::npos) << dri.err;

  write_file(tmp / "opt.toml", "robot = \"" + ds("paper_cell/robot.toml") +
                                   "\"\nmap = \"m.h5\"\n[path]\ncl_file = \"" +
                                   ds("paper_cell/slots.csv") + "\"\n" + kExampleJob);
  const ProgramRun optimize =
      run_redmill(tmp.path(), {"optimize", "--job", "opt.toml", "--out", "o"});
  EXPECT_EQ(optimize.exit_code, 2) << describe(optimize);
  EXPECT_NE(optimize.err.find("opt.toml: modes = (table): not allowed here"), std::string::npos)
      << optimize.err;
}

// The SDM density is a library default, the same for every command: the same cut gives the same
// spectral radius in `stability` and `dri`, with or without an [sdm] table that sets no steps.
TEST(Cli, SameCutSameSpectralRadiusInEveryCommand) {
  TemporaryFolder tmp;
  std::string automatic = kExampleJob;
  automatic = automatic.substr(0, automatic.find("[sdm]"));
  write_file(tmp / "auto.toml", automatic);
  write_file(tmp / "order.toml", automatic + "[sdm]\norder = 1\n");
  const ProgramRun a = run_redmill(tmp.path(), {"stability", "--job", "auto.toml"});
  const ProgramRun b = run_redmill(tmp.path(), {"stability", "--job", "order.toml"});
  const ProgramRun d = run_redmill(tmp.path(), {"dri", "--job", "auto.toml"});
  ASSERT_EQ(a.exit_code, 0) << describe(a);
  ASSERT_EQ(b.exit_code, 0) << describe(b);
  ASSERT_EQ(d.exit_code, 0) << describe(d);
  const double rho = parse_json(a.out).at("spectral_radius").get<double>();
  EXPECT_TRUE(parse_json(a.out).at("automatic_steps").get<bool>());
  EXPECT_EQ(parse_json(b.out).at("spectral_radius").get<double>(), rho);
  EXPECT_EQ(parse_json(d.out).at("spectral_radius").get<double>(), rho);
  EXPECT_EQ(parse_json(a.out).at("steps").get<int>(),
            parse_json(d.out).at("sdm").at("steps").get<int>());
}

TEST(Cli, LobesTable) {
  TemporaryFolder tmp;
  write_file(tmp / "job.toml", kExampleJob);
  const ProgramRun r =
      run_redmill(tmp.path(), {"lobes", "--job", "job.toml", "--out", "LOBES.csv"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const std::string text = slurp(tmp / "LOBES.csv");
  EXPECT_EQ(first_line(text).rfind("spindle_rpm,depth_limit_mm", 0), 0u) << first_line(text);
  const auto rows = csv_rows(text);
  ASSERT_EQ(rows.size(), 13u);  // header + rpm_points
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double rpm = std::stod(rows[i][0]), depth = std::stod(rows[i][1]);
    EXPECT_GE(rpm, 2000.0 - 1e-6);
    EXPECT_LE(rpm, 12000.0 + 1e-6);
    EXPECT_GT(depth, 0.0);
    EXPECT_LE(depth, 10.0 + 1e-6);
  }
  EXPECT_NEAR(std::stod(rows[1][0]), 2000.0, 1e-6);
  EXPECT_NEAR(std::stod(rows.back()[0]), 12000.0, 1e-6);
  expect_no_temporaries(tmp.path());
}

TEST(Cli, DriOfTheExampleJob) {
  TemporaryFolder tmp;
  write_file(tmp / "job.toml", kExampleJob);
  const ProgramRun r = run_redmill(
      tmp.path(), {"dri", "--job", "job.toml", "--out", "DRI.json", "--profile", "PROFILE.csv"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const json j = parse_json(slurp(tmp / "DRI.json"));
  for (const char* key :
       {"sle_up_um", "sle_down_um", "dri_um", "dri_literal", "ra_um", "rz_um", "spectral_radius"}) {
    ASSERT_TRUE(j.contains(key)) << key << " missing in " << j.dump();
    EXPECT_TRUE(std::isfinite(j.at(key).get<double>())) << key;
  }
  EXPECT_GE(j.at("ra_um").get<double>(), 0.0);
  EXPECT_GE(j.at("rz_um").get<double>(), j.at("ra_um").get<double>());
  EXPECT_LT(j.at("spectral_radius").get<double>(), 1.0);
  EXPECT_TRUE(fs::exists(tmp / "PROFILE.csv"));
  expect_no_temporaries(tmp.path());
}

// ---------------------------------------------------------------------------------------------
// Builds the paper-cell maps once (from the stored ground truth: fast) for the map and optimize
// tests: MAP.h5 of the DIAGONAL cell (one mode per direction: a prediction is a MODES.json),
// generated here as `campaign generate --cell-model diagonal`, and ORIENTED.h5 of the bundled
// campaign (the oriented cell: modes with shapes).
class CliMap : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new TemporaryFolder;
    generate_ = new ProgramRun(run_redmill(
        folder_->path(), {"campaign", "generate", "--seed", "2024", "--cell-model", "diagonal",
                          "--out", "DIAGONAL.h5", "--ground-truth", "DIAGONAL.json"}));
    build_ = new ProgramRun(
        generate_->exit_code != 0
            ? *generate_
            : run_redmill(folder_->path(), {"map", "build", "--campaign", "DIAGONAL.h5", "--out",
                                            "MAP.h5", "--use-ground-truth", "--method", "idw"}));
    oriented_build_ = new ProgramRun(run_redmill(
        folder_->path(), {"map", "build", "--campaign", ds("paper_cell/campaign.h5"), "--out",
                          "ORIENTED.h5", "--use-ground-truth", "--method", "idw"}));
  }
  static void TearDownTestSuite() {
    delete oriented_build_;
    delete build_;
    delete generate_;
    delete folder_;
  }
  static fs::path map_path() { return folder_->path() / "MAP.h5"; }
  static fs::path oriented_map_path() { return folder_->path() / "ORIENTED.h5"; }
  static TemporaryFolder* folder_;
  static ProgramRun* generate_;
  static ProgramRun* build_;
  static ProgramRun* oriented_build_;
};
TemporaryFolder* CliMap::folder_ = nullptr;
ProgramRun* CliMap::generate_ = nullptr;
ProgramRun* CliMap::build_ = nullptr;
ProgramRun* CliMap::oriented_build_ = nullptr;

TEST_F(CliMap, BuildPredictAtASampleGivesItsGroundTruth) {
  ASSERT_EQ(build_->exit_code, 0) << describe(*build_);
  ASSERT_TRUE(fs::exists(map_path()));
  expect_no_temporaries(folder_->path());

  const json truth = parse_json(slurp(folder_->path() / "DIAGONAL.json"));
  ASSERT_EQ(truth.at("cell_model").get<std::string>(), "diagonal");
  ASSERT_TRUE(truth.contains("postures")) << "ground_truth.json has no postures";
  const json& sample = truth.at("postures").at(7);
  std::string q_text;
  for (const auto& x : sample.at("q_deg")) {
    std::ostringstream s;
    s.precision(17);
    s << x.get<double>();
    q_text += (q_text.empty() ? "" : ",") + s.str();
  }
  TemporaryFolder tmp;
  const ProgramRun r =
      run_redmill(tmp.path(), {"map", "predict", "--map", map_path().string(), "--q-deg", q_text});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const json j = parse_json(r.out);
  for (const char* dir : {"x", "y"}) {
    const json& got = j.at("modes").at(dir);
    const json& want = sample.at("modes").at(dir);
    ASSERT_EQ(got.size(), want.size()) << dir;
    for (std::size_t k = 0; k < got.size(); ++k) {
      for (const char* key : {"f_hz", "zeta", "modal_mass_kg", "stiffness_n_per_m"}) {
        EXPECT_NEAR(got[k].at(key).get<double>() / want[k].at(key).get<double>(), 1.0, 1e-6)
            << dir << " mode " << k << " " << key;
      }
    }
  }
  // The prediction is a MODES.json: a stability job reads it as modes_file, as if typed.
  write_file(tmp / "P.json", r.out);
  std::ostringstream typed;
  typed.precision(17);
  for (const char* dir : {"x", "y"}) {
    for (const auto& m : j.at("tool_tip_modes").at(dir)) {
      typed << "\n[[modes." << dir << "]]\nf_hz = " << m.at("f_hz").get<double>()
            << "\nzeta = " << m.at("zeta").get<double>()
            << "\nstiffness_n_per_m = " << m.at("stiffness_n_per_m").get<double>() << "\n";
    }
  }
  const std::string cut =
      "[tool]\nteeth = 2\ndiameter_mm = 12.0\n[material]\nkt_n_per_mm2 = 796\nkr_n_per_mm2 = "
      "168\n[cut]\nmilling = \"down\"\nradial_immersion = 0.5\nspindle_rpm = 6000\n"
      "axial_depth_mm = 1.0\n";
  write_file(tmp / "by_file.toml", "modes_file = \"P.json\"\n" + cut);
  write_file(tmp / "typed.toml", cut + typed.str());
  const ProgramRun by_file = run_redmill(tmp.path(), {"stability", "--job", "by_file.toml"});
  const ProgramRun by_hand = run_redmill(tmp.path(), {"stability", "--job", "typed.toml"});
  ASSERT_EQ(by_file.exit_code, 0) << describe(by_file);
  ASSERT_EQ(by_hand.exit_code, 0) << describe(by_hand);
  EXPECT_EQ(by_file.out, by_hand.out);
}

TEST_F(CliMap, Validate) {
  ASSERT_EQ(build_->exit_code, 0) << describe(*build_);
  TemporaryFolder tmp;
  const ProgramRun r = run_redmill(
      tmp.path(), {"map", "validate", "--map", map_path().string(), "--out", "validate.json"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const json j = parse_json(slurp(tmp / "validate.json"));
  EXPECT_TRUE(j.is_object() && !j.empty()) << j.dump();
  expect_no_temporaries(tmp.path());
}

TEST_F(CliMap, OptimizeSmallJob) {
  ASSERT_EQ(build_->exit_code, 0) << describe(*build_);
  TemporaryFolder tmp;
  write_file(tmp / "path.csv",
             "x_mm,y_mm,z_mm,i,j,k\n935.0,-95.0,121.2,0,0,1\n935.0,-65.0,121.2,0,0,1\n");
  const std::string job = optimizer_job(
      map_path().string(), "[lobes]\nrpm_points = 12\n",
      "min_deg = -30\nmax_deg = 30\nstep_deg = 15\nobjective = \"dri\"\nsmooth = true\n");
  write_file(tmp / "job.toml", job);
  const ProgramRun r = run_redmill(tmp.path(), {"optimize", "--job", "job.toml", "--out", "out"});
  ASSERT_EQ(r.exit_code, 0) << describe(r) << "\njob:\n" << job;
  const fs::path out = tmp / "out";
  const std::string sweep_text = slurp(out / "gamma_sweep.csv");
  const std::string plan_text = slurp(out / "plan.csv");
  // The documented columns first, in order (extra columns may follow: "add, never rename").
  EXPECT_EQ(
      first_line(sweep_text)
          .rfind("point_id,gamma_deg,feasible,reason,spectral_radius,stable,dri_um,q1_deg,q2_deg,"
                 "q3_deg,q4_deg,q5_deg,q6_deg",
                 0),
      0u)
      << first_line(sweep_text);
  EXPECT_EQ(
      first_line(plan_text).rfind(
          "point_id,gamma_deg,dri_um,spectral_radius,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg", 0),
      0u)
      << first_line(plan_text);
  const json summary = parse_json(slurp(out / "summary.json"));
  EXPECT_TRUE(summary.is_object());

  const auto sweep = csv_rows(sweep_text);
  const auto plan = csv_rows(plan_text);
  ASSERT_EQ(sweep.size(), 1u + 2 * 5);  // 2 points x 5 gammas
  ASSERT_EQ(plan.size(), 3u);
  const auto truthy = [](const std::string& s) { return s == "1" || s == "true"; };
  for (std::size_t p = 1; p < plan.size(); ++p) {
    bool matched = false;
    for (std::size_t s = 1; s < sweep.size(); ++s) {
      if (sweep[s][0] != plan[p][0]) continue;
      if (std::abs(std::stod(sweep[s][1]) - std::stod(plan[p][1])) > 1e-9) continue;
      matched = true;
      EXPECT_TRUE(truthy(sweep[s][2])) << "plan gamma infeasible: " << plan_text;
      EXPECT_TRUE(truthy(sweep[s][5])) << "plan gamma unstable: " << plan_text;
      EXPECT_LT(std::stod(sweep[s][4]), 1.0);
      EXPECT_NEAR(std::stod(sweep[s][6]), std::stod(plan[p][2]),
                  1e-6 * std::abs(std::stod(plan[p][2])) + 1e-9);
      for (int k = 0; k < 6; ++k) {
        EXPECT_NEAR(std::stod(sweep[s][7 + k]), std::stod(plan[p][4 + k]), 1e-6);
      }
    }
    EXPECT_TRUE(matched) << "plan row " << p << " not in gamma_sweep.csv";
  }
  expect_no_temporaries(tmp.path());
}

// [dri] in an optimizer job sets the response options as for `redmill dri`: with the literal
// definition the dri objective is the literal index; summary.json names the map and the job.
TEST_F(CliMap, OptimizeReadsTheDriTable) {
  ASSERT_EQ(build_->exit_code, 0) << describe(*build_);
  TemporaryFolder tmp;
  write_file(tmp / "path.csv",
             "x_mm,y_mm,z_mm,i,j,k\n935.0,-95.0,121.2,0,0,1\n935.0,-65.0,121.2,0,0,1\n");
  const std::string job = optimizer_job(
      map_path().string(), "[lobes]\nrpm_points = 12\n",
      "min_deg = -30\nmax_deg = 30\nstep_deg = 30\n\n[dri]\ndefinition = \"literal\"\n");
  write_file(tmp / "job.toml", job);
  const ProgramRun r = run_redmill(tmp.path(), {"optimize", "--job", "job.toml", "--out", "out"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const auto sweep = csv_rows(slurp(tmp / "out" / "gamma_sweep.csv"));
  const auto& header = sweep.at(0);
  const auto column = [&](const std::string& name) {
    const auto at = std::find(header.begin(), header.end(), name);
    EXPECT_NE(at, header.end()) << name;
    return static_cast<std::size_t>(at - header.begin());
  };
  const std::size_t objective = column("objective"), literal = column("dri_literal"),
                    dri_um = column("dri_um");
  int compared = 0;
  for (std::size_t i = 1; i < sweep.size(); ++i) {
    if (sweep[i][objective].empty()) continue;
    EXPECT_DOUBLE_EQ(std::stod(sweep[i][objective]), std::stod(sweep[i][literal]));
    EXPECT_NE(std::stod(sweep[i][objective]), std::stod(sweep[i][dri_um]));
    ++compared;
  }
  EXPECT_GT(compared, 0);
  const json summary = parse_json(slurp(tmp / "out" / "summary.json"));
  EXPECT_EQ(summary.at("map_source").get<std::string>(), "map " + map_path().string());
  EXPECT_EQ(summary.at("job").get<std::string>(), "job.toml");
  expect_no_temporaries(tmp.path());
}

// One IK-branch rule (robot/branch_selection.hpp) for every command: at the same CL point and
// gamma grid, `kin sweep`, `map gamma-plot` and `optimize` report the same joints. At this point
// joint 6 has an in-limit +360 deg twin (-6.1 deg and 353.9 deg at gamma = -40), which the three
// commands once chose differently.
TEST_F(CliMap, KinSweepMapGammaPlotAndOptimizeChooseTheSameJoints) {
  ASSERT_EQ(build_->exit_code, 0) << describe(*build_);
  ASSERT_EQ(oriented_build_->exit_code, 0) << describe(*oriented_build_);
  TemporaryFolder tmp;
  const std::string robot = ds("paper_cell/robot.toml");
  const std::vector<std::string> grid{"--gamma-min-deg",  "-40", "--gamma-max-deg", "40",
                                      "--gamma-step-deg", "10"};
  auto with_grid = [&](std::vector<std::string> args) {
    args.insert(args.end(), grid.begin(), grid.end());
    return args;
  };
  const ProgramRun kin =
      run_redmill(tmp.path(), with_grid({"kin", "sweep", "--robot", robot, "--point",
                                         "935.0,-95.0,121.2,0,0,1", "--out", "kin.csv"}));
  ASSERT_EQ(kin.exit_code, 0) << describe(kin);
  const ProgramRun map = run_redmill(
      tmp.path(),
      with_grid({"map", "gamma-plot", "--map", oriented_map_path().string(), "--robot", robot,
                 "--point-mm", "935.0,-95.0,121.2", "--axis", "0,0,1", "--out", "map.csv"}));
  ASSERT_EQ(map.exit_code, 0) << describe(map);
  write_file(tmp / "path.csv", "x_mm,y_mm,z_mm,i,j,k\n935.0,-95.0,121.2,0,0,1\n");
  const std::string job = optimizer_job(
      map_path().string(), "",
      "min_deg = -40\nmax_deg = 40\nstep_deg = 10\nobjective = \"dri\"\nsmooth = false\n");
  write_file(tmp / "job.toml", job);
  const ProgramRun optimize =
      run_redmill(tmp.path(), {"optimize", "--job", "job.toml", "--out", "out"});
  ASSERT_EQ(optimize.exit_code, 0) << describe(optimize);

  // gamma (deg) -> q1..q6 (deg) of each table: first q column, rows with joints only.
  using Table = std::vector<std::pair<double, std::vector<double>>>;
  auto joints = [](const std::string& text, int gamma_column, int q_column) {
    Table table;
    const auto rows = csv_rows(text);
    for (std::size_t r = 1; r < rows.size(); ++r) {
      if (static_cast<int>(rows[r].size()) < q_column + 6 || rows[r][q_column].empty()) continue;
      std::vector<double> q;
      for (int k = 0; k < 6; ++k) q.push_back(std::stod(rows[r][q_column + k]));
      table.emplace_back(std::stod(rows[r][gamma_column]), q);
    }
    return table;
  };
  const Table from_kin = joints(slurp(tmp / "kin.csv"), 0, 6);
  const Table from_map = joints(slurp(tmp / "map.csv"), 0, 2);
  const Table from_optimize = joints(slurp(tmp / "out" / "gamma_sweep.csv"), 1, 7);
  ASSERT_EQ(from_kin.size(), 9u);
  ASSERT_EQ(from_map.size(), 9u);
  ASSERT_EQ(from_optimize.size(), 9u);
  for (std::size_t i = 0; i < from_kin.size(); ++i) {
    const double gamma = -40.0 + 10.0 * static_cast<double>(i);
    for (const Table* other : {&from_map, &from_optimize}) {
      ASSERT_NEAR((*other)[i].first, gamma, 1e-9);
      ASSERT_NEAR(from_kin[i].first, gamma, 1e-9);
      for (int k = 0; k < 6; ++k) {
        // The tables print 6 (map) to 10 significant digits; a branch differs by degrees.
        EXPECT_NEAR((*other)[i].second[k], from_kin[i].second[k], 1e-3)
            << "gamma " << gamma << " deg, q" << k + 1
            << (other == &from_map ? " map" : " optimize");
      }
    }
    // The branch nearest all-zero joints at gamma = 0: joint 6 near 0, not its 360 deg twin.
    EXPECT_LT(std::abs(from_kin[i].second[5]), 180.0) << "gamma " << gamma;
  }
}

// `map gamma-plot` on an oriented map (the bundled campaign's truth, IDW: exact at the samples):
// at Table 1's point 1 and the sampled gammas, each mode as the base-x and base-y driving points
// see it, k / u_d^2, with the truth's own f, k and shape (ground_truth.json).
TEST_F(CliMap, OrientedMapGammaPlotGivesEachModeAsTheDrivingPointsSeeIt) {
  ASSERT_EQ(oriented_build_->exit_code, 0) << describe(*oriented_build_);
  const json truth = parse_json(slurp(datasets_dir() / "paper_cell/ground_truth.json"));
  ASSERT_EQ(truth.at("cell_model").get<std::string>(), "oriented");
  TemporaryFolder tmp;
  for (int mode = 0; mode < 2; ++mode) {
    const std::string csv = "mode" + std::to_string(mode) + ".csv";
    const ProgramRun r = run_redmill(
        tmp.path(), {"map", "gamma-plot", "--map", oriented_map_path().string(), "--robot",
                     ds("paper_cell/robot.toml"), "--point-mm", "935,-95,121.2", "--gamma-min-deg",
                     "-40", "--gamma-max-deg", "40", "--gamma-step-deg", "10", "--mode",
                     std::to_string(mode), "--out", csv});
    ASSERT_EQ(r.exit_code, 0) << describe(r);
    const auto rows = csv_rows(slurp(tmp / csv));
    ASSERT_EQ(rows.size(), 10u);
    ASSERT_EQ(rows[0][8], "fx_hz");
    int compared = 0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const double gamma = std::stod(rows[i][0]);
      for (const auto& posture : truth.at("postures")) {
        if (posture.at("point_id").get<int>() != 1 ||
            std::abs(posture.at("gamma_deg").get<double>() - gamma) > 1e-9) {
          continue;
        }
        const json& m = posture.at("oriented_modes").at(mode);
        const double k = m.at("stiffness_n_per_m").get<double>();
        const double ux = m.at("shape").at(0).get<double>();
        const double uy = m.at("shape").at(1).get<double>();
        EXPECT_NEAR(std::stod(rows[i][8]) / m.at("f_hz").get<double>(), 1.0, 1e-6);
        EXPECT_NEAR(std::stod(rows[i][9]) / (k / (ux * ux)), 1.0, 1e-6) << "gamma " << gamma;
        EXPECT_NEAR(std::stod(rows[i][12]) / (k / (uy * uy)), 1.0, 1e-6) << "gamma " << gamma;
        ++compared;
      }
    }
    EXPECT_EQ(compared, 9) << "mode " << mode;
  }
  const ProgramRun beyond = run_redmill(
      tmp.path(), {"map", "gamma-plot", "--map", oriented_map_path().string(), "--robot",
                   ds("paper_cell/robot.toml"), "--point-mm", "935,-95,121.2", "--mode", "4"});
  EXPECT_EQ(beyond.exit_code, 2) << describe(beyond);
  EXPECT_NE(beyond.err.find("--mode 4: the map has 4 modes with shapes"), std::string::npos)
      << beyond.err;
}

}  // namespace
