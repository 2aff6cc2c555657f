#include "kinematics/iterative_ik.h"

#include <cmath>
#include <cstdio>

#include "kinematics/forward_kinematics.h"
#include "kinematics/pseudo_inverse.h"
#include "kinematics/target_check.h"

namespace mearm::kinematics {

namespace {

Eigen::Vector3d Invert(const IkOptions& o, const Eigen::Matrix3d& J, const Eigen::Vector3d& ds) {
  return o.solver == IkSolverKind::kDls ? SolveDamped3(J, ds, o.dls_damping)
                                        : SolvePseudoInverse3(J, ds, o.sv_cutoff);
}

// One limited step: joints that would leave their interval are pinned to the
// bound and the remaining ones re-solved for what is left of Δs.
JointVector LimitedStep(const ArmModel& model, const IkOptions& o, const Eigen::Matrix3d& J,
                        const JointVector& q, const Eigen::Vector3d& ds, bool* limited) {
  Eigen::Matrix3d J_free = J;
  Eigen::Vector3d ds_left = ds;
  JointVector dq = Invert(o, J_free, ds_left);
  bool pinned[3] = {false, false, false};
  *limited = false;
  for (int pass = 0; pass < 3; ++pass) {
    bool any = false;
    for (int i = 0; i < 3; ++i) {
      if (pinned[i]) continue;
      const Interval& lim = model.joint_limits_rad[i];
      const double next = q[i] + dq[i];
      if (next < lim.lo || next > lim.hi) {
        const double to_bound = (next < lim.lo ? lim.lo : lim.hi) - q[i];
        ds_left -= J.col(i) * to_bound;
        J_free.col(i).setZero();
        pinned[i] = true;
        any = true;
        dq[i] = to_bound;
      }
    }
    if (!any) break;
    *limited = true;
    const JointVector dq_free = Invert(o, J_free, ds_left);
    for (int i = 0; i < 3; ++i) {
      if (!pinned[i]) dq[i] = dq_free[i];
    }
  }
  return model.Clamp(q + dq);
}

}  // namespace

void SolveIterative(const ArmModel& model, const Eigen::Vector3d& p_target, const JointVector& q0,
                    const IkOptions& o, IkResult* out) {
  RequireStartPose(model, q0);
  out->path_rad.clear();
  out->message.clear();
  out->q_rad = q0;
  out->iterations = 0;
  if (o.record_path) out->path_rad.push_back(q0);

  const PointJacobianEvaluator fk(model);
  Eigen::Vector3d s;
  Eigen::Matrix3d J;
  fk.Evaluate(q0, &s, &J);
  Eigen::Vector3d e = p_target - s;
  double err = e.norm();
  out->initial_error_cm = out->final_error_cm = std::isfinite(err) ? err : 0.0;

  const TargetCheck check = CheckTarget(model, p_target);
  if (!check.ok()) {
    out->status = check.status;
    out->message = check.message;
    return;
  }

  // Squared norms in the loop: no square root on the iteration's critical path.
  const bool dls = o.solver == IkSolverKind::kDls;
  const bool clamp_step = std::isfinite(o.max_step_cm);
  const double tol2 = o.tolerance_cm * o.tolerance_cm;
  constexpr double kProgress2 = (1.0 - 1e-3) * (1.0 - 1e-3);  // 0.1% per stall window
  JointVector q = q0;
  Eigen::Vector3d e_prev = e;
  double err2 = e.squaredNorm();
  double best_err2 = err2;
  int best_iter = 0;
  bool limited_since_best = false;
  out->status = IkStatus::kIterationCap;
  for (int it = 1; err2 >= tol2; ++it) {
    if (it > o.max_iterations) {
      out->status = IkStatus::kIterationCap;
      char buf[128];
      std::snprintf(buf, sizeof buf, "no convergence in %d iterations (|e| = %.4f cm)",
                    o.max_iterations, std::sqrt(err2));
      out->message = buf;
      break;
    }
    Eigen::Vector3d ds = o.kp * e + o.kd * (e - e_prev);
    if (clamp_step) {
      const double ds_norm = ds.norm();
      if (ds_norm > o.max_step_cm) ds *= o.max_step_cm / ds_norm;
    }
    const JointVector dq = dls ? SolveDamped3(J, ds, o.dls_damping) : SolvePseudoInverse3(J, ds, o.sv_cutoff);
    const JointVector q_next = q + dq;
    if (model.WithinLimits(q_next)) {
      q = q_next;
    } else {
      bool limited = false;
      q = LimitedStep(model, o, J, q, ds, &limited);
      limited_since_best |= limited;
    }
    fk.Evaluate(q, &s, &J);
    e_prev = e;
    e = p_target - s;
    err2 = e.squaredNorm();
    out->iterations = it;
    if (o.record_path) out->path_rad.push_back(q);
    if (err2 < best_err2 * kProgress2) {
      best_err2 = err2;
      best_iter = it;
      limited_since_best = false;
    } else if (it - best_iter >= o.stall_iterations) {
      out->status = limited_since_best ? IkStatus::kJointLimit : IkStatus::kUnreachable;
      char buf[160];
      std::snprintf(buf, sizeof buf, "stalled at |e| = %.3f cm after %d iterations%s", std::sqrt(err2), it,
                    limited_since_best ? ", held by a joint limit" : ", no joint motion reduces it");
      out->message = buf;
      break;
    }
  }
  if (err2 < tol2) out->status = IkStatus::kConverged;
  out->q_rad = q;
  out->final_error_cm = std::sqrt(err2);
}

IkResult SolvePdPij(const ArmModel& model, const Eigen::Vector3d& p_target,
                    const JointVector& q0, const IkOptions& options) {
  IkOptions o = options;
  o.solver = IkSolverKind::kPdPij;
  IkResult r;
  r.path_rad.reserve(128);
  SolveIterative(model, p_target, q0, o, &r);
  return r;
}

IkResult SolveDls(const ArmModel& model, const Eigen::Vector3d& p_target, const JointVector& q0,
                  const IkOptions& options) {
  IkOptions o = options;
  o.solver = IkSolverKind::kDls;
  IkResult r;
  r.path_rad.reserve(128);
  SolveIterative(model, p_target, q0, o, &r);
  return r;
}

}  // namespace mearm::kinematics
