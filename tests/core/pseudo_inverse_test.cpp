// The pseudo-inverses of core/pseudo_inverse.hpp against the SVD's: full row rank, redundant rows,
// zero rows (inverted without them), a positive definite S (the Cholesky shortcut) and the fade
// between low and high (the eigen-solver, the Cholesky shortcut does not take it).
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>

#include "allocation_counter.hpp"
#include "core/operational_space.hpp"
#include "core/pseudo_inverse.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

// A⁺ from the SVD, singular values below sqrt(1e-12) of the largest dropped (low of A Aᵀ).
MatrixX svdPinv(const MatrixX& A) {
  Eigen::JacobiSVD<MatrixX> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& s = svd.singularValues();
  VectorX inv = VectorX::Zero(s.size());
  for (int k = 0; k < s.size(); ++k) {
    if (s[k] > 1e-6 * s[0]) inv[k] = 1.0 / s[k];
  }
  return svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
}

MatrixX randomMatrix(int rows, int cols, std::mt19937& rng) {
  std::normal_distribution<double> n;
  MatrixX A(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) A(i, j) = n(rng);
  }
  return A;
}

TEST(PseudoInverse, FullRowRankRedundantAndZeroRowsMatchTheSvd) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const int rows = 1 + (trial / 3) % 6, cols = 7;
    MatrixX A = randomMatrix(rows, cols, rng);
    int rank = rows;
    const int kind = trial % 3;  // 0: full rank, 1: a repeated row, 2: zero rows
    if (kind == 1 && rows > 1) {
      A.row(rows - 1) = 2.0 * A.row(0);
      --rank;
    }
    if (kind == 2) {
      for (int i = 0; i < rows; i += 2) A.row(i).setZero();
      rank = rows / 2;
    }
    PseudoInverse pinv(rows);
    MatrixX out(cols, rows);
    const int got = pinv.compute(A, out);
    EXPECT_EQ(got, rank) << "trial " << trial;
    // Tolerance: round-off on O(1) entries of well-conditioned random matrices.
    EXPECT_LT((out - svdPinv(A)).norm(), 1e-9 * (1.0 + out.norm())) << "trial " << trial;
    EXPECT_LT((A * out * A - A).norm(), 1e-9 * (1.0 + A.norm())) << "trial " << trial;
    EXPECT_EQ(test::allocationsDuring([&] { pinv.compute(A, out); }), 0);
  }
}

TEST(PseudoInverse, PositiveDefiniteSymmetricIsTheInverse) {
  std::mt19937 rng(5);
  for (int n = 1; n <= 7; ++n) {
    const MatrixX B = randomMatrix(n, n + 2, rng);
    const MatrixX S = B * B.transpose();
    PseudoInverse pinv(n);
    MatrixX out(n, n);
    EXPECT_EQ(pinv.computeSymmetric(S, out), n);
    EXPECT_LT((S * out - MatrixX::Identity(n, n)).norm(), 1e-9) << n;
    MatrixX unsized;  // sized by the call, as the world checks pass it
    EXPECT_EQ(pinv.computeSymmetric(S, unsized), n);
    EXPECT_EQ(unsized, out);
  }
}

TEST(PseudoInverse, EigenvaluesBetweenLowAndHighAreFaded) {
  // S = V diag(1, 0.5, σ) Vᵀ: σ = 5e-11 (relative, between low 1e-12 and high 1e-10) gets the
  // weight of singularDirectionWeight; σ = 0 is dropped; σ = 2e-10 is kept whole.
  std::mt19937 rng(7);
  const Eigen::HouseholderQR<MatrixX> qr(randomMatrix(3, 3, rng));
  const MatrixX V = qr.householderQ();
  for (const double sigma : {0.0, 5e-11, 2e-10}) {
    const Vector3 d(1.0, 0.5, sigma);
    const MatrixX S = V * d.asDiagonal() * V.transpose();
    const double w = singularDirectionWeight(sigma, 1e-12, 1e-10);
    const Vector3 inv(1.0, 2.0, w > 0.0 ? w / sigma : 0.0);
    const MatrixX expected = V * inv.asDiagonal() * V.transpose();
    PseudoInverse pinv(3);
    MatrixX out(3, 3);
    EXPECT_EQ(pinv.computeSymmetric(S, out), w > 0.0 ? 3 : 2) << sigma;
    // Tolerance: the eigen-solver's round-off on 1/σ, relative to ‖S⁺‖.
    EXPECT_LT((out - expected).norm(), 1e-5 * expected.norm()) << sigma;
  }
}

}  // namespace
}  // namespace cosmos
