#include <gtest/gtest.h>

#include "kinematics/forward_kinematics.h"
#include "kinematics/iterative_ik.h"
#include "paper_targets.h"

namespace mearm::kinematics {
namespace {

TEST(Dls, ConvergesOnPaperTargets) {
  const ArmModel m = PaperArm();
  for (const auto& t : mearm::testing::PaperObjects()) {
    const IkResult r = SolveDls(m, t.p(), m.initial_q_rad, {});
    ASSERT_EQ(r.status, IkStatus::kConverged) << t.name << ": " << r.message;
    EXPECT_LT((EndEffectorPosition(m, r.q_rad) - t.p()).norm(), IkOptions{}.tolerance_cm);
    EXPECT_LT(r.iterations, 90);
  }
}

TEST(Dls, StepStaysBoundedNearASingularity) {
  // Nearly stretched (θ3 = −0.5°), pulled inward along the arm, the singular
  // direction: the pseudoinverse step blows up as 1/σ, the damped one stays small.
  ArmModel m = PaperArm();
  m.joint_limits_rad = {Interval{-kPi, kPi}, Interval{-kPi, kPi}, Interval{-kPi, kPi}};
  const JointVector q0(DegToRad(90), DegToRad(40), DegToRad(-0.5));
  const Eigen::Vector3d s0 = EndEffectorPosition(m, q0);
  const Eigen::Vector3d shoulder = FramePoses(m, q0)[1].translation();
  const Eigen::Vector3d wrist = FramePoses(m, q0)[3].translation();
  const Eigen::Vector3d target = s0 - 0.5 * (wrist - shoulder).normalized();
  IkOptions o;
  o.max_iterations = 1;
  const IkResult dls = SolveDls(m, target, q0, o);
  const IkResult pinv = SolvePdPij(m, target, q0, o);
  const double dls_step = (dls.q_rad - q0).norm(), pinv_step = (pinv.q_rad - q0).norm();
  EXPECT_LT(dls_step, 0.05);
  EXPECT_GT(pinv_step, 5 * dls_step);
  EXPECT_TRUE(dls.q_rad.allFinite());
}

}  // namespace
}  // namespace mearm::kinematics
