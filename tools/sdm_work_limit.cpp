#include "tools/sdm_work_limit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "stability/sdm_steps.hpp"
#include "tools/work_limit.hpp"

namespace redmill::cli {

double sdm_solve_seconds(stability::SdmEigenSolver solver, int steps, int modes) {
  const double m = static_cast<double>(steps);
  if (solver == stability::SdmEigenSolver::kDense) {
    // Measured: 8.7 s at 300 steps, 24 s at 400 (2 modes, Release, one core): Phi is formed by
    // `steps` dense products of matrices of about `steps` rows, so the time grows as steps^4.
    constexpr double kSecondsPerStepToTheFourth = 1.0e-9;
    return kSecondsPerStepToTheFourth * m * m * m * m;
  }
  // Measured (Release, one core), linear in the steps: 2 modes at 250 Hz, 40 000 steps 0.25 s
  // (6e-6 s per step); 2 modes at 50 kHz, where many steps come from, 9 600 steps 0.19 s and
  // 20 000 steps 0.8 s (2e-5 to 4e-5 s per step: the Arnoldi needs more vectors); 8 modes
  // about (8 / 2)^1.3 times 2 modes.
  constexpr double kSecondsPerStepAt2Modes = 2.0e-5;
  return kSecondsPerStepAt2Modes * m * std::pow(std::max(1.0, modes / 2.0), 1.3);
}

SdmSolveSize sdm_solve_size(const stability::MillingJob& job,
                            const stability::SdmOptions& options) {
  SdmSolveSize size;
  size.steps = stability::sdm_steps_per_period(job, options);
  const int modes =
      static_cast<int>(job.modes.x.size() + job.modes.y.size() + job.modes.oriented.size());
  size.estimated_s = sdm_solve_seconds(options.eigen_solver, size.steps, modes);
  const bool dense = options.eigen_solver == stability::SdmEigenSolver::kDense;
  size.description =
      fmt::format("sdm solve, {} steps per tooth period{}", size.steps, dense ? " (dense)" : "");
  return size;
}

void check_sdm_work(const stability::MillingJob& job, const stability::SdmOptions& options,
                    const SdmWorkload& load, bool allow_large) {
  if (allow_large || job.modes.empty()) return;
  const SdmSolveSize size = sdm_solve_size(job, options);
  const int steps = size.steps;
  const bool dense = options.eigen_solver == stability::SdmEigenSolver::kDense;
  const int limit = dense ? kSdmDenseStepLimit : kSdmKrylovStepLimit;
  if (steps <= limit) return;
  const double seconds = load.solves * size.estimated_s;
  if (seconds <= kSdmQuickSeconds) return;
  const std::string solver = dense ? " (dense solver)" : "";
  const std::string name =
      options.steps != 0
          ? load.source + ": sdm.steps" + solver
          : fmt::format("{}: sdm steps{} (automatic, for the {:g} Hz mode at {} = {:g})",
                        load.source, solver, stability::highest_mode_frequency_hz(job),
                        load.speed_key, job.cut.spindle_rpm);
  check_work({name, static_cast<double>(steps), static_cast<double>(limit), seconds}, false);
}

}  // namespace redmill::cli
