#pragma once
// Nonlinear refinement (Ceres, Levenberg-Marquardt) of every parameter of the modal model on the
// complex FRFs: the shared poles, each FRF's residues and residual terms. Optionally weighted by
// coherence. Returns a Ceres-style summary; a fit that did not converge says so.
#include <string>
#include <vector>

#include "fitting/band.hpp"
#include "fitting/lsfd.hpp"
#include "fitting/poles.hpp"

namespace redmill::fitting {

struct RefineOptions {
  int max_iterations = 200;
  bool coherence_weighting = false;  // residual of bin k times the coherence at k
  bool lower_residual = true;        // false: L is held at 0
  bool upper_residual = true;        // false: U is held at 0
  double function_tolerance = 1e-14;
  double parameter_tolerance = 1e-12;
  double gradient_tolerance = 1e-16;
};

struct RefineSummary {
  bool usable = false;      // the solution can be used (converged, or stopped with a lower cost)
  bool converged = false;   // Ceres reported CONVERGENCE
  std::string termination;  // Ceres termination type, e.g. "CONVERGENCE", "NO_CONVERGENCE"
  std::string message;      // Ceres message or the reason it was not run
  int iterations = 0;
  double initial_cost = 0.0;  // 1/2 sum of squared residuals, FRFs scaled to unit peak
  double final_cost = 0.0;
  std::string brief_report;  // Ceres BriefReport()
};

struct RefineResult {
  std::vector<Pole> poles;
  std::vector<ResidueModel> models;  // one per FRF of the band
  RefineSummary summary;
};

// Starts from `poles` and `models` (LSFD) and returns the refined model; on failure the start
// values come back unchanged with the reason in the summary.
RefineResult refine_model(const FrfBand& band, const std::vector<Pole>& poles,
                          const std::vector<ResidueModel>& models,
                          const RefineOptions& options = {});

}  // namespace redmill::fitting
