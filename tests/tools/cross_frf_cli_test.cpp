// `dri` and `lobes` with the full 2 x 2 tool-tip FRF matrix (--frf-xy, --frf-yx, issue #16): the
// FRFs written from an analytic coupled model give that model's answer given as modes with
// shapes ([[modes.oriented]]), and dropping the cross FRFs changes it.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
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

struct ShapedTestMode {
  double f_hz, zeta, k_n_per_m, ux, uy;
};

// Two modes with orthogonal shapes at 40 deg and 130 deg from the feed, and one along the feed.
const double kAngle = 40.0 * std::numbers::pi / 180.0;
const std::vector<ShapedTestMode> kCoupled = {
    {120.0, 0.02, 8e5, std::cos(kAngle), std::sin(kAngle)},
    {150.0, 0.03, 1.2e6, -std::sin(kAngle), std::cos(kAngle)},
    {380.0, 0.035, 4e6, 1.0, 0.0}};

// G_rc(f) = sum_r u_r,row u_r,col / (k_r (1 - (f/f_r)^2 + 2 i zeta_r f/f_r)).
std::complex<double> receptance(int row, int col, double f_hz) {
  std::complex<double> h = 0;
  for (const auto& m : kCoupled) {
    const double u[2] = {m.ux, m.uy};
    const double r = f_hz / m.f_hz;
    h += u[row] * u[col] / (m.k_n_per_m * std::complex<double>(1 - r * r, 2 * m.zeta * r));
  }
  return h;
}

// One entry of the receptance matrix every `step_hz` from 0 to `top_hz`.
void write_frf(const fs::path& path, int row, int col, double step_hz, double top_hz) {
  std::ostringstream s;
  s.precision(17);
  s << "# form = receptance\nf_hz,re,im,coherence\n";
  const int n = static_cast<int>(std::lround(top_hz / step_hz));
  for (int i = 0; i <= n; ++i) {
    const double f = step_hz * i;
    const std::complex<double> h = receptance(row, col, f);
    s << f << "," << h.real() << "," << h.imag() << ",1\n";
  }
  write_file(path, s.str());
}

std::string oriented_modes_toml() {
  std::ostringstream s;
  s.precision(17);
  for (const auto& m : kCoupled) {
    s << "\n[[modes.oriented]]\nf_hz = " << m.f_hz << "\nzeta = " << m.zeta
      << "\nstiffness_n_per_m = " << m.k_n_per_m << "\nshape = [" << m.ux << ", " << m.uy << "]\n";
  }
  return s.str();
}

constexpr const char* kTool = R"(
[tool]
teeth = 2
diameter_mm = 12.0

[material]
kt_n_per_mm2 = 796
kr_n_per_mm2 = 168
)";

// 6000 rpm with 2 teeth: a 200 Hz tooth frequency, so every force harmonic lies on the FRFs'
// 0.25 Hz grid; 64 samples per tooth period keep 31 harmonics (to 6200 Hz, inside 0-6400 Hz).
constexpr const char* kDriCut = R"(
[cut]
milling = "down"
radial_immersion = 0.5
spindle_rpm = 6000
axial_depth_mm = 0.3
feed_per_tooth_mm = 0.05

[dri]
samples_per_tooth_period = 64
)";

constexpr const char* kLobeCut = R"(
[cut]
milling = "down"
radial_immersion = 0.5

[lobes]
rpm_min = 3000
rpm_max = 9000
rpm_points = 25
depth_max_mm = 20
)";

class CrossFrfCli : public ::testing::Test {
 protected:
  void SetUp() override {
    write_frf(tmp_ / "Hxx.csv", 0, 0, 0.25, 6400.0);
    write_frf(tmp_ / "Hyy.csv", 1, 1, 0.25, 6400.0);
    write_frf(tmp_ / "Hxy.csv", 0, 1, 0.25, 6400.0);
    write_frf(tmp_ / "Hyx.csv", 1, 0, 0.25, 6400.0);
  }
  json dri(std::vector<std::string> args) {
    args.insert(args.begin(), "dri");
    const ProgramRun r = run_redmill(tmp_.path(), args);
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    return r.exit_code == 0 ? json::parse(r.out) : json::object();
  }
  TemporaryFolder tmp_;
};

// |a - b| / |b|, or |a - b| / 1e-300 for b = 0 (then only a = b passes a tolerance).
double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

TEST_F(CrossFrfCli, DriFromTheFrfMatrixEqualsTheDriOfTheModesWithShapes) {
  write_file(tmp_ / "modal.toml", std::string(kTool) + kDriCut + oriented_modes_toml());
  write_file(tmp_ / "frf.toml", std::string(kTool) + kDriCut);
  const json modal = dri({"--job", "modal.toml"});
  const json matrix = dri({"--job", "frf.toml", "--frf-x", "Hxx.csv", "--frf-y", "Hyy.csv",
                           "--frf-xy", "Hxy.csv", "--frf-yx", "Hyx.csv"});
  ASSERT_TRUE(modal.contains("dri_um") && matrix.contains("dri_um"));
  EXPECT_EQ(modal.at("stable"), true);
  EXPECT_EQ(matrix.at("harmonics_dropped"), 0);
  const double dri_modal = modal.at("dri_um");
  ASSERT_GT(dri_modal, 0.05);
  ASSERT_LT(dri_modal, 100.0);
  // Every harmonic sits on a grid point, where the linear interpolation returns the sample
  // itself: what is left is the files' 17 printed digits, far below 1e-9.
  for (const char* key : {"dri_um", "ra_um", "rz_um", "rt_um", "sle_down_um"}) {
    EXPECT_LT(relative(matrix.at(key).get<double>(), modal.at(key).get<double>()), 1e-9) << key;
  }
  for (const char* axis : {"x", "y"}) {
    EXPECT_LT(relative(matrix.at("mean_deflection_um").at(axis).get<double>(),
                       modal.at("mean_deflection_um").at(axis).get<double>()),
              1e-9)
        << axis;
  }
  const json& used = matrix.at("dynamics").at("frfs");
  EXPECT_EQ(used.at("xy").at("file"), "Hxy.csv");
  EXPECT_EQ(used.at("yx").at("file"), "Hyx.csv");
  EXPECT_EQ(used.at("xy").at("form"), "receptance");

  // One cross FRF stands for both (reciprocity: the model's H_xy = H_yx).
  const json one =
      dri({"--job", "frf.toml", "--frf-x", "Hxx.csv", "--frf-y", "Hyy.csv", "--frf-yx", "Hyx.csv"});
  EXPECT_LT(relative(one.at("dri_um").get<double>(), dri_modal), 1e-9);
  EXPECT_FALSE(one.at("dynamics").at("frfs").contains("xy"));

  // The driving points alone (before --frf-xy) miss the coupling: 9.82 vs 9.24 um.
  const json diagonal = dri({"--job", "frf.toml", "--frf-x", "Hxx.csv", "--frf-y", "Hyy.csv"});
  EXPECT_GT(relative(diagonal.at("dri_um").get<double>(), dri_modal), 0.05)
      << diagonal.at("dri_um") << " vs " << dri_modal;
  EXPECT_GT(relative(diagonal.at("mean_deflection_um").at("y").get<double>(),
                     modal.at("mean_deflection_um").at("y").get<double>()),
            0.05);
}

std::vector<double> column(const std::string& csv, const std::string& name) {
  const auto rows = redmill::testing::csv_rows(csv);
  std::vector<double> out;
  if (rows.empty()) return out;
  const auto at = std::find(rows[0].begin(), rows[0].end(), name) - rows[0].begin();
  for (std::size_t i = 1; i < rows.size(); ++i) out.push_back(std::stod(rows[i].at(at)));
  return out;
}

TEST_F(CrossFrfCli, ZeroOrderLobesFromTheFrfMatrixMatchTheModesWithShapes) {
  write_file(tmp_ / "modal.toml", std::string(kTool) + kLobeCut + oriented_modes_toml());
  write_file(tmp_ / "frf.toml", std::string(kTool) + kLobeCut);
  const auto lobes = [&](std::vector<std::string> args) {
    args.insert(args.begin(), "lobes");
    const ProgramRun r = run_redmill(tmp_.path(), args);
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    return column(slurp(tmp_ / args.back()), "zero_order_depth_mm");
  };
  const auto by_modes = lobes({"--job", "modal.toml", "--out", "m.csv"});
  const auto by_matrix = lobes({"--job", "frf.toml", "--frf-x", "Hxx.csv", "--frf-y", "Hyy.csv",
                                "--frf-xy", "Hxy.csv", "--frf-yx", "Hyx.csv", "--out", "f.csv"});
  const auto by_diagonal =
      lobes({"--job", "frf.toml", "--frf-x", "Hxx.csv", "--frf-y", "Hyy.csv", "--out", "d.csv"});
  ASSERT_EQ(by_modes.size(), 25u);
  ASSERT_EQ(by_matrix.size(), 25u);
  ASSERT_EQ(by_diagonal.size(), 25u);
  // The chatter frequency is not on the grid: linear interpolation of a resonance of half-power
  // width 2 zeta f = 4.8 Hz on a 0.25 Hz grid errs by at most (0.25 / 2.4)^2 / 8 = 0.14 % of the
  // peak; 1 % is that bound with the margin of the limit's sensitivity to G.
  double worst_diagonal = 0.0;
  for (std::size_t i = 0; i < by_modes.size(); ++i) {
    EXPECT_NEAR(by_matrix[i] / by_modes[i], 1.0, 0.01) << "speed " << i;
    worst_diagonal = std::max(worst_diagonal, std::abs(by_diagonal[i] / by_modes[i] - 1.0));
  }
  const double min_modes = *std::min_element(by_modes.begin(), by_modes.end());
  const double min_matrix = *std::min_element(by_matrix.begin(), by_matrix.end());
  const double min_diagonal = *std::min_element(by_diagonal.begin(), by_diagonal.end());
  EXPECT_NEAR(min_matrix / min_modes, 1.0, 0.01);
  // The driving points alone: 0.212 vs 0.489 mm at the lobe minimum.
  EXPECT_GT(std::abs(min_diagonal / min_modes - 1.0), 0.3) << min_diagonal << " vs " << min_modes;
  EXPECT_GT(worst_diagonal, 0.3);
}

TEST_F(CrossFrfCli, ACrossFrfWithoutBothDrivingPointsOrOnAnotherGridIsRefused) {
  write_file(tmp_ / "frf.toml", std::string(kTool) + kDriCut);
  write_file(tmp_ / "lobes.toml", std::string(kTool) + kLobeCut);
  write_frf(tmp_ / "Hxy_half.csv", 0, 1, 0.5, 6400.0);
  write_frf(tmp_ / "Hxy_short.csv", 0, 1, 0.25, 3200.0);
  struct Case {
    std::vector<std::string> args;
    std::vector<std::string> named;  // what the one-line message must name
  };
  const std::vector<Case> cases = {
      {{"dri", "--job", "frf.toml", "--frf-x", "Hxx.csv", "--frf-xy", "Hxy.csv"},
       {"--frf-xy Hxy.csv", "--frf-y missing"}},
      {{"dri", "--job", "frf.toml", "--frf-yx", "Hyx.csv"}, {"--frf-yx Hyx.csv", "--frf-x"}},
      {{"dri", "--job", "frf.toml", "--frf-x", "Hxx.csv", "--frf-y", "Hyy.csv", "--frf-xy",
        "Hxy_half.csv"},
       {"Hxy_half.csv: f_hz", "Hxx.csv"}},
      {{"dri", "--job", "frf.toml", "--frf-x", "Hxx.csv", "--frf-y", "Hyy.csv", "--frf-yx",
        "Hyx.csv", "--frf-xy", "Hxy_short.csv"},
       {"Hxy_short.csv: f_hz", "12801 frequencies"}},
      {{"lobes", "--job", "lobes.toml", "--frf-y", "Hyy.csv", "--frf-xy", "Hxy.csv"},
       {"--frf-xy Hxy.csv", "--frf-x missing"}},
      {{"lobes", "--job", "lobes.toml", "--frf-x", "Hxx.csv", "--frf-y", "Hyy.csv", "--frf-yx",
        "Hxy_half.csv"},
       {"Hxy_half.csv: f_hz"}},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"--out", "out.file"});
    const ProgramRun r = run_redmill(tmp_.path(), args);
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const auto& name : c.named) EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(tmp_ / "out.file")) << c.args[0];
  }
}

TEST_F(CrossFrfCli, AnOrientedModeWithoutAnInPlaneShapeIsRefusedByName) {
  write_file(tmp_ / "axial.toml", std::string(kTool) + kDriCut +
                                      "\n[[modes.oriented]]\nf_hz = 100\nzeta = 0.02\n"
                                      "stiffness_n_per_m = 1e6\nshape = [0, 0, 1]\n");
  const ProgramRun r = run_redmill(tmp_.path(), {"dri", "--job", "axial.toml"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("axial.toml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("modes.oriented[0].shape"), std::string::npos) << r.err;
}

}  // namespace
