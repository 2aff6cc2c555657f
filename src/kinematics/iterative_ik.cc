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

// The planar class's iterate, in scalars: the joint angles and the sin/cos
// of φ1, φ2 and φ2 + φ3 (carried from one iterate to the next by angle
// addition), and e = target − s.
struct PlanarIterate {
  double q0, q1, q2;
  double s1, c1, s2, c2, s23, c23;
  double ex, ey, ez;
};

#define MEARM_INLINE [[gnu::always_inline]] inline

// e at the iterate's angles; returns |e|².
MEARM_INLINE double PlanarError(const PointJacobianEvaluator::Planar& g, const Eigen::Vector3d& t, PlanarIterate* it,
                                double* r) {
  *r = g.a1_cm + g.a2_cm * it->c2 + g.a3_cm * it->c23 + g.wrist_r_cm;
  it->ex = t.x() - *r * it->c1;
  it->ey = t.y() - *r * it->s1;
  it->ez = t.z() - (g.d1_cm + g.a2_cm * it->s2 + g.a3_cm * it->s23 + g.wrist_z_cm);
  return it->ex * it->ex + it->ey * it->ey + it->ez * it->ez;
}

// The PD step Δs = Kp·e + Kd·(e − e_prev), clamped to max_step_cm when finite.
MEARM_INLINE void PdStep(const IkOptions& o, bool clamp, const PlanarIterate& it, double px, double py, double pz,
                         double ds[3]) {
  ds[0] = o.kp * it.ex + o.kd * (it.ex - px);
  ds[1] = o.kp * it.ey + o.kd * (it.ey - py);
  ds[2] = o.kp * it.ez + o.kd * (it.ez - pz);
  if (!clamp) return;
  const double n = std::sqrt(ds[0] * ds[0] + ds[1] * ds[1] + ds[2] * ds[2]);
  if (n > o.max_step_cm) {
    const double k = o.max_step_cm / n;
    ds[0] *= k, ds[1] *= k, ds[2] *= k;
  }
}

// J⁺Δs: J is block-diagonal in the arm frame (tangential, radial, up),
// J = R_z(φ1) · diag(r, B) with B the 2×2 planar Jacobian, so its singular
// values are |r| and those of B, and J⁺Δs = (Δs_tan / r, B⁻¹ (Δs_rad, Δs_z))
// exactly whenever every singular value exceeds the cutoff (Sylvester's
// criterion on BᵀB − c²I); otherwise the general SVD.
MEARM_INLINE void PlanarSolve(const PointJacobianEvaluator::Planar& g, const IkOptions& o, const PlanarIterate& it,
                              double r, const double ds[3], double dq[3], Eigen::Matrix3d* J_full) {
  const double cut2 = o.sv_cutoff * o.sv_cutoff;
  const double dr3 = -g.a3_cm * it.s23, dr2 = -g.a2_cm * it.s2 + dr3;
  const double dz3 = g.a3_cm * it.c23, dz2 = g.a2_cm * it.c2 + dz3;
  const double g11 = dr2 * dr2 + dz2 * dz2 - cut2, g22 = dr3 * dr3 + dz3 * dz3 - cut2;
  const double g12 = dr2 * dr3 + dz2 * dz3;
  *J_full << -r * it.s1, dr2 * it.c1, dr3 * it.c1, r * it.c1, dr2 * it.s1, dr3 * it.s1, 0.0, dz2, dz3;
  if (r * r > cut2 && g11 > 0.0 && g11 * g22 - g12 * g12 > 0.0) [[likely]] {
    const double ds_tan = it.c1 * ds[1] - it.s1 * ds[0], ds_rad = it.c1 * ds[0] + it.s1 * ds[1];
    const double inv_det = 1.0 / (dr2 * dz3 - dr3 * dz2);
    dq[0] = ds_tan / r;
    dq[1] = (dz3 * ds_rad - dr3 * ds[2]) * inv_det;
    dq[2] = (dr2 * ds[2] - dz2 * ds_rad) * inv_det;
  } else {
    const JointVector v = SolveTruncatedSvd3(*J_full, Eigen::Vector3d(ds[0], ds[1], ds[2]), o.sv_cutoff);
    dq[0] = v[0], dq[1] = v[1], dq[2] = v[2];
  }
}

// Moves the iterate's sin/cos by the joints' steps (angle addition, or
// recomputed for a step beyond the small-angle range).
MEARM_INLINE void AdvanceTrig(double d1, double d2, double d23, double off1, double off2, double off23,
                              PlanarIterate* it) {
  if (std::abs(d1) <= kSmallAngleMaxRad && std::abs(d2) <= kSmallAngleMaxRad && std::abs(d23) <= kSmallAngleMaxRad)
      [[likely]] {
    // (φ1, φ2) in one register pair, φ2 + φ3 in the other.
    Double2 sd, cd, sd23, cd23;
    SinCosSmall2(Double2{d1, d2}, &sd, &cd);
    SinCosSmall2(Double2{d23, d23}, &sd23, &cd23);
    const Double2 s0{it->s1, it->s2}, c0{it->c1, it->c2};
    const Double2 sn = s0 * cd + c0 * sd, cn = c0 * cd - s0 * sd;
    it->s1 = sn[0], it->s2 = sn[1], it->c1 = cn[0], it->c2 = cn[1];
    const double s23_0 = it->s23;
    it->s23 = s23_0 * cd23[0] + it->c23 * sd23[0];
    it->c23 = it->c23 * cd23[0] - s23_0 * sd23[0];
  } else {
    RotateTrig(d1, it->q0 + off1, &it->s1, &it->c1);
    RotateTrig(d2, it->q1 + off2, &it->s2, &it->c2);
    RotateTrig(d23, it->q1 + it->q2 + off23, &it->s23, &it->c23);
  }
}

// PD-PIJ on the closed-form (planar) class, in scalars (PlanarSolve says why
// J⁺ is closed-form there).
double PlanarPdPijLoop(const ArmModel& model, const PointJacobianEvaluator& fk,
                       const Eigen::Vector3d& p_target, const IkOptions& o, IkResult* out) {
  const PointJacobianEvaluator::Planar g = fk.planar_geometry();
  const double off1 = model.dh[0].theta_offset_rad, off2 = model.dh[1].theta_offset_rad;
  const double off23 = off2 + model.dh[2].theta_offset_rad;
  const bool clamp_step = std::isfinite(o.max_step_cm);
  const double max_step_rad = DegToRad(o.max_joint_step_deg);
  const auto& lim = model.joint_limits_rad;
  PlanarIterate it{out->q_rad[0], out->q_rad[1], out->q_rad[2], 0, 0, 0, 0, 0, 0, 0, 0, 0};
  SinCos(it.q0 + off1, &it.s1, &it.c1);
  SinCos(it.q1 + off2, &it.s2, &it.c2);
  SinCos(it.q1 + it.q2 + off23, &it.s23, &it.c23);
  double r;
  double err2 = PlanarError(g, p_target, &it, &r);
  double px = it.ex, py = it.ey, pz = it.ez;  // e of the previous iterate
  StopRule rule(o, err2);
  for (int k = 1; !rule.Converged(err2); ++k) {
    if (rule.CapReached(k, err2, out)) break;
    double ds[3], dq[3];
    Eigen::Matrix3d J;
    PdStep(o, clamp_step, it, px, py, pz, ds);
    PlanarSolve(g, o, it, r, ds, dq, &J);
    const double largest = std::max({std::abs(dq[0]), std::abs(dq[1]), std::abs(dq[2])});
    if (largest > max_step_rad) [[unlikely]] {
      const double f = max_step_rad / largest;
      dq[0] *= f, dq[1] *= f, dq[2] *= f;
    }
    double n0 = it.q0 + dq[0], n1 = it.q1 + dq[1], n2 = it.q2 + dq[2];
    bool limited = false;
    if (!(lim[0].Contains(n0) && lim[1].Contains(n1) && lim[2].Contains(n2))) [[unlikely]] {
      const JointVector qn =
          LimitedStep(model, o, J, JointVector(it.q0, it.q1, it.q2), Eigen::Vector3d(ds[0], ds[1], ds[2]), &limited);
      n0 = qn[0], n1 = qn[1], n2 = qn[2];
    }
    const double d1 = n0 - it.q0, d2 = n1 - it.q1, d23 = d2 + (n2 - it.q2);
    it.q0 = n0, it.q1 = n1, it.q2 = n2;
    AdvanceTrig(d1, d2, d23, off1, off2, off23, &it);
    px = it.ex, py = it.ey, pz = it.ez;
    err2 = PlanarError(g, p_target, &it, &r);
    out->iterations = k;
    if (o.record_path) out->path_rad.emplace_back(it.q0, it.q1, it.q2);
    if (rule.Stalled(k, err2, limited, out)) break;
  }
  out->q_rad = JointVector(it.q0, it.q1, it.q2);
  return err2;
}

#undef MEARM_INLINE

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
