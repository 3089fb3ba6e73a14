// Moore-Penrose pseudo-inverses of small dynamic matrices, allocation-free after construction, for
// the projections of constrained and underactuated control (mistry §II-III): P = I − J_c⁺ J_c,
// [(I − B) N]⁺, [P B]⁺, and the Schur complement of the constrained dynamics.
//
// A⁺ = Aᵀ (A Aᵀ)⁺ with (A Aᵀ)⁺ = V diag(w_k / σ_k) Vᵀ from the eigen-decomposition of the symmetric
// Gram matrix. A direction whose eigenvalue σ_k, relative to the largest, lies below `low` is
// dropped (w = 0: exact rank deficiency, e.g. redundant constraints), above `high` kept (w = 1),
// and faded with the C¹ weight of core/operational_space.hpp in between, so that A⁺ stays
// continuous and bounded, ‖A⁺‖ ≤ 1 / sqrt(low σ_max), through a loss of rank: never infinite, never
// NaN. The eigen-solver works on matrices of at most kMaxRows rows held inline (Eigen's
// dynamic-size tridiagonalisation allocates its Householder workspace on every call).
//
// Two exact shortcuts keep the eigen-solver for the matrices that need it. A zero diagonal entry
// of a positive semi-definite S is a zero row and column (|S_ij|² ≤ S_ii S_jj), a zero eigenvalue
// (w = 0) that leaves the others and σ_max alone, so the rows with a nonzero diagonal are inverted
// alone: the zero rows of A (those of I − B, all but the passive joints', in (I − B) N) and of
// J_c (its constraints outside [from, until)). A positive definite S = L Lᵀ (Cholesky) has σ_min ≥
// 1 / tr(S⁻¹) and σ_max ≤ tr(S); when 1 / tr(S⁻¹) ≥ high tr(S), every w is 1 and S⁺ = S⁻¹ from the
// factor, as the eigen-solver would give it.
#pragma once

#include <array>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "core/data.hpp"

namespace cosmos {

class PseudoInverse {
 public:
  static constexpr int kMaxRows = 32;
  using Gram = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kMaxRows>;
  using GramVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1>;

  /// For matrices of `rows` ≤ kMaxRows rows (else std::invalid_argument). low < high are
  /// eigenvalues of A Aᵀ (squared singular values) relative to the largest.
  explicit PseudoInverse(int rows, double low = 1e-12, double high = 1e-10);
  /// A⁺ (cols×rows) into `out`. Returns the rank: the directions with w > 0.
  int compute(const MatrixX& A, MatrixX& out);
  /// S⁺ of a symmetric positive semi-definite S (rows×rows) into `out`. Returns the rank.
  int computeSymmetric(const MatrixX& S, MatrixX& out);

 private:
  /// inverse_ ← symmetric_⁺ (both r×r); returns the rank.
  int invertSymmetric();

  double low_, high_;
  MatrixX gram_, gramInv_;
  Gram symmetric_, inverse_, scaledV_;
  Eigen::SelfAdjointEigenSolver<Gram> eigen_;
  Eigen::LLT<Gram> llt_;
  GramVector weights_;
  std::array<int, kMaxRows> kept_{};  ///< the rows of S (or A Aᵀ) with a nonzero diagonal
};

}  // namespace cosmos
