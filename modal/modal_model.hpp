#pragma once
// A modal model with mode shapes in a declared frame: each mode is a single-degree-of-freedom
// oscillator (Mode: frequency, damping, mass and stiffness) acting along a unit shape vector u,
// so that the receptance matrix is G(iw) = sum_r u_r u_r^T / (k_r (1 - (w/w_r)^2 + 2 i zeta_r
// w/w_r)). "A mode per direction" is the special case u = e_x, e_y or e_z.
#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "modal/campaign.hpp"
#include "modal/error.hpp"

namespace redmill {

struct ModalModel {
  std::string frame = "base";  // the frame the shapes are written in
  std::vector<ShapedMode> modes;
};

// The per-direction model (modes along x, y and z) as shapes along the axes.
ModalModel modal_model_from_directions(const std::vector<Mode>& x, const std::vector<Mode>& y,
                                       const std::vector<Mode>& z = {}, std::string frame = "base");

// Checks every shape (finite, not of zero length) and scales it to unit length; the error names
// `field` and the mode index ("modes.oriented[1].shape = (0, 0, 0): zero length").
Expected<ShapedMode> normalized(const ShapedMode& mode, const std::string& field);

// The shapes seen from another frame: u' = R u, with R the rotation from the model's frame to
// `frame` (columns: the model frame's axes written in the new frame).
ModalModel rotated(const ModalModel& model, const Eigen::Matrix3d& rotation, std::string frame);

// The model in the milling frame of a cut: x along `feed`, y along `normal`, z = x cross y,
// with `feed` and `normal` unit and orthogonal in the model's frame.
ModalModel in_milling_frame(const ModalModel& model, const Eigen::Vector3d& feed,
                            const Eigen::Vector3d& normal);

// Receptance matrix G(i omega) (m/N) of the model in its frame.
Eigen::Matrix3cd receptance_matrix(const ModalModel& model, double omega_rad_s);

}  // namespace redmill
