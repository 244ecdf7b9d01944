#pragma once
// The dynamic response index (DRI) of a stable cut, and the one call the gamma optimizer makes per
// (point, gamma): forced response -> wall profiles -> SLE, roughness, DRI.
//
// The paper (Liu et al. 2024, Eq. 33) prints
//   DRI = (1/L) sum_{l=1}^{L-1} (P_{l+1} - P_l) (y_{l+1} - y_l),
// P the peak positions of the surface-normal vibration signal, y the displacement at the peaks,
// L the number of peaks. `dri_literal` implements exactly that. On a periodic steady state with
// one peak per period the peaks are equally spaced (P_{l+1} - P_l = const) and the sum telescopes
// to const (y_L - y_1) = 0: the printed formula does not rank postures. The default index,
// `dri_um`, is therefore the mean peak-to-valley of the surface-normal vibration y_d(t) over the
// steady-state tooth periods (the quantity the paper's Fig. 13 / Table 3 compare with roughness;
// see docs/dynamic-response.md). Which of the two the optimizer minimises is an option.
#include <vector>

#include <Eigen/Core>

#include "modal/error.hpp"
#include "stability/forced_response.hpp"
#include "stability/milling_model.hpp"
#include "stability/roughness.hpp"
#include "stability/surface_profile.hpp"

namespace redmill::stability {

// Indices i of the local maxima of s: s[i] > s[i-1] and s[i] >= s[i+1] (interior samples only;
// the first sample of a plateau counts).
std::vector<int> peak_indices(const std::vector<double>& signal);

// The paper's formula as printed: (1/L) sum_{l=1}^{L-1} (P_{l+1} - P_l)(y_{l+1} - y_l); 0 for
// fewer than two peaks. For s = [0, 1, 0, 3, 0, 2, 0] with P = sample index it gives 2/3.
double dri_literal(const std::vector<double>& peak_positions,
                   const std::vector<double>& peak_values);

// Literal DRI of a sampled signal: peaks by peak_indices, P = index * position_step.
double dri_literal_of_signal(const std::vector<double>& signal, double position_step);

// Mean over the steady state's tooth periods of (max - min) of the normal displacement y_d.
double mean_peak_to_valley_m(const SteadyState& steady);

enum class DriDefinition {
  kPeakToValley,  // default: mean peak-to-valley of y_d per tooth period (um)
  kLiteral,       // the printed formula (P in tooth periods, y in um)
};

struct DynamicResponseOptions {
  ForcedResponseOptions forced;  // includes the runout
  SurfaceOptions surface;
  RoughnessOptions roughness;
  DriDefinition definition = DriDefinition::kPeakToValley;
  // Tooth periods of the steady-state signal scanned for peaks by the literal formula (0 = the
  // same revolutions as the surface profile).
  int literal_tooth_periods = 0;
};

struct DynamicResponseSummary {
  double dri_um = 0.0;       // mean peak-to-valley of the normal vibration
  double dri_literal = 0.0;  // paper's formula, P in tooth periods (t / T), y in um
  double dri = 0.0;          // the index `definition` selects (the optimizer's objective)
  DriDefinition definition = DriDefinition::kPeakToValley;
  // Surface location error of each wall (um; + = material left); NaN when the cut does not
  // leave that wall (up milling has no down wall and vice versa).
  double sle_up_um = 0.0;
  double sle_down_um = 0.0;
  // Roughness of the finished wall: the worse (larger) of the machined walls.
  double ra_um = 0.0;
  double rq_um = 0.0;
  double rz_um = 0.0;
  double rt_um = 0.0;
  Roughness up;  // per wall (SI); zeros when not machined
  Roughness down;
  bool up_machined = false;
  bool down_machined = false;
  double mean_deflection_um[2] = {0.0, 0.0};  // static (mean) tool deflection x, y
  int harmonics_dropped = 0;                  // sampled FRF: harmonics above its band
};

// Buffers reused from call to call (Pinocchio's Data); after a call they hold the steady state
// and the wall profiles of that call (for CSV output and plots). One per thread.
struct DynamicResponseWorkspace {
  ForcedResponseWorkspace forced;
  SteadyState steady;
  SurfaceWorkspace surface;
  MachinedWalls walls;
  std::vector<double> signal;
};

Expected<void> check(const DynamicResponseOptions& options);

// From the job's modes. The job is validated (errors name the key); needs f_z > 0.
Expected<DynamicResponseSummary> dynamic_response(const MillingJob& job,
                                                  const DynamicResponseOptions& options,
                                                  DynamicResponseWorkspace& workspace);
Expected<DynamicResponseSummary> dynamic_response(const MillingJob& job,
                                                  const DynamicResponseOptions& options = {});
// From sampled tool-tip FRFs (measured or IDW-predicted); the job's modes are ignored.
Expected<DynamicResponseSummary> dynamic_response(const MillingJob& job,
                                                  const SampledToolTipFrf& frf,
                                                  const DynamicResponseOptions& options,
                                                  DynamicResponseWorkspace& workspace);

}  // namespace redmill::stability
