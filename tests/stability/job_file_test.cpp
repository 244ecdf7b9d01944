// The job reader of the cut tables (stability/job_file.cpp): the documented example, unit
// conversion, error messages that name the file, the key and the value, the modes policy, and the
// schema every key is declared in.
#include "stability/job_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/example_job.hpp"
#include "tests/support/schema_doc.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::stability {
namespace {

// The example job, with comments (a documented example written as a user would).
const std::string kInterfaceExample = redmill::testing::example_job();

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string error_of(const std::string& text, const JobReadOptions& options = {}) {
  auto job = parse_job_file(text, "job.toml", options);
  EXPECT_FALSE(job) << "accepted:\n" << text;
  return job ? std::string() : job.error().message;
}

TEST(JobFileReader, ReadsTheInterfaceExampleInSiUnits) {
  auto file = parse_job_file(kInterfaceExample, "job.toml");
  ASSERT_TRUE(file) << file.error().message;
  const auto& job = file->job;
  EXPECT_EQ(job.tool.teeth, 3);
  EXPECT_DOUBLE_EQ(job.tool.diameter_m, 6e-3);
  EXPECT_DOUBLE_EQ(job.tool.helix_rad, 0.0);
  EXPECT_EQ(job.axial_slices, 1);
  EXPECT_DOUBLE_EQ(job.coefficients.kt_n_per_m2, 1661.8e6);
  EXPECT_DOUBLE_EQ(job.coefficients.kr_n_per_m2, 1240.8e6);
  EXPECT_EQ(job.cut.milling, MillingKind::kSlot);
  EXPECT_DOUBLE_EQ(job.cut.radial_immersion, 1.0);
  EXPECT_DOUBLE_EQ(job.cut.spindle_rpm, 5000.0);
  EXPECT_DOUBLE_EQ(job.cut.axial_depth_m, 1e-3);
  EXPECT_DOUBLE_EQ(job.cut.feed_per_tooth_m, 8e-6);
  ASSERT_EQ(job.modes.x.size(), 1u);
  ASSERT_EQ(job.modes.y.size(), 1u);
  const double omega = 2 * std::numbers::pi * 250.0;
  EXPECT_NEAR(job.modes.x[0].modal_mass_kg, 5e6 / (omega * omega), 1e-12);
  EXPECT_DOUBLE_EQ(job.modes.y[0].damping_ratio, 0.04);
  EXPECT_TRUE(file->has_lobes);
  EXPECT_DOUBLE_EQ(file->lobes.rpm_min, 2000.0);
  EXPECT_DOUBLE_EQ(file->lobes.rpm_max, 12000.0);
  EXPECT_EQ(file->lobes.rpm_points, 400);
  EXPECT_DOUBLE_EQ(file->lobes.depth_max_m, 10e-3);
  EXPECT_TRUE(file->has_sdm);
  EXPECT_EQ(file->sdm.order, SdmOrder::kFirst);
  EXPECT_EQ(file->sdm.steps, 40);
}

TEST(JobFileReader, ConvertsTheAlternativeKeys) {
  std::string text =
      replaced(kInterfaceExample, "feed_per_tooth_mm = 0.008", "feed_mm_per_min = 120");
  text = replaced(text, "milling = \"slot\"", "milling = \"down\"");
  text = replaced(text, "radial_depth_mm = 6.0", "radial_immersion = 0.25");
  text = replaced(text, "stiffness_n_per_m = 5.0e6  #", "modal_mass_kg = 2.0 #");
  text = replaced(text, "helix_deg = 0.0", "helix_deg = 30.0");
  text = replaced(text, "order = 1", "order = 0");
  auto file = parse_job_file(text, "job.toml");
  ASSERT_TRUE(file) << file.error().message;
  // f_z = v_f / (N Omega) = 120 mm/min / (3 * 5000 /min) = 0.008 mm.
  EXPECT_NEAR(file->job.cut.feed_per_tooth_m, 8e-6, 1e-18);
  EXPECT_EQ(file->job.cut.milling, MillingKind::kDown);
  EXPECT_DOUBLE_EQ(file->job.cut.radial_immersion, 0.25);
  const double omega = 2 * std::numbers::pi * 250.0;
  EXPECT_NEAR(file->job.modes.x[0].stiffness_n_per_m, 2.0 * omega * omega, 1e-6);
  EXPECT_NEAR(file->job.tool.helix_rad, std::numbers::pi / 6, 1e-15);
  EXPECT_EQ(file->job.axial_slices, 8);  // default with a helix
  EXPECT_EQ(file->sdm.order, SdmOrder::kZeroth);
}

TEST(JobFileReader, OptionalTablesAndRigidDirection) {
  std::string text = kInterfaceExample;
  text = text.substr(0, text.find("[lobes]"));
  text = replaced(text, "[[modes.y]]\nf_hz = 250.0\nzeta = 0.04\nstiffness_n_per_m = 5.0e6\n", "");
  auto file = parse_job_file(text, "job.toml");
  ASSERT_TRUE(file) << file.error().message;
  EXPECT_FALSE(file->has_lobes);
  EXPECT_FALSE(file->has_sdm);
  EXPECT_EQ(file->sdm.steps, 0);  // automatic
  EXPECT_TRUE(file->job.modes.y.empty());
}

TEST(JobFileReader, ErrorsNameFileKeyAndValue) {
  const std::string t = kInterfaceExample;
  EXPECT_EQ(error_of(replaced(t, "spindle_rpm = 5000", "spindel_rpm = 5000")),
            "job.toml: cut.spindel_rpm = 5000: unknown key (valid keys of [cut]: milling, "
            "radial_depth_mm, radial_immersion, spindle_rpm, axial_depth_mm, feed_per_tooth_mm, "
            "feed_mm_per_min)");
  EXPECT_EQ(error_of(replaced(t, "teeth = 3", "teeth = \"3\"")),
            "job.toml: tool.teeth = \"3\": must be an integer");
  EXPECT_EQ(error_of(replaced(t, "teeth = 3", "teeth = 0")),
            "job.toml: tool.teeth = 0: must lie in [1, 1000]");
  EXPECT_NE(error_of(replaced(t, "zeta = 0.04\nstiffness_n_per_m = 5.0e6  #",
                              "zeta = -0.04\nstiffness_n_per_m = 5.0e6  #"))
                .find("job.toml: modes.x[0].zeta = -0.04"),
            std::string::npos);
  EXPECT_EQ(error_of(replaced(t, "stiffness_n_per_m = 5.0e6  #", "stiffness_n_per_m = 0.0  #")),
            "job.toml: modes.x[0].stiffness_n_per_m = 0: must be positive");
  EXPECT_EQ(error_of(replaced(t, "stiffness_n_per_m = 5.0e6\n\n[lobes]",
                              "stiffness_n_per_m = -1.0\n\n[lobes]")),
            "job.toml: modes.y[0].stiffness_n_per_m = -1: must be positive");
  std::string immersion = replaced(t, "radial_depth_mm = 6.0", "radial_immersion = 1.5");
  immersion = replaced(immersion, "\"slot\"", "\"up\"");
  EXPECT_NE(error_of(immersion).find("job.toml: cut.radial_immersion = 1.5: must lie in (0, 1]"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(replaced(t, "radial_depth_mm = 6.0", "radial_immersion = 0"),
                              "\"slot\"", "\"down\""))
                .find("cut.radial_immersion = 0:"),
            std::string::npos);
  EXPECT_EQ(error_of(replaced(t, "steps = 40", "steps = 1")),
            "job.toml: sdm.steps = 1: must lie in [2, 100000]");
  EXPECT_EQ(error_of(replaced(t, "order = 1", "order = 2")),
            "job.toml: sdm.order = 2: must be 0 or 1");
  EXPECT_EQ(error_of(replaced(t, "\"slot\"", "\"climb\"")),
            "job.toml: cut.milling = \"climb\": must be \"up\", \"down\" or \"slot\"");
  EXPECT_EQ(error_of(replaced(t, "rpm_points = 400", "rpm_points = 0")),
            "job.toml: lobes.rpm_points = 0: must be >= 1");
  EXPECT_EQ(error_of(replaced(t, "diameter_mm = 6.0", "diameter_mm = true")),
            "job.toml: tool.diameter_mm = true: must be a number");
  EXPECT_EQ(error_of(replaced(t, "[tool]", "[robot]\nname = \"r\"\n[tool]")),
            "job.toml: robot = (table): unknown key (valid keys of the top level: tool, material, "
            "cut, modes, modes_file, lobes, sdm, dri, runout)");
  EXPECT_NE(error_of("[tool\nteeth = 3").find("job.toml:1:"), std::string::npos);
}

TEST(JobFileReader, CallerMayAllowExtraTablesAndOmitTheOperatingPoint) {
  JobReadOptions options;
  options.extra_top_level = {"robot", "path"};
  std::string text = replaced(kInterfaceExample, "[tool]", "[robot]\nname = \"r\"\n[tool]");
  EXPECT_TRUE(parse_job_file(text, "job.toml", options));
  std::string no_point = replaced(kInterfaceExample, "spindle_rpm = 5000\n", "");
  EXPECT_EQ(error_of(no_point), "job.toml: cut.spindle_rpm: missing (required)");
  options.require_operating_point = false;
  EXPECT_TRUE(parse_job_file(no_point, "job.toml", options));
}

TEST(JobFileReader, ReadsAFileAndNamesAMissingOne) {
  redmill::testing::TemporaryFolder folder;
  const auto path = folder / "job.toml";
  std::ofstream(path) << kInterfaceExample;
  auto file = read_job_file(path);
  ASSERT_TRUE(file) << file.error().message;
  EXPECT_EQ(file->source, path.string());
  auto missing = read_job_file(folder / "none.toml");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("none.toml"), std::string::npos);
}

// Every key of every table set, each to a value that differs from its default.
const char* const kEveryKey = R"(
[tool]
teeth = 4
diameter_mm = 10.0
helix_deg = 30.0
axial_slices = 5

[material]
kt_n_per_mm2 = 2000
kr_n_per_mm2 = 600

[cut]
milling = "down"
radial_immersion = 0.25
spindle_rpm = 8000
axial_depth_mm = 2.0
feed_per_tooth_mm = 0.05

[[modes.x]]
f_hz = 600.0
zeta = 0.03
stiffness_n_per_m = 2.0e7

[[modes.y]]
f_hz = 700.0
zeta = 0.02
modal_mass_kg = 1.5

[[modes.oriented]]
f_hz = 800.0
zeta = 0.025
stiffness_n_per_m = 3.0e7
shape = [3.0, 4.0]

[lobes]
rpm_min = 3000
rpm_max = 9000
rpm_points = 50
depth_max_mm = 5.0
depth_scan_points = 30
depth_tolerance = 0.002
accuracy = 0.02
max_refinements = 3
search_density = 0.5
threads = 2
zero_order = false

[sdm]
order = 0
steps = 60
steps_per_mode_period = 20.0
min_cutting_steps = 24
solver = "dense"

[dri]
definition = "literal"
revolutions = 3
points_per_feed = 16
samples_per_tooth_period = 128
cutoff_mm = 0.25
sections = 4

[runout]
radius_offsets_um = [0.0, 2.5, -1.0, 0.5]
eccentricity_um = 3.0
phase_deg = 90.0
)";

TEST(JobFileReader, ReadsOrientedModesAndRefusesAShapeOutOfTheCuttingPlane) {
  const std::string cut = R"(
[tool]
teeth = 2
diameter_mm = 10.0
[material]
kt_n_per_mm2 = 2000
kr_n_per_mm2 = 600
[cut]
milling = "down"
radial_immersion = 0.5
spindle_rpm = 8000
axial_depth_mm = 1.0
)";
  const auto with_shape = [&](const std::string& shape) {
    return cut +
           "[[modes.oriented]]\nf_hz = 500\nzeta = 0.02\nmodal_mass_kg = 2.0\nshape = " + shape +
           "\n";
  };
  auto tilted = parse_job_file(with_shape("[1.0, -1.0, 1.0]"), "job.toml");
  ASSERT_TRUE(tilted) << tilted.error().message;
  const auto& m = tilted->job.modes.oriented.at(0);
  EXPECT_NEAR((m.shape - Eigen::Vector3d(1.0, -1.0, 1.0) / std::sqrt(3.0)).norm(), 0.0, 1e-15);
  // The stiffness follows from the mass: k = m w^2.
  EXPECT_NEAR(m.mode.stiffness_n_per_m / (2.0 * std::pow(2 * std::numbers::pi * 500, 2)), 1.0,
              1e-12);
  EXPECT_TRUE(tilted->job.modes.x.empty() && tilted->job.modes.y.empty());
  for (const auto& [shape, expected] : std::vector<std::pair<std::string, std::string>>{
           {"[0.0, 0.0, 1.0]", "job.toml: modes.oriented[0].shape = (array): has no component"},
           {"[0, 0]", "modes.oriented[0].shape"},
           {"[1, 0, 0, 0]", "modes.oriented[0].shape"},
           {"[1]", "modes.oriented[0].shape"}}) {
    auto bad = parse_job_file(with_shape(shape), "job.toml");
    ASSERT_FALSE(bad) << shape;
    EXPECT_NE(bad.error().message.find(expected), std::string::npos) << bad.error().message;
  }
}

TEST(JobFileReader, ReadsEveryKeyOfTheSchema) {
  auto file = parse_job_file(kEveryKey, "job.toml");
  ASSERT_TRUE(file) << file.error().message;
  const auto& j = file->job;
  EXPECT_EQ(j.tool.teeth, 4);
  EXPECT_DOUBLE_EQ(j.tool.diameter_m, 10e-3);
  EXPECT_NEAR(j.tool.helix_rad, std::numbers::pi / 6, 1e-15);
  EXPECT_EQ(j.axial_slices, 5);
  EXPECT_DOUBLE_EQ(j.coefficients.kt_n_per_m2, 2000e6);
  EXPECT_DOUBLE_EQ(j.coefficients.kr_n_per_m2, 600e6);
  EXPECT_EQ(j.cut.milling, MillingKind::kDown);
  EXPECT_DOUBLE_EQ(j.cut.radial_immersion, 0.25);
  EXPECT_DOUBLE_EQ(j.cut.spindle_rpm, 8000.0);
  EXPECT_DOUBLE_EQ(j.cut.axial_depth_m, 2e-3);
  EXPECT_DOUBLE_EQ(j.cut.feed_per_tooth_m, 5e-5);
  ASSERT_EQ(j.modes.x.size(), 1u);
  ASSERT_EQ(j.modes.y.size(), 1u);
  EXPECT_DOUBLE_EQ(j.modes.x[0].natural_frequency_hz, 600.0);
  EXPECT_DOUBLE_EQ(j.modes.x[0].damping_ratio, 0.03);
  EXPECT_DOUBLE_EQ(j.modes.x[0].stiffness_n_per_m, 2e7);
  EXPECT_DOUBLE_EQ(j.modes.y[0].modal_mass_kg, 1.5);
  ASSERT_EQ(j.modes.oriented.size(), 1u);
  EXPECT_DOUBLE_EQ(j.modes.oriented[0].mode.natural_frequency_hz, 800.0);
  EXPECT_DOUBLE_EQ(j.modes.oriented[0].mode.damping_ratio, 0.025);
  EXPECT_DOUBLE_EQ(j.modes.oriented[0].mode.stiffness_n_per_m, 3e7);
  // Scaled to unit length, z = 0 when the list has two numbers.
  EXPECT_NEAR((j.modes.oriented[0].shape - Eigen::Vector3d(0.6, 0.8, 0.0)).norm(), 0.0, 1e-15);
  const auto& lo = file->lobes;
  EXPECT_DOUBLE_EQ(lo.rpm_min, 3000.0);
  EXPECT_DOUBLE_EQ(lo.rpm_max, 9000.0);
  EXPECT_EQ(lo.rpm_points, 50);
  EXPECT_DOUBLE_EQ(lo.depth_max_m, 5e-3);
  EXPECT_EQ(lo.depth_scan_points, 30);
  EXPECT_DOUBLE_EQ(lo.depth_tolerance, 0.002);
  EXPECT_DOUBLE_EQ(lo.accuracy, 0.02);
  EXPECT_EQ(lo.max_refinements, 3);
  EXPECT_DOUBLE_EQ(lo.search_density, 0.5);
  EXPECT_EQ(lo.threads, 2);
  EXPECT_FALSE(lo.zero_order);
  const auto& so = file->sdm;
  EXPECT_EQ(so.order, SdmOrder::kZeroth);
  EXPECT_EQ(so.steps, 60);
  EXPECT_DOUBLE_EQ(so.steps_per_mode_period, 20.0);
  EXPECT_EQ(so.min_cutting_steps, 24);
  EXPECT_EQ(so.eigen_solver, SdmEigenSolver::kDense);
  const auto& r = file->response;
  EXPECT_EQ(r.definition, DriDefinition::kLiteral);
  EXPECT_EQ(r.surface.revolutions, 3);
  EXPECT_EQ(r.surface.points_per_feed, 16);
  EXPECT_EQ(r.forced.samples_per_tooth_period, 128);
  EXPECT_DOUBLE_EQ(r.roughness.cutoff_m, 0.25e-3);
  EXPECT_EQ(r.roughness.sections, 4);
  ASSERT_EQ(r.forced.runout.radius_offsets_m.size(), 4u);
  EXPECT_DOUBLE_EQ(r.forced.runout.radius_offsets_m[1], 2.5e-6);
  EXPECT_DOUBLE_EQ(r.forced.runout.eccentricity_m, 3e-6);
  EXPECT_NEAR(r.forced.runout.phase_rad, std::numbers::pi / 2, 1e-15);
  EXPECT_TRUE(file->has_lobes && file->has_sdm && file->has_dri && file->has_runout);

  // The example sets every key the schema declares (except the alternatives of
  // ConvertsTheAlternativeKeys): a key added to the schema must be added here, and read.
  const std::vector<std::string> alternatives = {
      "cut.radial_depth_mm", "cut.feed_mm_per_min", "modes.x.modal_mass_kg",
      "modes.y.stiffness_n_per_m", "modes.oriented.modal_mass_kg"};
  for (const auto& table : job_schema().tables) {
    if (table.name.empty() || table.name == "modes") continue;
    for (const auto& key : table.keys) {
      const std::string name = table.name + "." + key.name;
      if (std::find(alternatives.begin(), alternatives.end(), name) != alternatives.end()) continue;
      const std::string header =
          table.name.rfind("modes.", 0) == 0 ? "[[" + table.name + "]]" : "[" + table.name + "]";
      const std::string text = kEveryKey;
      const auto at = text.find(header);
      ASSERT_NE(at, std::string::npos) << header;
      const auto end = text.find("\n[", at + header.size());
      EXPECT_NE(text.substr(at, end - at).find("\n" + key.name + " = "), std::string::npos)
          << name << " is declared but not in kEveryKey";
    }
  }
}

TEST(JobFileReader, SchemaDeclaresTypeDefaultAndDocForEveryKey) {
  std::size_t keys = 0;
  for (const auto& table : job_schema().tables) {
    EXPECT_FALSE(table.doc.empty()) << table.title();
    for (const auto& key : table.keys) {
      ++keys;
      EXPECT_FALSE(key.doc.empty()) << table.name << "." << key.name;
      if (key.type != KeyType::kTable && key.type != KeyType::kTableList) {
        EXPECT_FALSE(key.default_text.empty()) << table.name << "." << key.name;
      }
      // A unit in the name is the unit of the schema (diameter_mm is in mm).
      for (const auto& [suffix, unit] :
           std::vector<std::pair<std::string, std::string>>{{"_mm", "mm"},
                                                            {"_deg", "deg"},
                                                            {"_hz", "Hz"},
                                                            {"_um", "um"},
                                                            {"_kg", "kg"},
                                                            {"_rpm", "rpm"}}) {
        const auto& n = key.name;
        if (n.size() > suffix.size() &&
            n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0) {
          EXPECT_EQ(key.unit, unit) << table.name << "." << n;
        }
      }
    }
  }
  EXPECT_GT(keys, 50u);
}

TEST(JobFileReader, EveryKeyIsDocumentedInTheInterfaceDoc) {
  redmill::testing::expect_schema_documented(job_schema(), "Top level (cut tables)");
}

TEST(JobFileReader, UnknownKeyListsTheValidKeysOfItsTable) {
  for (const auto& table : job_schema().tables) {
    if (table.name.empty() || table.name == "modes") continue;
    const std::string header =
        table.name.rfind("modes.", 0) == 0 ? "[[" + table.name + "]]" : "[" + table.name + "]";
    const std::string text = replaced(kEveryKey, header + "\n", header + "\nbogus_key = 1\n");
    const std::string where = table.name.rfind("modes.", 0) == 0 ? table.name + "[0]" : table.name;
    EXPECT_EQ(error_of(text), "job.toml: " + where +
                                  ".bogus_key = 1: unknown key (valid keys of [" + table.name +
                                  "]: " + table.key_list() + ")");
  }
  EXPECT_EQ(error_of(replaced(kEveryKey, "[[modes.x]]", "[[modes.z]]")),
            "job.toml: modes.z = (array): unknown key (valid keys of [modes]: x, y, oriented)");
}

// Every number with a finite bound: a value just past it is refused, naming file, key and value.
TEST(JobFileReader, RangeErrorsNameFileKeyAndValue) {
  int checked = 0;
  for (const auto& table : job_schema().tables) {
    if (table.name.empty() || table.name == "modes") continue;
    for (const auto& key : table.keys) {
      if (key.type != KeyType::kReal && key.type != KeyType::kInteger) continue;
      for (const bool low : {true, false}) {
        const double bound = low ? key.min : key.max;
        if (!std::isfinite(bound)) continue;
        const bool exclusive = low ? key.min_exclusive : key.max_exclusive;
        double bad = exclusive ? bound : (low ? bound - 1.0 : bound + 1.0);
        if (key.type == KeyType::kReal && !exclusive) bad = low ? bound - 0.5 : bound + 0.5;
        std::ostringstream value;
        value.precision(17);
        value << bad;
        std::string literal = value.str();
        if (key.type == KeyType::kReal && literal.find_first_of(".e") == std::string::npos) {
          literal += ".0";
        }
        const std::string header =
            table.name.rfind("modes.", 0) == 0 ? "[[" + table.name + "]]" : "[" + table.name + "]";
        std::string text = kEveryKey;
        const auto at = text.find(header);
        const auto line = text.find("\n" + key.name + " = ", at);
        std::string job;
        if (line != std::string::npos && line < text.find("\n[", at + header.size())) {
          const auto eol = text.find('\n', line + 1);
          job = text.substr(0, line + 1) + key.name + " = " + literal + text.substr(eol);
        } else {
          job = replaced(text, header + "\n", header + "\n" + key.name + " = " + literal + "\n");
          if (key.name == "radial_depth_mm") job = replaced(job, "radial_immersion = 0.25\n", "");
          if (key.name == "feed_mm_per_min") job = replaced(job, "feed_per_tooth_mm = 0.05\n", "");
          const bool oriented = table.name == "modes.oriented";
          if (key.name == "modal_mass_kg") {
            job = replaced(
                job, oriented ? "stiffness_n_per_m = 3.0e7\n" : "stiffness_n_per_m = 2.0e7\n", "");
          }
          if (key.name == "stiffness_n_per_m") job = replaced(job, "modal_mass_kg = 1.5\n", "");
        }
        const std::string where =
            table.name.rfind("modes.", 0) == 0 ? table.name + "[0]" : table.name;
        const std::string error = error_of(job);
        EXPECT_EQ(error.rfind("job.toml: " + where + "." + key.name + " = ", 0), 0u)
            << where << "." << key.name << " = " << literal << ": " << error;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 40);
  EXPECT_EQ(error_of(replaced(kEveryKey, "diameter_mm = 10.0", "diameter_mm = inf")),
            "job.toml: tool.diameter_mm = inf: must be finite");
  EXPECT_EQ(error_of(replaced(kEveryKey, "radius_offsets_um = [0.0, 2.5, -1.0, 0.5]",
                              "radius_offsets_um = [0.0, \"a\"]")),
            "job.toml: runout.radius_offsets_um[1] = \"a\": must be a number");
}

TEST(JobFileReader, UnitSlipsGetAHint) {
  EXPECT_EQ(error_of(replaced(kEveryKey, "stiffness_n_per_m = 2.0e7", "stiffness_n_per_m = 5")),
            "job.toml: modes.x[0].stiffness_n_per_m = 5: implausible in N/m (did you mean N/um? "
            "5 N/um is 5e6 N/m)");
  EXPECT_EQ(error_of(replaced(kEveryKey, "kt_n_per_mm2 = 2000", "kt_n_per_mm2 = 1.6e9")),
            "job.toml: material.kt_n_per_mm2 = 1.6e+09: implausible in N/mm^2 (that is N/m^2: "
            "1.6e9 N/m^2 is 1600 N/mm^2)");
  EXPECT_EQ(error_of(replaced(kEveryKey, "zeta = 0.03", "zeta = 3")),
            "job.toml: modes.x[0].zeta = 3: must lie in (0, 1) (a ratio, not a percentage: 4 % "
            "is 0.04)");
  EXPECT_NE(error_of(replaced(kEveryKey, "diameter_mm = 10.0", "diameter_mm = 0.01"))
                .find("did you give metres?"),
            std::string::npos);
  // Plausible values pass.
  EXPECT_TRUE(parse_job_file(replaced(kEveryKey, "zeta = 0.03", "zeta = 0.2"), "job.toml"));
}

TEST(JobFileReader, ModesPolicy) {
  const std::string no_xy_modes =
      replaced(replaced(kEveryKey,
                        "[[modes.x]]\nf_hz = 600.0\nzeta = 0.03\nstiffness_n_per_m = 2.0e7\n", ""),
               "[[modes.y]]\nf_hz = 700.0\nzeta = 0.02\nmodal_mass_kg = 1.5\n", "");
  const std::string no_modes = replaced(
      no_xy_modes,
      "[[modes.oriented]]\nf_hz = 800.0\nzeta = 0.025\nstiffness_n_per_m = 3.0e7\nshape = [3.0, "
      "4.0]\n",
      "");
  JobReadOptions options;
  options.modes = ModesPolicy::kRequired;
  EXPECT_EQ(error_of(no_modes, options).rfind("job.toml: modes: missing", 0), 0u);
  EXPECT_TRUE(parse_job_file(kEveryKey, "job.toml", options));

  options.modes = ModesPolicy::kOptional;
  auto optional = parse_job_file(no_modes, "job.toml", options);
  ASSERT_TRUE(optional) << optional.error().message;
  EXPECT_TRUE(optional->job.modes.x.empty() && optional->job.modes.y.empty());
  auto given = parse_job_file(kEveryKey, "job.toml", options);
  ASSERT_TRUE(given) << given.error().message;
  EXPECT_EQ(given->job.modes.x.size(), 1u);

  options.modes = ModesPolicy::kForbidden;
  options.modes_forbidden_reason = "the map predicts them";
  EXPECT_TRUE(parse_job_file(no_modes, "job.toml", options));
  EXPECT_EQ(error_of(kEveryKey, options),
            "job.toml: modes = (table): not allowed here (the map predicts them)");
}

}  // namespace
}  // namespace redmill::stability
