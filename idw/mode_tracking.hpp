#pragma once
// Modes with shapes tracked across postures (docs/posture-map.md): which mode of one identified
// posture is which mode of another, so that a map interpolates frequency, damping, stiffness and
// shape of the same physical mode, never of a swapped pair or of a sign-flipped shape.
//
// The samples are visited along a minimum spanning tree of the joint metric, from the first sample
// with the most modes. The tracked modes ("slots") are that sample's modes; a sample's modes are
// matched to the slots by the assignment that maximises sum (MAC(u_r, u'_r) - |ln(f'_r / f_r)|),
// each slot represented by its mode in the nearest already-tracked sample that has it (MAC of the
// real shapes; the frequency term settles modes whose shapes turn a lot between neighbours), and
// every shape's sign is set so that u . u' >= 0. A sample with fewer modes than slots leaves a
// hole in each slot it has no mode for (a weak mode not identified, a mode outside the band).
// When every sample has the same number of modes this is the neighbour-to-neighbour matching of
// the spanning tree. A mode that the fullest sample lacks (another sample of as many modes has it
// instead of one of the slots') is matched to the best slot and, its shape being another, is
// reported ambiguous. A match is ambiguous when some matched pair has MAC below `min_mac` or when
// another assignment scores within `min_margin` of the best: the map keeps the best one and says
// so.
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
  // Per sample, one entry per slot (index r is one physical mode in every sample), shapes
  // sign-aligned with the mode each was matched to; an entry whose `present` is false is a hole
  // (a default ShapedMode: frequency 0, never to be used).
  std::vector<std::vector<ShapedMode>> sets;
  std::vector<std::vector<bool>> present;  // per sample, per slot
  std::vector<int> carriers;               // per slot: how many samples have the mode
  std::vector<int> matched_to;  // per sample: the neighbour it was matched to (-1 for the first)
  double worst_mac = 1.0;       // smallest MAC of a matched pair
  // One line per ambiguous match: "posture 12 vs posture 13: ...".
  std::vector<std::string> ambiguities;
  int slots() const { return static_cast<int>(carriers.size()); }
  bool complete() const;  // no hole anywhere
};

// Every mode needs a finite, non-zero shape and a positive frequency (an error names the sample
// and the mode); `names` (one per sample, e.g. "posture 12") are used in messages.
Expected<TrackedModes> track_modes(const std::vector<JointVector>& q,
                                   const std::vector<std::vector<ShapedMode>>& sets,
                                   const std::vector<std::string>& names,
                                   const TrackingOptions& options = {});

// (a . b)^2 / (|a|^2 |b|^2); 0 when either is zero.
double real_mac(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace redmill::idw
