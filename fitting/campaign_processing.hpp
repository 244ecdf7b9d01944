#pragma once
// Campaign processing (what `redmill campaign process` and `redmill optimize` with a campaign
// call): records -> FRFs with per-hit acceptance (modal/frf_estimation.hpp) -> modes
// (fitting/modal_fit.hpp) for every posture and direction, written into the campaign.
#include <string>
#include <vector>

#include "fitting/modal_fit.hpp"
#include "modal/campaign.hpp"
#include "modal/error.hpp"
#include "modal/frf_estimation.hpp"
#include "modal/progress.hpp"

namespace redmill::fitting {

struct CampaignProcessOptions {
  // FRF estimation; the form is forced to receptance (the map stores receptance modes).
  FrfOptions frf;
  // Modal fit of each (posture, direction) FRF. Default band 150..1600 Hz: the band in which the
  // bundled paper cell's campaign (datasets/paper_cell) recovers its ground-truth modes
  // (tests/cellsim/paper_recovery_slow_test.cpp). Set both to 0 for the whole FRF.
  FitOptions fit = default_fit_options();
  int threads = 2;  // fitting workers, >= 1

  static FitOptions default_fit_options() {
    FitOptions f;
    f.band_lo_hz = 150.0;
    f.band_hi_hz = 1600.0;
    return f;
  }
  Expected<void> validate() const;  // names the field and value at fault
};

struct CampaignFitReport {
  int posture_index = 0;
  Direction direction = Direction::kX;
  FitSummary summary;        // success / message / synthesis error / warnings
  std::vector<double> f_hz;  // identified natural frequencies (empty on failure)
};

struct CampaignProcessSummary {
  CampaignFrfSummary frfs;                  // FRFs written, hits rejected, skipped pairs
  std::vector<CampaignFitReport> fits;      // one per driving-point FRF, in campaign.frfs order
  std::vector<CampaignFitReport> failures;  // the fits without usable modes
  std::size_t mode_sets = 0;                // PostureModes written into campaign.modes
  // Poly-reference fits of the postures with cross FRFs (their in-plane x-y FRF matrix; the
  // direction field is unused), in posture order, and those without usable shapes (not written
  // to campaign.oriented_modes; they do not fail the processing: ok() looks at `failures`).
  std::vector<CampaignFitReport> shape_fits;
  std::vector<CampaignFitReport> shape_failures;
  bool cancelled = false;
  double seconds = 0.0;
  bool ok() const { return !cancelled && failures.empty(); }
};

// One line naming the options that change the identified modes (stored with them in the campaign
// file: Campaign::modes_processing).
std::string describe(const CampaignProcessOptions& options);

// Fills campaign.hit_assessments, campaign.frfs, campaign.modes (replaced; a failed fit leaves
// its (posture, direction) without modes and is listed in `failures`), campaign.oriented_modes
// (replaced: for every posture with cross FRFs, one poly-reference fit of its x-y FRF matrix,
// shapes in the base frame scaled by the driving points, z left 0) and
// campaign.modes_processing. Fails (Expected) on invalid
// options or records.
Expected<CampaignProcessSummary> process_campaign(Campaign& campaign,
                                                  const CampaignProcessOptions& options = {},
                                                  const ProgressCallback& progress = {});

}  // namespace redmill::fitting
