// Kinematics benchmarks: FK, Jacobian, the 3×3 solves, and one IK solve per
// paper target for PD-PIJ, DLS, the closed form — against Orocos KDL's
// ChainIkSolverPos_NR on the same DH chain, measured in the same binary.
#include <array>

#include <benchmark/benchmark.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include <Eigen/SVD>

#include "kinematics/analytic_ik.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/ik_solver.h"
#include "kinematics/iterative_ik.h"
#include "kinematics/pseudo_inverse.h"

namespace {

using namespace mearm::kinematics;

// Table 5 objects at the pick height z = 12.73 cm.
const std::array<Eigen::Vector3d, 12> kPaperTargets = {{
    {-10.99, 49.70, 12.73}, {-0.75, 53.72, 12.73}, {-0.40, 42.01, 12.73}, {8.08, 46.71, 12.73},
    {-8.31, 53.81, 12.73},  {-4.57, 47.58, 12.73}, {5.15, 53.38, 12.73},  {11.74, 42.88, 12.73},
    {-10.08, 44.03, 12.73}, {2.03, 48.57, 12.73},  {6.93, 41.11, 12.73},  {12.15, 51.86, 12.73},
}};

void BM_ForwardKinematics(benchmark::State& state) {
  const ArmModel m = PaperArm();
  JointVector q = m.initial_q_rad;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    benchmark::DoNotOptimize(EndEffectorPosition(m, q));
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_Jacobian(benchmark::State& state) {
  const ArmModel m = PaperArm();
  JointVector q = m.initial_q_rad;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    benchmark::DoNotOptimize(PositionJacobian(m, q));
  }
}
BENCHMARK(BM_Jacobian);

// s and J together, as the solvers' inner loop evaluates them.
void BM_PointJacobian(benchmark::State& state) {
  const ArmModel m = PaperArm();
  const PointJacobianEvaluator eval(m);
  JointVector q = m.initial_q_rad;
  Eigen::Vector3d p;
  Eigen::Matrix3d J;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    eval.Evaluate(q, &p, &J);
    benchmark::DoNotOptimize(p);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_PointJacobian);

void BM_Svd3(benchmark::State& state) {
  const Eigen::Matrix3d J = PositionJacobian(PaperArm(), PaperArm().initial_q_rad);
  for (auto _ : state) {
    benchmark::DoNotOptimize(J);
    benchmark::DoNotOptimize(ComputeSvd3(J));
  }
}
BENCHMARK(BM_Svd3);

void BM_EigenJacobiSvd3(benchmark::State& state) {
  const Eigen::Matrix3d J = PositionJacobian(PaperArm(), PaperArm().initial_q_rad);
  for (auto _ : state) {
    benchmark::DoNotOptimize(J);
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
    benchmark::DoNotOptimize(svd.singularValues());
  }
}
BENCHMARK(BM_EigenJacobiSvd3);

void BM_SolvePseudoInverse3(benchmark::State& state) {
  const Eigen::Matrix3d J = PositionJacobian(PaperArm(), PaperArm().initial_q_rad);
  const Eigen::Vector3d b(0.3, -0.2, 0.1);
  for (auto _ : state) {
    benchmark::DoNotOptimize(J);
    benchmark::DoNotOptimize(SolvePseudoInverse3(J, b, 1e-3));
  }
}
BENCHMARK(BM_SolvePseudoInverse3);

// One solve per benchmark iteration, cycling through the 12 targets, from the
// initial pose, with the servo path recorded (into a reused buffer).
void SolveCycle(benchmark::State& state, IkSolverKind kind) {
  const ArmModel m = PaperArm();
  IkOptions o;
  o.solver = kind;
  IkResult r;
  r.path_rad.reserve(o.max_iterations + 1);
  std::size_t i = 0;
  long iterations = 0, solves = 0;
  for (auto _ : state) {
    if (kind == IkSolverKind::kAnalytic) {
      r = SolveAnalytic(m, kPaperTargets[i], m.initial_q_rad, o);
    } else {
      SolveIterative(m, kPaperTargets[i], m.initial_q_rad, o, &r);
    }
    if (!r.ok()) state.SkipWithError("solve failed");
    iterations += r.iterations;
    ++solves;
    benchmark::DoNotOptimize(r.q_rad);
    i = (i + 1) % kPaperTargets.size();
  }
  state.counters["ik_iterations"] = static_cast<double>(iterations) / static_cast<double>(solves);
}

void BM_PdPij_PaperTargets(benchmark::State& state) { SolveCycle(state, IkSolverKind::kPdPij); }
BENCHMARK(BM_PdPij_PaperTargets);

void BM_Dls_PaperTargets(benchmark::State& state) { SolveCycle(state, IkSolverKind::kDls); }
BENCHMARK(BM_Dls_PaperTargets);

void BM_Analytic_PaperTargets(benchmark::State& state) { SolveCycle(state, IkSolverKind::kAnalytic); }
BENCHMARK(BM_Analytic_PaperTargets);

// A straightforward Eigen PD-PIJ (dynamic JacobiSVD pseudoinverse every
// iteration), to show what the fixed-size path buys.
void BM_PdPijPlainEigen_PaperTargets(benchmark::State& state) {
  const ArmModel m = PaperArm();
  const IkOptions o;
  std::size_t i = 0;
  std::vector<JointVector> path;
  for (auto _ : state) {
    path.clear();
    JointVector q = m.initial_q_rad;
    path.push_back(q);
    Eigen::Vector3d e = kPaperTargets[i] - EndEffectorPosition(m, q), e_prev = e;
    for (int it = 0; it < o.max_iterations && e.norm() >= o.tolerance_cm; ++it) {
      const Eigen::MatrixXd J = PositionJacobian(m, q);
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::VectorXd inv = svd.singularValues();
      for (int k = 0; k < inv.size(); ++k) inv[k] = inv[k] > o.sv_cutoff ? 1.0 / inv[k] : 0.0;
      const Eigen::MatrixXd pinv = svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
      const Eigen::Vector3d ds = o.kp * e + o.kd * (e - e_prev);
      q = m.Clamp(q + pinv * ds);
      path.push_back(q);
      e_prev = e;
      e = kPaperTargets[i] - EndEffectorPosition(m, q);
    }
    benchmark::DoNotOptimize(q);
    i = (i + 1) % kPaperTargets.size();
  }
}
BENCHMARK(BM_PdPijPlainEigen_PaperTargets);

// The peer: KDL on the same 4-joint DH chain. KDL has no coupled joints, so
// the target is the full pose X_B4 of the closed-form solution (θ4 follows
// the coupling), solved by Newton–Raphson with the pinv velocity solver.
struct KdlPeer {
  KDL::Chain chain;
  std::array<KDL::Frame, 12> goals;
  KDL::JntArray q0{4};
  explicit KdlPeer(const ArmModel& m) {
    for (int i = 0; i < 4; ++i) {
      chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                    KDL::Frame::DH(m.dh[i].a_cm, m.dh[i].alpha_rad, m.dh[i].d_cm, 0.0)));
    }
    for (int i = 0; i < 3; ++i) q0(i) = m.initial_q_rad[i];
    q0(3) = m.Theta4(m.initial_q_rad);
    KDL::ChainFkSolverPos_recursive fk(chain);
    for (std::size_t k = 0; k < goals.size(); ++k) {
      IkOptions o;
      const JointVector q = SolveAnalytic(m, kPaperTargets[k], m.initial_q_rad, o).q_rad;
      KDL::JntArray qk(4);
      for (int i = 0; i < 3; ++i) qk(i) = q[i];
      qk(3) = m.Theta4(q);
      fk.JntToCart(qk, goals[k]);
    }
  }
};

void KdlCycle(benchmark::State& state, double eps) {
  const ArmModel m = PaperArm();
  KdlPeer peer(m);
  KDL::ChainFkSolverPos_recursive fk(peer.chain);
  KDL::ChainIkSolverVel_pinv vel(peer.chain);
  KDL::ChainIkSolverPos_NR ik(peer.chain, fk, vel, 100, eps);
  KDL::JntArray out(4);
  std::size_t i = 0;
  for (auto _ : state) {
    const int rc = ik.CartToJnt(peer.q0, peer.goals[i], out);
    if (rc < 0) state.SkipWithError("KDL solve failed");
    benchmark::DoNotOptimize(out.data);
    i = (i + 1) % peer.goals.size();
  }
}

// KDL's defaults (maxiter 100, eps 1e-6): how its users run it.
void BM_Kdl_PaperTargets(benchmark::State& state) { KdlCycle(state, 1e-6); }
BENCHMARK(BM_Kdl_PaperTargets);

// KDL stopped at the same 0.032 (cm, and rad for the orientation part).
void BM_Kdl_PaperTargets_Tol032(benchmark::State& state) { KdlCycle(state, 0.032); }
BENCHMARK(BM_Kdl_PaperTargets_Tol032);

}  // namespace

BENCHMARK_MAIN();
