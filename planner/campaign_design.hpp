#pragma once
// Which postures to hammer next (`redmill campaign design`): from the path's reachable
// (point, gamma) nodes, the `budget` postures that fill the joint space of the plan best.
//
// The nodes are those of the optimizer's kinematic sweep (plan_gamma with dynamics off: IK,
// branch tracking along gamma, joint limits, singularity margin), so a designed posture is exactly
// one the plan may use. The design is greedy maximin in the posture map's joint metric
// (idw::joint_distance): each pick is the node farthest from every posture measured so far (the
// map's samples, when a map is given) and every earlier pick; without samples the first pick is
// the node nearest the centroid of all nodes. A map's prediction error grows with the distance to
// its nearest sample (IDW's by construction, a stationary GP's posterior variance likewise), so
// shrinking the largest such distance over the plan's nodes (the covering radius) is what bounds
// the map's worst error where the plan looks.
//
// With a map that has a predictive variance (GP) and the job, the design is by variance instead
// (planner/variance_design.cpp, docs/posture-map.md "Which postures to measure next"): the map's
// point-value plan of the job gives the decision nodes: those whose objective is within
// kCompetingMargin of their point's best feasible one (the objective decides among them) and
// those whose spectral radius lies within kRhoBand of 1 (stability decides them). At each, the
// posterior sd of rho and of the objective (relative to the point's best) is the linearised
// propagation of the map's joint posterior (idw/posterior_draws.hpp: each GP's sd with its
// widening, the parameters' correlation R; the sensitivities by finite differences of
// kSensitivityStep in each GP's target). The decision sd is the sum of those sds over the decision
// nodes. Greedy: each pick is the reachable node whose measurement would lower it most; the GPs'
// posterior covariance is then conditioned on the pick (a GP's posterior variance does not depend
// on the observed value, so this is exact for the map, linear for rho and the objective). A map
// without variance (IDW), or a map without the job, gets the maximin design around its samples
// and a note.
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "idw/idw.hpp"
#include "idw/posture_map.hpp"
#include "modal/error.hpp"
#include "planner/gamma_planner.hpp"
#include "stability/dynamic_response_index.hpp"

namespace redmill::planner {

struct CampaignDesignOptions {
  int budget = 0;            // postures to choose, >= 1
  GammaSearchOptions gamma;  // the gamma grid, singularity margin and reference_q (no dynamics)
  idw::JointMetric metric;   // the map's metric when designing for a map
  std::vector<robot::JointVector> measured;  // postures already measured (a map's samples)
  // The variance design: the response the objective reads (the job's [dri]); gamma's sdm,
  // objective and threads are the plan's.
  stability::DynamicResponseOptions response;

  Expected<void> check() const;  // names the option and the value at fault
};

enum class DesignMethod { kMaximin, kVariance };
const char* to_string(DesignMethod method);  // "maximin", "variance"

inline constexpr double kRhoBand = 0.1;           // |rho - 1| of a stability decision node
inline constexpr double kSensitivityStep = 0.01;  // in a GP's target (log units for log targets)

// The summed posterior sd of the plan's decision (variance design, see above).
struct DecisionSd {
  double rho_sd_sum = 0.0;                 // over the stability decision nodes
  double objective_relative_sd_sum = 0.0;  // over the objective ones: sd / |the point's best|
  double total() const { return rho_sd_sum + objective_relative_sd_sum; }
};

struct DesignedPosture {
  int point = 0;     // index into the path
  int point_id = 0;  // the path's point number
  double gamma_rad = 0.0;
  int line = 0;  // read_postures_csv: the file's line (0 otherwise)
  robot::JointVector q = robot::JointVector::Zero();
  Eigen::Vector3d tcp_m = Eigen::Vector3d::Zero();  // TCP position in the base frame
  // Distance (metric, rad) to the nearest measured or earlier designed posture when this one was
  // chosen; infinite for the first pick of a design without samples.
  double nearest_rad = std::numeric_limits<double>::infinity();
  // Variance design: the decision sd once this posture and the earlier picks are measured.
  DecisionSd decision_after;
};

struct CampaignDesign {
  std::vector<DesignedPosture> postures;  // in the order chosen
  int candidate_nodes = 0;                // reachable (point, gamma) nodes of the path
  // Largest distance from a node to its nearest posture (metric, rad): with the measured ones
  // only (infinite when there are none) and with the design added.
  double covering_radius_before_rad = std::numeric_limits<double>::infinity();
  double covering_radius_after_rad = std::numeric_limits<double>::infinity();
  DesignMethod method = DesignMethod::kMaximin;
  // Variance design: the decision nodes and the decision sd before and after the design.
  int rho_decision_nodes = 0;
  int objective_decision_nodes = 0;
  DecisionSd decision_before;
  DecisionSd decision_after;
  std::vector<std::string> notes;  // e.g. why a map got the maximin design
};

// Errors: bad options, a path without reachable nodes, a budget above the number of nodes.
Expected<CampaignDesign> design_campaign(const robot::Robot& robot,
                                         const std::vector<ClPoint>& path,
                                         const CampaignDesignOptions& options);

// The design for a map and a job, `options.budget` postures: by variance for a map with a
// predictive variance (GP), else maximin around the map's samples with a note. options.measured
// and options.metric are the map's (whatever the caller set).
Expected<CampaignDesign> design_campaign(const robot::Robot& robot,
                                         const std::vector<ClPoint>& path,
                                         const idw::PostureMap& map,
                                         const stability::MillingJob& job,
                                         const CampaignDesignOptions& options);

// The decision sd of a GP map's plan for the job (as the variance design computes it) before and
// after measuring `added` postures (any joint vectors; e.g. another design's picks). Errors: a map
// without variance, a plan that cannot be made.
struct DecisionSdChange {
  DecisionSd before;
  DecisionSd after;
};
Expected<DecisionSdChange> decision_sd_change(const robot::Robot& robot,
                                              const std::vector<ClPoint>& path,
                                              const idw::PostureMap& map,
                                              const stability::MillingJob& job,
                                              const CampaignDesignOptions& options,
                                              const std::vector<robot::JointVector>& added);

// postures.csv (docs/interface.md "redmill campaign design"): posture,point_id,gamma_deg,
// q1_deg..q6_deg,tcp_x_mm,tcp_y_mm,tcp_z_mm,nearest_deg; a variance design adds rho_sd_sum,
// objective_sd_sum, decision_sd and decision_sd_reduction (after each pick, and what it removed).
std::string postures_csv(const CampaignDesign& design);

// Reads postures.csv (point_id, gamma_deg and q1_deg..q6_deg are required; other columns are
// ignored). Errors name the file, the line and the column.
Expected<std::vector<DesignedPosture>> read_postures_csv(const std::filesystem::path& file);

}  // namespace redmill::planner
