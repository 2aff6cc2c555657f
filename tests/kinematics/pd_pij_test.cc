#include "kinematics/iterative_ik.h"

#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "kinematics/forward_kinematics.h"
#include "kinematics/ik_solver.h"
#include "paper_targets.h"

namespace mearm::kinematics {
namespace {

using mearm::testing::PaperBins;
using mearm::testing::PaperObjects;

void ExpectSaneResult(const ArmModel& m, const IkResult& r) {
  ASSERT_TRUE(r.q_rad.allFinite());
  ASSERT_TRUE(m.WithinLimits(r.q_rad));
  ASSERT_TRUE(std::isfinite(r.final_error_cm));
  for (std::size_t k = 0; k < r.path_rad.size(); ++k) {
    ASSERT_TRUE(r.path_rad[k].allFinite());
    ASSERT_TRUE(m.WithinLimits(r.path_rad[k]));
    // The servo path never jumps: at most max_joint_step_deg per iteration.
    if (k > 0) {
      ASSERT_LE((r.path_rad[k] - r.path_rad[k - 1]).cwiseAbs().maxCoeff(),
                DegToRad(IkOptions{}.max_joint_step_deg) + 1e-12);
    }
  }
}

TEST(PdPij, ConvergesOnPaperTargetsAndBins) {
  const ArmModel m = PaperArm();
  const IkOptions o;
  double sum_final = 0;
  int min_it = 1 << 30, max_it = 0;
  for (const auto& t : PaperObjects()) {
    const IkResult r = SolvePdPij(m, t.p(), m.initial_q_rad, o);
    ASSERT_EQ(r.status, IkStatus::kConverged) << t.name << ": " << r.message;
    ExpectSaneResult(m, r);
    EXPECT_LT(r.final_error_cm, o.tolerance_cm);
    EXPECT_LT((EndEffectorPosition(m, r.q_rad) - t.p()).norm(), o.tolerance_cm);
    sum_final += r.final_error_cm;
    min_it = std::min(min_it, r.iterations);
    max_it = std::max(max_it, r.iterations);
    std::printf("  %s: %d iterations, final error %.4f cm\n", t.name, r.iterations, r.final_error_cm);
  }
  for (const auto& b : PaperBins()) {
    const IkResult r = SolvePdPij(m, b.p(), m.initial_q_rad, o);
    ASSERT_EQ(r.status, IkStatus::kConverged) << b.name << ": " << r.message;
    ExpectSaneResult(m, r);
    std::printf("  %s: %d iterations, final error %.4f cm\n", b.name, r.iterations, r.final_error_cm);
  }
  EXPECT_NEAR(sum_final / 12, 0.0305, 0.0305 * 0.05);
  // Paper: 73–93 iterations with its (unstated) stop rule; a stop at
  // |e| < 0.031–0.032 cm takes 60–68.
  EXPECT_GE(min_it, 55);
  EXPECT_LE(max_it, 75);
  RecordProperty("paper_targets_min_iterations", min_it);
  RecordProperty("paper_targets_max_iterations", max_it);
  std::printf("  iterations %d..%d, mean final error %.4f cm\n", min_it, max_it, sum_final / 12);
}

// Table 6: the 24 routes of one sorting trial (pick from where the last place
// ended, place in the colour's bin), with the paper's initial errors.
TEST(PdPij, ReproducesTable6RouteSequence) {
  const ArmModel m = PaperArm();
  const IkOptions o;
  constexpr double kTable6InitialCm[24] = {18.85, 18.72, 27.82, 27.82, 22.05, 22.05, 31.28, 31.28,
                                           23.31, 16.34, 17.25, 17.25, 27.48, 27.48, 32.62, 32.62,
                                           12.33, 16.48, 24.08, 24.08, 31.16, 31.16, 33.11, 33.11};
  JointVector q = m.initial_q_rad;
  Eigen::Vector3d previous_target = EndEffectorPosition(m, q);
  double sum_ideal_initial = 0, sum_initial = 0, sum_final = 0, sum_iterations = 0;
  int min_it = 1 << 30, max_it = 0;
  for (int k = 0; k < 24; ++k) {
    const Eigen::Vector3d target =
        k % 2 == 0 ? PaperObjects()[k / 2].p() : PaperBins()[k / 8].p();  // 4 objects per colour
    const IkResult r = SolvePdPij(m, target, q, o);
    ASSERT_EQ(r.status, IkStatus::kConverged) << "route " << k << ": " << r.message;
    // Each route starts where the last one converged (≤ 0.032 cm short of its target).
    EXPECT_NEAR(r.initial_error_cm, kTable6InitialCm[k], 0.05) << "route " << k;
    sum_ideal_initial += (target - previous_target).norm();
    previous_target = target;
    sum_initial += r.initial_error_cm;
    sum_final += r.final_error_cm;
    sum_iterations += r.iterations;
    min_it = std::min(min_it, r.iterations);
    max_it = std::max(max_it, r.iterations);
    q = r.q_rad;
  }
  EXPECT_NEAR(sum_ideal_initial / 24, 24.99, 0.01);  // Table 6: 24.99 cm, with z = 12.73
  EXPECT_NEAR(sum_initial / 24, 24.99, 0.04);
  EXPECT_NEAR(sum_final / 24, 0.0305, 0.0305 * 0.05);  // Table 6: 0.0305 cm (the tolerance is set to match it)
  std::printf("  24 routes: mean initial %.3f cm, mean final %.4f cm, %d..%d iterations (mean %.1f)\n",
              sum_initial / 24, sum_final / 24, min_it, max_it, sum_iterations / 24);
  RecordProperty("table6_mean_iterations", std::to_string(sum_iterations / 24));
}

TEST(PdPij, PathIsTheServoTrajectory) {
  const ArmModel m = PaperArm();
  const IkResult r = SolvePdPij(m, PaperObjects()[0].p(), m.initial_q_rad, {});
  ASSERT_EQ(r.path_rad.size(), static_cast<std::size_t>(r.iterations) + 1);
  EXPECT_EQ(r.path_rad.front(), m.initial_q_rad);
  EXPECT_EQ(r.path_rad.back(), r.q_rad);
  // Kp = 0.1: s covers about 10% of the remaining error per iteration, so
  // the error shrinks monotonically and no step jumps.
  double prev = r.initial_error_cm;
  for (std::size_t k = 1; k < r.path_rad.size(); ++k) {
    const double err = (PaperObjects()[0].p() - EndEffectorPosition(m, r.path_rad[k])).norm();
    EXPECT_LT(err, prev);
    EXPECT_GT(err, 0.85 * prev);
    prev = err;
  }
}

TEST(PdPij, TargetOutsideBoxIsRefusedUnmoved) {
  const ArmModel m = PaperArm();
  const IkResult r = SolvePdPij(m, {50, 40, 20}, m.initial_q_rad, {});
  EXPECT_EQ(r.status, IkStatus::kOutsideBox);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.q_rad, m.initial_q_rad);
  EXPECT_NE(r.message.find("outside the workspace box"), std::string::npos) << r.message;
}

TEST(PdPij, NanTargetIsOutsideTheBox) {
  const ArmModel m = PaperArm();
  const IkResult r = SolvePdPij(m, {NAN, 40, 20}, m.initial_q_rad, {});
  EXPECT_EQ(r.status, IkStatus::kOutsideBox);
  ExpectSaneResult(m, r);
}

TEST(PdPij, UnreachableTargetFailsFastWithoutMoving) {
  const ArmModel m = PaperArm();
  const IkResult r = SolvePdPij(m, {40, 60, 10}, m.initial_q_rad, {});
  EXPECT_EQ(r.status, IkStatus::kUnreachable);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_NE(r.message.find("beyond the arm's reach"), std::string::npos) << r.message;
}

TEST(PdPij, LimitBlockedTargetIsReportedWithTheJoint) {
  const ArmModel m = PaperArm();
  const IkResult r = SolvePdPij(m, {0, 25, 10}, m.initial_q_rad, {});
  EXPECT_EQ(r.status, IkStatus::kJointLimit);
  EXPECT_NE(r.message.find("theta3"), std::string::npos) << r.message;
  ExpectSaneResult(m, r);
}

// A DH table outside the closed-form class (d2 ≠ 0) has no pre-check: the
// iteration itself must stop and say why, never loop to the cap or go NaN.
ArmModel NoClosedForm() {
  ArmModel m = PaperArm();
  m.dh[1].d_cm = 0.5;
  return m;
}

TEST(PdPij, WithoutClosedFormAnUnreachableTargetStalls) {
  const ArmModel m = NoClosedForm();
  ASSERT_FALSE(m.HasClosedForm());
  const IkResult r = SolvePdPij(m, {40, 60, 10}, m.initial_q_rad, {});
  EXPECT_TRUE(r.status == IkStatus::kUnreachable || r.status == IkStatus::kJointLimit)
      << ToString(r.status) << ": " << r.message;
  EXPECT_LT(r.iterations, IkOptions{}.max_iterations);
  EXPECT_GT(r.final_error_cm, 1.0);
  ExpectSaneResult(m, r);
}

TEST(PdPij, WithoutClosedFormALimitBlockedTargetStopsAtTheLimit) {
  const ArmModel m = NoClosedForm();
  const IkResult r = SolvePdPij(m, {0, 25, 10}, m.initial_q_rad, {});
  EXPECT_EQ(r.status, IkStatus::kJointLimit) << r.message;
  EXPECT_NEAR(r.q_rad[2], m.joint_limits_rad[2].lo, 1e-12);  // θ3 held at −160°
  ExpectSaneResult(m, r);
}

TEST(PdPij, SlidesAlongALimitInsteadOfSticking) {
  // θ2 capped at 60°: from the initial pose (93°) that is violated at once…
  // so start inside, at θ2 = 60°, and ask for a target whose solution has θ2
  // near the cap; the first steps push θ2 past it and must be re-solved.
  ArmModel m = PaperArm();
  m.joint_limits_rad[1].hi = DegToRad(75.0);
  const JointVector q0(DegToRad(120), DegToRad(75), DegToRad(-120));
  const JointVector goal(DegToRad(80), DegToRad(74), DegToRad(-128));
  const Eigen::Vector3d p = EndEffectorPosition(m, goal);
  const IkResult r = SolvePdPij(m, p, q0, {});
  ASSERT_EQ(r.status, IkStatus::kConverged) << r.message;
  ExpectSaneResult(m, r);
  int at_limit = 0;
  for (const JointVector& q : r.path_rad) at_limit += std::abs(q[1] - m.joint_limits_rad[1].hi) < 1e-12;
  EXPECT_GT(at_limit, 1) << "the path never touched the θ2 limit: the test does not exercise it";
}

TEST(PdPij, SingularStartConvergesWithoutNaN) {
  // Stretched arm (θ3 = 0) pointing straight up: the arm-plane Jacobian has
  // rank 1 and the truncated pseudoinverse must still lead away from it.
  ArmModel m = PaperArm();
  m.joint_limits_rad = {Interval{-kPi, kPi}, Interval{-kPi, kPi}, Interval{-kPi, kPi}};
  const JointVector q0(DegToRad(90), DegToRad(90), 0.0);
  for (const auto& t : PaperObjects()) {
    const IkResult r = SolvePdPij(m, t.p(), q0, {});
    ExpectSaneResult(m, r);
    EXPECT_EQ(r.status, IkStatus::kConverged) << t.name << ": " << r.message;
  }
}

TEST(PdPij, TargetAtTheSingularReachBoundaryEndsWithAStatus) {
  // A target on the outer boundary of reach is a singular configuration
  // (θ3 = 0): the iteration slows as σ → 0 but must end converged or with a
  // status, never NaN.
  ArmModel m = PaperArm();
  m.joint_limits_rad = {Interval{-kPi, kPi}, Interval{-kPi, kPi}, Interval{-kPi, kPi}};
  for (double elevation_deg : {10.0, 30.0, 45.0}) {
    const Eigen::Vector3d p = EndEffectorPosition(m, JointVector(DegToRad(90), DegToRad(elevation_deg), 0.0));
    if (!m.workspace.Contains(p)) continue;
    const IkResult r = SolvePdPij(m, p, m.initial_q_rad, {});
    ExpectSaneResult(m, r);
    EXPECT_TRUE(r.status == IkStatus::kConverged || r.status == IkStatus::kUnreachable)
        << ToString(r.status) << ": " << r.message;
    EXPECT_LT(r.iterations, IkOptions{}.max_iterations) << "ran to the cap";
    if (r.status == IkStatus::kConverged) {
      EXPECT_LT(r.final_error_cm, IkOptions{}.tolerance_cm);
    }
  }
}

TEST(PdPij, IterationCapIsReported) {
  const ArmModel m = PaperArm();
  IkOptions o;
  o.max_iterations = 10;
  const IkResult r = SolvePdPij(m, PaperObjects()[3].p(), m.initial_q_rad, o);
  EXPECT_EQ(r.status, IkStatus::kIterationCap);
  EXPECT_EQ(r.iterations, 10);
  EXPECT_GT(r.final_error_cm, o.tolerance_cm);
  EXPECT_NE(r.message.find("10 iterations"), std::string::npos) << r.message;
}

TEST(PdPij, BadStartPoseThrowsNamingIt) {
  const ArmModel m = PaperArm();
  for (const JointVector& q0 : {JointVector(NAN, 1, -1), JointVector(DegToRad(170), DegToRad(90), DegToRad(-100))}) {
    try {
      SolvePdPij(m, {0, 40, 20}, q0, {});
      FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("start pose"), std::string::npos) << e.what();
    }
  }
}

TEST(IkOptions, RejectsUnusableValues) {
  IkOptions o;
  o.kp = 0.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = {};
  o.tolerance_cm = -1;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = {};
  o.max_iterations = 0;
  EXPECT_THROW(SolveIk(PaperArm(), {0, 40, 20}, PaperArm().initial_q_rad, o), std::invalid_argument);
}

}  // namespace
}  // namespace mearm::kinematics

namespace mearm::kinematics {
namespace {

// The planar fast loop and the general loop run the same iteration: on a
// model nudged out of the closed-form class by 2e-12 cm they give the same
// iterates.
TEST(PdPij, PlanarAndGeneralLoopsAgree) {
  const ArmModel planar = PaperArm();
  ArmModel general = PaperArm();
  general.dh[1].d_cm = 2e-12;
  ASSERT_TRUE(planar.HasClosedForm());
  ASSERT_FALSE(general.HasClosedForm());
  std::mt19937_64 rng(51);
  int compared = 0;
  while (compared < 500) {
    JointVector q;
    for (int i = 0; i < 3; ++i) {
      q[i] = std::uniform_real_distribution<double>(planar.joint_limits_rad[i].lo, planar.joint_limits_rad[i].hi)(rng);
    }
    const Eigen::Vector3d p = EndEffectorPosition(planar, q);
    if (!planar.workspace.Contains(p)) continue;
    const IkResult a = SolvePdPij(planar, p, planar.initial_q_rad, {});
    const IkResult b = SolvePdPij(general, p, planar.initial_q_rad, {});
    ASSERT_EQ(a.status, b.status);
    ASSERT_EQ(a.iterations, b.iterations);
    ASSERT_EQ(a.path_rad.size(), b.path_rad.size());
    for (std::size_t k = 0; k < a.path_rad.size(); ++k) {
      ASSERT_LT((a.path_rad[k] - b.path_rad[k]).cwiseAbs().maxCoeff(), 1e-9) << "iterate " << k;
    }
    ++compared;
  }
}

}  // namespace
}  // namespace mearm::kinematics
