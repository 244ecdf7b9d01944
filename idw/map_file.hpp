#pragma once
// The posture map file (HDF5, schema "redmill.posture_map", version 1). Layout (every dataset has
// a `units` attribute):
//   /                      attributes schema, schema_version, software, software_version,
//                          created_utc, method ("idw" | "gp"), source (campaign it came from);
//                          optional robot_name, robot_fingerprint (the robot the map was built
//                          for: robot::arm_fingerprint; absent in older files = not recorded)
//   /settings              attributes idw_power, idw_neighbours, idw_coincidence_tolerance_rad,
//                          wrap_angles (0|1), far_distance_rad (0 = automatic),
//                          min_mode_samples (optional, 0 when absent), gp_kernel,
//                          gp_log_targets (0|1), gp_min_noise_std, gp_prior_log_sd,
//                          gp_signal_prior_log_sd, gp_restarts, gp_max_iterations;
//                          dataset joint_weights (6, "1")
//   /samples               q_deg (n x 6, deg), posture_index (n, "1"), joint_min_deg and
//                          joint_max_deg (6, deg: the samples' joint box; derived, not read back)
//   /selection             (optional: a map chosen by cross-validation, idw/map_selection.hpp)
//                          attributes scheme, folds, chosen (a name); per candidate: name,
//                          method, note (strings), cv_error, cv_error_frequency,
//                          cv_error_stiffness (NaN = not evaluated), idw_power (C, "1"),
//                          idw_neighbours (C, "1")
//   /samples/x, /samples/y attribute modes (m); natural_frequency_hz (n x m, Hz),
//                          damping_ratio (n x m, "1"), modal_mass_kg (n x m, kg),
//                          stiffness_n_per_m (n x m, N/m); an oriented map's x group also
//                          shape (n x m x 3, "1") and, when some posture lacks a tracked mode,
//                          present (n x m, "1": 1 = the posture has the mode; 0 = a hole, its
//                          values stored as 0 and never read as a mode; absent = all present)
//   /gp                    (method gp) one row per (direction, mode, parameter), in that order:
//                          direction (M, "1": 0=x, 1=y), mode (M, "1"), parameter (M, "1":
//                          0=f_hz, 1=zeta, 2=stiffness_n_per_m), length_scale_rad (M x 6, rad),
//                          signal_std (M, "1"), noise_std (M, "1") in standardised target units,
//                          negative_log_likelihood (M, "1")
#include <filesystem>
#include <string>

#include "idw/posture_map.hpp"
#include "modal/atomic_write.hpp"
#include "modal/error.hpp"

namespace redmill::idw {

inline constexpr const char* kMapSchema = "redmill.posture_map";
inline constexpr int kMapSchemaVersion = 1;

struct MapFileInfo {
  std::string source;  // e.g. the campaign file name
  std::string software_version;
  std::string created_utc;
};

// Atomic (temporary file + fsync + rename).
Expected<void> write_map(const std::filesystem::path& path, const PostureMap& map,
                         const std::string& source = {}, const AtomicWriteOptions& options = {});

// Validates schema, shapes and units; every error names the file and the path inside it. A GP map
// is rebuilt from its stored hyperparameters (no refit).
Expected<PostureMap> read_map(const std::filesystem::path& path, MapFileInfo* info = nullptr);

}  // namespace redmill::idw
