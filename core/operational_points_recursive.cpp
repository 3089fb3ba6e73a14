#include "core/operational_points_recursive.hpp"

#include <algorithm>

#include "core/aba.hpp"
#include "core/jacobian.hpp"
#include "core/joint.hpp"

namespace cosmos {

OperationalPointsRecursion::OperationalPointsRecursion(const Model& model,
                                                       const OperationalPoints& ops)
    : Omega(model.nbodies, Matrix6::Zero()),
      T(ops.points.size() * ops.points.size(), Matrix6::Zero()),
      ancestor(ops.points.size() * ops.points.size()),
      top(ops.points.size()),
      aboveAPoint(model.nbodies, false),
      aGravity(model.nbodies, Motion::Zero()),
      zero(VectorX::Zero(model.nv)),
      Jb(ops.m, 6),
      HbInvJbt(6, ops.m) {
  const std::size_t np = ops.points.size();
  for (std::size_t r = 0; r < np; ++r) {
    top[r] = model.frames[ops.points[r].frame].body;
    for (std::size_t s = 0; s < np; ++s) {
      int i = model.frames[ops.points[r].frame].body;
      int j = model.frames[ops.points[s].frame].body;
      // A parent's index is below its children's.
      while (i != j) {
        if (i > j) {
          i = model.parent[i];
        } else {
          j = model.parent[j];
        }
      }
      ancestor[r * np + s] = i;
      top[r] = std::min(top[r], i);
    }
    for (int i = model.frames[ops.points[r].frame].body; i > 0; i = model.parent[i]) {
      aboveAPoint[i] = true;
    }
  }
}

namespace {

// Y = X Λ Xᵀ of a symmetric motion-space Λ = [[A, B], [Bᵀ, C]] given in λ, for X = X_i,λ the
// motion transform of liMi = X_λ,i = (R, p) inverted: with P = [p]×, X = diag(Rᵀ, Rᵀ) [[E, −P],
// [0, E]], so Y = diag(Rᵀ, Rᵀ) [[A − P Bᵀ + B' P, B'], [B'ᵀ, C]] diag(R, R) with B' = B − P C.
Matrix6 expressMotionMatrixIn(const SE3& liMi, const Matrix6& Lambda) {
  const Matrix3 P = skew(liMi.p);
  const auto C = Lambda.bottomRightCorner<3, 3>();
  const Matrix3 B = Lambda.topRightCorner<3, 3>() - P * C;
  const Matrix3 A = Lambda.topLeftCorner<3, 3>() - P * Lambda.bottomLeftCorner<3, 3>() + B * P;
  const Matrix3& R = liMi.R;
  Matrix6 Y;
  Y.topLeftCorner<3, 3>().noalias() = R.transpose() * A * R;
  Y.topRightCorner<3, 3>().noalias() = R.transpose() * B * R;
  Y.bottomLeftCorner<3, 3>() = Y.topRightCorner<3, 3>().transpose();
  Y.bottomRightCorner<3, 3>().noalias() = R.transpose() * C * R;
  return Y;
}

// Step 2 at body i (abiko (36)): Λ_i,i = S D⁻¹ Sᵀ + L Y Lᵀ with Y = X_i,λ Λ_λ,λ X_i,λᵀ and
// L = E − S D⁻¹ Uᵀ, from the articulated-body terms the ABA left in data. For one DOF, with
// w = Y U: Λ_i,i = Y − D⁻¹ (S wᵀ + w Sᵀ) + (D⁻² Uᵀ w + D⁻¹) S Sᵀ = Y − (S zᵀ + z Sᵀ), one
// symmetric rank-2 update with z = D⁻¹ w − ½ (D⁻² Uᵀ w + D⁻¹) S.
template <int NV>
void outwardStep(const Model& model, const Data& data, OperationalPointsRecursion& rec, int i) {
  const int iv = model.idxV[i];
  const Eigen::Matrix<double, 6, NV> S = motionSubspace<NV>(model, i);
  const Eigen::Matrix<double, 6, NV> U = data.U.middleCols<NV>(iv);
  const Eigen::Matrix<double, NV, NV> Dinv = data.Dinv.block<NV, NV>(iv, iv);
  const Matrix6 Y = expressMotionMatrixIn(data.liMi[i], rec.Omega[model.parent[i]]);
  Matrix6& Omega = rec.Omega[i];
  if constexpr (NV == 1) {
    const double d = Dinv(0, 0);
    const Motion w = Y * U;
    const Motion z = d * w - (0.5 * (d * d * U.col(0).dot(w) + d)) * S;
    Omega = Y;
    Omega.noalias() -= S * z.transpose();
    Omega.noalias() -= z * S.transpose();
  } else {
    Matrix6 L = Matrix6::Identity();
    L.noalias() -= S * Dinv * U.transpose();
    Omega.noalias() = S * Dinv * S.transpose();
    Omega.noalias() += L * Y * L.transpose();
  }
}

// T ← T L_k X_k,λ(k), one step of T_i = P_i P_λ(i) ⋯ (abiko (37)) on the R task rows of T:
// T L = T − (T S) D⁻¹ Uᵀ, and the rows of (T L) X are those of T L moved as forces by
// X_k,λᵀ = X*_λ,k: [T_l, T_a] → [T_l Rᵀ, T_a Rᵀ − T_l Rᵀ [p]×].
template <int NV, int R>
void propagateUp(const Model& model, const Data& data, int k, Eigen::Matrix<double, R, 6>& T) {
  const int iv = model.idxV[k];
  const Eigen::Matrix<double, R, NV> TSDinv =
      T * motionSubspace<NV>(model, k) * data.Dinv.block<NV, NV>(iv, iv);
  T.noalias() -= TSDinv * data.U.middleCols<NV>(iv).transpose();
  const SE3& X = data.liMi[k];
  const Eigen::Matrix<double, R, 3> Tl = T.template leftCols<3>() * X.R.transpose();
  T.template rightCols<3>() = T.template rightCols<3>() * X.R.transpose() - Tl * skew(X.p);
  T.template leftCols<3>() = Tl;
}

// Step 3 for point r with R task rows: T = G_r's rows, G = [R, −R [r]×; 0, R] (abiko (38)), walked
// from its body down to the highest common ancestor it shares with another point, left in
// rec.T[r, s] at the common ancestor with point s: one walk per point for all its pairs.
template <int R>
void walkDown(const Model& model, const Data& data, const OperationalPoints& ops,
              OperationalPointsRecursion& rec, std::size_t r) {
  const std::size_t np = ops.points.size();
  const Frame& F = model.frames[ops.points[r].frame];
  const Matrix3& Rw = data.oMi[F.body].R;
  Matrix6 G = Matrix6::Zero();
  G.topLeftCorner<3, 3>() = Rw;
  G.topRightCorner<3, 3>().noalias() = -Rw * skew(F.placement.p);
  G.bottomRightCorner<3, 3>() = Rw;
  Eigen::Matrix<double, R, 6> T = G.middleRows<R>(firstTaskRow(ops.points[r].type));
  for (int i = F.body;; i = model.parent[i]) {
    for (std::size_t s = 0; s < np; ++s) {
      if (rec.ancestor[r * np + s] == i) rec.T[r * np + s].topRows<R>() = T;
    }
    if (i == rec.top[r]) break;
    if (model.nvJoint[i] == 1) {
      propagateUp<1, R>(model, data, i, T);
    } else {
      propagateUp<6, R>(model, data, i, T);
    }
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

  // Step 2: Λ_i,i outward from Λ_0,0 = 0.
  rec.Omega[0].setZero();
  for (int i = 1; i < model.nbodies; ++i) {
    if (!rec.aboveAPoint[i]) continue;
    if (model.nvJoint[i] == 1) {
      outwardStep<1>(model, data, rec, i);
    } else {
      outwardStep<6>(model, data, rec, i);
    }
  }

  // Steps 3 and 4: Γ_e⁻¹ block by block, Λ_r,s = T_r Λ_c,c T_sᵀ at their common ancestor c
  // (abiko (37-38)).
  const std::size_t np = ops.points.size();
  for (std::size_t r = 0; r < np; ++r) {
    if (taskRows(ops.points[r].type) == 6) {
      walkDown<6>(model, data, ops, rec, r);
    } else {
      walkDown<3>(model, data, ops, rec, r);
    }
  }
  for (std::size_t r = 0; r < np; ++r) {
    for (std::size_t s = r; s < np; ++s) {
      const Matrix6 block =
          rec.T[r * np + s] * rec.Omega[rec.ancestor[r * np + s]] * rec.T[s * np + r].transpose();
      const int mr = taskRows(ops.points[r].type), ms = taskRows(ops.points[s].type);
      ops.LambdaInv.block(ops.firstRow[r], ops.firstRow[s], mr, ms) = block.topLeftCorner(mr, ms);
      ops.LambdaInv.block(ops.firstRow[s], ops.firstRow[r], ms, mr) =
          block.topLeftCorner(mr, ms).transpose();
    }
  }

  // The stacked Jacobians (J*_m of a free-floating base, abiko (23-29)) for the kinematic
  // singularity test of computeOperationalPointForces: O(n) per point, like the recursions.
  computeJointJacobians(model, data);
  computeOperationalPointJacobians(model, data, ops);
  if (ops.base == BaseMode::FreeFloating) {
    // Λ⁻¹ = Γ_e⁻¹ − J_b H_b⁻¹ J_bᵀ (abiko §VI.C); J_b of a point = [E, −[p]×; 0, E] X_W,base.
    FloatingBase& fb = *ops.floating;
    const Matrix6 Xbase = data.oMi[1].motionMatrix();
    for (std::size_t k = 0; k < ops.points.size(); ++k) {
      const Frame& F = model.frames[ops.points[k].frame];
      Matrix6 shift = Matrix6::Identity();
      shift.topRightCorner<3, 3>() = -skew(data.oMi[F.body].actPoint(F.placement.p));
      const Matrix6 JbPoint = shift * Xbase;
      const TaskType type = ops.points[k].type;
      rec.Jb.middleRows(ops.firstRow[k], taskRows(type)) =
          JbPoint.middleRows(firstTaskRow(type), taskRows(type));
    }
    rec.HbInvJbt = rec.Jb.transpose();
    fb.HbLlt.solveInPlace(rec.HbInvJbt);
    ops.LambdaInv.noalias() -= rec.Jb * rec.HbInvJbt;
  }
  return computeOperationalPointForces(ops);
}

}  // namespace cosmos
