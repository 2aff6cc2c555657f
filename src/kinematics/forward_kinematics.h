#pragma once
/// @file
/// Forward kinematics of the DH chain and the geometric position Jacobian.

#include <array>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kinematics/arm_model.h"
#include "kinematics/fast_trig.h"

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

/// Position of `s` and its Jacobian together, precomputed for one model: the
/// solvers' inner loop. For the closed-form class it evaluates the planar
/// form r = a1 + a2·cos φ2 + a3·cos(φ2+φ3) + wrist, z = d1 + …, with three
/// sin/cos pairs; any other DH table goes through the general chain. Both give
/// the same numbers as ComputeChain + PositionJacobian (tested).
class PointJacobianEvaluator {
 public:
  explicit PointJacobianEvaluator(const ArmModel& model);
  /// p_BE_B (cm) and ∂p/∂q (cm/rad) at q (rad); J may be null.
  void Evaluate(const JointVector& q_rad, Eigen::Vector3d* p_BE_B_cm, Eigen::Matrix3d* J) const {
    if (planar_) {
      EvaluatePlanar(q_rad, p_BE_B_cm, J);
    } else {
      EvaluateGeneral(q_rad, p_BE_B_cm, J);
    }
  }

  /// True for the closed-form (planar) class.
  bool planar() const { return planar_; }

  /// Planar models: the constants of r = a1 + a2·cos φ2 + a3·cos(φ2+φ3) + wrist_r
  /// and z = d1 + a2·sin φ2 + a3·sin(φ2+φ3) + wrist_z (cm).
  struct Planar {
    double a1_cm, a2_cm, a3_cm, d1_cm, wrist_r_cm, wrist_z_cm;
  };
  Planar planar_geometry() const { return {a1_cm_, a2_cm_, a3_cm_, d1_cm_, wrist_r_cm_, wrist_z_cm_}; }

 private:
  void EvaluatePlanar(const JointVector& q, Eigen::Vector3d* p, Eigen::Matrix3d* J) const {
    double s1, c1, s2, c2, s3, c3;
    SinCos(q[0] + theta_offset_rad_[0], &s1, &c1);
    SinCos(q[1] + theta_offset_rad_[1], &s2, &c2);
    SinCos(q[2] + theta_offset_rad_[2], &s3, &c3);
    const double c23 = c2 * c3 - s2 * s3, s23 = s2 * c3 + c2 * s3;
    const double r = a1_cm_ + a2_cm_ * c2 + a3_cm_ * c23 + wrist_r_cm_;
    (*p)[0] = r * c1;
    (*p)[1] = r * s1;
    (*p)[2] = d1_cm_ + a2_cm_ * s2 + a3_cm_ * s23 + wrist_z_cm_;
    if (J) {
      const double dr3 = -a3_cm_ * s23, dr2 = -a2_cm_ * s2 + dr3;
      const double dz3 = a3_cm_ * c23, dz2 = a2_cm_ * c2 + dz3;
      J->col(0) << -r * s1, r * c1, 0.0;
      J->col(1) << dr2 * c1, dr2 * s1, dz2;
      J->col(2) << dr3 * c1, dr3 * s1, dz3;
    }
  }
  void EvaluateGeneral(const JointVector& q, Eigen::Vector3d* p, Eigen::Matrix3d* J) const;

  const ArmModel& model_;
  bool planar_;
  double cos_alpha_[4], sin_alpha_[4];
  double wrist_r_cm_, wrist_z_cm_;  // link 4's constant offset in the arm plane
  double theta_offset_rad_[3];
  double a1_cm_, a2_cm_, a3_cm_, d1_cm_;
};

}  // namespace mearm::kinematics
