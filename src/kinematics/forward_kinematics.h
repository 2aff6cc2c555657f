#pragma once
/// @file
/// Forward kinematics of the DH chain and the geometric position Jacobian.

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kinematics/arm_model.h"

namespace mearm::kinematics {

/// Origins and z axes of DH frames 0..4, all in the base frame B (cm).
/// frame 0 is B itself; frame 4's origin is the controlled point `s` (E).
struct ChainGeometry {
  std::array<Eigen::Vector3d, 5> p_BF_B_cm;
  std::array<Eigen::Vector3d, 5> z_F_B;
};

/// Fills `out` with every frame origin and z axis for joint angles q (rad).
void ComputeChain(const ArmModel& model, const JointVector& q_rad, ChainGeometry* out);

/// Position of `s` in B, cm.
Eigen::Vector3d EndEffectorPosition(const ArmModel& model, const JointVector& q_rad);

/// Full poses X_BF of DH frames 0..4 in B (translation in cm).
std::array<Eigen::Isometry3d, 5> FramePoses(const ArmModel& model, const JointVector& q_rad);

/// The 3×3 geometric position Jacobian ∂p_BE_B/∂(θ1, θ2, θ3) in cm/rad, with
/// the coupling θ4 = offset − (θ2 + θ3) folded in: column i is
/// z_{i−1} × (p_E − p_{i−1}), minus column 4 for θ2 and θ3.
Eigen::Matrix3d PositionJacobian(const ArmModel& model, const JointVector& q_rad);

/// The same Jacobian from an already computed chain (no trigonometry).
Eigen::Matrix3d PositionJacobian(const ChainGeometry& chain);

}  // namespace mearm::kinematics
