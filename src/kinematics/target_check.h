#pragma once
/// @file
/// Classifies a target before any solver moves: inside the box, within reach,
/// reachable inside the joint limits.

#include <string>

#include <Eigen/Core>

#include "kinematics/analytic_ik.h"
#include "kinematics/arm_model.h"
#include "kinematics/ik_types.h"

namespace mearm::kinematics {

struct TargetCheck {
  /// kConverged means "solvable"; otherwise kOutsideBox, kUnreachable or kJointLimit.
  IkStatus status = IkStatus::kConverged;
  std::string message;
  /// The closed-form solutions (limits not applied), when the model has them.
  SolutionSet solutions;
  bool ok() const { return status == IkStatus::kConverged; }
};

/// Box test always; reach and joint-limit tests when the model has a closed
/// form (otherwise the iterative solvers detect those by stalling).
TargetCheck CheckTarget(const ArmModel& model, const Eigen::Vector3d& p_BE_B_cm);

/// "(x, y, z) cm" with two decimals, for messages.
std::string FormatPointCm(const Eigen::Vector3d& p_cm);

}  // namespace mearm::kinematics
