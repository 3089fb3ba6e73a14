#include "core/minverse.hpp"

#include <cassert>

#include "core/joint.hpp"

namespace cosmos {

namespace {
// Backward step at body i (rows r = DOFs of i, columns s = DOFs of i's subtree):
//   M⁻¹[r, r] = D⁻¹,  M⁻¹[r, s∖r] = −D⁻¹ Sᵀ F_i[:, s∖r],
//   F_i[:, s] += U M⁻¹[r, s],  F_λ[:, s] += X* F_i[:, s],  Iᵃ_λ += X* (Iᵃ − U D⁻¹ Uᵀ) X⁻¹.
// Entries of row r outside the subtree start at zero: unit torques there do not reach body i in the
// backward sweep.
template <int NV>
void backwardStep(const Model& model, Data& data, int i) {
  const int iv = model.idxV[i];
  const int end = model.subtreeEndV(i);
  const Eigen::Matrix<double, 6, NV> S = motionSubspace<NV>(model, i);
  computeArticulatedJointTerms<NV>(model, data, i);
  const Eigen::Matrix<double, 6, NV> U = data.U.middleCols<NV>(iv);
  const Eigen::Matrix<double, NV, NV> Dinv = data.Dinv.block<NV, NV>(iv, iv);

  // Column by column with fixed-size blocks: no temporaries on the heap.
  auto rows = data.Minv.middleRows<NV>(iv);
  rows.middleCols(iv, NV) = Dinv;
  Matrix6X& Fi = data.Fminv[i];
  for (int c = iv + NV; c < end; ++c) rows.col(c) = -Dinv * (S.transpose() * Fi.col(c));
  rows.rightCols(model.nv - end).setZero();

  const int lambda = model.parent[i];
  if (lambda == 0) return;
  Matrix6X& Fl = data.Fminv[lambda];
  for (int c = iv; c < end; ++c) {
    Fi.col(c) += U * rows.col(c);
    Fl.col(c) += data.liMi[i].actForce(Fi.col(c));
  }
  data.Ia[lambda] += expressInertiaMatrixIn(data.liMi[i], data.Ia[i] - U * Dinv * U.transpose());
}

// Forward step at body i, upper triangle only (columns c ≥ first DOF of i):
//   A_i[:, c] = X⁻¹ A_λ[:, c],  M⁻¹[r, c] −= D⁻¹ Uᵀ A_i[:, c],  A_i[:, c] += S M⁻¹[r, c].
template <int NV>
void forwardStep(const Model& model, Data& data, int i) {
  const int iv = model.idxV[i];
  auto rows = data.Minv.middleRows<NV>(iv);
  Matrix6X& Ai = data.Aminv[i];
  const Eigen::Matrix<double, 6, NV> S = motionSubspace<NV>(model, i);
  const int lambda = model.parent[i];
  if (lambda == 0) {
    for (int c = iv; c < model.nv; ++c) Ai.col(c) = S * rows.col(c);
    return;
  }
  const Matrix6X& Al = data.Aminv[lambda];
  const Eigen::Matrix<double, NV, 6> DU =
      data.Dinv.block<NV, NV>(iv, iv) * data.U.middleCols<NV>(iv).transpose();
  for (int c = iv; c < model.nv; ++c) {
    const Motion a = data.liMi[i].actInvMotion(Al.col(c));
    rows.col(c) -= DU * a;
    Ai.col(c) = a + S * rows.col(c);
  }
}
}  // namespace

const MatrixX& computeMinverse(const Model& model, Data& data, const VectorX& q) {
  assert(q.size() == model.nq);
  for (int i = 1; i < model.nbodies; ++i) data.liMi[i] = placementInParent(model, i, q);
  return computeMinverse(model, data);
}

const MatrixX& computeMinverse(const Model& model, Data& data) {
  assert(check(model, data));
  for (int i = 1; i < model.nbodies; ++i) {
    data.Ia[i] = model.inertia[i].matrix();
    data.Fminv[i].middleCols(model.idxV[i], model.subtreeEndV(i) - model.idxV[i]).setZero();
  }
  for (int i = model.nbodies - 1; i > 0; --i) {
    if (model.nvJoint[i] == 1) {
      backwardStep<1>(model, data, i);
    } else {
      backwardStep<6>(model, data, i);
    }
  }
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.nvJoint[i] == 1) {
      forwardStep<1>(model, data, i);
    } else {
      forwardStep<6>(model, data, i);
    }
  }
  data.Minv.triangularView<Eigen::StrictlyLower>() = data.Minv.transpose();
  return data.Minv;
}

}  // namespace cosmos
