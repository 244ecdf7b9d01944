#pragma once
// Internal (not installed): LSFD residues from the normal equations, the Gram matrix of the
// modal basis built by partial fractions instead of a pass over the bins per pair of columns
// (the stabilization diagram's residue fit per order, issue #16 "speed").
//
// For receptance (p = 0) every modal column is a Cauchy function e_c(u) = 1 / (u - c), u = i w,
// c a pole or its conjugate (left half-plane). Since conj(u) = -u on the frequency axis,
//   sum_k conj(e_a(u_k)) e_b(u_k) = -(T(b) + conj(T(a))) / (c_b + conj(c_a)),
//   T(c) = sum_k e_c(u_k),
// exactly (the denominator has real part Re c_a + Re c_b < 0, never zero); on the diagonal it is
// Re T(a) / (-Re c_a), a sum of positive terms. So the Gram matrix costs one sum per column plus
// O(1) per entry, where forming it from the basis costs O(bins) per entry. The residual columns'
// products and the right-hand sides are summed directly. The system is solved by Cholesky after
// scaling to unit diagonal (the column normalisation the QR of estimate_residues uses).
#include <optional>
#include <vector>

#include "fitting/band.hpp"
#include "fitting/lsfd.hpp"
#include "fitting/poles.hpp"

namespace redmill::fitting::internal {

// What estimate_residues(band, poles, options) returns, to the accuracy of the normal equations,
// or nullopt when this path does not apply (a form other than receptance, coherence weighting,
// no poles, fewer usable bins than unknowns) or the scaled Gram matrix is too ill-conditioned for
// it (a Cholesky pivot below `min_pivot`): the caller then uses estimate_residues.
std::optional<std::vector<ResidueModel>> estimate_residues_gram(const FrfBand& band,
                                                                const std::vector<Pole>& poles,
                                                                const LsfdOptions& options = {},
                                                                double min_pivot = 1e-8);

}  // namespace redmill::fitting::internal
