#pragma once
// The size of a semi-discretization before it is solved: how many steps per tooth period the
// solver (sdm.hpp) will use for a cut, so that a command can bound its work up front
// (tools/sdm_work_limit.hpp) instead of finding out after hours.
#include "stability/milling_model.hpp"
#include "stability/sdm.hpp"

namespace redmill::stability {

// Steps per tooth period of sdm_stability(job, options) at the job's spindle speed and depth:
// options.steps when given (at least one per free-flight interval), else the automatic count.
// The job must pass validated() (its modes set the automatic count).
int sdm_steps_per_period(const MillingJob& job, const SdmOptions& options);

// The highest natural frequency of the job's modes (Hz; 0 without modes): the mode that sets the
// automatic steps.
double highest_mode_frequency_hz(const MillingJob& job);

}  // namespace redmill::stability
