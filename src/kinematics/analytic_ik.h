#pragma once
/// @file
/// Closed-form inverse kinematics for the MeArm geometry class
/// (ArmModel::HasClosedForm): base angle from atan2, the constant wrist
/// offset of link 4 subtracted, the cosine rule in the arm plane.

#include <vector>

#include <Eigen/Core>

#include "kinematics/arm_model.h"
#include "kinematics/ik_types.h"

namespace mearm::kinematics {

/// Every joint solution (θ1 branch × elbow, up to 4) that places `s` at
/// p_BE_B_cm, limits not applied; angles wrapped into the joint limits where a
/// 2π shift allows. Empty when the target is beyond reach. Requires
/// model.HasClosedForm() (throws std::invalid_argument otherwise).
std::vector<JointVector> ClosedFormSolutions(const ArmModel& model,
                                             const Eigen::Vector3d& p_BE_B_cm);

/// How far (cm) the target lies outside the arm's annulus of reach in the arm
/// plane; ≤ 0 when it is within reach. Requires model.HasClosedForm().
double ReachExcess(const ArmModel& model, const Eigen::Vector3d& p_BE_B_cm);

/// Solves by the closed form: the within-limit solution nearest to q_start.
/// The path is {q_start, solution}; iterations = 1.
IkResult SolveAnalytic(const ArmModel& model, const Eigen::Vector3d& p_BE_B_cm,
                       const JointVector& q_start_rad, const IkOptions& options);

}  // namespace mearm::kinematics
