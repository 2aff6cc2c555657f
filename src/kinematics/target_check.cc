#include "kinematics/target_check.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "kinematics/analytic_ik.h"

namespace mearm::kinematics {

std::string FormatPointCm(const Eigen::Vector3d& p_cm) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f) cm", p_cm.x(), p_cm.y(), p_cm.z());
  return buf;
}

namespace {

std::string FormatInterval(const Interval& i, double scale) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "[%g, %g]", i.lo * scale, i.hi * scale);
  return buf;
}

// Name and distance (deg) of the joint limit a solution violates most.
std::string WorstViolation(const ArmModel& model, const JointVector& q, double* excess_deg) {
  std::string what;
  *excess_deg = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Interval& lim = model.joint_limits_rad[i];
    const double over = std::max(lim.lo - q[i], q[i] - lim.hi);
    if (RadToDeg(over) > *excess_deg) {
      *excess_deg = RadToDeg(over);
      char buf[128];
      std::snprintf(buf, sizeof buf, "theta%d = %.1f deg (limit %s deg)", i + 1, RadToDeg(q[i]),
                    FormatInterval(lim, 180.0 / kPi).c_str());
      what = buf;
    }
  }
  return what;
}

}  // namespace

TargetCheck CheckTarget(const ArmModel& model, const Eigen::Vector3d& p_BE_B_cm) {
  TargetCheck check;
  if (!model.workspace.Contains(p_BE_B_cm)) {
    check.status = IkStatus::kOutsideBox;
    check.message = "target " + FormatPointCm(p_BE_B_cm) + " is outside the workspace box x " +
                    FormatInterval(model.workspace.x_cm, 1) + ", y " +
                    FormatInterval(model.workspace.y_cm, 1) + ", z " +
                    FormatInterval(model.workspace.z_cm, 1) + " cm";
    return check;
  }
  if (!model.HasClosedForm()) return check;
  check.solutions = ClosedFormSolutions(model, p_BE_B_cm);
  const SolutionSet& solutions = check.solutions;
  if (solutions.empty()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f cm", ReachExcess(model, p_BE_B_cm));
    check.status = IkStatus::kUnreachable;
    check.message = "target " + FormatPointCm(p_BE_B_cm) + " lies " + buf +
                    " beyond the arm's reach";
    return check;
  }
  double least = std::numeric_limits<double>::infinity();
  std::string least_what;
  for (const JointVector& q : solutions) {
    if (model.WithinLimits(q)) return check;
    double excess;
    std::string what = WorstViolation(model, q, &excess);
    if (excess < least) {
      least = excess;
      least_what = what;
    }
  }
  check.status = IkStatus::kJointLimit;
  check.message = "target " + FormatPointCm(p_BE_B_cm) + " needs " + least_what;
  return check;
}

}  // namespace mearm::kinematics
