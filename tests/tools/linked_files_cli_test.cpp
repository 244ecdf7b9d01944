// Steps linked by files that carry their own form, units and windows (issue #14 part 4): FRF
// files state form and exponential-window decay and `fit` reads them.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "tests/support/test_support.hpp"
#include "tests/tools/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using redmill::testing::describe;
using redmill::testing::ProgramRun;
using redmill::testing::run_redmill;
using redmill::testing::slurp;
using redmill::testing::TemporaryFolder;
using redmill::testing::write_file;

struct TestMode {
  double f_hz, zeta, mass_kg;
};
const std::vector<TestMode> kModes = {{120.0, 0.02, 1.5}, {380.0, 0.035, 0.8}};

// Receptance of kModes at the Laplace variable s.
std::complex<double> receptance(std::complex<double> s) {
  std::complex<double> h = 0;
  for (const auto& m : kModes) {
    const double wn = 2 * std::numbers::pi * m.f_hz;
    h += 1.0 / (m.mass_kg * (s * s + 2 * m.zeta * wn * s + wn * wn));
  }
  return h;
}

// What `redmill frf` measures through an exponential window exp(-sigma t), as accelerance:
// (sigma + i w)^2 H(sigma + i w). `header` goes before the column header.
void write_windowed_accelerance(const fs::path& path, double sigma, const std::string& header) {
  std::ostringstream s;
  s.precision(17);
  s << header << "f_hz,re,im,coherence\n";
  for (double f = 1.0; f <= 800.0 + 1e-9; f += 0.25) {
    const std::complex<double> x(sigma, 2 * std::numbers::pi * f);
    const std::complex<double> a = x * x * receptance(x);
    s << f << "," << a.real() << "," << a.imag() << ",1\n";
  }
  write_file(path, s.str());
}

std::string header(const std::string& form, const std::string& units, double sigma) {
  std::ostringstream s;
  s.precision(17);
  s << "# redmill FRF\n# form = " << form << "\n# units = " << units
    << "\n# exp_window_decay_per_s = " << sigma << "\n";
  return s.str();
}

json fit(const fs::path& dir, std::vector<std::string> args) {
  args.insert(args.begin(), "fit");
  args.insert(args.end(), {"--out", "MODES.json", "--band-hz", "50:600"});
  const ProgramRun r = run_redmill(dir, args);
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  return json::parse(slurp(dir / "MODES.json"));
}

constexpr double kSigma = 6.0;  // 1/s: zeta would read 0.0080 / 0.0025 too high at 120 / 380 Hz

TEST(LinkedFiles, FitTakesFormAndWindowDecayFromTheFrfFile) {
  TemporaryFolder tmp;
  write_windowed_accelerance(tmp / "A.csv", kSigma, header("accelerance", "(m/s^2)/N", kSigma));
  const json j = fit(tmp.path(), {"--frf", "A.csv"});
  EXPECT_NEAR(j.at("fit").at("exp_window_decay_per_s").get<double>(), kSigma, 1e-9);
  const json& modes = j.at("modes");
  ASSERT_EQ(modes.size(), 2u) << j.dump(1);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(modes[i].at("f_hz").get<double>() / kModes[i].f_hz, 1.0, 1e-6);
    EXPECT_NEAR(modes[i].at("zeta").get<double>() / kModes[i].zeta, 1.0, 1e-5);
    EXPECT_NEAR(modes[i].at("modal_mass_kg").get<double>() / kModes[i].mass_kg, 1.0, 1e-5);
  }
}

TEST(LinkedFiles, FlagsAgreeingWithTheFileAreAccepted) {
  TemporaryFolder tmp;
  write_windowed_accelerance(tmp / "A.csv", kSigma, header("accelerance", "(m/s^2)/N", kSigma));
  const json j =
      fit(tmp.path(), {"--frf", "A.csv", "--form", "accelerance", "--exp-window-decay-per-s", "6"});
  EXPECT_NEAR(j.at("modes")[0].at("zeta").get<double>() / kModes[0].zeta, 1.0, 1e-5);
}

TEST(LinkedFiles, AnOldFileWithoutHeaderLinesTakesTheFlags) {
  TemporaryFolder tmp;
  write_windowed_accelerance(tmp / "A.csv", kSigma, "");
  const json j =
      fit(tmp.path(), {"--frf", "A.csv", "--form", "accelerance", "--exp-window-decay-per-s", "6"});
  EXPECT_NEAR(j.at("modes")[1].at("zeta").get<double>() / kModes[1].zeta, 1.0, 1e-5);
}

TEST(LinkedFiles, AFlagContradictingTheFileIsAnErrorNamingFileAndBothValues) {
  TemporaryFolder tmp;
  write_windowed_accelerance(tmp / "A.csv", kSigma, header("accelerance", "(m/s^2)/N", kSigma));
  const ProgramRun form =
      run_redmill(tmp.path(), {"fit", "--frf", "A.csv", "--form", "receptance"});
  EXPECT_EQ(form.exit_code, 2) << describe(form);
  EXPECT_NE(form.err.find("A.csv"), std::string::npos) << form.err;
  EXPECT_NE(form.err.find("accelerance"), std::string::npos) << form.err;
  EXPECT_NE(form.err.find("receptance"), std::string::npos) << form.err;
  const ProgramRun decay =
      run_redmill(tmp.path(), {"fit", "--frf", "A.csv", "--exp-window-decay-per-s", "2.5"});
  EXPECT_EQ(decay.exit_code, 2) << describe(decay);
  EXPECT_NE(decay.err.find("A.csv"), std::string::npos) << decay.err;
  EXPECT_NE(decay.err.find(" 6 "), std::string::npos) << decay.err;
  EXPECT_NE(decay.err.find("2.5"), std::string::npos) << decay.err;
  EXPECT_FALSE(fs::exists(tmp / "MODES.json"));
}

TEST(LinkedFiles, FitRefusesAFormItCannotUseInOneLine) {
  TemporaryFolder tmp;
  write_windowed_accelerance(tmp / "S.csv", 0.0, header("dynamic_stiffness", "N/m", 0.0));
  const ProgramRun r = run_redmill(tmp.path(), {"fit", "--frf", "S.csv"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("S.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("dynamic_stiffness"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  write_windowed_accelerance(tmp / "U.csv", 0.0, header("accelerance", "g/N", 0.0));
  const ProgramRun units = run_redmill(tmp.path(), {"fit", "--frf", "U.csv"});
  EXPECT_EQ(units.exit_code, 2) << describe(units);
  EXPECT_NE(units.err.find("g/N"), std::string::npos) << units.err;
}

// `redmill frf` writes what `fit` needs: through CSV and UFF the fit needs no --form and no
// decay, and gives what the flags give on a file without header lines.
TEST(LinkedFiles, FrfOutputsFeedFitWithoutRetyping) {
  TemporaryFolder tmp;
  std::vector<std::string> frf = {"frf"};
  for (int i = 1; i <= 5; ++i) {
    frf.push_back("--input");
    frf.push_back((redmill::testing::datasets_dir() /
                   ("pyfrf_impact_5hits/measurements_" + std::to_string(i) + ".npy"))
                      .string());
  }
  frf.insert(frf.end(), {"--exp-window", "0.1", "--form", "mobility", "--report", "r.json"});
  for (const std::string out : {"F.csv", "F.uff"}) {
    std::vector<std::string> args = frf;
    args.insert(args.end(), {"--out", out});
    const ProgramRun r = run_redmill(tmp.path(), args);
    ASSERT_EQ(r.exit_code, 0) << describe(r);
  }
  const double decay = json::parse(slurp(tmp / "r.json")).at("exp_window_decay_per_s");
  ASSERT_GT(decay, 1.0);
  const std::string csv = slurp(tmp / "F.csv");
  EXPECT_EQ(csv.rfind("# redmill FRF\n# form = mobility\n# units = (m/s)/N\n", 0), 0u) << csv;
  std::string old;  // the same data without the header lines
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    if (line[0] != '#') old += line + "\n";
  }
  write_file(tmp / "old.csv", old);
  std::ostringstream d;
  d.precision(17);
  d << decay;
  const auto run_fit = [&](std::vector<std::string> args) {
    args.insert(args.begin(), "fit");
    args.insert(args.end(), {"--out", "M.json", "--band-hz", "150:1600", "--no-refine"});
    const ProgramRun r = run_redmill(tmp.path(), args);
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    return json::parse(slurp(tmp / "M.json"));
  };
  const json by_flags =
      run_fit({"--frf", "old.csv", "--form", "mobility", "--exp-window-decay-per-s", d.str()});
  const json plain = run_fit({"--frf", "old.csv"});
  for (const std::string file : {"F.csv", "F.uff"}) {
    const json by_file = run_fit({"--frf", file});
    EXPECT_NEAR(by_file.at("fit").at("exp_window_decay_per_s").get<double>(), decay, 1e-8);
    ASSERT_EQ(by_file.at("modes").size(), by_flags.at("modes").size()) << file;
    for (std::size_t r = 0; r < by_flags.at("modes").size(); ++r) {
      const double zeta = by_flags.at("modes")[r].at("zeta");
      EXPECT_NEAR(by_file.at("modes")[r].at("zeta").get<double>(), zeta, 1e-6 * zeta) << file;
      EXPECT_NEAR(by_file.at("modes")[r].at("modal_mass_kg").get<double>(),
                  by_flags.at("modes")[r].at("modal_mass_kg").get<double>(),
                  1e-4 * by_flags.at("modes")[r].at("modal_mass_kg").get<double>())
          << file;
    }
  }
  // Without the header lines and the flags, the decay is missing from the damping.
  ASSERT_FALSE(plain.at("modes").empty());
  EXPECT_GT(plain.at("modes")[0].at("zeta").get<double>(),
            by_flags.at("modes")[0].at("zeta").get<double>() * 1.2);
}

}  // namespace

namespace {

// Receptance of kModes along x and, scaled by 1.5 in stiffness (mass 1.5 x), along y, as FRF CSVs.
void write_driving_points(const fs::path& dir) {
  for (const auto& [name, scale] : {std::pair{"Hxx.csv", 1.0}, {"Hyy.csv", 1.5}}) {
    std::ostringstream s;
    s.precision(17);
    s << "# form = receptance\nf_hz,re,im,coherence\n";
    for (double f = 1.0; f <= 800.0 + 1e-9; f += 0.25) {
      const std::complex<double> h = receptance({0.0, 2 * std::numbers::pi * f}) / scale;
      s << f << "," << h.real() << "," << h.imag() << ",1\n";
    }
    write_file(dir / name, s.str());
  }
}

constexpr const char* kCut = R"(
[tool]
teeth = 2
diameter_mm = 12.0

[material]
kt_n_per_mm2 = 796
kr_n_per_mm2 = 168

[cut]
milling = "down"
radial_immersion = 0.5
spindle_rpm = 6000
axial_depth_mm = 1.0
feed_per_tooth_mm = 0.05

[lobes]
rpm_min = 3000
rpm_max = 9000
rpm_points = 7
depth_max_mm = 20
)";

std::string typed_modes(const json& file) {
  std::ostringstream s;
  s.precision(17);
  for (const char* d : {"x", "y"}) {
    for (const auto& m : file.at("tool_tip_modes").at(d)) {
      s << "\n[[modes." << d << "]]\nf_hz = " << m.at("f_hz").get<double>()
        << "\nzeta = " << m.at("zeta").get<double>()
        << "\nstiffness_n_per_m = " << m.at("stiffness_n_per_m").get<double>() << "\n";
    }
  }
  return s.str();
}

TEST(LinkedFiles, FitModesFileDrivesALobesJobAsTypedModesDo) {
  TemporaryFolder tmp;
  write_driving_points(tmp.path());
  fs::create_directories(tmp / "fit");
  const ProgramRun r =
      run_redmill(tmp.path(), {"fit", "--frf", "Hxx.csv", "--frf", "Hyy.csv", "--dof", "x:x",
                               "--dof", "y:y", "--out", "fit/MODES.json", "--band-hz", "50:600"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const json modes = json::parse(slurp(tmp / "fit/MODES.json"));
  EXPECT_EQ(modes.at("format"), "redmill-modes");
  EXPECT_EQ(modes.at("format_version"), 1);
  for (const auto& [d, scale] : {std::pair{"x", 1.0}, {"y", 1.5}}) {
    const json& list = modes.at("tool_tip_modes").at(d);
    ASSERT_EQ(list.size(), 2u) << modes.dump(1);
    for (std::size_t i = 0; i < 2; ++i) {
      const double wn = 2 * std::numbers::pi * kModes[i].f_hz;
      EXPECT_NEAR(list[i].at("f_hz").get<double>() / kModes[i].f_hz, 1.0, 1e-6);
      EXPECT_NEAR(
          list[i].at("stiffness_n_per_m").get<double>() / (scale * kModes[i].mass_kg * wn * wn),
          1.0, 1e-5);
    }
  }
  // The modes file path is relative to the job file (here in a subfolder).
  fs::create_directories(tmp / "jobs");
  write_file(tmp / "jobs/by_file.toml", "modes_file = \"../fit/MODES.json\"\n" + std::string(kCut));
  write_file(tmp / "jobs/typed.toml", std::string(kCut) + typed_modes(modes));
  const ProgramRun by_file =
      run_redmill(tmp.path(), {"lobes", "--job", "jobs/by_file.toml", "--out", "a.csv"});
  ASSERT_EQ(by_file.exit_code, 0) << describe(by_file);
  const ProgramRun typed =
      run_redmill(tmp.path(), {"lobes", "--job", "jobs/typed.toml", "--out", "b.csv"});
  ASSERT_EQ(typed.exit_code, 0) << describe(typed);
  EXPECT_EQ(slurp(tmp / "a.csv"), slurp(tmp / "b.csv"));
  // stability and dri take it too.
  for (const char* command : {"stability", "dri"}) {
    const ProgramRun a = run_redmill(tmp.path(), {command, "--job", "jobs/by_file.toml"});
    const ProgramRun b = run_redmill(tmp.path(), {command, "--job", "jobs/typed.toml"});
    ASSERT_EQ(a.exit_code, 0) << command << describe(a);
    json ja = json::parse(a.out), jb = json::parse(b.out);
    if (std::string(command) == "dri") {
      EXPECT_EQ(ja.at("dynamics").at("modes_from"), "jobs/../fit/MODES.json");
      EXPECT_EQ(jb.at("dynamics").at("modes_from"), "jobs/typed.toml");
      ja.erase("dynamics");
      jb.erase("dynamics");
    }
    EXPECT_EQ(ja, jb) << command;
  }
}

TEST(LinkedFiles, ModesFileErrorsNameTheJobAndTheFile) {
  TemporaryFolder tmp;
  write_file(tmp / "both.toml", "modes_file = \"M.json\"\n" + std::string(kCut) +
                                    "[[modes.x]]\nf_hz = 100\nzeta = 0.02\n"
                                    "stiffness_n_per_m = 1e7\n");
  write_file(tmp / "M.json",
             R"({"format": "redmill-modes", "format_version": 1, "tool_tip_modes": {"x": [)"
             R"({"f_hz": 100, "zeta": 1.5, "stiffness_n_per_m": 1e7}], "y": []}})");
  write_file(tmp / "bad.toml", "modes_file = \"M.json\"\n" + std::string(kCut));
  write_file(tmp / "F.json", R"({"modes": [{"f_hz": 100, "zeta": 0.02}]})");
  write_file(tmp / "fitonly.toml", "modes_file = \"F.json\"\n" + std::string(kCut));
  write_file(tmp / "missing.toml", "modes_file = \"nowhere.json\"\n" + std::string(kCut));
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"both.toml", {"both.toml", "modes_file", "not both"}},
      {"bad.toml", {"bad.toml", "M.json", "tool_tip_modes.x[0].zeta = 1.5"}},
      {"fitonly.toml", {"F.json", "--dof x:x"}},
      {"missing.toml", {"missing.toml", "nowhere.json"}},
  };
  for (const auto& [job, expected] : cases) {
    const ProgramRun r = run_redmill(tmp.path(), {"lobes", "--job", job, "--out", "l.csv"});
    EXPECT_EQ(r.exit_code, 2) << job << describe(r);
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    for (const auto& e : expected) EXPECT_NE(r.err.find(e), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(tmp / "l.csv"));
  }
}

}  // namespace

namespace {

// Tool-tip modes of the FRF-lobes tests: two in x, one in y (f_hz, zeta, k).
const std::vector<std::tuple<double, double, double>> kToolX = {{120.0, 0.02, 8e5},
                                                                {380.0, 0.035, 4e6}};
const std::vector<std::tuple<double, double, double>> kToolY = {{150.0, 0.03, 1.2e6}};

constexpr const char* kLobeCut = R"(
[tool]
teeth = 2
diameter_mm = 12.0

[material]
kt_n_per_mm2 = 796
kr_n_per_mm2 = 168

[cut]
milling = "down"
radial_immersion = 0.5

[lobes]
rpm_min = 3000
rpm_max = 9000
rpm_points = 61
depth_max_mm = 20
)";

// The analytic FRF of `modes` times (i w)^p (p = 0 receptance, 2 accelerance), 0-1200 Hz.
void write_tool_frf(const fs::path& path,
                    const std::vector<std::tuple<double, double, double>>& modes,
                    const std::string& form, int p) {
  std::ostringstream s;
  s.precision(17);
  s << "# form = " << form << "\nf_hz,re,im,coherence\n";
  for (int i = 0; i <= 4800; ++i) {
    const double f = 0.25 * i;
    const double w = 2 * std::numbers::pi * f;
    std::complex<double> h = 0;
    for (const auto& [fn, zeta, k] : modes) {
      const double r = f / fn;
      h += 1.0 / (k * std::complex<double>(1 - r * r, 2 * zeta * r));
    }
    h *= std::pow(std::complex<double>(0.0, w), p);
    s << f << "," << h.real() << "," << h.imag() << ",1\n";
  }
  write_file(path, s.str());
}

std::string typed_tool_modes() {
  std::ostringstream s;
  s.precision(17);
  for (const auto& [d, list] : {std::pair{"x", &kToolX}, {"y", &kToolY}}) {
    for (const auto& [f, zeta, k] : *list) {
      s << "\n[[modes." << d << "]]\nf_hz = " << f << "\nzeta = " << zeta
        << "\nstiffness_n_per_m = " << k << "\n";
    }
  }
  return s.str();
}

std::vector<double> column(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::istringstream h(line);
  for (std::string c; std::getline(h, c, ',');) header.push_back(c);
  const auto at = std::find(header.begin(), header.end(), name) - header.begin();
  std::vector<double> out;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    for (long i = 0; i <= at; ++i) std::getline(row, cell, ',');
    out.push_back(std::stod(cell));
  }
  return out;
}

TEST(LinkedFiles, LobesFromMeasuredFrfsMatchTheModalModelTheyWereSampledFrom) {
  TemporaryFolder tmp;
  write_file(tmp / "modal.toml", std::string(kLobeCut) + typed_tool_modes());
  write_file(tmp / "frf.toml", kLobeCut);
  write_tool_frf(tmp / "Hx.csv", kToolX, "receptance", 0);
  write_tool_frf(tmp / "Hy.csv", kToolY, "receptance", 0);
  write_tool_frf(tmp / "Ax.csv", kToolX, "accelerance", 2);
  write_tool_frf(tmp / "Ay.csv", kToolY, "accelerance", 2);
  const ProgramRun modal =
      run_redmill(tmp.path(), {"lobes", "--job", "modal.toml", "--out", "m.csv"});
  ASSERT_EQ(modal.exit_code, 0) << describe(modal);
  const ProgramRun frf = run_redmill(tmp.path(), {"lobes", "--job", "frf.toml", "--frf-x", "Hx.csv",
                                                  "--frf-y", "Hy.csv", "--out", "f.csv"});
  ASSERT_EQ(frf.exit_code, 0) << describe(frf);
  const std::string f_csv = slurp(tmp / "f.csv");
  EXPECT_EQ(
      f_csv.rfind("spindle_rpm,zero_order_depth_mm,zero_order_chatter_hz,unstable_found\n", 0), 0u);
  const auto by_modes = column(slurp(tmp / "m.csv"), "zero_order_depth_mm");
  const auto by_frf = column(f_csv, "zero_order_depth_mm");
  ASSERT_EQ(by_modes.size(), 61u);
  ASSERT_EQ(by_frf.size(), 61u);
  const double min_modes = *std::min_element(by_modes.begin(), by_modes.end());
  const double min_frf = *std::min_element(by_frf.begin(), by_frf.end());
  EXPECT_NEAR(min_frf / min_modes, 1.0, 0.01) << min_frf << " vs " << min_modes;
  for (std::size_t i = 0; i < by_modes.size(); ++i) {
    EXPECT_NEAR(by_frf[i] / by_modes[i], 1.0, 0.01) << "speed " << i;
  }
  // The chatter frequency at the lobe minimum is the modal one too.
  const auto at = std::min_element(by_modes.begin(), by_modes.end()) - by_modes.begin();
  EXPECT_NEAR(column(f_csv, "zero_order_chatter_hz")[at] /
                  column(slurp(tmp / "m.csv"), "zero_order_chatter_hz")[at],
              1.0, 0.01);
  // Accelerance files that say so are converted: the same lobes.
  const ProgramRun acc = run_redmill(tmp.path(), {"lobes", "--job", "frf.toml", "--frf-x", "Ax.csv",
                                                  "--frf-y", "Ay.csv", "--out", "a.csv"});
  ASSERT_EQ(acc.exit_code, 0) << describe(acc);
  const auto by_accelerance = column(slurp(tmp / "a.csv"), "zero_order_depth_mm");
  for (std::size_t i = 0; i < by_frf.size(); ++i) {
    EXPECT_NEAR(by_accelerance[i] / by_frf[i], 1.0, 1e-6) << "speed " << i;
  }
  // One source of dynamics: a job with modes and FRFs is refused.
  const ProgramRun both = run_redmill(
      tmp.path(), {"lobes", "--job", "modal.toml", "--frf-x", "Hx.csv", "--out", "b.csv"});
  EXPECT_EQ(both.exit_code, 2) << describe(both);
  EXPECT_NE(both.err.find("modal.toml"), std::string::npos) << both.err;
  EXPECT_FALSE(fs::exists(tmp / "b.csv"));
}

}  // namespace

namespace {

TEST(LinkedFiles, DriConvertsAStatedAcceleranceAndSaysWhichDynamicsItUsed) {
  TemporaryFolder tmp;
  // The cut of kLobeCut with an operating point.
  std::string tables = kLobeCut;
  tables.replace(tables.find("[cut]"), tables.find("[lobes]") - tables.find("[cut]"),
                 "[cut]\nmilling = \"down\"\nradial_immersion = 0.5\nspindle_rpm = 6000\n"
                 "axial_depth_mm = 0.3\nfeed_per_tooth_mm = 0.05\n\n");
  write_file(tmp / "modal.toml", tables + typed_tool_modes());
  write_file(tmp / "frf.toml", tables);
  write_tool_frf(tmp / "Hx.csv", kToolX, "receptance", 0);
  write_tool_frf(tmp / "Hy.csv", kToolY, "receptance", 0);
  write_tool_frf(tmp / "Ax.csv", kToolX, "accelerance", 2);
  write_tool_frf(tmp / "Ay.csv", kToolY, "accelerance", 2);
  const auto dri = [&](std::vector<std::string> args) {
    args.insert(args.begin(), "dri");
    const ProgramRun r = run_redmill(tmp.path(), args);
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    return std::pair{json::parse(r.out), r.err};
  };
  const auto [modal, modal_err] = dri({"--job", "modal.toml"});
  const auto [receptance, receptance_err] =
      dri({"--job", "frf.toml", "--frf-x", "Hx.csv", "--frf-y", "Hy.csv"});
  const auto [accelerance, accelerance_err] =
      dri({"--job", "frf.toml", "--frf-x", "Ax.csv", "--frf-y", "Ay.csv"});
  const double dri_modal = modal.at("dri_um");
  ASSERT_GT(dri_modal, 0.01);
  ASSERT_LT(dri_modal, 100.0);
  EXPECT_NEAR(receptance.at("dri_um").get<double>() / dri_modal, 1.0, 0.01);
  EXPECT_NEAR(accelerance.at("dri_um").get<double>() / receptance.at("dri_um").get<double>(), 1.0,
              1e-6);
  EXPECT_EQ(modal.at("dynamics").at("response"), "modes");
  EXPECT_EQ(modal.at("dynamics").at("stability"), "modes");
  EXPECT_FALSE(modal.at("dynamics").contains("frfs"));
  const json& used = accelerance.at("dynamics");
  EXPECT_EQ(used.at("response"), "frfs");
  EXPECT_EQ(used.at("stability"), "none");
  EXPECT_EQ(used.at("frfs").at("x").at("file"), "Ax.csv");
  EXPECT_EQ(used.at("frfs").at("x").at("form"), "accelerance");
  EXPECT_EQ(used.at("frfs").at("x").at("converted"), true);
  EXPECT_EQ(used.at("frfs").at("y").at("file"), "Ay.csv");
  EXPECT_TRUE(receptance_err.empty()) << receptance_err;
  // The job's modes and FRFs together: the output and a note on stderr say which gave what.
  const auto [mixed, mixed_err] = dri({"--job", "modal.toml", "--frf-x", "Ax.csv"});
  EXPECT_EQ(mixed.at("dynamics").at("response"), "frfs");
  EXPECT_EQ(mixed.at("dynamics").at("stability"), "modes");
  EXPECT_EQ(mixed.at("dynamics").at("modes_from"), "modal.toml");
  EXPECT_FALSE(mixed.at("dynamics").at("frfs").contains("y"));
  EXPECT_NE(mixed_err.find("Ax.csv"), std::string::npos) << mixed_err;
  EXPECT_NE(mixed_err.find("modal.toml"), std::string::npos) << mixed_err;
}

}  // namespace
