#include "core/floating_base.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/jacobian.hpp"

namespace cosmos {

FloatingBase::FloatingBase(const Model& model)
    : n(model.nv - 6),
      Hb(Matrix6::Zero()),
      HbLlt(6),
      Hbm(Matrix6X::Zero(6, std::max(model.nv - 6, 0))),
      JbStar(Matrix6X::Zero(6, std::max(model.nv - 6, 0))),
      Hstar(MatrixX::Zero(std::max(model.nv - 6, 0), std::max(model.nv - 6, 0))),
      J6(Matrix6X::Zero(6, model.nv)) {
  if (!model.hasFloatingBase() || model.subtreeEnd[1] != model.nbodies) {
    throw std::invalid_argument("FloatingBase: model '" + model.name +
                                "' has no floating root joint carrying every body");
  }
}

namespace {
// J*_b = −H_b⁻¹ H_bm (abiko (3)), in place.
void solveBaseJacobian(FloatingBase& fb) {
  fb.HbLlt.compute(fb.Hb);
  const Matrix6 HbInv = fb.HbLlt.solve(Matrix6::Identity());
  fb.JbStar.noalias() = -HbInv * fb.Hbm;
}
}  // namespace

const Matrix6X& computeGeneralizedBaseJacobian(const Model& /*model*/, const Data& data,
                                               FloatingBase& fb) {
  fb.Hb = data.M.topLeftCorner<6, 6>();
  fb.Hbm = data.M.topRightCorner(6, fb.n);
  solveBaseJacobian(fb);
  return fb.JbStar;
}

const Matrix6X& computeGeneralizedBaseJacobianRecursive(const Model& model, Data& data,
                                                        FloatingBase& fb) {
  // Composite inertias I^C_h = I_h + Σ X*_hi I^C_i X_ih (abiko (19)), body frames.
  for (int i = 1; i < model.nbodies; ++i) data.Ycrb[i] = model.inertia[i];
  for (int i = model.nbodies - 1; i > 1; --i) {
    data.Ycrb[model.parent[i]] += data.Ycrb[i].expressedIn(data.liMi[i]);
  }
  // H_b = I^C_0 and column k of H_bm = X*_0k I^C_k S_k (abiko (23-25)).
  fb.Hb = data.Ycrb[1].matrix();
  fb.Hb.diagonal() += model.armature.head<6>();
  const SE3 baseInv = data.oMi[1].inverse();
  for (int i = 2; i < model.nbodies; ++i) {
    const SE3 X0i = baseInv * data.oMi[i];
    for (int k = model.idxV[i]; k < model.idxV[i] + model.nvJoint[i]; ++k) {
      fb.Hbm.col(k - 6) = X0i.actForce(data.Ycrb[i] * model.motionSubspace[k]);
    }
  }
  solveBaseJacobian(fb);
  return fb.JbStar;
}

void computeGeneralizedFrameJacobian(const Model& model, const Data& data, FloatingBase& fb,
                                     int frame, Matrix6X& Jstar) {
  // J*_m = J_m + J_b J*_b (abiko (5), the frame form abiko (27-29)).
  frameJacobian(model, data, frame, fb.J6);
  Jstar = fb.J6.rightCols(fb.n);
  Jstar.noalias() += fb.J6.leftCols<6>() * fb.JbStar;
}

const MatrixX& computeGeneralizedInertia(const Model& /*model*/, const Data& data,
                                         FloatingBase& fb) {
  // H* = H_m − H_bmᵀ H_b⁻¹ H_bm = H_m + H_bmᵀ J*_b (abiko (7)).
  fb.Hstar = data.M.bottomRightCorner(fb.n, fb.n);
  fb.Hstar.noalias() += fb.Hbm.transpose() * fb.JbStar;
  return fb.Hstar;
}

Force spatialMomentum(const Model& model, const Data& data) {
  Force L = Force::Zero();
  for (int i = 1; i < model.nbodies; ++i) {
    L += data.oMi[i].actForce(model.inertia[i] * data.v[i]);
  }
  return L;
}

}  // namespace cosmos
