// τ = Y θ (nakanishi (80)): the RNEA of Featherstone 2008, Table 5.1, with every body force written
// as a 6×10 matrix times θ_i. The body force f_i = I_i a_i + v_i ×* I_i v_i is linear in θ_i:
// I(θ) x = Φ(x) θ, so f_i = (Φ(a_i) + [v_i ×*] Φ(v_i)) θ_i = A_i θ_i, with a_i the body
// acceleration with gravity folded in. Joint k of body j carries the forces of j's subtree:
// Y(k, θ_i) = S_kᵀ X*_j,i A_i for every body i in that subtree, carried up one parent at a time.
#include "core/regressor.hpp"

#include "core/kinematics.hpp"

namespace cosmos {

namespace {

using BodyColumns = Eigen::Matrix<double, 6, 10>;

// Φ(x): I(θ) x = [m x_l − h × x_a; Ī x_a + h × x_l] = Φ(x) θ (the Inertia product, Featherstone
// (2.63)), columns in the order of θ_i.
BodyColumns inertiaColumns(const Motion& x) {
  const Vector3 l = x.head<3>();
  const Vector3 w = x.tail<3>();
  BodyColumns P = BodyColumns::Zero();
  P.col(0).head<3>() = l;
  for (int k = 0; k < 3; ++k) {
    const Vector3 e = Vector3::Unit(k);
    P.col(1 + k).head<3>() = w.cross(e);  // −e × ω
    P.col(1 + k).tail<3>() = e.cross(l);
  }
  // Ī ω with Ī = [[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]].
  P(3, 4) = w.x();
  P(3, 5) = w.y();
  P(4, 5) = w.x();
  P(3, 6) = w.z();
  P(5, 6) = w.x();
  P(4, 7) = w.y();
  P(4, 8) = w.z();
  P(5, 8) = w.y();
  P(5, 9) = w.z();
  return P;
}

}  // namespace

RegressorLayout makeRegressorLayout(const Model& model, const RegressorOptions& options) {
  RegressorLayout layout;
  layout.options = options;
  layout.bodies = model.nbodies - 1;
  layout.dofColumn.assign(model.nv, -1);
  for (int k = 0; k < model.nv; ++k) {
    if (model.jointType[model.bodyOfDof[k]] == JointType::Floating) continue;
    layout.dofColumn[k] = static_cast<int>(layout.jointDofs.size());
    layout.jointDofs.push_back(k);
  }
  const int perDof = options.viscous + options.coulomb + options.armature;
  layout.columns = 10 * layout.bodies + perDof * static_cast<int>(layout.jointDofs.size());
  return layout;
}

InertialParameters inertialParameters(const Inertia& Y) {
  InertialParameters theta;
  theta << Y.m, Y.h, Y.I(0, 0), Y.I(0, 1), Y.I(0, 2), Y.I(1, 1), Y.I(1, 2), Y.I(2, 2);
  return theta;
}

Inertia inertiaOfParameters(const InertialParameters& theta) {
  Inertia Y;
  Y.m = theta[0];
  Y.h = theta.segment<3>(1);
  Y.I << theta[4], theta[5], theta[6], theta[5], theta[7], theta[8], theta[6], theta[8], theta[9];
  return Y;
}

VectorX modelParameters(const Model& model, const RegressorLayout& layout, const VectorX& viscous,
                        const VectorX& coulomb) {
  VectorX theta = VectorX::Zero(layout.columns);
  for (int i = 1; i < model.nbodies; ++i) {
    theta.segment<10>(layout.inertial(i)) = inertialParameters(model.inertia[i]);
  }
  for (const int k : layout.jointDofs) {
    if (layout.viscous(k) >= 0 && viscous.size() > 0) theta[layout.viscous(k)] = viscous[k];
    if (layout.coulomb(k) >= 0 && coulomb.size() > 0) theta[layout.coulomb(k)] = coulomb[k];
    if (layout.armature(k) >= 0) theta[layout.armature(k)] = model.armature[k];
  }
  return theta;
}

Model modelWithParameters(const Model& model, const RegressorLayout& layout, const VectorX& theta) {
  Model out = model;
  for (int i = 1; i < model.nbodies; ++i) {
    out.inertia[i] = inertiaOfParameters(theta.segment<10>(layout.inertial(i)));
  }
  for (const int k : layout.jointDofs) {
    if (layout.armature(k) >= 0) out.armature[k] = theta[layout.armature(k)];
  }
  return out;
}

void computeRegressor(const Model& model, Data& data, const RegressorLayout& layout,
                      const VectorX& q, const VectorX& v, const VectorX& a, MatrixX& Y) {
  forwardKinematics(model, data, q, v, a);
  Y.setZero();
  for (int i = 1; i < model.nbodies; ++i) {
    Motion ai = data.a[i];
    ai.head<3>() -= data.oMi[i].R.transpose() * model.gravity;  // a_0 = −g seen in body i
    const Motion& vi = data.v[i];
    const BodyColumns Pv = inertiaColumns(vi);
    BodyColumns F = inertiaColumns(ai);
    for (int c = 0; c < 10; ++c) F.col(c) += crossForce(vi, Pv.col(c));
    const int col = layout.inertial(i);
    for (int j = i; j > 0; j = model.parent[j]) {
      for (int k = model.idxV[j]; k < model.idxV[j] + model.nvJoint[j]; ++k) {
        Y.block<1, 10>(k, col) = model.motionSubspace[k].transpose() * F;
      }
      if (model.parent[j] > 0) {
        for (int c = 0; c < 10; ++c) F.col(c) = data.liMi[j].actForce(F.col(c));
      }
    }
  }
  for (const int k : layout.jointDofs) {
    if (layout.viscous(k) >= 0) Y(k, layout.viscous(k)) = v[k];
    if (layout.coulomb(k) >= 0) Y(k, layout.coulomb(k)) = (v[k] > 0) - (v[k] < 0);
    if (layout.armature(k) >= 0) Y(k, layout.armature(k)) = a[k];
  }
}

}  // namespace cosmos
