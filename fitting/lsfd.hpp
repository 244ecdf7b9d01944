#pragma once
// LSFD (least-squares frequency domain) residues for poles shared by one or more FRFs, with
// lower and upper residual terms, and synthesis of the fitted model.
//
// The model of an FRF of form p (0 receptance, 1 mobility, 2 accelerance) is
//   H(w) = (x)^p sum_r [A_r / (iw - s_r) + conj(A_r) / (iw - conj(s_r))]
//          + L x^(p-2) + U x^p,   x = sigma + iw,
// sigma being the exponential window's decay rate (0 without a window; FrfBand),
// so A_r is always the receptance residue (m/(N s)), L the lower residual (inverse mass, the
// modes below the band) and U the upper residual (flexibility, the modes above it); L and U are
// real.
#include <complex>
#include <vector>

#include <Eigen/Core>

#include "fitting/band.hpp"
#include "fitting/poles.hpp"
#include "modal/error.hpp"

namespace redmill::fitting {

struct ResidueModel {
  std::vector<std::complex<double>> residues;  // receptance residue A_r per pole, m/(N s)
  double lower_residual = 0.0;                 // L, coefficient of (iw)^(p-2)
  double upper_residual = 0.0;                 // U, coefficient of (iw)^p
};

struct LsfdOptions {
  bool lower_residual = true;
  bool upper_residual = true;
  bool coherence_weighting = false;  // weight each bin by the FRF's coherence
};

// One ResidueModel per FRF (column of the band). Fails if there are no poles or fewer usable
// bins than unknowns.
Expected<std::vector<ResidueModel>> estimate_residues(const FrfBand& band,
                                                      const std::vector<Pole>& poles,
                                                      const LsfdOptions& options = {});

// The model at frequency f_hz (the lower-residual term is left out at 0 Hz, where it is infinite
// for receptance and mobility).
std::complex<double> evaluate_model(double f_hz, FrfForm form, const std::vector<Pole>& poles,
                                    const ResidueModel& model, double window_sigma = 0.0);
Eigen::VectorXcd synthesize(const Eigen::VectorXd& f_hz, FrfForm form,
                            const std::vector<Pole>& poles, const ResidueModel& model,
                            double window_sigma = 0.0);
// The contribution of one mode (pole and its conjugate) alone.
Eigen::VectorXcd mode_contribution(const Eigen::VectorXd& f_hz, FrfForm form, const Pole& pole,
                                   std::complex<double> residue, double window_sigma = 0.0);

// Whether bin frequency f_hz can be used with the lower residual of this form (not at 0 Hz
// for receptance and mobility).
bool usable_bin(double f_hz, FrfForm form, bool lower_residual);

}  // namespace redmill::fitting
