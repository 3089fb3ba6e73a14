#include "core/operational_points_recursive.hpp"

#include "core/aba.hpp"
#include "core/jacobian.hpp"
#include "core/joint.hpp"

namespace cosmos {

OperationalPointsRecursion::OperationalPointsRecursion(const Model& model,
                                                       const OperationalPoints& ops)
    : T(ops.points.size(), Matrix6::Zero()),
      Y(ops.points.size(), Matrix6::Zero()),
      block(ops.points.size() * ops.points.size(), Matrix6::Zero()),
      next(ops.points.size()),
      aGravity(model.nbodies, Motion::Zero()),
      zero(VectorX::Zero(model.nv)),
      Jb(ops.m, 6),
      JbW(ops.m, 6) {}

namespace {

// One point's share of sweepBody on its R task rows: y = T S_k, T ← T − y D_k⁻¹ U_kᵀ.
template <int NV, int R>
void sweepPoint(const Eigen::Matrix<double, 6, NV>& S, const Eigen::Matrix<double, 6, NV>& UDinv,
                Matrix6& T, Matrix6& Y) {
  Y.topLeftCorner<R, NV>().noalias() = T.topRows<R>() * S;
  T.topRows<R>().noalias() -= Y.topLeftCorner<R, NV>() * UDinv.transpose();
}

// Steps 2-4 at body k: every point r at or below k forms y_r = T_r S_k and moves on,
// T_r ← T_r P_k (abiko (36-37)); every pair (r, s) of them gains y_r D_k⁻¹ y_sᵀ in its block of
// Γ_e⁻¹. T is kept on world coordinates (T X_k,0, X_k,0 the motion transform from the world to
// body k), where P_k = L_k X_k,λ(k) becomes the rank-NV update E − S_k D_k⁻¹ U_kᵀ with S_k and U_k
// in world coordinates (data.J's columns and X*_0,k U_k): no transform from body to body.
template <int NV>
void sweepBody(const Model& model, const Data& data, const OperationalPoints& ops,
               OperationalPointsRecursion& rec, int k) {
  const std::size_t np = ops.points.size();
  const int iv = model.idxV[k];
  const Eigen::Matrix<double, NV, NV> Dinv = data.Dinv.block<NV, NV>(iv, iv);
  const Eigen::Matrix<double, 6, NV> S = data.J.middleCols<NV>(iv);
  Eigen::Matrix<double, 6, NV> UDinv;  // U_k D_k⁻¹ in world coordinates (D⁻¹ is symmetric)
  for (int c = 0; c < NV; ++c) UDinv.col(c) = data.oMi[k].actForce(data.U.col(iv + c));
  UDinv = UDinv * Dinv;
  for (std::size_t r = 0; r < np; ++r) {
    if (rec.next[r] != k) continue;
    if (taskRows(ops.points[r].type) == 6) {
      sweepPoint<NV, 6>(S, UDinv, rec.T[r], rec.Y[r]);
    } else {
      sweepPoint<NV, 3>(S, UDinv, rec.T[r], rec.Y[r]);
    }
  }
  for (std::size_t r = 0; r < np; ++r) {
    if (rec.next[r] != k) continue;
    const Eigen::Matrix<double, 6, NV> yDinv = rec.Y[r].leftCols<NV>() * Dinv;
    for (std::size_t s = r; s < np; ++s) {
      if (rec.next[s] != k) continue;
      rec.block[r * np + s].noalias() += yDinv * rec.Y[s].leftCols<NV>().transpose();
    }
  }
  for (std::size_t r = 0; r < np; ++r) {
    if (rec.next[r] == k) rec.next[r] = model.parent[k];
  }
}

// The world-aligned classical acceleration of a frame origin from its body's spatial velocity v
// and acceleration a (body frame): [R (a_v + α × r + ω × (v_v + ω × r)); R α] (abiko (41-42)).
Motion frameAcceleration(const SE3& oMi, const Vector3& r, const Motion& v, const Motion& a) {
  const Vector3 w = v.tail<3>();
  const Vector3 vPoint = v.head<3>() + w.cross(r);
  Motion out;
  out.head<3>() = oMi.R * (a.head<3>() + a.tail<3>().cross(r) + w.cross(vPoint));
  out.tail<3>() = oMi.R * a.tail<3>();
  return out;
}

// The points' accelerations from body velocities v (nullptr: at rest) and accelerations aGravity
// with gravity folded in (a − X a_g, a_g = [g; 0], as the ABA leaves them), gravity added back:
// the folded-in term is −g at every point.
template <typename Out>
void pointAccelerations(const Model& model, const Data& data, const OperationalPoints& ops,
                        const std::vector<Motion>* v, const std::vector<Motion>& aGravity,
                        Out& out) {
  for (std::size_t k = 0; k < ops.points.size(); ++k) {
    const Frame& F = model.frames[ops.points[k].frame];
    const Motion vBody = v != nullptr ? (*v)[F.body] : Motion::Zero();
    Motion acc = frameAcceleration(data.oMi[F.body], F.placement.p, vBody, aGravity[F.body]);
    acc.head<3>() += model.gravity;
    const TaskType type = ops.points[k].type;
    out.segment(ops.firstRow[k], taskRows(type)) = acc.segment(firstTaskRow(type), taskRows(type));
  }
}

// The ABA's outward pass at rest under zero torque, a_0 = −[g; 0]: u = 0, so
// a_i = a' − S D⁻¹ Uᵀ a' with a' = X_i,λ a_λ (abiko (40) with c_i = 0 and p^A = 0). It reuses the
// articulated-body terms in data instead of a second full ABA.
template <int NV>
void gravityStep(const Model& model, const Data& data, std::vector<Motion>& a, int i) {
  const int iv = model.idxV[i];
  const Motion ai = data.liMi[i].actInvMotion(a[model.parent[i]]);
  const Eigen::Matrix<double, NV, 1> qdd =
      -(data.Dinv.block<NV, NV>(iv, iv) * (data.U.middleCols<NV>(iv).transpose() * ai));
  a[i] = ai + motionSubspace<NV>(model, i) * qdd;
}
}  // namespace

bool computeOperationalPointsRecursive(const Model& model, Data& data, const VectorX& q,
                                       const VectorX& v, OperationalPoints& ops,
                                       OperationalPointsRecursion& rec) {
  // Steps 1 and 5: the zero-torque articulated-body algorithm (velocity and gravity), then its
  // outward pass alone at rest for the gravity part (the articulated-body terms do not depend on
  // velocity or gravity).
  aba(model, data, q, v, rec.zero);
  data.oMi[0] = SE3{};
  for (int i = 1; i < model.nbodies; ++i) data.oMi[i] = data.oMi[model.parent[i]] * data.liMi[i];
  pointAccelerations(model, data, ops, &data.v, data.aGravity, ops.biasVelocity);
  rec.aGravity[0] << -model.gravity, Vector3::Zero();
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.nvJoint[i] == 1) {
      gravityStep<1>(model, data, rec.aGravity, i);
    } else {
      gravityStep<6>(model, data, rec.aGravity, i);
    }
  }
  pointAccelerations(model, data, ops, nullptr, rec.aGravity, ops.biasGravity);
  ops.biasVelocity -= ops.biasGravity;

  // Steps 2-4: Γ_e⁻¹ block by block in one inward sweep, each point's T starting from its map G
  // (abiko (38)) on world coordinates, G X_i,0 = [E, −[p]×; 0, E] at the point p, task rows on
  // top (rows below stay zero).
  computeJointJacobians(model, data);
  const std::size_t np = ops.points.size();
  for (std::size_t r = 0; r < np; ++r) {
    const Frame& F = model.frames[ops.points[r].frame];
    Matrix6 G = Matrix6::Identity();
    G.topRightCorner<3, 3>() = -skew(data.oMi[F.body].actPoint(F.placement.p));
    const TaskType type = ops.points[r].type;
    rec.Jb.middleRows(ops.firstRow[r], taskRows(type)) =
        G.middleRows(firstTaskRow(type), taskRows(type));
    rec.T[r].topRows(taskRows(type)) = rec.Jb.middleRows(ops.firstRow[r], taskRows(type));
    rec.next[r] = F.body;
  }
  for (Matrix6& block : rec.block) block.setZero();
  for (int k = model.nbodies - 1; k > 0; --k) {
    if (model.nvJoint[k] == 1) {
      sweepBody<1>(model, data, ops, rec, k);
    } else {
      sweepBody<6>(model, data, ops, rec, k);
    }
  }
  for (std::size_t r = 0; r < np; ++r) {
    for (std::size_t s = r; s < np; ++s) {
      const int mr = taskRows(ops.points[r].type), ms = taskRows(ops.points[s].type);
      const auto block = rec.block[r * np + s].topLeftCorner(mr, ms);
      ops.LambdaInv.block(ops.firstRow[r], ops.firstRow[s], mr, ms) = block;
      ops.LambdaInv.block(ops.firstRow[s], ops.firstRow[r], ms, mr) = block.transpose();
    }
  }

  // The stacked Jacobians (J*_m of a free-floating base, abiko (23-29)) for the kinematic
  // singularity test of computeOperationalPointForces: O(n) per point, like the recursions.
  computeOperationalPointJacobians(model, data, ops);
  if (ops.base == BaseMode::FreeFloating) {
    // Λ⁻¹ = Γ_e⁻¹ − J_b H_b⁻¹ J_bᵀ (abiko §VI.C); J_b = rec.Jb X_W,base, so
    // J_b H_b⁻¹ J_bᵀ = rec.Jb W rec.Jbᵀ with W = X_W,base H_b⁻¹ X_W,baseᵀ.
    const Matrix6 Xbase = data.oMi[1].motionMatrix();
    const Matrix6 W = Xbase * ops.floating->HbLlt.solve(Xbase.transpose());
    rec.JbW.noalias() = rec.Jb * W;
    ops.LambdaInv.noalias() -= rec.JbW * rec.Jb.transpose();
  }
  return computeOperationalPointForces(ops);
}

}  // namespace cosmos
