#pragma once
// The posture modal map: modal parameters at any joint configuration, from identified postures.
//
// Two methods: inverse distance weighting (the paper's; exact at the samples) and Gaussian-process
// regression (smooth, with a predictive standard deviation). Both work per direction (x, y) and per
// mode; modes are matched across samples BY INDEX within a direction (mode r of every sample is the
// same physical mode; every sample must have the same number of modes in a direction, as stored,
// e.g. sorted by frequency). Each method predicts natural frequency, damping ratio and modal
// stiffness independently; modal mass is derived as m = k / (2 pi f)^2 so that the three stay
// consistent, and the residue as the unit-mode-shape driving-point residue -i / (2 m omega_d).
#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "idw/gaussian_process.hpp"
#include "idw/idw.hpp"
#include "idw/map_record.hpp"
#include "idw/mode_tracking.hpp"
#include "modal/campaign.hpp"
#include "modal/error.hpp"
#include "modal/progress.hpp"

namespace redmill::idw {

enum class MapMethod { kIdw = 0, kGaussianProcess = 1 };
const char* to_string(MapMethod method);  // "idw", "gp"
Expected<MapMethod> parse_map_method(const std::string& text);

// The interpolated quantities (mass is derived, see above).
enum class ModalParameter { kFrequency = 0, kDamping = 1, kStiffness = 2, kMass = 3 };
const char* to_string(ModalParameter parameter);  // "f_hz", "zeta", "stiffness_n_per_m", ...
inline constexpr int kDirections = 2;             // x, y

// One identified posture.
struct ModalSample {
  int posture_index = -1;  // in the campaign; -1 when not from one
  JointVector q_rad = JointVector::Zero();
  std::array<std::vector<Mode>, kDirections> modes;  // [0] = x, [1] = y
  // An ORIENTED sample (modes with shapes in the base frame) has shapes[r], the unit shape of
  // modes[0][r], and modes[1] empty; a map's samples are all oriented or none. Building the map
  // tracks them across postures (idw/mode_tracking.hpp): modes[0][r] is the same physical mode
  // in every sample, with shapes sign-aligned between neighbours.
  std::vector<Eigen::Vector3d> shapes;
  bool oriented() const { return !shapes.empty(); }
};

struct MapSettings {
  MapMethod method = MapMethod::kIdw;
  IdwOptions idw;  // used by kIdw (and for the nearest-sample distance of both methods)
  GpOptions gp;    // used by kGaussianProcess
  // A query farther than this from every sample (IDW metric, rad) gets a warning. 0 = automatic:
  // the larger of twice the largest nearest-neighbour distance among the samples and the longest
  // edge of their minimum spanning tree.
  double far_distance_rad = 0.0;

  Expected<void> validate() const;
};

// Fewest samples a method accepts (GP: enough to fit 8 hyperparameters with its prior).
int minimum_samples(MapMethod method);

struct PredictedMode {
  Mode mode;
  // Predictive standard deviations (GP only; 0 for IDW).
  double natural_frequency_std_hz = 0.0;
  double damping_ratio_std = 0.0;
  double stiffness_std_n_per_m = 0.0;
  double modal_mass_std_kg = 0.0;
};

struct MapPrediction {
  std::array<std::vector<PredictedMode>, kDirections> modes;
  // Oriented map: the unit base-frame shape of modes[0][r], normalised: IDW, the IDW-weighted sum
  // of the tracked sample shapes; GP, the GP means of the shape components, conditioned on the
  // tracked sample shapes with the mode's own shape hyperparameters (fitted on its three
  // components together: a shape can turn with the posture while k stays constant).
  std::vector<Eigen::Vector3d> shapes;
  double nearest_distance_rad = 0.0;  // IDW metric
  int nearest_sample = -1;
  bool far = false;  // nearest_distance_rad > the map's far distance
  // GP only: the largest predictive std relative to the predicted value, over every parameter.
  double max_relative_std = 0.0;
  std::vector<std::string> warnings;
};

// A GP of one (direction, mode, parameter) and its fit report.
struct GpParameterModel {
  int direction = 0;
  int mode = 0;
  ModalParameter parameter = ModalParameter::kFrequency;
  GaussianProcess gp;
  GpFitSummary summary;
};

class PostureMap {
 public:
  PostureMap() = default;

  // Validates samples and settings, fits the GP hyperparameters when the method needs them.
  static Expected<PostureMap> build(std::vector<ModalSample> samples, const MapSettings& settings,
                                    const ProgressCallback& progress = {});
  // Rebuilds a GP map with known hyperparameters (no fit): what reading a map file does.
  // `hyperparameters` is ordered as gp_models() is: direction, mode, parameter (f, zeta, k).
  // `shape_hyperparameters` (oriented maps), one set per mode as shape_hyperparameters() gives;
  // empty: the mode's stiffness hyperparameters, as maps written before they were fitted had.
  static Expected<PostureMap> with_hyperparameters(
      std::vector<ModalSample> samples, const MapSettings& settings,
      const std::vector<GpHyperparameters>& hyperparameters,
      const std::vector<GpHyperparameters>& shape_hyperparameters = {});

  MapPrediction predict(const JointVector& q) const;

  const std::vector<ModalSample>& samples() const { return samples_; }
  const MapSettings& settings() const { return settings_; }
  double far_distance_rad() const { return far_distance_; }
  const std::vector<GpParameterModel>& gp_models() const { return gp_; }
  // Oriented GP map: per mode, the hyperparameters its shape components share (fitted jointly on
  // the three components: GaussianProcess::fit_shared) and that fit's summary.
  const std::vector<GpHyperparameters>& shape_hyperparameters() const { return shape_hyper_; }
  const std::vector<GpFitSummary>& shape_fit_summaries() const { return shape_fit_; }
  int modes_in(int direction) const { return mode_count_[direction]; }
  // Oriented map (samples with shapes): the modes' tracking across the samples.
  bool oriented() const { return !samples_.empty() && samples_.front().oriented(); }
  double tracking_worst_mac() const { return tracking_worst_mac_; }
  const std::vector<std::string>& tracking_ambiguities() const { return tracking_ambiguities_; }
  // The smallest and largest angle of each joint over the samples, rad (no wrapping).
  JointVector joint_min_rad() const;
  JointVector joint_max_rad() const;
  // The robot and the method choice (map_record.hpp); empty unless set.
  const MapRecord& record() const { return record_; }
  void set_record(MapRecord record) { record_ = std::move(record); }

 private:
  // One GP of the map (direction d, mode r, parameter p, its targets); `index` counts the GPs in
  // the stored order. Fills model.gp (and may set model.summary).
  using GpMaker = std::function<Expected<GaussianProcess>(
      int d, int r, ModalParameter p, const std::vector<double>& targets, std::size_t index,
      GpParameterModel& model)>;
  // The checks and the non-GP state shared by build() and with_hyperparameters(): validated
  // settings and samples, the joint vectors and the far distance.
  static Expected<PostureMap> from_samples(std::vector<ModalSample> samples,
                                           const MapSettings& settings);
  // The hyperparameters of oriented mode r's shape from its components' targets (x, y, z).
  using ShapeHyperMaker = std::function<Expected<GpHyperparameters>(
      int r, const std::vector<std::vector<double>>& components, GpFitSummary& summary)>;
  std::size_t gp_count() const;  // 3 parameters per mode and direction
  // Makes every GP in the stored order, then an oriented map's shape GPs; a failure names the
  // direction, mode and parameter.
  Expected<void> make_gp_models(const GpMaker& make, const ShapeHyperMaker& shape_hyper);

  std::vector<ModalSample> samples_;
  std::vector<JointVector> q_;
  MapSettings settings_;
  std::array<int, kDirections> mode_count_{};
  double far_distance_ = 0.0;
  std::vector<GpParameterModel> gp_;
  // Oriented GP map: per mode, the GPs of the shape's x, y, z components, conditioned with the
  // mode's shape hyperparameters.
  std::vector<std::array<GaussianProcess, 3>> shape_gp_;
  std::vector<GpHyperparameters> shape_hyper_;
  std::vector<GpFitSummary> shape_fit_;
  MapRecord record_;
  double tracking_worst_mac_ = 1.0;
  std::vector<std::string> tracking_ambiguities_;
};

// How messages and outputs name mode `mode` of direction `direction`: "direction x, mode 1" for
// per-direction samples; for oriented samples (direction 0) "mode 1 (412 Hz, shape (0.91, 0.41,
// 0.02))", with the mean frequency over the samples and the mean of their sign-aligned unit
// shapes (normalised): an oriented mode has no direction of its own.
std::string mode_label(const std::vector<ModalSample>& samples, int direction, int mode);
// The mean unit shape of oriented mode `mode` over the samples (zero for per-direction ones).
Eigen::Vector3d mean_shape(const std::vector<ModalSample>& samples, int mode);

// Samples from a campaign: identified modes (Campaign::modes) or, when `use_ground_truth`, the
// ground truth of a synthetic campaign. Postures without both x and y mode sets are skipped.
// A campaign with modes with shapes (Campaign::oriented_modes, or oriented_ground_truth) gives
// oriented samples instead, tracked across postures (idw/mode_tracking.hpp, plain joint metric);
// postures without such a set are skipped.
Expected<std::vector<ModalSample>> samples_from_campaign(const Campaign& campaign,
                                                         bool use_ground_truth);

// Cross-validation: the map is rebuilt without each fold and predicts the held-out samples.
struct CrossValidationOptions {
  int folds = 0;  // 0 (or >= samples) = leave-one-out; else k-fold with shuffled assignment
  unsigned seed = 1;
  // GP: refit hyperparameters in every fold (true, slower, honest) or keep the full-data ones.
  bool refit_hyperparameters = true;
  // GP without refit: these hyperparameters (ordered as gp_models()) instead of a fit on all
  // samples; nullptr = fit them.
  const std::vector<GpHyperparameters>* hyperparameters = nullptr;
};

struct ParameterError {
  int direction = 0;
  int mode = 0;
  ModalParameter parameter = ModalParameter::kFrequency;
  double rms_relative = 0.0;  // sqrt(mean((pred - true)^2 / true^2))
  double max_relative = 0.0;
  int worst_sample = -1;  // index into the samples
};

struct CrossValidationResult {
  MapMethod method = MapMethod::kIdw;
  int folds = 0;  // number of folds run (n for leave-one-out)
  int samples = 0;
  std::vector<ParameterError> errors;  // direction, mode, parameter (f, zeta, k, m)
  // Held-out predictions, [sample][direction][mode].
  std::vector<std::array<std::vector<Mode>, kDirections>> predictions;
};

// The errors of held-out predictions ([sample][direction][mode], every sample's mode counts)
// against the samples, per direction, mode and parameter (f, zeta, k, m).
std::vector<ParameterError> prediction_errors(
    const std::vector<ModalSample>& samples,
    const std::vector<std::array<std::vector<Mode>, kDirections>>& predictions);

Expected<CrossValidationResult> cross_validate(const std::vector<ModalSample>& samples,
                                               const MapSettings& settings,
                                               const CrossValidationOptions& options = {},
                                               const ProgressCallback& progress = {});

}  // namespace redmill::idw
