#pragma once
// Uncertainty to the decision (issue 17 part 3): the map's joint posterior draws of the modes at a
// node carried to its spectral radius and objective (planner/node_uncertainty.cpp).
//
// Stability, per node (evaluate_stability_draws, called by the node evaluation after the point
// SDM): the spectral radius of every draw, the SDM workspace of the node's thread reused. Screen:
// the first kPilotDraws draws are solved; when they and the point value lie on the same side of
// rho = 1 and |rho_point - 1| exceeds kScreenSpread times their rms deviation from the point
// value, every draw is counted on that side without being solved (the probability is then 0 or
// 1); otherwise the draws are solved in order until the node can no longer reach
// min_stability_probability (more unstable draws than it allows: early exit) or all are.
// With an extrapolation margin m (extrapolation_margin below) "rho < 1" reads "rho + m < 1"
// throughout. stability_probability = the fraction of the draws with rho < 1, the unsolved draws of
// an early exit counted as unstable (a lower bound, below the minimum exactly when the node fails
// it).
//
// Objective (draw_objectives, after the sweep): the response of every stable draw of the nodes
// that compete for their point's optimum (feasible, point objective within kCompetingMargin of the
// point's best), in parallel; objective_mean and objective_sd over those draws, and the value the
// plan minimises, the mean or the GammaSearchOptions::objective_quantile upper quantile. Other
// nodes keep their point objective.
#include "modal/error.hpp"
#include "planner/cutting_frame.hpp"
#include "planner/gamma_planner.hpp"
#include "stability/sdm.hpp"

namespace redmill::planner {

inline constexpr int kPilotDraws = 2;
inline constexpr double kScreenSpread = 8.0;
inline constexpr double kCompetingMargin = 0.1;

// Fills the candidate's spectral_radius_mean, stability_probability, draw_stable and
// stability_draws_evaluated; needs its spectral_radius (the point value). Errors: a draw that
// cannot be evaluated.
Expected<void> evaluate_stability_draws(const ModeDrawsAtPosture& mode_draws,
                                        const CuttingFrame& frame, const stability::MillingJob& job,
                                        const GammaSearchOptions& options,
                                        stability::SdmWorkspace& workspace,
                                        GammaCandidate& candidate);

// The extrapolation margin of a node outside the samples' hull (GammaSearchOptions::hull_margin):
// the point spectral radius with the map's modes at hull_q (the hull's point nearest the node) in
// the node's cut, and |rho - that|; sets hull_spectral_radius and extrapolation_margin, which
// evaluate_stability_draws then applies. Errors: the map or the SDM failing there.
Expected<void> extrapolation_margin(const ModesAtPosture& modes, const robot::JointVector& hull_q,
                                    const CuttingFrame& frame, const stability::MillingJob& job,
                                    const GammaSearchOptions& options,
                                    stability::SdmWorkspace& workspace, GammaCandidate& candidate);

// True unless the candidate has a stability probability below the options' minimum.
bool probably_stable(const GammaCandidate& candidate, const GammaSearchOptions& options);

// The objective over the draws of the competing nodes (see above); candidates' objective,
// objective_mean, objective_sd and objective_draws.
void draw_objectives(const PlannerInputs& inputs, const GammaSearchOptions& options,
                     GammaPlan& plan);

}  // namespace redmill::planner
