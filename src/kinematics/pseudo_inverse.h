#pragma once
/// @file
/// Fixed-size 3×3 decompositions for the IK step: SVD, truncated
/// Moore–Penrose pseudoinverse and damped least squares.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mearm::kinematics {

/// A = U · diag(sigma) · Vᵀ with sigma sorted descending, U and V orthonormal.
struct Svd3 {
  Eigen::Matrix3d U;
  Eigen::Vector3d sigma;
  Eigen::Matrix3d V;
};

/// SVD of a 3×3 matrix by one-sided Jacobi rotations (converged to machine
/// precision in 3–5 sweeps; small singular values keep relative accuracy).
Svd3 ComputeSvd3(const Eigen::Matrix3d& A);

/// Truncated pseudoinverse V Σ⁺ Uᵀ: singular values ≤ cutoff are treated as 0.
Eigen::Matrix3d PseudoInverse3(const Eigen::Matrix3d& A, double cutoff);

/// x = A⁺ b with the same truncation. When every singular value exceeds the
/// cutoff (checked exactly: AᵀA − cutoff²·I positive definite, by Sylvester's
/// criterion) A⁺ = A⁻¹ and the solve is closed-form (Cramer's rule); otherwise
/// it goes through ComputeSvd3. Both paths give the same x.
inline Eigen::Vector3d SolvePseudoInverse3(const Eigen::Matrix3d& A, const Eigen::Vector3d& b,
                                           double cutoff);

/// The SVD path of SolvePseudoInverse3 (any rank).
Eigen::Vector3d SolveTruncatedSvd3(const Eigen::Matrix3d& A, const Eigen::Vector3d& b, double cutoff);

/// Damped least squares x = Aᵀ(AAᵀ + λ²I)⁻¹ b, i.e. σ/(σ² + λ²) per singular
/// direction (Buss). λ = damping > 0 in the units of A's entries.
Eigen::Vector3d SolveDamped3(const Eigen::Matrix3d& A, const Eigen::Vector3d& b, double damping);

inline Eigen::Vector3d SolvePseudoInverse3(const Eigen::Matrix3d& A, const Eigen::Vector3d& b,
                                           double cutoff) {
  // M = AᵀA − c²I; positive definite ⇔ σ_min(A) > c ⇔ A⁺ = A⁻¹.
  const Eigen::Vector3d c0 = A.col(0), c1 = A.col(1), c2 = A.col(2);
  const double c2sq = cutoff * cutoff;
  const double m00 = c0.dot(c0) - c2sq, m11 = c1.dot(c1) - c2sq, m22 = c2.dot(c2) - c2sq;
  const double m01 = c0.dot(c1), m02 = c0.dot(c2), m12 = c1.dot(c2);
  const double minor2 = m00 * m11 - m01 * m01;
  const double minor3 = m00 * (m11 * m22 - m12 * m12) - m01 * (m01 * m22 - m12 * m02) +
                        m02 * (m01 * m12 - m11 * m02);
  if (m00 > 0.0 && minor2 > 0.0 && minor3 > 0.0) [[likely]] {
    // Cramer's rule: the rows of A⁻¹ are the cross products of A's columns / det.
    const Eigen::Vector3d r0 = c1.cross(c2), r1 = c2.cross(c0), r2 = c0.cross(c1);
    const double inv_det = 1.0 / c0.dot(r0);
    return Eigen::Vector3d(r0.dot(b), r1.dot(b), r2.dot(b)) * inv_det;
  }
  return SolveTruncatedSvd3(A, b, cutoff);
}

}  // namespace mearm::kinematics
