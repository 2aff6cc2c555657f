#pragma once
/// @file
/// The paper's PD pseudoinverse-Jacobian iteration (PD-PIJ) and its damped
/// least-squares variant. Each iteration:
///   e = p_target − FK(θ);  Δs = Kp·e + Kd·(e − e_prev);  Δθ = J⁺Δs;  θ += Δθ
/// with e_prev = e on the first iteration (no derivative kick). A joint
/// that would cross its limit is held at the limit and the step is re-solved
/// for the others, so the iteration slides along a limit instead of sticking.

#include <Eigen/Core>

#include "kinematics/arm_model.h"
#include "kinematics/ik_types.h"

namespace mearm::kinematics {

/// PD-PIJ from q_start (must be finite and within limits: throws
/// std::invalid_argument otherwise). Targets the closed form classifies as
/// outside the box, unreachable or limit-blocked return at once, unmoved.
IkResult SolvePdPij(const ArmModel& model, const Eigen::Vector3d& p_target_B_cm,
                    const JointVector& q_start_rad, const IkOptions& options);

/// As SolvePdPij with Δθ = Jᵀ(JJᵀ + λ²I)⁻¹Δs, λ = options.dls_damping.
IkResult SolveDls(const ArmModel& model, const Eigen::Vector3d& p_target_B_cm,
                  const JointVector& q_start_rad, const IkOptions& options);

/// Allocation-free form for hot loops: `out` keeps its path capacity.
void SolveIterative(const ArmModel& model, const Eigen::Vector3d& p_target_B_cm,
                    const JointVector& q_start_rad, const IkOptions& options, IkResult* out);

}  // namespace mearm::kinematics
