#include "kinematics/ik_solver.h"

#include "core/name_value.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "kinematics/analytic_ik.h"
#include "kinematics/iterative_ik.h"

namespace mearm::kinematics {

std::string_view ToString(IkSolverKind kind) { return EnumName(kind); }

std::string_view ToString(IkStatus status) {
  switch (status) {
    case IkStatus::kConverged: return "converged";
    case IkStatus::kIterationCap: return "iteration_cap";
    case IkStatus::kOutsideBox: return "outside_box";
    case IkStatus::kUnreachable: return "unreachable";
    case IkStatus::kJointLimit: return "joint_limit";
  }
  return "unknown";
}

const std::array<std::pair<IkSolverKind, const char*>, 3>& EnumNames(IkSolverKind) {
  static const std::array<std::pair<IkSolverKind, const char*>, 3> names = {
      {{IkSolverKind::kPdPij, "pdpij"}, {IkSolverKind::kDls, "dls"}, {IkSolverKind::kAnalytic, "analytic"}}};
  return names;
}

std::optional<IkSolverKind> ParseSolverKind(std::string_view name) { return ParseEnum<IkSolverKind>(name); }

void IkOptions::Validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("ik options: " + what); };
  if (!(std::isfinite(kp) && kp > 0.0 && kp <= 2.0)) fail("kp must be in (0, 2], got " + std::to_string(kp));
  if (!(std::isfinite(kd) && kd >= 0.0 && kd <= 2.0)) fail("kd must be in [0, 2], got " + std::to_string(kd));
  if (!(std::isfinite(tolerance_cm) && tolerance_cm > 0.0))
    fail("tolerance_cm must be > 0, got " + std::to_string(tolerance_cm));
  if (max_iterations < 1) fail("max_iterations must be >= 1, got " + std::to_string(max_iterations));
  if (!(std::isfinite(sv_cutoff) && sv_cutoff >= 0.0))
    fail("sv_cutoff must be >= 0, got " + std::to_string(sv_cutoff));
  if (!(std::isfinite(dls_damping) && dls_damping > 0.0))
    fail("dls_damping must be > 0, got " + std::to_string(dls_damping));
  if (!(max_step_cm > 0.0)) fail("max_step_cm must be > 0, got " + std::to_string(max_step_cm));
  if (!(max_joint_step_deg > 0.0))
    fail("max_joint_step_deg must be > 0, got " + std::to_string(max_joint_step_deg));
  if (stall_iterations < 1) fail("stall_iterations must be >= 1, got " + std::to_string(stall_iterations));
}

IkResult SolveIk(const ArmModel& model, const Eigen::Vector3d& p_target,
                 const JointVector& q_start, const IkOptions& options) {
  options.Validate();
  switch (options.solver) {
    case IkSolverKind::kAnalytic:
      RequireStartPose(model, q_start);
      return SolveAnalytic(model, p_target, q_start, options);
    case IkSolverKind::kDls: return SolveDls(model, p_target, q_start, options);
    case IkSolverKind::kPdPij: break;
  }
  return SolvePdPij(model, p_target, q_start, options);
}

}  // namespace mearm::kinematics
