#pragma once
// The example job of the tests of the cut tables (keys: docs/interface.md "Job files"): a 3-tooth
// 6 mm slot (Table 2 of Liu et al. 2024: Kt 1661.8, Kr 1240.8 N/mm^2, 5000 rpm, f_z 8 um) on one
// 250 Hz mode per direction (zeta 0.04, 5 N/um), written as a user would, comments included;
// shared by the job reader's and the command line's tests.
#include <string>

namespace redmill::testing {

// [tool], [material] and [cut], `axial_depth_mm` deep.
inline std::string example_cut_tables(const std::string& axial_depth_mm) {
  return R"(
[tool]
teeth = 3
diameter_mm = 6.0
helix_deg = 0.0            # optional

[material]
kt_n_per_mm2 = 1661.8
kr_n_per_mm2 = 1240.8      # radial (normal) coefficient

[cut]
milling = "slot"           # "up" | "down" | "slot"
radial_depth_mm = 6.0      # or: radial_immersion = 0.05  (a_e / D)
spindle_rpm = 5000
axial_depth_mm = )" +
         axial_depth_mm + R"(
feed_per_tooth_mm = 0.008  # or: feed_mm_per_min = 120
)";
}

// The two modes, [[modes.x]] and [[modes.y]].
inline constexpr const char* kExampleModes = R"(
# modes of the tool tip, per direction; several modes allowed per direction
[[modes.x]]
f_hz = 250.0
zeta = 0.04
stiffness_n_per_m = 5.0e6  # or: modal_mass_kg = ...

[[modes.y]]
f_hz = 250.0
zeta = 0.04
stiffness_n_per_m = 5.0e6
)";

// The whole job: the cut tables 1 mm deep, the modes, [lobes] (rpm_points speeds from 2000 to
// 12000 rpm, depths up to 10 mm) and [sdm] (first order, 40 steps).
inline std::string example_job(int rpm_points = 400) {
  return example_cut_tables("1.0") + kExampleModes + R"(
[lobes]
rpm_min = 2000
rpm_max = 12000
rpm_points = )" +
         std::to_string(rpm_points) +
         R"(
depth_max_mm = 10.0

[sdm]
order = 1                  # 0: the paper's zeroth-order delay interpolation; 1: first-order SDM
steps = 40                 # intervals per tooth period
)";
}

}  // namespace redmill::testing
