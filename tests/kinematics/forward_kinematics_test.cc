#include "kinematics/forward_kinematics.h"

#include <random>

#include <gtest/gtest.h>

namespace mearm::kinematics {
namespace {

JointVector RandomWithinLimits(const ArmModel& m, std::mt19937_64& rng) {
  JointVector q;
  for (int i = 0; i < 3; ++i) {
    std::uniform_real_distribution<double> u(m.joint_limits_rad[i].lo, m.joint_limits_rad[i].hi);
    q[i] = u(rng);
  }
  return q;
}

// The reference: the DH chain as 4×4 products, and the geometric Jacobian
// z_{i−1} × (p_E − p_{i−1}) from it (the paper's formula).
Eigen::Vector3d ChainFk(const ArmModel& m, const JointVector& q) { return FramePoses(m, q)[4].translation(); }
Eigen::Matrix3d ChainJacobian(const ArmModel& m, const JointVector& q) {
  ChainGeometry chain;
  ComputeChain(m, q, &chain);
  return PositionJacobian(chain);
}

TEST(ForwardKinematics, InitialPoseMatchesPaper) {
  const ArmModel m = PaperArm();
  for (const Eigen::Vector3d& s : {EndEffectorPosition(m, m.initial_q_rad), ChainFk(m, m.initial_q_rad)}) {
    EXPECT_NEAR(s.x(), -20.157, 1e-3);
    EXPECT_NEAR(s.y(), 34.912, 1e-3);
    EXPECT_NEAR(s.z(), 19.946, 1e-3);
  }
  EXPECT_NEAR(RadToDeg(m.Theta4(m.initial_q_rad)), 39.0, 1e-12);
}

TEST(ForwardKinematics, ZeroPoseIsStretchedAlongX) {
  // θ = (0, 0, 0): every link along x, so s = (3 + 22.3 + 31.5 + 14, 0, 17.5).
  const Eigen::Vector3d s = EndEffectorPosition(PaperArm(), JointVector::Zero());
  EXPECT_NEAR(s.x(), 70.8, 1e-12);
  EXPECT_NEAR(s.y(), 0.0, 1e-12);
  EXPECT_NEAR(s.z(), 17.5, 1e-12);
}

TEST(ForwardKinematics, FramePosesAgreeWithChainAndKeepLink4Level) {
  const ArmModel m = PaperArm();
  std::mt19937_64 rng(7);
  for (int k = 0; k < 500; ++k) {
    const JointVector q = RandomWithinLimits(m, rng);
    const auto poses = FramePoses(m, q);
    ChainGeometry chain;
    ComputeChain(m, q, &chain);
    for (int i = 0; i < 5; ++i) {
      EXPECT_LT((poses[i].translation() - chain.p_BF_B_cm[i]).norm(), 1e-12);
      EXPECT_LT((poses[i].linear().col(2) - chain.z_F_B[i]).norm(), 1e-12);
    }
    // The parallel linkage keeps link 4 (frame 4's x axis) parallel to the table.
    EXPECT_NEAR(poses[4].linear()(2, 0), 0.0, 1e-12);
    // Frame 1 origin: a1 = 3 cm out along the base angle, d1 = 17.5 cm up.
    EXPECT_NEAR(poses[1].translation().z(), 17.5, 1e-12);
    EXPECT_NEAR(poses[1].translation().head<2>().norm(), 3.0, 1e-12);
  }
}

void ExpectJacobianMatchesFiniteDifferences(const ArmModel& m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double h = 1e-6;
  for (int k = 0; k < 1000; ++k) {
    const JointVector q = RandomWithinLimits(m, rng);
    const Eigen::Matrix3d J = ChainJacobian(m, q);
    for (int i = 0; i < 3; ++i) {
      JointVector qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Eigen::Vector3d fd = (ChainFk(m, qp) - ChainFk(m, qm)) / (2 * h);
      ASSERT_LT((J.col(i) - fd).norm(), 1e-6 * (1.0 + fd.norm())) << "joint " << i << " sample " << k;
    }
  }
}

TEST(Jacobian, MatchesFiniteDifferencesOnPaperArm) { ExpectJacobianMatchesFiniteDifferences(PaperArm(), 11); }

TEST(Jacobian, MatchesFiniteDifferencesOnGeneralDhTable) {
  // Offsets, a twisted link and a d on every row: the coupling still folds in.
  ArmModel m = PaperArm();
  m.dh[0].theta_offset_rad = 0.1;
  m.dh[1] = {20.0, 0.2, 1.5, -0.3};
  m.dh[2] = {30.0, -0.1, 0.7, 0.25};
  m.dh[3] = {12.0, 0.3, -0.4, 0.05};
  m.theta4_offset_rad = 0.2;
  ExpectJacobianMatchesFiniteDifferences(m, 12);
}

}  // namespace
}  // namespace mearm::kinematics

namespace mearm::kinematics {
namespace {

void ExpectEvaluatorMatchesChain(const ArmModel& m, std::uint64_t seed) {
  const PointJacobianEvaluator eval(m);
  std::mt19937_64 rng(seed);
  for (int k = 0; k < 2000; ++k) {
    JointVector q;
    for (int i = 0; i < 3; ++i) q[i] = std::uniform_real_distribution<double>(-3.5, 3.5)(rng);
    Eigen::Vector3d p;
    Eigen::Matrix3d J;
    eval.Evaluate(q, &p, &J);
    ASSERT_LT((p - ChainFk(m, q)).norm(), 1e-12);
    ASSERT_LT((J - ChainJacobian(m, q)).norm(), 1e-12);
    ASSERT_EQ(EndEffectorPosition(m, q), p);
    ASSERT_EQ(PositionJacobian(m, q), J);
  }
}

TEST(PointJacobianEvaluator, PlanarFormMatchesTheDhChain) {
  ArmModel m = PaperArm();
  ExpectEvaluatorMatchesChain(m, 31);
  m.dh[0].theta_offset_rad = 0.2;
  m.dh[1].theta_offset_rad = -0.1;
  m.dh[2].theta_offset_rad = 0.3;
  m.theta4_offset_rad = 0.15;
  ASSERT_TRUE(m.HasClosedForm());
  ExpectEvaluatorMatchesChain(m, 32);
}

TEST(PointJacobianEvaluator, GeneralChainMatchesTheDhChain) {
  ArmModel m = PaperArm();
  m.dh[1] = {20.0, 0.2, 1.5, -0.3};
  m.dh[3] = {12.0, 0.3, -0.4, 0.05};
  ASSERT_FALSE(m.HasClosedForm());
  ExpectEvaluatorMatchesChain(m, 33);
}

}  // namespace
}  // namespace mearm::kinematics
