#pragma once
// Joint draws of the modal parameters a GP posture map predicts at one posture.
//
// The map has one GP per (direction, mode, parameter) on log f, log zeta and log k. The parameters
// are correlated (a stiffer posture also has a higher frequency), so the draws are joint: the
// posterior at q is taken as the shared-kernel (intrinsic coregionalisation) model's, mean_j(q) +
// sd_j(q) * e_j with e ~ N(0, R), where mean_j and sd_j are GP j's own predictive mean and sd and R
// is the correlation of the parameters over the map's samples (of their standardised log targets,
// shrunk by `kCorrelationShrinkage` towards the identity so that it stays positive definite with
// few samples). The draws use a fixed set of standard normals (one matrix for the whole map, made
// once from the seed with a portable generator): every posture is drawn with the same e, so the
// result does not depend on the order in which postures are asked for or on the thread, and two
// neighbouring postures differ smoothly (common random numbers).
// Calibration: a GP fitted to few samples is often over-confident, so each GP's sd is multiplied
// by the rms of its standardised leave-one-out residuals, (y_i - mu_-i) / sd_-i (closed form,
// Rasmussen & Williams 2006, Eq. 5.12), when that exceeds 1 (it is 1 for a well-calibrated GP).
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "idw/posture_map.hpp"
#include "modal/error.hpp"

namespace redmill::idw {

using ModeDraw = std::array<std::vector<Mode>, kDirections>;  // [direction][mode]

class PosteriorSampler {
 public:
  static constexpr double kCorrelationShrinkage = 0.1;
  static constexpr std::uint64_t kDefaultSeed = 20240301;

  // A GP map only (an IDW map has no predictive variance: the error says so); draws >= 2. The map
  // must outlive the sampler.
  static Expected<PosteriorSampler> make(const PostureMap& map, int draws,
                                         std::uint64_t seed = kDefaultSeed);

  // `draws()` joint draws of every mode at q.
  std::vector<ModeDraw> draw(const JointVector& q) const;

  int draws() const { return static_cast<int>(normals_.cols()); }
  // The parameter correlation R (rows and columns in the order of PostureMap::gp_models()).
  const Eigen::MatrixXd& correlation() const { return correlation_; }
  // The sd factor of each GP (>= 1, see above).
  const Eigen::VectorXd& sd_factor() const { return sd_factor_; }

 private:
  const PostureMap* map_ = nullptr;
  Eigen::MatrixXd correlation_;
  Eigen::VectorXd sd_factor_;
  Eigen::MatrixXd normals_;  // L z: gp_models() x draws, correlated standard normals
};

}  // namespace redmill::idw
