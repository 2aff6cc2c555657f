#include "kinematics/pseudo_inverse.h"

#include <random>

#include <Eigen/SVD>
#include <gtest/gtest.h>

namespace mearm::kinematics {
namespace {

Eigen::Matrix3d RandomMatrix(std::mt19937_64& rng, double scale = 30.0) {
  std::normal_distribution<double> n(0.0, scale);
  Eigen::Matrix3d A;
  for (int i = 0; i < 9; ++i) A(i) = n(rng);
  return A;
}

// A random matrix with chosen singular values.
Eigen::Matrix3d WithSingularValues(std::mt19937_64& rng, const Eigen::Vector3d& sigma) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(RandomMatrix(rng), Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * sigma.asDiagonal() * svd.matrixV().transpose();
}

Eigen::Matrix3d ReferencePinv(const Eigen::Matrix3d& A, double cutoff) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d inv = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    if (svd.singularValues()[k] > cutoff) inv[k] = 1.0 / svd.singularValues()[k];
  }
  return svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
}

TEST(Svd3, ReconstructsAndMatchesEigen) {
  std::mt19937_64 rng(1);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Matrix3d A = RandomMatrix(rng);
    const Svd3 s = ComputeSvd3(A);
    const Eigen::Vector3d ref = Eigen::JacobiSVD<Eigen::Matrix3d>(A).singularValues();
    ASSERT_LT((s.sigma - ref).norm(), 1e-9 * ref[0]);
    ASSERT_LT((s.U * s.sigma.asDiagonal() * s.V.transpose() - A).norm(), 1e-9 * ref[0]);
    ASSERT_LT((s.U.transpose() * s.U - Eigen::Matrix3d::Identity()).norm(), 1e-9);
    ASSERT_LT((s.V.transpose() * s.V - Eigen::Matrix3d::Identity()).norm(), 1e-9);
    ASSERT_GE(s.sigma[0], s.sigma[1]);
    ASSERT_GE(s.sigma[1], s.sigma[2]);
  }
}

TEST(Svd3, HandlesRankDeficientAndZeroMatrices) {
  std::mt19937_64 rng(2);
  for (const Eigen::Vector3d& sigma :
       {Eigen::Vector3d(40, 10, 0), Eigen::Vector3d(25, 0, 0), Eigen::Vector3d(0, 0, 0),
        Eigen::Vector3d(30, 30, 30), Eigen::Vector3d(30, 30, 1e-9)}) {
    const Eigen::Matrix3d A = WithSingularValues(rng, sigma);
    const Svd3 s = ComputeSvd3(A);
    EXPECT_TRUE(s.U.allFinite() && s.V.allFinite() && s.sigma.allFinite());
    EXPECT_LT((s.sigma - sigma).norm(), 1e-12 * (1 + sigma[0]));
    EXPECT_LT((s.U * s.sigma.asDiagonal() * s.V.transpose() - A).norm(), 1e-9 * (1 + sigma[0]));
    EXPECT_LT((s.U.transpose() * s.U - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  }
}

TEST(PseudoInverse3, SatisfiesPenroseConditionsAndMatchesEigen) {
  std::mt19937_64 rng(3);
  for (int k = 0; k < 1000; ++k) {
    // Full rank, a kept small σ (1e-4 > cutoff) or an exact zero (dropped).
    const double cutoff = 1e-6;
    const Eigen::Matrix3d A = k % 2 ? RandomMatrix(rng)
                                    : WithSingularValues(rng, Eigen::Vector3d(50, 5, k % 4 ? 0.0 : 1e-4));
    const Eigen::Matrix3d P = PseudoInverse3(A, cutoff);
    ASSERT_LT((P - ReferencePinv(A, cutoff)).norm(), 1e-7 * (1 + P.norm()));
    ASSERT_LT((A * P * A - A).norm(), 1e-8 * (1 + A.norm()));
    ASSERT_LT((P * A * P - P).norm(), 1e-8 * (1 + P.norm()) * (1 + P.norm()));
    ASSERT_LT(((A * P).transpose() - A * P).norm(), 1e-8);
    ASSERT_LT(((P * A).transpose() - P * A).norm(), 1e-8);
  }
}

TEST(SolvePseudoInverse3, ClosedFormPathEqualsSvdPath) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  int fast = 0, slow = 0;
  for (int k = 0; k < 4000; ++k) {
    // Singular values straddle the cutoff so both paths run.
    const double smallest = std::pow(10.0, -5.0 + 5.0 * (k % 100) / 100.0);  // 1e-5 .. 1
    const double cutoff = 1e-2;
    if (std::abs(smallest / cutoff - 1.0) < 0.01) continue;  // the boundary itself is a coin toss
    const Eigen::Matrix3d A = WithSingularValues(rng, Eigen::Vector3d(60, 20, smallest));
    const Eigen::Vector3d b(n(rng), n(rng), n(rng));
    const Eigen::Vector3d x = SolvePseudoInverse3(A, b, cutoff);
    const Eigen::Vector3d ref = ReferencePinv(A, cutoff) * b;
    ASSERT_TRUE(x.allFinite());
    ASSERT_LT((x - ref).norm(), 1e-7 * (1 + ref.norm())) << "smallest sigma " << smallest;
    (smallest > cutoff ? fast : slow)++;
  }
  EXPECT_GT(fast, 1000);
  EXPECT_GT(slow, 1000);
}

TEST(SolvePseudoInverse3, ZeroMatrixGivesZeroStep) {
  const Eigen::Vector3d x = SolvePseudoInverse3(Eigen::Matrix3d::Zero(), Eigen::Vector3d(1, 2, 3), 1e-3);
  EXPECT_EQ(x, Eigen::Vector3d::Zero());
}

TEST(SolveDamped3, DampsEverySingularDirection) {
  std::mt19937_64 rng(5);
  const double lambda = 2.0;
  for (int k = 0; k < 500; ++k) {
    const Eigen::Matrix3d A = WithSingularValues(rng, Eigen::Vector3d(40, 8, k % 3 ? 0.5 : 0.0));
    const Eigen::Vector3d b(1.0, -2.0, 0.5);
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Vector3d gain;
    for (int i = 0; i < 3; ++i) {
      const double s = svd.singularValues()[i];
      gain[i] = s / (s * s + lambda * lambda);
    }
    const Eigen::Vector3d ref = svd.matrixV() * gain.asDiagonal() * svd.matrixU().transpose() * b;
    ASSERT_LT((SolveDamped3(A, b, lambda) - ref).norm(), 1e-10);
  }
}

}  // namespace
}  // namespace mearm::kinematics
