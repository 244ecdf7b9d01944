#pragma once
// The adaptive evaluation of the dynamics sweep (GammaSearchOptions::adaptive_stride): whether
// the nodes between two evaluated points of a chunk may be interpolated, and the interpolation.
// docs/design.md, "Cheaper nodes along a path".
#include <vector>

#include "planner/gamma_planner.hpp"

namespace redmill::planner {

// A node whose dynamics were computed: stable with a response, or unstable (a spectral radius).
bool has_dynamics(const GammaCandidate& node);

// Whether two evaluated points (their rows over gamma) bracket interior points that may be
// interpolated: the same per-point best gamma, the same reason at every gamma, and where both
// have dynamics, spectral radii within rho_tolerance of each other and both farther than that
// from 1, objectives and dri within dri_tolerance relative, and the same machined walls.
bool rows_agree(const std::vector<GammaCandidate>& a, const std::vector<GammaCandidate>& b,
                const GammaSearchOptions& options);

// Linear interpolation of the dynamics of `a` and `b` (both has_dynamics, same reason) at
// t in (0, 1) into `node` (whose kinematics and modes are its own): spectral radius, stability,
// response, objective; node.interpolated = true.
void interpolate_dynamics(const GammaCandidate& a, const GammaCandidate& b, double t,
                          Objective objective, GammaCandidate& node);

}  // namespace redmill::planner
