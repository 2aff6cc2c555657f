#pragma once
/// @file
/// Fixed-size 3×3 decompositions for the IK step: SVD, truncated
/// Moore–Penrose pseudoinverse and damped least squares.

#include <Eigen/Core>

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
Eigen::Vector3d SolvePseudoInverse3(const Eigen::Matrix3d& A, const Eigen::Vector3d& b,
                                    double cutoff);

/// Damped least squares x = Aᵀ(AAᵀ + λ²I)⁻¹ b, i.e. σ/(σ² + λ²) per singular
/// direction (Buss). λ = damping > 0 in the units of A's entries.
Eigen::Vector3d SolveDamped3(const Eigen::Matrix3d& A, const Eigen::Vector3d& b, double damping);

}  // namespace mearm::kinematics
