#include "core/pseudo_inverse.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/operational_space.hpp"

namespace cosmos {

namespace {
int checkedRows(int rows) {
  if (rows > PseudoInverse::kMaxRows) {
    throw std::invalid_argument("PseudoInverse: " + std::to_string(rows) + " rows, at most " +
                                std::to_string(PseudoInverse::kMaxRows));
  }
  return rows;
}
}  // namespace

PseudoInverse::PseudoInverse(int rows, double low, double high)
    : low_(low),
      high_(high),
      gram_(MatrixX::Zero(checkedRows(rows), rows)),
      gramInv_(MatrixX::Zero(rows, rows)),
      symmetric_(Gram::Zero(rows, rows)),
      inverse_(Gram::Zero(rows, rows)),
      scaledV_(Gram::Zero(rows, rows)),
      eigen_(rows),
      llt_(rows),
      weights_(GramVector::Zero(rows)) {}

int PseudoInverse::invertSymmetric() {
  const int n = static_cast<int>(symmetric_.rows());
  llt_.compute(symmetric_);
  if (llt_.info() == Eigen::Success) {
    inverse_.setIdentity(n, n);
    llt_.solveInPlace(inverse_);
    // Every eigenvalue above high σ_max (header): S⁺ = S⁻¹. A NaN fails the test.
    const double traceInverse = inverse_.trace();
    if (traceInverse > 0.0 && 1.0 >= high_ * symmetric_.trace() * traceInverse) return n;
  }
  eigen_.compute(symmetric_);
  const auto& sigma = eigen_.eigenvalues();  // ascending
  const double scale = std::max(sigma[n - 1], 0.0);
  int rank = 0;
  weights_.resize(n);
  for (int k = 0; k < n; ++k) {
    const double w =
        scale > 0.0 ? singularDirectionWeight(sigma[k], low_ * scale, high_ * scale) : 0.0;
    weights_[k] = w > 0.0 ? w / sigma[k] : 0.0;
    rank += w > 0.0 ? 1 : 0;
  }
  scaledV_.noalias() = eigen_.eigenvectors() * weights_.asDiagonal();
  inverse_.noalias() = scaledV_ * eigen_.eigenvectors().transpose();
  return rank;
}

int PseudoInverse::computeSymmetric(const MatrixX& S, MatrixX& out) {
  // The rows with a nonzero diagonal (header), inverted alone; the others' rows of S⁺ are zero.
  int r = 0;
  for (int i = 0; i < S.rows(); ++i) {
    if (S(i, i) > 0.0) kept_[r++] = i;
  }
  symmetric_.resize(r, r);
  for (int i = 0; i < r; ++i) {
    for (int j = 0; j < r; ++j) symmetric_(i, j) = S(kept_[i], kept_[j]);
  }
  const int rank = r > 0 ? invertSymmetric() : 0;
  out.setZero(S.rows(), S.rows());  // sized as S (an empty `out` too)
  for (int i = 0; i < r; ++i) {
    for (int j = 0; j < r; ++j) out(kept_[i], kept_[j]) = inverse_(i, j);
  }
  return rank;
}

int PseudoInverse::compute(const MatrixX& A, MatrixX& out) {
  gram_.noalias() = A * A.transpose();
  const int rank = computeSymmetric(gram_, gramInv_);
  out.noalias() = A.transpose() * gramInv_;  // A⁺ = Aᵀ (A Aᵀ)⁺
  return rank;
}

}  // namespace cosmos
