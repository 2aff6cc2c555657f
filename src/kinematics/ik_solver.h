#pragma once
/// @file
/// One entry point for every IK solver, chosen by IkOptions::solver.

#include <Eigen/Core>

#include "kinematics/arm_model.h"
#include "kinematics/ik_types.h"

namespace mearm::kinematics {

/// Solves for `s` at p_target_B_cm from q_start_rad with options.solver.
/// Throws std::invalid_argument for invalid options or a start pose that is
/// not finite or outside the limits; every other outcome is an IkStatus.
IkResult SolveIk(const ArmModel& model, const Eigen::Vector3d& p_target_B_cm,
                 const JointVector& q_start_rad, const IkOptions& options = {});

}  // namespace mearm::kinematics
