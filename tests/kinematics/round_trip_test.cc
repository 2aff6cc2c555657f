// FK(IK(p)) = p over 10,000 seeded random reachable targets for every solver,
// and the iterative solvers land on a closed-form solution.
#include <random>

#include <gtest/gtest.h>

#include "kinematics/analytic_ik.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/ik_solver.h"
#include "kinematics/target_check.h"

namespace mearm::kinematics {
namespace {

constexpr std::uint64_t kSeed = 20261214;
constexpr int kTargets = 10000;

// Targets made by FK of joint angles drawn inside the limits, kept when
// inside the workspace box: reachable by construction.
std::vector<Eigen::Vector3d> ReachableTargets(const ArmModel& m) {
  std::mt19937_64 rng(kSeed);
  std::vector<Eigen::Vector3d> out;
  while (static_cast<int>(out.size()) < kTargets) {
    JointVector q;
    for (int i = 0; i < 3; ++i) {
      q[i] = std::uniform_real_distribution<double>(m.joint_limits_rad[i].lo, m.joint_limits_rad[i].hi)(rng);
    }
    const Eigen::Vector3d p = EndEffectorPosition(m, q);
    if (m.workspace.Contains(p)) out.push_back(p);
  }
  return out;
}

class RoundTrip : public ::testing::TestWithParam<IkSolverKind> {};

TEST_P(RoundTrip, FkOfIkReturnsTheTarget) {
  const ArmModel m = PaperArm();
  IkOptions o;
  o.solver = GetParam();
  o.record_path = true;
  const double tol = o.solver == IkSolverKind::kAnalytic ? 1e-9 : o.tolerance_cm;
  int converged = 0;
  double worst_angle_gap_deg = 0;
  for (const Eigen::Vector3d& p : ReachableTargets(m)) {
    const IkResult r = SolveIk(m, p, m.initial_q_rad, o);
    ASSERT_TRUE(r.q_rad.allFinite());
    ASSERT_TRUE(m.WithinLimits(r.q_rad));
    ASSERT_EQ(r.status, IkStatus::kConverged) << FormatPointCm(p) << ": " << r.message;
    ASSERT_LT((EndEffectorPosition(m, r.q_rad) - p).norm(), tol) << FormatPointCm(p);
    if (o.solver != IkSolverKind::kAnalytic) {
      for (std::size_t k = 1; k < r.path_rad.size(); ++k) {
        ASSERT_TRUE(m.WithinLimits(r.path_rad[k]));
        ASSERT_LE((r.path_rad[k] - r.path_rad[k - 1]).cwiseAbs().maxCoeff(), DegToRad(o.max_joint_step_deg) + 1e-12);
      }
    }
    ++converged;
    // Closed form and iteration agree: the iterate is one of the exact solutions.
    double gap = 1e9;
    for (const JointVector& s : ClosedFormSolutions(m, p)) gap = std::min(gap, (s - r.q_rad).cwiseAbs().maxCoeff());
    worst_angle_gap_deg = std::max(worst_angle_gap_deg, RadToDeg(gap));
  }
  EXPECT_EQ(converged, kTargets);
  // 0.032 cm at ≥ 20 cm/rad of Jacobian is at most ~0.1°; allow 0.5°.
  EXPECT_LT(worst_angle_gap_deg, 0.5);
  RecordProperty("worst_angle_gap_deg", std::to_string(worst_angle_gap_deg));
}

INSTANTIATE_TEST_SUITE_P(AllSolvers, RoundTrip,
                         ::testing::Values(IkSolverKind::kPdPij, IkSolverKind::kDls, IkSolverKind::kAnalytic),
                         [](const ::testing::TestParamInfo<IkSolverKind>& p) { return std::string(ToString(p.param)); });

}  // namespace
}  // namespace mearm::kinematics
