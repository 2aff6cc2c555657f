#pragma once
/// @file
/// The arm's kinematic description: a standard Denavit–Hartenberg table, the
/// parallel-linkage coupling of joint 4, joint limits and the target box.
///
/// Frames: B = robot base (frame 0 of the DH chain), E = the controlled point
/// `s` (origin of DH frame 4). Lengths in cm, angles in rad unless a name
/// says `_deg`.

#include <array>
#include <string>

#include <Eigen/Core>

#include "core/units.h"

namespace mearm::kinematics {

// The conversions of core/units.h, also as kinematics:: names.
using ::mearm::DegToRad;
using ::mearm::kPi;
using ::mearm::RadToDeg;

/// Joint angles of the three actuated joints θ1..θ3, in rad.
using JointVector = Eigen::Vector3d;

/// One row of a standard DH table: T = Rz(θ + theta_offset) Tz(d) Tx(a) Rx(α).
struct DhRow {
  double a_cm = 0.0;
  double alpha_rad = 0.0;
  double d_cm = 0.0;
  double theta_offset_rad = 0.0;
};

/// Closed interval [lo, hi].
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  bool Contains(double v) const { return v >= lo && v <= hi; }
};

/// The target box for `s` (paper Table 3), in cm, base frame B.
struct WorkspaceBox {
  Interval x_cm{-40.0, 40.0};
  Interval y_cm{20.0, 60.0};
  Interval z_cm{10.0, 60.0};
  /// True when p_BE_B lies inside the box (false for any NaN component).
  bool Contains(const Eigen::Vector3d& p_BE_B_cm) const {
    return x_cm.Contains(p_BE_B_cm.x()) && y_cm.Contains(p_BE_B_cm.y()) &&
           z_cm.Contains(p_BE_B_cm.z());
  }
};

/// Kinematic model of the 4-link MeArm-class arm.
///
/// Joint 4 is passive: θ4 = theta4_offset − (θ2 + θ3), so link 4 keeps a
/// constant angle to the base plane. Only θ1..θ3 are variables.
struct ArmModel {
  std::array<DhRow, 4> dh{};
  double theta4_offset_rad = 0.0;
  /// Limits of θ1..θ3 in rad.
  std::array<Interval, 3> joint_limits_rad{};
  WorkspaceBox workspace{};
  /// The paper's initial pose (θ1, θ2, θ3), rad.
  JointVector initial_q_rad = JointVector::Zero();

  /// θ4 for given θ1..θ3 (rad).
  double Theta4(const JointVector& q_rad) const {
    return theta4_offset_rad - (q_rad[1] + q_rad[2]);
  }
  /// True when every angle is inside its limit (false for NaN).
  bool WithinLimits(const JointVector& q_rad) const {
    return joint_limits_rad[0].Contains(q_rad[0]) && joint_limits_rad[1].Contains(q_rad[1]) &&
           joint_limits_rad[2].Contains(q_rad[2]);
  }
  /// q clamped into the joint limits.
  JointVector Clamp(const JointVector& q_rad) const;
  /// True when the closed-form solver applies: α1 = 90°, α2..α4 = 0,
  /// d2..d4 = 0 (the MeArm geometry class, whatever the lengths).
  bool HasClosedForm() const;
  /// Throws std::invalid_argument naming the field when the model is not
  /// usable (non-finite numbers, empty or inverted limits, initial pose
  /// outside the limits).
  void Validate() const;
};

/// Throws std::invalid_argument when q (a solver's start pose) is not finite
/// or lies outside the joint limits, naming the angles in degrees.
void RequireStartPose(const ArmModel& model, const JointVector& q_rad);

/// The paper's arm: Table 1 DH parameters, Table 3 box, initial pose
/// (120, 93, −132)°, and this project's joint limits (see models/README.md):
/// θ1 ∈ [20, 160]°, θ2 ∈ [30, 150]°, θ3 ∈ [−160, −20]°.
ArmModel PaperArm();

}  // namespace mearm::kinematics
