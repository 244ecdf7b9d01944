#pragma once
// The cuts and modal models the stability tests (and bench/stability_bench.cpp) share.
#include <cmath>
#include <numbers>

#include "modal/modal_model.hpp"
#include "stability/milling_model.hpp"

namespace redmill::stability::testing {

// The paper's slot (D = 6 mm, N = 3, Al 7075: Kt 1661.8, Kr 1240.8 N/mm^2, 5000 rpm, f_z 8 um)
// without modes.
inline MillingJob paper_slot_cut(double axial_depth_m) {
  MillingJob job;
  job.tool = {3, 6e-3, 0.0};
  job.coefficients = {1661.8e6, 1240.8e6};
  job.cut = {MillingKind::kSlot, 1.0, 5000.0, axial_depth_m, 8e-6};
  return job;
}

// The paper's slot, 0.2 mm deep, on a spindle-head-like mode pair (x 310 Hz, 9 N/um; y 280 Hz,
// 12 N/um; zeta 0.04).
inline MillingJob paper_slot() {
  MillingJob job = paper_slot_cut(0.2e-3);
  job.modes.x.push_back(Mode{310.0, 0.04, 0.0, 9.0e6, {}});
  job.modes.y.push_back(Mode{280.0, 0.04, 0.0, 1.2e7, {}});
  return job;
}

// Insperger & Stepan's material (Kt 6e8 N/m^2, Kn 2e8 N/m^2) cut by a tool of `teeth` teeth and
// diameter_m, without modes; depth and feed per tooth are left at 0.
inline MillingJob benchmark_material_cut(int teeth, double diameter_m, MillingKind kind,
                                         double immersion, double rpm) {
  MillingJob job;
  job.tool.teeth = teeth;
  job.tool.diameter_m = diameter_m;
  job.coefficients.kt_n_per_m2 = 6e8;
  job.coefficients.kr_n_per_m2 = 2e8;
  job.cut.milling = kind;
  job.cut.radial_immersion = immersion;
  job.cut.spindle_rpm = rpm;
  return job;
}

// Insperger & Stepan's benchmark mode: 922 Hz, zeta 0.011, m 0.03993 kg.
inline Mode benchmark_mode() {
  Mode m;
  m.natural_frequency_hz = 922.0;
  m.damping_ratio = 0.011;
  m.modal_mass_kg = 0.03993;
  return m;
}

// Insperger & Stepan's single-degree-of-freedom milling benchmark (the mode above in x, their
// material, 2 teeth, D = 20 mm), validated.
inline MillingJob benchmark_job(MillingKind kind, double immersion, double rpm = 5000.0,
                                double depth_m = CutParameters{}.axial_depth_m) {
  MillingJob job = benchmark_material_cut(2, 0.02, kind, immersion, rpm);
  job.cut.axial_depth_m = depth_m;
  job.modes.x.push_back(benchmark_mode());
  return *validated(job);
}

// A mode given by its modal stiffness (the mass is left for validated() to derive).
inline Mode stiffness_mode(double f_hz, double zeta, double k_n_per_m) {
  Mode m;
  m.natural_frequency_hz = f_hz;
  m.damping_ratio = zeta;
  m.stiffness_n_per_m = k_n_per_m;
  return m;
}

// Half-immersion down milling with the benchmark's tool (2 teeth, D = 20 mm) at 11 000 rpm,
// f_z 0.1 mm (the third tooth harmonic sits on coupled_model()'s 1100 Hz mode), without modes.
inline MillingJob coupled_cut(double depth_m) {
  MillingJob job = benchmark_material_cut(2, 0.02, MillingKind::kDown, 0.5, 11000.0);
  job.cut.axial_depth_m = depth_m;
  job.cut.feed_per_tooth_m = 0.1e-3;
  return job;
}

// Two modes with orthogonal shapes at 25 deg and 115 deg from the x axis: 922 Hz, zeta 0.011,
// 1.34 N/um and 1100 Hz, zeta 0.015, 2 N/um.
inline ModalModel coupled_model() {
  ModalModel model;
  const double a = 25.0 * std::numbers::pi / 180.0;
  model.modes.push_back({stiffness_mode(922.0, 0.011, 1.34e6), {std::cos(a), std::sin(a), 0.0}});
  model.modes.push_back({stiffness_mode(1100.0, 0.015, 2.0e6), {-std::sin(a), std::cos(a), 0.0}});
  return model;
}

// `diagonal`'s per-direction modes as modes with shapes along x and y, validated.
inline MillingJob with_modes_as_shapes(MillingJob diagonal) {
  diagonal.modes.oriented =
      modal_model_from_directions(diagonal.modes.x, diagonal.modes.y, {}, "milling").modes;
  diagonal.modes.x.clear();
  diagonal.modes.y.clear();
  return *validated(diagonal);
}

// `job` on the modes of `milling_frame` (a model in the milling frame: x feed, y normal),
// validated.
inline MillingJob with_model(MillingJob job, const ModalModel& milling_frame) {
  job.modes.oriented = milling_frame.modes;
  return *validated(job);
}

}  // namespace redmill::stability::testing
