#include "kinematics/analytic_ik.h"

#include <random>

#include <gtest/gtest.h>

#include "kinematics/forward_kinematics.h"
#include "kinematics/target_check.h"

namespace mearm::kinematics {
namespace {

TEST(ClosedForm, RecoversSampledJointAnglesAmongItsSolutions) {
  const ArmModel m = PaperArm();
  std::mt19937_64 rng(21);
  for (int k = 0; k < 5000; ++k) {
    JointVector q;
    for (int i = 0; i < 3; ++i) {
      q[i] = std::uniform_real_distribution<double>(m.joint_limits_rad[i].lo, m.joint_limits_rad[i].hi)(rng);
    }
    const Eigen::Vector3d p = EndEffectorPosition(m, q);
    const auto solutions = ClosedFormSolutions(m, p);
    ASSERT_FALSE(solutions.empty());
    double nearest = 1e9;
    for (const JointVector& s : solutions) {
      ASSERT_LT((EndEffectorPosition(m, s) - p).norm(), 1e-9);
      nearest = std::min(nearest, (s - q).norm());
    }
    ASSERT_LT(nearest, 1e-7);
  }
}

TEST(ClosedForm, HandlesOffsetsInTheDhTable) {
  ArmModel m = PaperArm();
  m.dh[0].theta_offset_rad = DegToRad(5);
  m.dh[1].theta_offset_rad = DegToRad(-3);
  m.dh[2].theta_offset_rad = DegToRad(4);
  m.theta4_offset_rad = DegToRad(10);  // link 4 tilted 10°+offsets from level
  ASSERT_TRUE(m.HasClosedForm());
  const JointVector q(DegToRad(100), DegToRad(70), DegToRad(-110));
  const Eigen::Vector3d p = EndEffectorPosition(m, q);
  double nearest = 1e9;
  for (const JointVector& s : ClosedFormSolutions(m, p)) nearest = std::min(nearest, (s - q).norm());
  EXPECT_LT(nearest, 1e-9);
}

TEST(ClosedForm, NoSolutionBeyondReach) {
  const ArmModel m = PaperArm();
  const Eigen::Vector3d far(40, 60, 10);  // inside the box, 1.85 cm beyond reach
  EXPECT_TRUE(ClosedFormSolutions(m, far).empty());
  EXPECT_NEAR(ReachExcess(m, far), std::hypot(std::hypot(40.0, 60.0) - 17.0, 7.5) - 53.8, 1e-9);
  EXPECT_LT(ReachExcess(m, Eigen::Vector3d(0, 45, 15)), 0.0);
}

TEST(ClosedForm, RefusesGeometryOutsideItsClass) {
  ArmModel m = PaperArm();
  m.dh[1].alpha_rad = 0.2;
  EXPECT_FALSE(m.HasClosedForm());
  try {
    ClosedFormSolutions(m, Eigen::Vector3d(0, 40, 20));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("closed-form"), std::string::npos);
  }
}

TEST(TargetCheck, ClassifiesBoxReachAndLimits) {
  const ArmModel m = PaperArm();
  EXPECT_EQ(CheckTarget(m, {0, 45, 12.73}).status, IkStatus::kConverged);
  EXPECT_EQ(CheckTarget(m, {50, 40, 20}).status, IkStatus::kOutsideBox);
  EXPECT_EQ(CheckTarget(m, {0, 40, 5}).status, IkStatus::kOutsideBox);
  EXPECT_EQ(CheckTarget(m, {NAN, 40, 20}).status, IkStatus::kOutsideBox);
  EXPECT_EQ(CheckTarget(m, {40, 60, 10}).status, IkStatus::kUnreachable);
  // Inside the inner annulus facing forward; reachable only by turning the
  // base to θ1 = −90°, past its limit.
  const TargetCheck behind = CheckTarget(m, {0, 21, 10});
  EXPECT_EQ(behind.status, IkStatus::kJointLimit);
  EXPECT_NE(behind.message.find("theta1"), std::string::npos) << behind.message;
  const TargetCheck blocked = CheckTarget(m, {0, 25, 10});  // needs θ3 ≈ −167°
  EXPECT_EQ(blocked.status, IkStatus::kJointLimit);
  EXPECT_NE(blocked.message.find("theta3"), std::string::npos) << blocked.message;
}

}  // namespace
}  // namespace mearm::kinematics
