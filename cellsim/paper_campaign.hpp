#pragma once
// Generates the SYNTHETIC paper-like impact-test campaign of the paper cell: postures = test
// points x gamma, simulated x and y hits per posture (good ones plus planted bad ones), raw int16
// ADC counts in volts, and the ground-truth modes of every posture. Bit-for-bit reproducible
// from the seed: every record draws from its own stream (seed, posture, direction, hit).
#include <cstdint>
#include <string>
#include <vector>

#include "cellsim/impact_simulator.hpp"
#include "cellsim/paper_cell.hpp"
#include "modal/campaign.hpp"
#include "modal/error.hpp"
#include "modal/joint_vector.hpp"
#include "modal/progress.hpp"

namespace redmill::cellsim {

// One posture to simulate as given (`campaign generate --postures`, e.g. from `campaign design`).
struct RequestedPosture {
  int point_id = 0;  // recorded with the posture
  double gamma_rad = 0.0;
  JointVector q_rad = JointVector::Zero();
};

struct PaperCampaignOptions {
  std::uint64_t seed = 2024;
  std::vector<int> point_ids;  // Table 1 numbers; empty: all 15
  // gamma from gamma_min_deg to gamma_max_deg in gamma_step_deg (the paper tested -40..40 by 10;
  // coarser sampling misses the best gamma).
  double gamma_min_deg = -40.0;
  double gamma_max_deg = 40.0;
  double gamma_step_deg = 10.0;
  int good_hits = 3;  // per posture and direction
  // One extra, planted bad hit in every bad_hit_every-th (posture, direction) pair, alternately a
  // double hit and an overload, at a position within the pair drawn from the seed. 0: none.
  int bad_hit_every = 5;
  // Record every hit with a triaxial accelerometer: besides the driving point, the responses in
  // the two other base axes (one more record each, same hit_index), so processing gives cross
  // FRFs. Their mode-shape ratios come from the cell's ground truth. Diagonal cell: a mode of the
  // x set has no y or z component and vice versa, so the cross channels hold sensor noise only
  // (their truth is H_xy = 0). Oriented cell: the ratios of the modes' base-frame shapes (z: 0),
  // so H_xy = H_yx = sum u_x u_y / k (...). The driving-point records are the same as without
  // the option.
  bool triaxial = false;
  // When not empty: exactly these postures, in this order, instead of point_ids x the gamma grid
  // (each must be finite and within the cell robot's joint limits).
  std::vector<RequestedPosture> postures;
  ImpactTestOptions impact;
};

Expected<void> validate(const PaperCampaignOptions& options, const PaperCell& cell);

struct PlantedBadHit {
  std::size_t record_index = 0;
  int posture_index = 0;
  Direction direction = Direction::kX;
  int hit_index = 0;
  HitDefect defect = HitDefect::kNone;
};

struct PaperCampaign {
  Campaign campaign;  // info.synthetic = true, ground_truth filled, no processing results
  std::vector<PlantedBadHit> planted;
};

// What datasets/paper_cell holds (its README's command): the oriented cell (paper_cell() with
// CellModel::kOriented) and triaxial hits, every other option at its default. The diagonal cell is
// paper_cell() with PaperCampaignOptions{} (`campaign generate --cell-model diagonal`).
PaperCell bundled_paper_cell();
PaperCampaignOptions bundled_campaign_options();

// Fails (naming the field or the point) on bad options, unreachable postures or cancellation.
Expected<PaperCampaign> generate_paper_campaign(const PaperCell& cell,
                                                const PaperCampaignOptions& options,
                                                const ProgressCallback& progress = {});

// The tool path of the paper's slots: one slot per x of Table 1, fed along +y_base (the milling
// frame's x) through its three test points; CSV `x_mm,y_mm,z_mm,i,j,k` (docs/interface.md), tool
// axis (0, 0, 1), points in slot order (ids 1, 6, 11, 2, 7, 12, ...).
std::string paper_toolpath_csv(const PaperCell& cell);

// The same slots as APT CLDATA (robot::parse_apt), with their approach and retract moves: per
// slot (order as paper_toolpath_csv), RAPID above the approach point (one point pitch, 30 mm,
// before the slot's first point along -y, kApproachClearanceMm above), RAPID down to the approach
// point, then the cut GOTO through the slot's three test points at FEDRAT `feed_mm_per_min`
// (MMPM), then RAPID up by the clearance. Only the test points are cutting points: each is reached
// by a feed move along +y_base. Every GOTO gives the tool axis (0, 0, 1); each test point's line
// carries its Table 1 id as a `$$ point N` comment.
inline constexpr double kApproachClearanceMm = 10.0;
inline constexpr double kPaperFeedMmPerMin = 120.0;  // Table 2: f_z 8 um at 5000 rpm, 3 teeth
std::string paper_toolpath_apt(const PaperCell& cell, double feed_mm_per_min = kPaperFeedMmPerMin);

}  // namespace redmill::cellsim
