#pragma once
// Internal (not installed): roots of the monic polynomials of a pole sweep, order after order.
//
// The LSCE sweep solves one polynomial per model order (2, 4, ..., 60 by default), each a few
// degrees above the last, and most of its roots (the physical poles) barely move between orders.
// The companion matrix's Schur form costs O(n^3) per order and was half of a whole LSCE fit; the
// Aberth-Ehrlich iteration costs O(n^2) per sweep over the roots and, started from the previous
// order's roots, converges in a few sweeps. Its result is the set of roots to working precision
// (each root is stopped once its Newton correction is at round-off or its backward error is below
// the polynomial's evaluation error bound), which is what the Schur form gives too; where it does
// not converge, the caller falls back to the Schur form.
#include <Eigen/Core>

namespace redmill::fitting::internal {

// Roots of x^n + c(n-1) x^(n-1) + ... + c(0) by Aberth-Ehrlich iteration from `start` (any n
// distinct values; fewer are topped up on a circle through the largest start, more are cut).
// Returns false (and leaves `roots` undefined) when some root has not converged within
// `max_sweeps` sweeps.
bool aberth_roots(const Eigen::VectorXcd& c, const Eigen::VectorXcd& start, Eigen::VectorXcd& roots,
                  int max_sweeps = 100);

}  // namespace redmill::fitting::internal
