#include "core/rnea.hpp"

#include <cassert>

#include "core/joint.hpp"

namespace cosmos {

namespace {
// One RNEA sweep into `out`. Gravity enters as a fictitious base acceleration a_0 = −g.
// Forward: v_i = X_i,λ v_λ + S q̇, a_i = X_i,λ a_λ + S q̈ + v_i × S q̇, f_i = Y_i a_i + v_i ×* Y_i
// v_i. Backward: τ_i = S_iᵀ f_i (+ armature q̈), f_λ += X*_λ,i f_i.
template <bool WithVelocity, bool WithAcceleration>
void rneaPass(const Model& model, Data& data, const VectorX& q, const VectorX* v, const VectorX* a,
              VectorX& out) {
  assert(check(model, data) && q.size() == model.nq && (v == nullptr || v->size() == model.nv) &&
         (a == nullptr || a->size() == model.nv));
  setRootWithGravity(model, data);
  for (int i = 1; i < model.nbodies; ++i) {
    const int lambda = model.parent[i];
    data.liMi[i] = placementInParent(model, i, q);
    Motion ai = data.liMi[i].actInvMotion(data.aGravity[lambda]);
    if constexpr (WithVelocity) {
      const Motion vJ = jointMotion(model, i, *v);
      data.v[i] = data.liMi[i].actInvMotion(data.v[lambda]) + vJ;
      ai += crossMotion(data.v[i], vJ);
    }
    if constexpr (WithAcceleration) ai += jointMotion(model, i, *a);
    data.aGravity[i] = ai;
    data.f[i] = model.inertia[i] * ai;
    if constexpr (WithVelocity) {
      data.f[i] += crossForce(data.v[i], model.inertia[i] * data.v[i]);
    }
  }
  for (int i = model.nbodies - 1; i > 0; --i) {
    const int iv = model.idxV[i];
    for (int k = 0; k < model.nvJoint[i]; ++k) {
      out[iv + k] = model.motionSubspace[iv + k].dot(data.f[i]);
      if constexpr (WithAcceleration) out[iv + k] += model.armature[iv + k] * (*a)[iv + k];
    }
    const int lambda = model.parent[i];
    if (lambda > 0) data.f[lambda] += data.liMi[i].actForce(data.f[i]);
  }
}
}  // namespace

const VectorX& rnea(const Model& model, Data& data, const VectorX& q, const VectorX& v,
                    const VectorX& a) {
  rneaPass<true, true>(model, data, q, &v, &a, data.tau);
  return data.tau;
}

const VectorX& nonLinearEffects(const Model& model, Data& data, const VectorX& q,
                                const VectorX& v) {
  rneaPass<true, false>(model, data, q, &v, nullptr, data.nle);
  return data.nle;
}

const VectorX& computeGeneralizedGravity(const Model& model, Data& data, const VectorX& q) {
  rneaPass<false, false>(model, data, q, nullptr, nullptr, data.g);
  return data.g;
}

void computeNonLinearEffectsAndGravity(const Model& model, Data& data) {
  assert(check(model, data));
  // data.f carries f (velocity and gravity), data.pa carries f_g (gravity only).
  for (int i = 1; i < model.nbodies; ++i) {
    const Inertia& Y = model.inertia[i];
    Motion ag = Motion::Zero();
    ag.head<3>().noalias() = -(data.oMi[i].R.transpose() * model.gravity);
    data.pa[i] = Y * ag;
    data.f[i] = Y * (data.a[i] + ag) + crossForce(data.v[i], Y * data.v[i]);
  }
  for (int i = model.nbodies - 1; i > 0; --i) {
    const int iv = model.idxV[i];
    for (int k = 0; k < model.nvJoint[i]; ++k) {
      data.nle[iv + k] = model.motionSubspace[iv + k].dot(data.f[i]);
      data.g[iv + k] = model.motionSubspace[iv + k].dot(data.pa[i]);
    }
    const int lambda = model.parent[i];
    if (lambda > 0) {
      data.f[lambda] += data.liMi[i].actForce(data.f[i]);
      data.pa[lambda] += data.liMi[i].actForce(data.pa[i]);
    }
  }
}

}  // namespace cosmos
