#pragma once
// The cap on the semi-discretization's steps per tooth period (docs/reliability.md, "Bounded
// work"), checked by every command that reaches the SDM (stability, dri, lobes, optimize and its
// lobe plot, placement) before it starts:
//   "job.toml: sdm.steps (dense solver) = 3 000 would take about 22 h; the limit is 300; use
//    --allow-large to go on"
//   "job.toml: sdm steps (automatic, for the 50000 Hz mode at lobes.rpm_min = 1000) = 20 000
//    would take about 53 min; the limit is 2 000; use --allow-large to go on"
// A count beyond the cap stops the command only when the command's estimated time is above
// kSdmQuickSeconds: one spectral radius at 20 000 steps takes a fraction of a second, a lobe
// diagram at those steps hours.
#include <string>

#include "stability/milling_model.hpp"
#include "stability/sdm.hpp"

namespace redmill::cli {

inline constexpr int kSdmKrylovStepLimit = 2000;
inline constexpr int kSdmDenseStepLimit = 300;
inline constexpr double kSdmQuickSeconds = 10.0;
// Spectral radii one spindle speed of the lobe search costs, in units of one solve at the
// [sdm] steps at the slowest speed (measured, one thread: 8 s per speed at 20 000 automatic
// steps, two 50 kHz modes, with the step doublings; explicit steps cost fewer).
inline constexpr double kSdmSolvesPerLobeSpeed = 20.0;

// Estimated seconds of one spectral radius at `steps` per tooth period with `modes` modes.
double sdm_solve_seconds(stability::SdmEigenSolver solver, int steps, int modes);

// One solve of `job` (validated, with modes) under `options`: its steps per tooth period, the
// estimated seconds and "sdm solve, 320 steps per tooth period (dense)" for progress lines.
struct SdmSolveSize {
  int steps = 0;
  double estimated_s = 0.0;
  std::string description;
};
SdmSolveSize sdm_solve_size(const stability::MillingJob& job, const stability::SdmOptions& options);

struct SdmWorkload {
  std::string source;     // the job file, as the user named it
  std::string speed_key;  // where the spindle speed of `job` comes from: "cut.spindle_rpm", ...
  double solves = 1.0;    // spectral radii the command computes at about these steps
};

// Throws CommandError (exit 2) when the steps per tooth period of `job` (validated, at its
// spindle speed and depth, with its modes) under `options` exceed the solver's cap, the
// estimated time of `load.solves` solves is above kSdmQuickSeconds, and not allow_large.
void check_sdm_work(const stability::MillingJob& job, const stability::SdmOptions& options,
                    const SdmWorkload& load, bool allow_large);

}  // namespace redmill::cli
