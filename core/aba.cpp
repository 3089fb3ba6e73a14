#include "core/aba.hpp"

#include <cassert>

#include "core/joint.hpp"

namespace cosmos {

namespace {
// Pass 2 at body i with NV DOFs: U, D⁻¹ (computeArticulatedJointTerms), u = τ − Sᵀ pᵃ; the parent
// receives Iᵃ_λ += X* (Iᵃ − U D⁻¹ Uᵀ) X⁻¹ and pᵃ_λ += X* (pᵃ + Iᵃ' c + U D⁻¹ u).
template <int NV>
void backwardStep(const Model& model, Data& data, int i, const VectorX& tau) {
  const int iv = model.idxV[i];
  const Eigen::Matrix<double, 6, NV> S = motionSubspace<NV>(model, i);
  computeArticulatedJointTerms<NV>(model, data, i);
  const auto U = data.U.middleCols<NV>(iv);
  const auto Dinv = data.Dinv.block<NV, NV>(iv, iv);
  data.u.segment<NV>(iv) = tau.segment<NV>(iv) - S.transpose() * data.pa[i];
  const int lambda = model.parent[i];
  if (lambda == 0) return;
  const Matrix6 Ia = data.Ia[i] - U * Dinv * U.transpose();
  const Force pa = data.pa[i] + Ia * data.aGravity[i] + U * (Dinv * data.u.segment<NV>(iv));
  data.Ia[lambda] += expressInertiaMatrixIn(data.liMi[i], Ia);
  data.pa[lambda] += data.liMi[i].actForce(pa);
}

// Pass 3 at body i: a' = X a_λ + c, q̈ = D⁻¹ (u − Uᵀ a'), a = a' + S q̈.
template <int NV>
void forwardStep(const Model& model, Data& data, int i) {
  const int iv = model.idxV[i];
  const Motion ai = data.liMi[i].actInvMotion(data.aGravity[model.parent[i]]) + data.aGravity[i];
  const auto U = data.U.middleCols<NV>(iv);
  const Eigen::Matrix<double, NV, 1> qdd =
      data.Dinv.block<NV, NV>(iv, iv) * (data.u.segment<NV>(iv) - U.transpose() * ai);
  data.ddq.segment<NV>(iv) = qdd;
  data.aGravity[i] = ai + motionSubspace<NV>(model, i) * qdd;
}
}  // namespace

const VectorX& aba(const Model& model, Data& data, const VectorX& q, const VectorX& v,
                   const VectorX& tau) {
  assert(check(model, data) && q.size() == model.nq && v.size() == model.nv &&
         tau.size() == model.nv);
  // Pass 1: velocities, velocity-product accelerations c_i = v_i × S q̇ (kept in data.aGravity
  // until pass 3 replaces them), rigid-body inertias and bias forces pᵃ_i = v_i ×* I_i v_i.
  setRootWithGravity(model, data);
  for (int i = 1; i < model.nbodies; ++i) {
    const int lambda = model.parent[i];
    data.liMi[i] = placementInParent(model, i, q);
    const Motion vJ = jointMotion(model, i, v);
    data.v[i] = data.liMi[i].actInvMotion(data.v[lambda]) + vJ;
    data.aGravity[i] = crossMotion(data.v[i], vJ);
    const Inertia& Y = model.inertia[i];
    data.Ia[i] = Y.matrix();
    data.pa[i] = crossForce(data.v[i], Y * data.v[i]);
  }
  for (int i = model.nbodies - 1; i > 0; --i) {
    if (model.nvJoint[i] == 1) {
      backwardStep<1>(model, data, i, tau);
    } else {
      backwardStep<6>(model, data, i, tau);
    }
  }
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.nvJoint[i] == 1) {
      forwardStep<1>(model, data, i);
    } else {
      forwardStep<6>(model, data, i);
    }
  }
  return data.ddq;
}

}  // namespace cosmos
