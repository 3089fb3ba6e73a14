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
      scaledV_(MatrixX::Zero(rows, rows)),
      symmetric_(Gram::Zero(rows, rows)),
      eigen_(rows),
      weights_(VectorX::Zero(rows)) {}

int PseudoInverse::computeSymmetric(const MatrixX& S, MatrixX& out) {
  if (S.rows() == 0) return 0;
  symmetric_ = S;
  eigen_.compute(symmetric_);
  const auto& sigma = eigen_.eigenvalues();  // ascending
  const double scale = std::max(sigma[sigma.size() - 1], 0.0);
  int rank = 0;
  for (int k = 0; k < sigma.size(); ++k) {
    const double w =
        scale > 0.0 ? singularDirectionWeight(sigma[k], low_ * scale, high_ * scale) : 0.0;
    weights_[k] = w > 0.0 ? w / sigma[k] : 0.0;
    rank += w > 0.0 ? 1 : 0;
  }
  scaledV_.noalias() = eigen_.eigenvectors() * weights_.asDiagonal();
  out.noalias() = scaledV_ * eigen_.eigenvectors().transpose();
  return rank;
}

int PseudoInverse::compute(const MatrixX& A, MatrixX& out) {
  gram_.noalias() = A * A.transpose();
  const int rank = computeSymmetric(gram_, gramInv_);
  out.noalias() = A.transpose() * gramInv_;  // A⁺ = Aᵀ (A Aᵀ)⁺
  return rank;
}

}  // namespace cosmos
