#pragma once
// Modes with shapes tracked across postures (docs/posture-map.md): which mode of one identified
// posture is which mode of another, so that a map interpolates frequency, damping, stiffness and
// shape of the same physical mode, never of a swapped pair or of a sign-flipped shape.
//
// The samples are visited along a minimum spanning tree of the joint metric from sample 0 (each
// posture is matched to its nearest already-tracked neighbour). A sample's modes are matched to
// its neighbour's by the permutation that maximises sum_r (MAC(u_r, u'_pi(r)) - |ln(f'_pi(r) /
// f_r)|) (MAC of the real shapes; the frequency term settles modes whose shapes turn a lot between
// neighbours), and every shape's sign is set so that u . u' >= 0. A match is ambiguous when some
// matched pair has MAC below `min_mac` or when another permutation scores within `min_margin` of
// the best: the map keeps the best one and says so.
#include <string>
#include <vector>

#include "idw/idw.hpp"
#include "modal/campaign.hpp"
#include "modal/error.hpp"

namespace redmill::idw {

struct TrackingOptions {
  JointMetric metric;
  double min_mac = 0.8;
  double min_margin = 0.2;
};

struct TrackedModes {
  // Per sample, its modes in the tracked order (index r is one physical mode in every sample),
  // shapes sign-aligned with the neighbour each was matched to.
  std::vector<std::vector<ShapedMode>> sets;
  std::vector<int> matched_to;  // per sample: the neighbour it was matched to (-1 for sample 0)
  double worst_mac = 1.0;       // smallest MAC of a matched pair
  // One line per ambiguous match: "posture 12 vs posture 13: ...".
  std::vector<std::string> ambiguities;
};

// Every set needs the same number of modes (an error names the sample) with finite, non-zero
// shapes; `names` (one per sample, e.g. "posture 12") are used in messages.
Expected<TrackedModes> track_modes(const std::vector<JointVector>& q,
                                   const std::vector<std::vector<ShapedMode>>& sets,
                                   const std::vector<std::string>& names,
                                   const TrackingOptions& options = {});

// (a . b)^2 / (|a|^2 |b|^2); 0 when either is zero.
double real_mac(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace redmill::idw
