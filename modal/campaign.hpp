#pragma once
// The campaign data model: impact records taken at robot postures, and what is derived from them
// (per-hit acceptance, FRFs, modal parameters). SI units throughout; angles in rad.
#include <array>
#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "modal/joint_vector.hpp"
#include "modal/types.hpp"

namespace redmill {

// One hammer hit: force and response samples as recorded.
struct ImpactRecord {
  int posture_index = -1;  // index into Campaign::postures; -1 outside a campaign
  int hit_index = 0;       // 0-based repeat number within (posture, direction)
  Direction excitation_direction = Direction::kX;
  Direction response_direction = Direction::kX;
  double sample_rate_hz = 0.0;
  int pretrigger_samples = 0;  // samples recorded before the trigger point

  ChannelUnit force_unit = ChannelUnit::kPhysical;     // kVolt: divide by the sensitivity
  ChannelUnit response_unit = ChannelUnit::kPhysical;  // kPhysical: SI of response_quantity
  ResponseQuantity response_quantity = ResponseQuantity::kAcceleration;
  double force_sensitivity_v_per_n = 0.0;      // used when force_unit is kVolt
  double response_sensitivity_v_per_si = 0.0;  // V per m/s^2, m/s or m; used for kVolt

  // ADC full scale (the rail) in channel units, for overload detection; 0 when unknown.
  double force_range = 0.0;
  double response_range = 0.0;
  // Quantisation step in channel units (volts per count); 0 when not quantised. A quantised
  // channel is stored in the campaign file as int16 counts.
  double force_step = 0.0;
  double response_step = 0.0;

  Eigen::VectorXd force;     // channel units
  Eigen::VectorXd response;  // channel units
};

// Where the robot was when the hits were taken.
struct Posture {
  int point_id = 0;                         // test point (the paper's Table 1 numbering)
  JointVector q_rad = JointVector::Zero();  // joint angles
  std::array<double, 3> tcp_position_m{};   // TCP position in the robot base frame
  double gamma_rad = 0.0;                   // redundant angle about the tool axis
};

// Why a hit was kept out of the average (or kAccepted).
struct HitAssessment {
  bool accepted = true;
  std::string reason;  // "" when accepted; else "double_hit", "overload", "weak_hit", ...
  double peak_force_n = 0.0;
};

// Exponential and force windows applied before the FFT, recorded so that damping can be corrected.
struct WindowSettings {
  double force_window_fraction = 0.0;   // 0: no force window
  double exp_window_final_value = 1.0;  // 1: no exponential window
  double exp_window_decay_per_s = 0.0;  // sigma of w(t) = exp(-sigma t); 0 when none
};

// A frequency response function on a frequency grid, with coherence.
struct Frf {
  Eigen::VectorXd f_hz;
  Eigen::VectorXcd values;    // SI units of `form`
  Eigen::VectorXd coherence;  // empty when unknown
  FrfForm form = FrfForm::kReceptance;
  FrfEstimator estimator = FrfEstimator::kH1;
  Direction excitation_direction = Direction::kX;
  Direction response_direction = Direction::kX;
  WindowSettings windows;
  int averages = 0;  // accepted hits averaged
};

struct PostureFrf {
  int posture_index = -1;
  Frf frf;
};

// One vibration mode at a driving point, "unity modal A" scaling (Liu et al. 2024, Eqs. 7-9).
struct Mode {
  double natural_frequency_hz = 0.0;  // undamped, |lambda| / 2 pi
  double damping_ratio = 0.0;
  double modal_mass_kg = 0.0;
  double stiffness_n_per_m = 0.0;
  std::complex<double> residue{0.0, 0.0};  // receptance residue A_r, m/(N s)
};

// A mode from frequency, damping ratio and stiffness, with its derived fields: modal mass
// k / omega^2 and the receptance residue -i / (2 m omega_d) (zero when m or omega_d is not
// positive).
Mode mode_from_stiffness(double natural_frequency_hz, double damping_ratio,
                         double stiffness_n_per_m);

// A mode acting along a unit shape vector u (modal/modal_model.hpp): `mode` holds its frequency,
// damping, and mass and stiffness along u (so the receptance near it is u u^T / k(...)).
struct ShapedMode {
  Mode mode;
  Eigen::Vector3d shape = Eigen::Vector3d::UnitX();  // unit length, in the model's frame
};

// The modes of one posture with their shapes in the robot base frame (poly-reference
// identification of the posture's FRF matrix, or the oriented synthetic cell's truth).
struct PostureShapedModes {
  int posture_index = -1;
  std::vector<ShapedMode> modes;  // by frequency
};

// The modes of one posture in one direction.
struct PostureModes {
  int posture_index = -1;
  Direction direction = Direction::kX;
  std::vector<Mode> modes;
};

struct RobotDescription {
  std::string name;
  std::string format;  // "toml" or "urdf": how `text` is to be read
  std::string text;    // the robot file's content (with the TCP tool offset)
};

struct CampaignInfo {
  std::string title;
  std::string description;
  bool synthetic = false;        // generated data, not a measurement
  std::string software_version;  // set on write
  std::string created_utc;       // ISO 8601, set on write
};

struct Campaign {
  CampaignInfo info;
  RobotDescription robot;
  std::vector<Posture> postures;
  std::vector<ImpactRecord> records;
  std::vector<HitAssessment> hit_assessments;  // empty, or one per record
  std::vector<PostureFrf> frfs;
  std::vector<PostureModes> modes;  // identified
  // How `modes` were made (the processing options, one line); "" when unknown.
  std::string modes_processing;
  std::vector<PostureModes> ground_truth;  // known answer (synthetic campaigns)
  // Modes with shapes in the base frame, per posture: identified from the FRF matrix (when the
  // campaign has cross FRFs) and the known answer of an oriented synthetic campaign.
  std::vector<PostureShapedModes> oriented_modes;
  std::vector<PostureShapedModes> oriented_ground_truth;
};

}  // namespace redmill
