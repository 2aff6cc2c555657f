#pragma once
/// @file
/// Options, statuses and results shared by every IK solver.

#include <array>
#include <limits>
#include <utility>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kinematics/arm_model.h"

namespace mearm::kinematics {

/// Which solver runs.
enum class IkSolverKind {
  kPdPij,     ///< the paper's PD pseudoinverse-Jacobian iteration
  kDls,       ///< the same PD step through damped least squares
  kAnalytic,  ///< closed form for the MeArm geometry class
};

/// How a solve ended.
enum class IkStatus {
  kConverged,      ///< |e| below the tolerance, inside the joint limits
  kIterationCap,   ///< still moving when max_iterations ran out
  kOutsideBox,     ///< the target lies outside the workspace box (Table 3); no motion
  kUnreachable,    ///< no joint angles reach the target (beyond the arm's reach); no motion
  kJointLimit,     ///< reaching it needs a joint beyond its limit; stopped at the limit
};

std::string_view ToString(IkSolverKind kind);
/// Every solver with its name (for configuration files).
const std::array<std::pair<IkSolverKind, const char*>, 3>& EnumNames(IkSolverKind);
std::string_view ToString(IkStatus status);
/// Parses "pdpij", "dls" or "analytic".
std::optional<IkSolverKind> ParseSolverKind(std::string_view name);

/// Solver settings. Defaults are the paper's gains and this project's stop
/// rule (see models/README.md for the tolerance).
struct IkOptions {
  IkSolverKind solver = IkSolverKind::kPdPij;
  double kp = 0.1;               ///< proportional gain on e (1/iteration)
  double kd = 0.01;              ///< derivative gain on e − e_prev
  double tolerance_cm = 0.032;   ///< stop when |e| < tolerance
  int max_iterations = 300;      ///< iteration cap
  double sv_cutoff = 1e-3;       ///< singular values ≤ this (cm/rad) are dropped from J⁺
  double dls_damping = 2.0;      ///< λ of damped least squares (cm/rad)
  /// Clamp |Δs| per iteration (cm); infinity = the paper's unclamped step.
  double max_step_cm = std::numeric_limits<double>::infinity();
  /// Largest joint motion per iteration (deg): a longer step is shortened,
  /// direction kept, so the servo path never jumps (near a singularity J⁺
  /// can ask for radians). The paper's targets never reach it.
  double max_joint_step_deg = 10.0;
  /// Stop as blocked when |e| has not dropped by 0.1% in this many iterations.
  int stall_iterations = 25;
  /// Record every iteration's joint angles in IkResult::path_rad.
  bool record_path = true;
  /// Throws std::invalid_argument naming the option when a value is unusable.
  void Validate() const;
};

/// Outcome of a solve. q_rad is always finite and within the joint limits.
struct IkResult {
  IkStatus status = IkStatus::kIterationCap;
  JointVector q_rad = JointVector::Zero();
  int iterations = 0;
  double initial_error_cm = 0.0;
  double final_error_cm = 0.0;
  /// Joint angles of iteration 0 (the start) .. iterations: the servo path.
  std::vector<JointVector> path_rad;
  /// Human-readable reason for any status but kConverged.
  std::string message;
  bool ok() const { return status == IkStatus::kConverged; }
};

}  // namespace mearm::kinematics
