#pragma once
// Stabilization diagram over model orders and automatic pole selection.
//
// A pole at order n is compared with the nearest pole (in frequency) of the previous order of the
// sweep: it is stable in frequency when |df| / f < frequency_tolerance, in damping when
// |dzeta| / zeta < damping_tolerance (or 2 |dzeta| f < bandwidth_tolerance_bins df) and in residue
// when |dA| / |A| < residue_tolerance, A being the vector of the pole's residues on every FRF of
// the band (norms over the FRFs). A pole stable in all three is "stable". The residues come from
// the pole estimator's own model (PoleSweep::residues) by default: no residue fit per order.
#include <string>
#include <vector>

#include "fitting/band.hpp"
#include "fitting/poles.hpp"
#include "modal/error.hpp"

namespace redmill::fitting {

enum class ResidueSource {
  kModel,  // PoleSweep::residues (LSFD per order when the sweep has none)
  kLsfd,   // an LSFD over the band with each order's poles (the reference; slow)
};

struct StabilizationOptions {
  double frequency_tolerance = 0.01;  // relative
  double damping_tolerance = 0.05;    // relative
  // Damping below the frequency resolution (half-power bandwidth 2 zeta f much narrower than a
  // bin, as on lightly damped structures) wanders between orders without meaning: a pole is also
  // stable in damping when its bandwidth 2 zeta f changes by less than this many bins. 0: off.
  double bandwidth_tolerance_bins = 0.05;
  double residue_tolerance = 0.05;  // relative; <= 0 turns the residue criterion off
  // kLsfd by default: with kModel 3 of the 270 bundled-campaign fits lose the 1200 Hz mode.
  ResidueSource residue_source = ResidueSource::kLsfd;
  // kLsfd: solve each order's LSFD from its Gram matrix built by partial fractions
  // (fitting/internal/lsfd_gram.hpp: O(bins) per pole instead of per pair of basis columns).
  // Receptance only; other forms, and orders whose scaled normal matrix is ill-conditioned, take
  // the QR of estimate_residues. false: estimate_residues for every order (the reference).
  bool lsfd_gram = true;
};

struct DiagramPole {
  Pole pole;
  std::complex<double> residue{0.0, 0.0};  // receptance residue on the first FRF
  Eigen::VectorXcd residues;               // receptance residue on every FRF
  bool frequency_stable = false;
  bool damping_stable = false;
  bool residue_stable = false;
  bool stable() const { return frequency_stable && damping_stable && residue_stable; }
};

struct StabilizationDiagram {
  PoleMethod method = PoleMethod::kLsce;
  std::vector<int> orders;
  std::vector<std::vector<DiagramPole>> poles;  // per order
  std::size_t stable_count() const;
};

StabilizationDiagram build_stabilization_diagram(const FrfBand& band, const PoleSweep& sweep,
                                                 const StabilizationOptions& options = {});

struct PoleSelectionOptions {
  // Requested frequencies (Hz). Empty: select automatically from clusters of stable poles.
  std::vector<double> near_hz;
  // With near_hz: also model the automatically found modes away from the requested ones.
  bool keep_companions = true;
  double near_tolerance =
      0.05;  // a requested mode takes stable poles within this relative distance
  // A requested mode with no fully stable pole near it may fall back to poles stable in frequency
  // and residue (damping not settled); the selection then carries a warning.
  bool near_allow_frequency_stable = true;
  double cluster_width = 0.005;  // relative frequency gap that ends a cluster
  // Automatic selection keeps clusters with at least this many stable poles and at least this
  // fraction of the diagram's orders.
  int min_cluster_size = 3;
  double min_cluster_fraction = 0.3;
};

struct PoleSelection {
  std::vector<Pole> poles;            // by frequency
  std::vector<int> cluster_sizes;     // stable poles behind each selected pole
  std::vector<std::string> problems;  // e.g. "no stable pole within 5% of 250 Hz"
  std::vector<std::string> warnings;  // e.g. a requested mode taken from frequency-stable poles
  // With near_hz: the other automatically found modes, kept in the model (so that they do not
  // bias the requested ones) but not reported as modes.
  std::vector<Pole> companions;
  bool ok() const { return problems.empty() && !poles.empty(); }
};

PoleSelection select_poles(const StabilizationDiagram& diagram,
                           const PoleSelectionOptions& options = {});

}  // namespace redmill::fitting
