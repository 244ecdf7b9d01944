#include "stability/sdm_steps.hpp"

#include <algorithm>

#include "stability/internal/sdm_grid.hpp"

namespace redmill::stability {

int sdm_steps_per_period(const MillingJob& job, const SdmOptions& options) {
  StepGrid grid;
  build_step_grid(job, options, grid);
  return grid.steps();
}

double highest_mode_frequency_hz(const MillingJob& job) {
  double f = 0.0;
  for (const auto& m : job.modes.x) f = std::max(f, m.natural_frequency_hz);
  for (const auto& m : job.modes.y) f = std::max(f, m.natural_frequency_hz);
  for (const auto& m : job.modes.oriented) f = std::max(f, m.mode.natural_frequency_hz);
  return f;
}

}  // namespace redmill::stability
