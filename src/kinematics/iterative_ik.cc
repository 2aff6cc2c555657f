#include "kinematics/iterative_ik.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "kinematics/fast_trig.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/pseudo_inverse.h"
#include "kinematics/target_check.h"

namespace mearm::kinematics {

namespace {

Eigen::Vector3d Invert(const IkOptions& o, const Eigen::Matrix3d& J, const Eigen::Vector3d& ds) {
  return o.solver == IkSolverKind::kDls ? SolveDamped3(J, ds, o.dls_damping)
                                        : SolvePseudoInverse3(J, ds, o.sv_cutoff);
}

// Shortens dq so that no joint moves more than max_rad, direction kept.
JointVector ShortenStep(const JointVector& dq, double max_rad) {
  const double largest = dq.cwiseAbs().maxCoeff();
  return largest > max_rad ? JointVector(dq * (max_rad / largest)) : dq;
}

// One limited step: joints that would leave their interval are pinned to the
// bound and the remaining ones re-solved for what is left of Δs.
JointVector LimitedStep(const ArmModel& model, const IkOptions& o, const Eigen::Matrix3d& J,
                        const JointVector& q, const Eigen::Vector3d& ds, bool* limited) {
  Eigen::Matrix3d J_free = J;
  Eigen::Vector3d ds_left = ds;
  JointVector dq = ShortenStep(Invert(o, J_free, ds_left), DegToRad(o.max_joint_step_deg));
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
  return model.Clamp(q + ShortenStep(dq, DegToRad(o.max_joint_step_deg)));
}

// The stop rule shared by both loops, on squared errors (no square root on
// the iteration's path): converged below the tolerance; iteration cap; or a
// stall, |e| not 0.1% lower within stall_iterations, reported as a joint
// limit when a limit was active since the last progress, else unreachable.
class StopRule {
 public:
  StopRule(const IkOptions& o, double err2)
      : o_(o), tol2_(o.tolerance_cm * o.tolerance_cm), best_err2_(err2) {}

  bool Converged(double err2) const { return err2 < tol2_; }

  // Before step `it`: true (and status set) when the cap is reached.
  bool CapReached(int it, double err2, IkResult* out) const {
    if (it <= o_.max_iterations) return false;
    out->status = IkStatus::kIterationCap;
    char buf[128];
    std::snprintf(buf, sizeof buf, "no convergence in %d iterations (|e| = %.4f cm)", o_.max_iterations,
                  std::sqrt(err2));
    out->message = buf;
    return true;
  }

  // After step `it` reached err2: true (and status set) when stalled.
  bool Stalled(int it, double err2, bool limited, IkResult* out) {
    constexpr double kProgress2 = (1.0 - 1e-3) * (1.0 - 1e-3);
    limited_since_best_ |= limited;
    if (err2 < best_err2_ * kProgress2) {
      best_err2_ = err2;
      best_iter_ = it;
      limited_since_best_ = false;
      return false;
    }
    if (it - best_iter_ < o_.stall_iterations) return false;
    out->status = limited_since_best_ ? IkStatus::kJointLimit : IkStatus::kUnreachable;
    char buf[160];
    std::snprintf(buf, sizeof buf, "stalled at |e| = %.3f cm after %d iterations%s", std::sqrt(err2), it,
                  limited_since_best_ ? ", held by a joint limit" : ", no joint motion reduces it");
    out->message = buf;
    return true;
  }

 private:
  const IkOptions& o_;
  double tol2_;
  double best_err2_;
  int best_iter_ = 0;
  bool limited_since_best_ = false;
};

// Any model, PD-PIJ or DLS, in Eigen fixed-size types.
double GenericLoop(const ArmModel& model, const PointJacobianEvaluator& fk, const Eigen::Vector3d& p_target,
                   const IkOptions& o, IkResult* out) {
  JointVector q = out->q_rad;
  Eigen::Vector3d s;
  Eigen::Matrix3d J;
  fk.Evaluate(q, &s, &J);
  Eigen::Vector3d e = p_target - s, e_prev = e;
  double err2 = e.squaredNorm();
  StopRule rule(o, err2);
  const bool clamp_step = std::isfinite(o.max_step_cm);
  const double max_step_rad = DegToRad(o.max_joint_step_deg);
  for (int it = 1; !rule.Converged(err2); ++it) {
    if (rule.CapReached(it, err2, out)) break;
    Eigen::Vector3d ds = o.kp * e + o.kd * (e - e_prev);
    if (clamp_step && ds.norm() > o.max_step_cm) ds *= o.max_step_cm / ds.norm();
    JointVector q_next = q + ShortenStep(Invert(o, J, ds), max_step_rad);
    bool limited = false;
    if (!model.WithinLimits(q_next)) q_next = LimitedStep(model, o, J, q, ds, &limited);
    q = q_next;
    fk.Evaluate(q, &s, &J);
    e_prev = e;
    e = p_target - s;
    err2 = e.squaredNorm();
    out->iterations = it;
    if (o.record_path) out->path_rad.push_back(q);
    if (rule.Stalled(it, err2, limited, out)) break;
  }
  out->q_rad = q;
  return err2;
}

// Moves (sin, cos) of an angle by d by angle addition; a step beyond the
// small-angle range is recomputed from the new angle.
inline void RotateTrig(double d, double new_angle_rad, double* s, double* c) {
  if (std::abs(d) <= kSmallAngleMaxRad) [[likely]] {
    double sd, cd;
    SinCosSmall(d, &sd, &cd);
    const double s0 = *s, c0 = *c;
    *s = s0 * cd + c0 * sd;
    *c = c0 * cd - s0 * sd;
  } else {
    SinCos(new_angle_rad, s, c);
  }
}

// PD-PIJ on the closed-form (planar) class, in scalars. J is block-diagonal
// in the arm frame (tangential, radial, up): J = R_z(φ1) · diag(r, B) with B
// the 2×2 planar Jacobian, so its singular values are |r| and those of B,
// and J⁺Δs = (Δs_tan / r, B⁻¹ (Δs_rad, Δs_z)) exactly whenever every singular
// value exceeds the cutoff (checked by Sylvester's criterion on BᵀB − c²I);
// otherwise the step goes through the general SVD. The sin/cos of φ1, φ2 and
// φ2 + φ3 are carried from one iterate to the next by angle addition.
double PlanarPdPijLoop(const ArmModel& model, const PointJacobianEvaluator& fk,
                       const Eigen::Vector3d& p_target, const IkOptions& o, IkResult* out) {
  const PointJacobianEvaluator::Planar g = fk.planar_geometry();
  const double kp = o.kp, kd = o.kd, cut2 = o.sv_cutoff * o.sv_cutoff;
  const double off1 = model.dh[0].theta_offset_rad, off2 = model.dh[1].theta_offset_rad;
  const double off23 = off2 + model.dh[2].theta_offset_rad;
  const double tx = p_target.x(), ty = p_target.y(), tz = p_target.z();
  const bool clamp_step = std::isfinite(o.max_step_cm);
  const double max_step_rad = DegToRad(o.max_joint_step_deg);
  const auto& lim = model.joint_limits_rad;
  double q0 = out->q_rad[0], q1 = out->q_rad[1], q2 = out->q_rad[2];
  double s1, c1, s2, c2, s23, c23;
  SinCos(q0 + off1, &s1, &c1);
  SinCos(q1 + off2, &s2, &c2);
  SinCos(q1 + q2 + off23, &s23, &c23);

  double r, ex, ey, ez;
  const auto evaluate = [&] {
    r = g.a1_cm + g.a2_cm * c2 + g.a3_cm * c23 + g.wrist_r_cm;
    ex = tx - r * c1;
    ey = ty - r * s1;
    ez = tz - (g.d1_cm + g.a2_cm * s2 + g.a3_cm * s23 + g.wrist_z_cm);
    return ex * ex + ey * ey + ez * ez;
  };
  double err2 = evaluate();
  double px = ex, py = ey, pz = ez;  // e of the previous iterate
  StopRule rule(o, err2);
  for (int it = 1; !rule.Converged(err2); ++it) {
    if (rule.CapReached(it, err2, out)) break;
    double dsx = kp * ex + kd * (ex - px), dsy = kp * ey + kd * (ey - py), dsz = kp * ez + kd * (ez - pz);
    if (clamp_step) {
      const double n = std::sqrt(dsx * dsx + dsy * dsy + dsz * dsz);
      if (n > o.max_step_cm) {
        const double k = o.max_step_cm / n;
        dsx *= k, dsy *= k, dsz *= k;
      }
    }
    const double dr3 = -g.a3_cm * s23, dr2 = -g.a2_cm * s2 + dr3;
    const double dz3 = g.a3_cm * c23, dz2 = g.a2_cm * c2 + dz3;
    const double g11 = dr2 * dr2 + dz2 * dz2 - cut2, g22 = dr3 * dr3 + dz3 * dz3 - cut2;
    const double g12 = dr2 * dr3 + dz2 * dz3;
    const auto full_jacobian = [&] {
      Eigen::Matrix3d J;
      J << -r * s1, dr2 * c1, dr3 * c1, r * c1, dr2 * s1, dr3 * s1, 0.0, dz2, dz3;
      return J;
    };
    // Joint angles live in scalars: no store/reload on the iteration's chain.
    double dq0, dq1, dq2;
    if (r * r > cut2 && g11 > 0.0 && g11 * g22 - g12 * g12 > 0.0) [[likely]] {
      const double ds_tan = c1 * dsy - s1 * dsx, ds_rad = c1 * dsx + s1 * dsy;
      const double inv_det = 1.0 / (dr2 * dz3 - dr3 * dz2);
      dq0 = ds_tan / r;
      dq1 = (dz3 * ds_rad - dr3 * dsz) * inv_det;
      dq2 = (dr2 * dsz - dz2 * ds_rad) * inv_det;
    } else {
      const JointVector dq = SolveTruncatedSvd3(full_jacobian(), Eigen::Vector3d(dsx, dsy, dsz), o.sv_cutoff);
      dq0 = dq[0], dq1 = dq[1], dq2 = dq[2];
    }
    const double largest = std::max({std::abs(dq0), std::abs(dq1), std::abs(dq2)});
    if (largest > max_step_rad) [[unlikely]] {
      const double k = max_step_rad / largest;
      dq0 *= k, dq1 *= k, dq2 *= k;
    }
    double n0 = q0 + dq0, n1 = q1 + dq1, n2 = q2 + dq2;
    bool limited = false;
    if (!(lim[0].Contains(n0) && lim[1].Contains(n1) && lim[2].Contains(n2))) [[unlikely]] {
      const JointVector qn = LimitedStep(model, o, full_jacobian(), JointVector(q0, q1, q2),
                                         Eigen::Vector3d(dsx, dsy, dsz), &limited);
      n0 = qn[0], n1 = qn[1], n2 = qn[2];
    }
    const double d1 = n0 - q0, d2 = n1 - q1, d23 = d2 + (n2 - q2);
    q0 = n0, q1 = n1, q2 = n2;
    if (std::abs(d1) <= kSmallAngleMaxRad && std::abs(d2) <= kSmallAngleMaxRad &&
        std::abs(d23) <= kSmallAngleMaxRad) [[likely]] {
      // (φ1, φ2) in one register pair, φ2 + φ3 in the other.
      Double2 sd, cd, sd23, cd23;
      SinCosSmall2(Double2{d1, d2}, &sd, &cd);
      SinCosSmall2(Double2{d23, d23}, &sd23, &cd23);
      const Double2 s0{s1, s2}, c0{c1, c2};
      const Double2 sn = s0 * cd + c0 * sd, cn = c0 * cd - s0 * sd;
      s1 = sn[0], s2 = sn[1], c1 = cn[0], c2 = cn[1];
      const double s23_0 = s23;
      s23 = s23_0 * cd23[0] + c23 * sd23[0];
      c23 = c23 * cd23[0] - s23_0 * sd23[0];
    } else {
      RotateTrig(d1, q0 + off1, &s1, &c1);
      RotateTrig(d2, q1 + off2, &s2, &c2);
      RotateTrig(d23, q1 + q2 + off23, &s23, &c23);
    }
    px = ex, py = ey, pz = ez;
    err2 = evaluate();
    out->iterations = it;
    if (o.record_path) out->path_rad.emplace_back(q0, q1, q2);
    if (rule.Stalled(it, err2, limited, out)) break;
  }
  out->q_rad = JointVector(q0, q1, q2);
  return err2;
}

}  // namespace

void SolveIterative(const ArmModel& model, const Eigen::Vector3d& p_target, const JointVector& q0,
                    const IkOptions& o, IkResult* out) {
  RequireStartPose(model, q0);
  out->path_rad.clear();
  out->message.clear();
  out->q_rad = q0;
  out->iterations = 0;
  out->status = IkStatus::kIterationCap;
  if (o.record_path) out->path_rad.push_back(q0);

  const PointJacobianEvaluator fk(model);
  Eigen::Vector3d s;
  fk.Evaluate(q0, &s, nullptr);
  const double err0 = (p_target - s).norm();
  out->initial_error_cm = out->final_error_cm = std::isfinite(err0) ? err0 : 0.0;

  const TargetCheck check = CheckTarget(model, p_target);
  if (!check.ok()) {
    out->status = check.status;
    out->message = check.message;
    return;
  }
  const double err2 = fk.planar() && o.solver == IkSolverKind::kPdPij
                          ? PlanarPdPijLoop(model, fk, p_target, o, out)
                          : GenericLoop(model, fk, p_target, o, out);
  if (err2 < o.tolerance_cm * o.tolerance_cm) {
    out->status = IkStatus::kConverged;
    out->message.clear();
  }
  out->final_error_cm = std::sqrt(err2);
}

namespace {

IkResult SolveWith(IkSolverKind kind, const ArmModel& model, const Eigen::Vector3d& p_target,
                   const JointVector& q0, const IkOptions& options) {
  IkOptions o = options;
  o.solver = kind;
  IkResult r;
  r.path_rad.reserve(128);
  SolveIterative(model, p_target, q0, o, &r);
  return r;
}

}  // namespace

IkResult SolvePdPij(const ArmModel& model, const Eigen::Vector3d& p_target,
                    const JointVector& q0, const IkOptions& options) {
  return SolveWith(IkSolverKind::kPdPij, model, p_target, q0, options);
}

IkResult SolveDls(const ArmModel& model, const Eigen::Vector3d& p_target, const JointVector& q0,
                  const IkOptions& options) {
  return SolveWith(IkSolverKind::kDls, model, p_target, q0, options);
}

}  // namespace mearm::kinematics
