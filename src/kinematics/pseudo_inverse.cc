#include "kinematics/pseudo_inverse.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace mearm::kinematics {

namespace {

// One-sided (Hestenes) Jacobi: rotates the columns of W = A·V until they are
// mutually orthogonal; then σ_k = |w_k| and u_k = w_k / σ_k. Unlike an
// eigensolver on AᵀA it keeps small singular values to relative accuracy.
void OneSidedJacobi(Eigen::Matrix3d& W, Eigen::Matrix3d& V) {
  V.setIdentity();
  constexpr int kPairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  constexpr double kEps = 1e-15;
  for (int sweep = 0; sweep < 12; ++sweep) {
    bool rotated = false;
    for (const auto& ij : kPairs) {
      const int i = ij[0], j = ij[1];
      const double alpha = W.col(i).squaredNorm(), beta = W.col(j).squaredNorm();
      const double gamma = W.col(i).dot(W.col(j));
      if (std::abs(gamma) <= kEps * std::sqrt(alpha * beta) || gamma == 0.0) continue;
      rotated = true;
      const double zeta = (beta - alpha) / (2.0 * gamma);
      const double t = std::copysign(1.0, zeta) / (std::abs(zeta) + std::sqrt(1.0 + zeta * zeta));
      const double c = 1.0 / std::sqrt(1.0 + t * t), s = c * t;
      const Eigen::Vector3d wi = W.col(i), vi = V.col(i);
      W.col(i) = c * wi - s * W.col(j);
      W.col(j) = s * wi + c * W.col(j);
      V.col(i) = c * vi - s * V.col(j);
      V.col(j) = s * vi + c * V.col(j);
    }
    if (!rotated) break;
  }
}

// Any unit vector orthogonal to unit vector a.
Eigen::Vector3d AnyOrthogonal(const Eigen::Vector3d& a) {
  const Eigen::Vector3d trial =
      std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return a.cross(trial).normalized();
}

}  // namespace

Svd3 ComputeSvd3(const Eigen::Matrix3d& A) {
  Eigen::Matrix3d W = A, V;
  OneSidedJacobi(W, V);
  Eigen::Vector3d norms(W.col(0).norm(), W.col(1).norm(), W.col(2).norm());
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int i, int j) { return norms[i] > norms[j]; });
  Svd3 out;
  for (int k = 0; k < 3; ++k) {
    out.V.col(k) = V.col(order[k]);
    out.sigma[k] = norms[order[k]];
  }
  // Columns whose norm is at rounding level carry no direction: complete U.
  const double tiny = out.sigma[0] * 1e-14;
  int rank = 0;
  for (int k = 0; k < 3 && out.sigma[k] > tiny && out.sigma[k] > 0.0; ++k) {
    out.U.col(k) = W.col(order[k]) / out.sigma[k];
    rank = k + 1;
  }
  if (rank == 0) out.U.col(0) = Eigen::Vector3d::UnitX();
  if (rank <= 1) out.U.col(1) = AnyOrthogonal(out.U.col(0));
  if (rank <= 2) out.U.col(2) = out.U.col(0).cross(out.U.col(1));
  return out;
}

Eigen::Matrix3d PseudoInverse3(const Eigen::Matrix3d& A, double cutoff) {
  const Svd3 svd = ComputeSvd3(A);
  Eigen::Matrix3d pinv = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k) {
    if (svd.sigma[k] > cutoff) pinv += svd.V.col(k) * svd.U.col(k).transpose() / svd.sigma[k];
  }
  return pinv;
}

Eigen::Vector3d SolveTruncatedSvd3(const Eigen::Matrix3d& A, const Eigen::Vector3d& b, double cutoff) {
  const Svd3 svd = ComputeSvd3(A);
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    if (svd.sigma[k] > cutoff) x += svd.V.col(k) * (svd.U.col(k).dot(b) / svd.sigma[k]);
  }
  return x;
}

Eigen::Vector3d SolveDamped3(const Eigen::Matrix3d& A, const Eigen::Vector3d& b, double damping) {
  // (AAᵀ + λ²I) is symmetric positive definite: solve by its adjugate.
  Eigen::Matrix3d M = A * A.transpose();
  M.diagonal().array() += damping * damping;
  const Eigen::Vector3d r0 = M.col(1).cross(M.col(2)), r1 = M.col(2).cross(M.col(0)),
                        r2 = M.col(0).cross(M.col(1));
  const double det = M.col(0).dot(r0);
  const Eigen::Vector3d y = Eigen::Vector3d(r0.dot(b), r1.dot(b), r2.dot(b)) / det;
  return A.transpose() * y;
}

}  // namespace mearm::kinematics
