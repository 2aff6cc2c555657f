// Kinematics benchmarks: FK, Jacobian, the 3×3 solves, and one IK solve per
// paper target for PD-PIJ, DLS, the closed form — against Orocos KDL's
// ChainIkSolverPos_NR and ChainIkSolverPos_LMA on the same DH chain (in
// metres, at KDL's defaults and at our tolerance) and a plain Eigen PD-PIJ,
// all measured in the same binary.
#include <algorithm>
#include <array>

#include <benchmark/benchmark.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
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

// Each solve benchmark cycles through the 12 targets, one solve per
// benchmark iteration, from the initial pose, and reports the mean number of
// iterations and the mean position error it stopped at (cm): a peer and ours
// are compared at the error each reached, not at a nominal setting.
struct SolveStats {
  long iterations = 0, solves = 0;
  double error_cm = 0.0;
  void Add(int it, double err_cm) {
    iterations += it;
    error_cm += err_cm;
    ++solves;
  }
  void Report(benchmark::State& state) const {
    const double n = static_cast<double>(std::max(solves, 1L));
    state.counters["iterations"] = static_cast<double>(iterations) / n;
    state.counters["final_error_cm"] = error_cm / n;
  }
};

// Ours, as the sorting controller runs it (record_path: the iterations are
// the servo trajectory), or returning the answer only, as a peer does.
void SolveCycle(benchmark::State& state, IkSolverKind kind, bool record_path) {
  const ArmModel m = PaperArm();
  IkOptions o;
  o.solver = kind;
  o.record_path = record_path;
  IkResult r;
  r.path_rad.reserve(o.max_iterations + 1);
  std::size_t i = 0;
  SolveStats stats;
  for (auto _ : state) {
    if (kind == IkSolverKind::kAnalytic) {
      r = SolveAnalytic(m, kPaperTargets[i], m.initial_q_rad, o);
    } else {
      SolveIterative(m, kPaperTargets[i], m.initial_q_rad, o, &r);
    }
    if (!r.ok()) state.SkipWithError("solve failed");
    stats.Add(r.iterations, r.final_error_cm);
    benchmark::DoNotOptimize(r.q_rad);
    i = (i + 1) % kPaperTargets.size();
  }
  stats.Report(state);
}

void BM_PdPij_PaperTargets(benchmark::State& state) { SolveCycle(state, IkSolverKind::kPdPij, true); }
BENCHMARK(BM_PdPij_PaperTargets);

void BM_PdPij_PaperTargets_NoPath(benchmark::State& state) { SolveCycle(state, IkSolverKind::kPdPij, false); }
BENCHMARK(BM_PdPij_PaperTargets_NoPath);

void BM_Dls_PaperTargets(benchmark::State& state) { SolveCycle(state, IkSolverKind::kDls, true); }
BENCHMARK(BM_Dls_PaperTargets);

void BM_Analytic_PaperTargets(benchmark::State& state) { SolveCycle(state, IkSolverKind::kAnalytic, true); }
BENCHMARK(BM_Analytic_PaperTargets);

// PD-PIJ as a good engineer would write it with plain Eigen: fixed-size
// types, the chain's frames computed once per iterate (s and J from them),
// Eigen's JacobiSVD<Matrix3d> for J⁺, the same stop rule, the path recorded.
void BM_PdPijPlainEigen_PaperTargets(benchmark::State& state) {
  const ArmModel m = PaperArm();
  const IkOptions o;
  std::size_t i = 0;
  std::vector<JointVector> path;
  path.reserve(o.max_iterations + 1);
  SolveStats stats;
  ChainGeometry chain;
  for (auto _ : state) {
    path.clear();
    JointVector q = m.initial_q_rad;
    path.push_back(q);
    ComputeChain(m, q, &chain);
    Eigen::Vector3d e = kPaperTargets[i] - chain.p_BF_B_cm[4], e_prev = e;
    int it = 0;
    for (; it < o.max_iterations && e.norm() >= o.tolerance_cm; ++it) {
      const Eigen::Matrix3d J = PositionJacobian(chain);
      const Eigen::JacobiSVD<Eigen::Matrix3d> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Vector3d inv = svd.singularValues();
      for (int k = 0; k < 3; ++k) inv[k] = inv[k] > o.sv_cutoff ? 1.0 / inv[k] : 0.0;
      const Eigen::Vector3d ds = o.kp * e + o.kd * (e - e_prev);
      q = m.Clamp(q + svd.matrixV() * inv.asDiagonal() * (svd.matrixU().transpose() * ds));
      path.push_back(q);
      ComputeChain(m, q, &chain);
      e_prev = e;
      e = kPaperTargets[i] - chain.p_BF_B_cm[4];
    }
    stats.Add(it, e.norm());
    benchmark::DoNotOptimize(q);
    i = (i + 1) % kPaperTargets.size();
  }
  stats.Report(state);
}
BENCHMARK(BM_PdPijPlainEigen_PaperTargets);

// The peer: Orocos KDL on the same 4-joint DH chain, built as KDL's users
// build it, in metres (KDL's tolerances are metres and radians). Its goals
// are the full poses X_B4 of the closed-form solutions (θ4 following the
// coupling, which KDL cannot express); ChainIkSolverPos_LMA is also given
// the position alone (weights 1, 1, 1, 0, 0, 0): the task PD-PIJ solves.
constexpr double kMPerCm = 0.01;
constexpr double kOurToleranceM = 0.032 * kMPerCm;  // IkOptions::tolerance_cm

struct KdlPeer {
  KDL::Chain chain;
  std::array<KDL::Frame, 12> goals;
  KDL::JntArray q0{4};
  explicit KdlPeer(const ArmModel& m) {
    for (int i = 0; i < 4; ++i) {
      chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                    KDL::Frame::DH(m.dh[i].a_cm * kMPerCm, m.dh[i].alpha_rad,
                                                   m.dh[i].d_cm * kMPerCm, 0.0)));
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
  // Distance from the goal's position to where joints q put frame 4, cm.
  double PositionErrorCm(const KDL::JntArray& q, std::size_t goal) {
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::Frame f;
    fk.JntToCart(q, f);
    return (f.p - goals[goal].p).Norm() / kMPerCm;
  }
};

// KDL's FK solver with a call count: one call per Newton-Raphson step.
class CountingFk : public KDL::ChainFkSolverPos_recursive {
 public:
  using KDL::ChainFkSolverPos_recursive::ChainFkSolverPos_recursive;
  using KDL::ChainFkSolverPos_recursive::JntToCart;
  int JntToCart(const KDL::JntArray& q, KDL::Frame& p, int segment = -1) override {
    ++calls;
    return KDL::ChainFkSolverPos_recursive::JntToCart(q, p, segment);
  }
  long calls = 0;
};

// ChainIkSolverPos_NR with ChainIkSolverVel_pinv: Newton-Raphson on the 6-D
// pose, stopping when every component of the pose error is below eps. The
// counts come from one untimed pass over the 12 goals after the timed loop.
void KdlNrCycle(benchmark::State& state, double eps) {
  KdlPeer peer(PaperArm());
  KDL::ChainFkSolverPos_recursive fk(peer.chain);
  KDL::ChainIkSolverVel_pinv vel(peer.chain);
  KDL::ChainIkSolverPos_NR ik(peer.chain, fk, vel, 100, eps);
  KDL::JntArray out(4);
  std::size_t i = 0;
  for (auto _ : state) {
    if (ik.CartToJnt(peer.q0, peer.goals[i], out) < 0) state.SkipWithError("KDL solve failed");
    benchmark::DoNotOptimize(out.data);
    i = (i + 1) % peer.goals.size();
  }
  CountingFk counting_fk(peer.chain);
  KDL::ChainIkSolverPos_NR counted(peer.chain, counting_fk, vel, 100, eps);
  SolveStats stats;
  for (std::size_t k = 0; k < peer.goals.size(); ++k) {
    const long before = counting_fk.calls;
    counted.CartToJnt(peer.q0, peer.goals[k], out);
    stats.Add(static_cast<int>(counting_fk.calls - before), peer.PositionErrorCm(out, k));
  }
  stats.Report(state);
}

// KDL's defaults (maxiter 100, eps 1e-6 m): how its users run it.
void BM_KdlNr_PaperTargets(benchmark::State& state) { KdlNrCycle(state, 1e-6); }
BENCHMARK(BM_KdlNr_PaperTargets);

// Stopped at our 0.032 cm (3.2e-4 m, and rad for the orientation).
void BM_KdlNr_PaperTargets_Tol032(benchmark::State& state) { KdlNrCycle(state, kOurToleranceM); }
BENCHMARK(BM_KdlNr_PaperTargets_Tol032);

// ChainIkSolverPos_LMA on the position alone: Levenberg-Marquardt, stopping
// when the weighted error's norm — here |e| — is below eps.
void KdlLmaCycle(benchmark::State& state, double eps) {
  KdlPeer peer(PaperArm());
  Eigen::Matrix<double, 6, 1> weights;
  weights << 1, 1, 1, 0, 0, 0;
  KDL::ChainIkSolverPos_LMA ik(peer.chain, weights, eps);
  KDL::JntArray out(4);
  std::size_t i = 0;
  for (auto _ : state) {
    if (ik.CartToJnt(peer.q0, peer.goals[i], out) < 0) state.SkipWithError("KDL solve failed");
    benchmark::DoNotOptimize(out.data);
    i = (i + 1) % peer.goals.size();
  }
  SolveStats stats;
  for (std::size_t k = 0; k < peer.goals.size(); ++k) {
    ik.CartToJnt(peer.q0, peer.goals[k], out);
    stats.Add(ik.lastNrOfIter, peer.PositionErrorCm(out, k));
  }
  stats.Report(state);
}

// LMA's defaults (eps 1e-5 m, maxiter 500, eps_joints 1e-15).
void BM_KdlLmaPosition_PaperTargets(benchmark::State& state) { KdlLmaCycle(state, 1e-5); }
BENCHMARK(BM_KdlLmaPosition_PaperTargets);

// Stopped at |e| < 0.032 cm, our stop rule exactly.
void BM_KdlLmaPosition_PaperTargets_Tol032(benchmark::State& state) { KdlLmaCycle(state, kOurToleranceM); }
BENCHMARK(BM_KdlLmaPosition_PaperTargets_Tol032);

}  // namespace

BENCHMARK_MAIN();
