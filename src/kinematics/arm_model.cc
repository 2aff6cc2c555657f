#include "kinematics/arm_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mearm::kinematics {

namespace {

[[noreturn]] void Fail(const std::string& field, const std::string& what) {
  throw std::invalid_argument("arm model: " + field + " " + what);
}

void RequireFinite(const std::string& field, double v) {
  if (!std::isfinite(v)) Fail(field, "must be a finite number");
}

void RequireInterval(const std::string& field, const Interval& i) {
  RequireFinite(field + ".lo", i.lo);
  RequireFinite(field + ".hi", i.hi);
  if (!(i.lo < i.hi)) {
    std::ostringstream s;
    s << "is [" << i.lo << ", " << i.hi << "]: the lower bound must be below the upper";
    Fail(field, s.str());
  }
}

// A MeArm-class arm is tens of cm long; a link of metres is a typo (or cm given as mm).
constexpr double kMaxLinkCm = 100.0;

// DH a is a distance along x (>= 0 by convention); links 2..4 are the arm's
// segments and need a length.
void RequireLength(const std::string& field, double a_cm, bool zero_allowed) {
  const bool ok = a_cm <= kMaxLinkCm && (zero_allowed ? a_cm >= 0.0 : a_cm > 0.0);
  if (ok) return;
  std::ostringstream s;
  s << "is " << a_cm << " cm: must be in " << (zero_allowed ? "[0, " : "(0, ") << kMaxLinkCm
    << "] cm (a DH length is not negative, and a link needs a length)";
  Fail(field, s.str());
}

bool Near(double a, double b) { return std::abs(a - b) < 1e-12; }

}  // namespace

JointVector ArmModel::Clamp(const JointVector& q_rad) const {
  JointVector out;
  for (int i = 0; i < 3; ++i) {
    out[i] = std::min(std::max(q_rad[i], joint_limits_rad[i].lo), joint_limits_rad[i].hi);
  }
  return out;
}

bool ArmModel::HasClosedForm() const {
  return Near(dh[0].alpha_rad, kPi / 2) && Near(dh[1].alpha_rad, 0.0) &&
         Near(dh[2].alpha_rad, 0.0) && Near(dh[3].alpha_rad, 0.0) && Near(dh[1].d_cm, 0.0) &&
         Near(dh[2].d_cm, 0.0) && Near(dh[3].d_cm, 0.0) && dh[1].a_cm > 0 && dh[2].a_cm > 0;
}

void ArmModel::Validate() const {
  for (int i = 0; i < 4; ++i) {
    const std::string row = "dh[" + std::to_string(i) + "]";
    RequireFinite(row + ".a_cm", dh[i].a_cm);
    RequireLength(row + ".a_cm", dh[i].a_cm, /*zero_allowed=*/i == 0);
    RequireFinite(row + ".alpha_deg", dh[i].alpha_rad);
    RequireFinite(row + ".d_cm", dh[i].d_cm);
    if (std::abs(dh[i].d_cm) > kMaxLinkCm) {
      Fail(row + ".d_cm", "is " + std::to_string(dh[i].d_cm) + " cm: a MeArm-class arm's offsets lie within +-" +
                             std::to_string(static_cast<int>(kMaxLinkCm)) + " cm");
    }
    RequireFinite(row + ".theta_offset_deg", dh[i].theta_offset_rad);
  }
  RequireFinite("theta4_offset_deg", theta4_offset_rad);
  for (int i = 0; i < 3; ++i) {
    RequireInterval("joint_limits_deg.theta" + std::to_string(i + 1), joint_limits_rad[i]);
  }
  RequireInterval("workspace_box_cm.x", workspace.x_cm);
  RequireInterval("workspace_box_cm.y", workspace.y_cm);
  RequireInterval("workspace_box_cm.z", workspace.z_cm);
  for (int i = 0; i < 3; ++i) {
    RequireFinite("initial_pose_deg[" + std::to_string(i) + "]", initial_q_rad[i]);
  }
  if (!WithinLimits(initial_q_rad)) {
    std::ostringstream s;
    s << "(" << RadToDeg(initial_q_rad[0]) << ", " << RadToDeg(initial_q_rad[1]) << ", "
      << RadToDeg(initial_q_rad[2]) << ") deg lies outside joint_limits_deg: widen the limits "
      << "or move the pose";
    Fail("initial_pose_deg", s.str());
  }
}

void RequireStartPose(const ArmModel& model, const JointVector& q) {
  if (q.allFinite() && model.WithinLimits(q)) return;
  std::ostringstream s;
  s << "start pose (" << RadToDeg(q[0]) << ", " << RadToDeg(q[1]) << ", " << RadToDeg(q[2])
    << ") deg is not finite or outside the joint limits: start from a pose inside them";
  throw std::invalid_argument(s.str());
}

ArmModel PaperArm() {
  ArmModel m;
  m.dh[0] = {3.0, DegToRad(90.0), 17.5, 0.0};
  m.dh[1] = {22.3, 0.0, 0.0, 0.0};
  m.dh[2] = {31.5, 0.0, 0.0, 0.0};
  m.dh[3] = {14.0, 0.0, 0.0, 0.0};
  m.theta4_offset_rad = 0.0;
  m.joint_limits_rad = {Interval{DegToRad(20.0), DegToRad(160.0)},
                        Interval{DegToRad(30.0), DegToRad(150.0)},
                        Interval{DegToRad(-160.0), DegToRad(-20.0)}};
  m.workspace = WorkspaceBox{};
  m.initial_q_rad = JointVector(DegToRad(120.0), DegToRad(93.0), DegToRad(-132.0));
  return m;
}

}  // namespace mearm::kinematics
