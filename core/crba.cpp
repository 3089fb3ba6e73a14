#include "core/crba.hpp"

#include <cassert>

#include "core/joint.hpp"

namespace cosmos {

// Backward sweep: I^c_i = I_i + Σ_children X*_i,c I^c_c X_c,i. For each DOF k of body i,
// F = I^c_i S_k gives M_kk' = S_k'ᵀ F on body i, then F is carried up the chain, F ← X*_λ,j F, and
// M_k'k = S_k'ᵀ F for every DOF k' of each ancestor j.
const MatrixX& crba(const Model& model, Data& data, const VectorX& q) {
  assert(q.size() == model.nq);
  for (int i = 1; i < model.nbodies; ++i) data.liMi[i] = placementInParent(model, i, q);
  return crba(model, data);
}

const MatrixX& crba(const Model& model, Data& data) {
  assert(check(model, data));
  for (int i = 1; i < model.nbodies; ++i) data.Ycrb[i] = model.inertia[i];
  for (int i = model.nbodies - 1; i > 0; --i) {
    const int iv = model.idxV[i];
    const int nvi = model.nvJoint[i];
    for (int k = iv; k < iv + nvi; ++k) {
      Force F = data.Ycrb[i] * model.motionSubspace[k];
      for (int kk = iv; kk < iv + nvi; ++kk) data.M(kk, k) = model.motionSubspace[kk].dot(F);
      data.M(k, k) += model.armature[k];
      for (int j = i; model.parent[j] > 0;) {
        F = data.liMi[j].actForce(F);
        j = model.parent[j];
        for (int kk = model.idxV[j]; kk < model.idxV[j] + model.nvJoint[j]; ++kk) {
          const double Mkk = model.motionSubspace[kk].dot(F);
          data.M(kk, k) = Mkk;
          data.M(k, kk) = Mkk;
        }
      }
    }
    const int lambda = model.parent[i];
    if (lambda > 0) data.Ycrb[lambda] += data.Ycrb[i].expressedIn(data.liMi[i]);
  }
  return data.M;
}

}  // namespace cosmos
