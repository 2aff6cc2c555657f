#include "kinematics/analytic_ik.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "kinematics/forward_kinematics.h"
#include "kinematics/target_check.h"

namespace mearm::kinematics {

namespace {

struct PlaneGeometry {
  double a1, a2, a3, d1;
  double wrist_r, wrist_z;  // constant offset of link 4 in the arm plane
};

PlaneGeometry Plane(const ArmModel& m) {
  if (!m.HasClosedForm()) {
    throw std::invalid_argument(
        "analytic IK: the arm model is outside the closed-form class (needs alpha = 90, 0, 0, 0 "
        "deg and d2 = d3 = d4 = 0): use --solver pdpij or dls");
  }
  // Link 4 keeps the constant plane angle ψ4 = Σ offsets + theta4_offset.
  const double psi4 = m.dh[1].theta_offset_rad + m.dh[2].theta_offset_rad +
                      m.dh[3].theta_offset_rad + m.theta4_offset_rad;
  return {m.dh[0].a_cm, m.dh[1].a_cm, m.dh[2].a_cm, m.dh[0].d_cm,
          m.dh[3].a_cm * std::cos(psi4), m.dh[3].a_cm * std::sin(psi4)};
}

// Wraps an angle in (−3π, 3π) by a multiple of 2π into [lo, hi] when
// possible, else into (−π, π].
double WrapInto(double angle, const Interval& limit) {
  double a = angle;
  if (a > kPi) a -= 2.0 * kPi;
  if (a > kPi) a -= 2.0 * kPi;
  if (a <= -kPi) a += 2.0 * kPi;
  if (a <= -kPi) a += 2.0 * kPi;
  if (limit.Contains(a)) return a;
  if (limit.Contains(a + 2.0 * kPi)) return a + 2.0 * kPi;
  if (limit.Contains(a - 2.0 * kPi)) return a - 2.0 * kPi;
  return a;
}

// Planar wrist-centre coordinates for one base branch (sign = ±1).
void WristPoint(const PlaneGeometry& g, const Eigen::Vector3d& p, double sign, double* r_w,
                double* z_w) {
  const double rho = std::hypot(p.x(), p.y());
  *r_w = sign * rho - g.a1 - g.wrist_r;
  *z_w = p.z() - g.d1 - g.wrist_z;
}

}  // namespace

double ReachExcess(const ArmModel& model, const Eigen::Vector3d& p_BE_B_cm) {
  const PlaneGeometry g = Plane(model);
  const double outer = g.a2 + g.a3, inner = std::abs(g.a2 - g.a3);
  double best = std::numeric_limits<double>::infinity();
  for (double sign : {1.0, -1.0}) {
    double r_w, z_w;
    WristPoint(g, p_BE_B_cm, sign, &r_w, &z_w);
    const double dist = std::hypot(r_w, z_w);
    best = std::min(best, std::max(dist - outer, inner - dist));
  }
  return best;
}

SolutionSet ClosedFormSolutions(const ArmModel& model, const Eigen::Vector3d& p_BE_B_cm) {
  const PlaneGeometry g = Plane(model);
  SolutionSet out;
  if (!p_BE_B_cm.allFinite()) return out;
  const double base = std::atan2(p_BE_B_cm.y(), p_BE_B_cm.x());
  for (double sign : {1.0, -1.0}) {
    double r_w, z_w;
    WristPoint(g, p_BE_B_cm, sign, &r_w, &z_w);
    double c3 = (r_w * r_w + z_w * z_w - g.a2 * g.a2 - g.a3 * g.a3) / (2.0 * g.a2 * g.a3);
    if (std::abs(c3) > 1.0 + 1e-12) continue;
    c3 = std::clamp(c3, -1.0, 1.0);
    const double phi1 = sign > 0 ? base : base + kPi;
    const double acos_c3 = std::acos(c3), s3 = std::sqrt(std::max(0.0, 1.0 - c3 * c3));
    const double to_wrist = std::atan2(z_w, r_w);
    for (double elbow : {-1.0, 1.0}) {
      const double phi3 = elbow * acos_c3;
      const double phi2 = to_wrist - std::atan2(g.a3 * elbow * s3, g.a2 + g.a3 * c3);
      JointVector q(phi1 - model.dh[0].theta_offset_rad, phi2 - model.dh[1].theta_offset_rad,
                    phi3 - model.dh[2].theta_offset_rad);
      for (int i = 0; i < 3; ++i) q[i] = WrapInto(q[i], model.joint_limits_rad[i]);
      out.push_back(q);
      if (c3 == 1.0 || c3 == -1.0) break;  // both elbows coincide
    }
  }
  return out;
}

IkResult SolveAnalytic(const ArmModel& model, const Eigen::Vector3d& p_BE_B_cm,
                       const JointVector& q_start_rad, const IkOptions& options) {
  IkResult result;
  result.q_rad = q_start_rad;
  const PointJacobianEvaluator fk(model);
  Eigen::Vector3d s;
  fk.Evaluate(q_start_rad, &s, nullptr);
  result.initial_error_cm = (p_BE_B_cm - s).norm();
  if (options.record_path) result.path_rad.push_back(q_start_rad);
  const TargetCheck check = CheckTarget(model, p_BE_B_cm);
  if (!check.ok()) {
    result.status = check.status;
    result.message = check.message;
    result.final_error_cm = result.initial_error_cm;
    return result;
  }
  double best = std::numeric_limits<double>::infinity();
  for (const JointVector& q : check.solutions) {
    if (!model.WithinLimits(q)) continue;
    const double d = (q - q_start_rad).squaredNorm();
    if (d < best) {
      best = d;
      result.q_rad = q;
    }
  }
  result.iterations = 1;
  if (options.record_path) result.path_rad.push_back(result.q_rad);
  fk.Evaluate(result.q_rad, &s, nullptr);
  result.final_error_cm = (p_BE_B_cm - s).norm();
  result.status = IkStatus::kConverged;
  return result;
}

}  // namespace mearm::kinematics
