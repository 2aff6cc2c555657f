#include "kinematics/forward_kinematics.h"

#include <cmath>


namespace mearm::kinematics {

namespace {

// Joint angle of DH row i (rad), the passive θ4 included.
double RowTheta(const ArmModel& model, const JointVector& q_rad, int i) {
  const double joint = i < 3 ? q_rad[i] : model.Theta4(q_rad);
  return joint + model.dh[i].theta_offset_rad;
}

// Local transform of DH row i: rotation columns and translation.
void RowTransform(const DhRow& row, double theta_rad, Eigen::Matrix3d* R, Eigen::Vector3d* t) {
  double ct, st, ca, sa;
  SinCos(theta_rad, &st, &ct);
  SinCos(row.alpha_rad, &sa, &ca);
  *R << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,    //
      0.0, sa, ca;
  *t << row.a_cm * ct, row.a_cm * st, row.d_cm;
}

}  // namespace

void ComputeChain(const ArmModel& model, const JointVector& q_rad, ChainGeometry* out) {
  Eigen::Matrix3d R_BF = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_BF_B = Eigen::Vector3d::Zero();
  out->p_BF_B_cm[0] = p_BF_B;
  out->z_F_B[0] = R_BF.col(2);
  for (int i = 0; i < 4; ++i) {
    Eigen::Matrix3d R_local;
    Eigen::Vector3d t_local;
    RowTransform(model.dh[i], RowTheta(model, q_rad, i), &R_local, &t_local);
    p_BF_B += R_BF * t_local;
    R_BF = R_BF * R_local;
    out->p_BF_B_cm[i + 1] = p_BF_B;
    out->z_F_B[i + 1] = R_BF.col(2);
  }
}

Eigen::Vector3d EndEffectorPosition(const ArmModel& model, const JointVector& q_rad) {
  Eigen::Vector3d p;
  PointJacobianEvaluator(model).Evaluate(q_rad, &p, nullptr);
  return p;
}

std::array<Eigen::Isometry3d, 5> FramePoses(const ArmModel& model, const JointVector& q_rad) {
  std::array<Eigen::Isometry3d, 5> poses;
  poses[0].setIdentity();
  for (int i = 0; i < 4; ++i) {
    Eigen::Matrix3d R_local;
    Eigen::Vector3d t_local;
    RowTransform(model.dh[i], RowTheta(model, q_rad, i), &R_local, &t_local);
    Eigen::Isometry3d X_local = Eigen::Isometry3d::Identity();
    X_local.linear() = R_local;
    X_local.translation() = t_local;
    poses[i + 1] = poses[i] * X_local;
  }
  return poses;
}

Eigen::Matrix3d PositionJacobian(const ChainGeometry& chain) {
  const Eigen::Vector3d& p_E = chain.p_BF_B_cm[4];
  Eigen::Vector3d col[4];
  for (int i = 0; i < 4; ++i) col[i] = chain.z_F_B[i].cross(p_E - chain.p_BF_B_cm[i]);
  Eigen::Matrix3d J;
  J.col(0) = col[0];
  J.col(1) = col[1] - col[3];
  J.col(2) = col[2] - col[3];
  return J;
}

Eigen::Matrix3d PositionJacobian(const ArmModel& model, const JointVector& q_rad) {
  Eigen::Vector3d p;
  Eigen::Matrix3d J;
  PointJacobianEvaluator(model).Evaluate(q_rad, &p, &J);
  return J;
}

PointJacobianEvaluator::PointJacobianEvaluator(const ArmModel& model)
    : model_(model), planar_(model.HasClosedForm()) {
  for (int i = 0; i < 4; ++i) SinCos(model.dh[i].alpha_rad, &sin_alpha_[i], &cos_alpha_[i]);
  const double psi4 = model.dh[1].theta_offset_rad + model.dh[2].theta_offset_rad +
                      model.dh[3].theta_offset_rad + model.theta4_offset_rad;
  double s4, c4;
  SinCos(psi4, &s4, &c4);
  wrist_r_cm_ = model.dh[3].a_cm * c4;
  wrist_z_cm_ = model.dh[3].a_cm * s4;
  for (int i = 0; i < 3; ++i) theta_offset_rad_[i] = model.dh[i].theta_offset_rad;
  a1_cm_ = model.dh[0].a_cm;
  a2_cm_ = model.dh[1].a_cm;
  a3_cm_ = model.dh[2].a_cm;
  d1_cm_ = model.dh[0].d_cm;
}

void PointJacobianEvaluator::EvaluateGeneral(const JointVector& q, Eigen::Vector3d* p,
                                             Eigen::Matrix3d* J) const {
  const auto& dh = model_.dh;
  // General DH chain with the α trigonometry precomputed.
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  Eigen::Vector3d origins[4], axes[4];
  for (int i = 0; i < 4; ++i) {
    origins[i] = o;
    axes[i] = R.col(2);
    double st, ct;
    SinCos(RowTheta(model_, q, i), &st, &ct);
    const double ca = cos_alpha_[i], sa = sin_alpha_[i];
    Eigen::Matrix3d R_local;
    R_local << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca;
    o += R * Eigen::Vector3d(dh[i].a_cm * ct, dh[i].a_cm * st, dh[i].d_cm);
    R = R * R_local;
  }
  *p = o;
  if (J) {
    Eigen::Vector3d col[4];
    for (int i = 0; i < 4; ++i) col[i] = axes[i].cross(o - origins[i]);
    J->col(0) = col[0];
    J->col(1) = col[1] - col[3];
    J->col(2) = col[2] - col[3];
  }
}

}  // namespace mearm::kinematics
