#include "core/operational_points_recursive.hpp"

#include "core/aba.hpp"
#include "core/joint.hpp"

namespace cosmos {

OperationalPointsRecursion::OperationalPointsRecursion(const Model& model,
                                                       const OperationalPoints& ops)
    : P(model.nbodies, Matrix6::Zero()),
      Omega(model.nbodies, Matrix6::Zero()),
      G(ops.points.size(), Matrix6::Zero()),
      zero(VectorX::Zero(model.nv)),
      Jb(ops.m, 6),
      HbInvJbt(6, ops.m) {}

namespace {
int taskRows(TaskType type) { return type == TaskType::Pose ? 6 : 3; }
int firstTaskRow(TaskType type) { return type == TaskType::Orientation ? 3 : 0; }

// Step 2 at body i (abiko (36)): P_i and Λ_i,i from the articulated-body terms the ABA left in
// data.
template <int NV>
void outwardStep(const Model& model, const Data& data, OperationalPointsRecursion& rec, int i) {
  const int iv = model.idxV[i];
  const Eigen::Matrix<double, 6, NV> S = motionSubspace<NV>(model, i);
  const Eigen::Matrix<double, NV, NV> Dinv = data.Dinv.block<NV, NV>(iv, iv);
  const Eigen::Matrix<double, 6, NV> SDinv = S * Dinv;
  Matrix6 Lt = Matrix6::Identity();
  Lt.noalias() -= SDinv * data.U.middleCols<NV>(iv).transpose();
  rec.P[i].noalias() = Lt * data.liMi[i].inverse().motionMatrix();
  rec.Omega[i].noalias() = SDinv * S.transpose();
  rec.Omega[i].noalias() += rec.P[i] * rec.Omega[model.parent[i]] * rec.P[i].transpose();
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

// The points' accelerations from data.v and data.aGravity (ABA with zero torque), gravity added
// back: aGravity holds a − X a_g with a_g = [g; 0], which is −g at every point.
template <typename Out>
void pointAccelerations(const Model& model, const Data& data, const OperationalPoints& ops,
                        Out& out) {
  for (std::size_t k = 0; k < ops.points.size(); ++k) {
    const Frame& F = model.frames[ops.points[k].frame];
    Motion acc =
        frameAcceleration(data.oMi[F.body], F.placement.p, data.v[F.body], data.aGravity[F.body]);
    acc.head<3>() += model.gravity;
    const TaskType type = ops.points[k].type;
    out.segment(ops.firstRow[k], taskRows(type)) = acc.segment(firstTaskRow(type), taskRows(type));
  }
}
}  // namespace

bool computeOperationalPointsRecursive(const Model& model, Data& data, const VectorX& q,
                                       const VectorX& v, OperationalPoints& ops,
                                       OperationalPointsRecursion& rec) {
  // Steps 1 and 5: zero-torque articulated-body passes, gravity alone then velocity and gravity.
  // Both leave the same articulated-body inertias (they do not depend on velocity).
  const bool gravity = !model.gravity.isZero(0.0);
  data.oMi[0] = SE3{};
  if (gravity) {
    aba(model, data, q, rec.zero, rec.zero);
    for (int i = 1; i < model.nbodies; ++i) data.oMi[i] = data.oMi[model.parent[i]] * data.liMi[i];
    pointAccelerations(model, data, ops, ops.biasGravity);
  } else {
    ops.biasGravity.setZero();
  }
  aba(model, data, q, v, rec.zero);
  if (!gravity) {
    for (int i = 1; i < model.nbodies; ++i) data.oMi[i] = data.oMi[model.parent[i]] * data.liMi[i];
  }
  pointAccelerations(model, data, ops, ops.biasVelocity);
  ops.biasVelocity -= ops.biasGravity;

  // Step 2: Λ_i,i outward from Λ_0,0 = 0.
  rec.Omega[0].setZero();
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.nvJoint[i] == 1) {
      outwardStep<1>(model, data, rec, i);
    } else {
      outwardStep<6>(model, data, rec, i);
    }
  }

  // Step 4's maps G = [R, −R [r]×; 0, R] (abiko (38)).
  for (std::size_t k = 0; k < ops.points.size(); ++k) {
    const Frame& F = model.frames[ops.points[k].frame];
    const Matrix3& R = data.oMi[F.body].R;
    Matrix6& G = rec.G[k];
    G.setZero();
    G.topLeftCorner<3, 3>() = R;
    G.topRightCorner<3, 3>().noalias() = -R * skew(F.placement.p);
    G.bottomRightCorner<3, 3>() = R;
  }

  // Step 3 and 4: Γ_e⁻¹ block by block (abiko (37-38)).
  for (std::size_t r = 0; r < ops.points.size(); ++r) {
    for (std::size_t s = r; s < ops.points.size(); ++s) {
      int i = model.frames[ops.points[r].frame].body;
      int j = model.frames[ops.points[s].frame].body;
      Matrix6 Ti = rec.G[r], Tj = rec.G[s];  // G_i T_i, G_j T_j as they grow
      // Up to the deepest common ancestor: a parent's index is below its children's.
      while (i != j) {
        if (i > j) {
          Ti = Ti * rec.P[i];
          i = model.parent[i];
        } else {
          Tj = Tj * rec.P[j];
          j = model.parent[j];
        }
      }
      const Matrix6 block = Ti * rec.Omega[i] * Tj.transpose();
      const TaskType tr = ops.points[r].type, ts = ops.points[s].type;
      ops.LambdaInv.block(ops.firstRow[r], ops.firstRow[s], taskRows(tr), taskRows(ts)) =
          block.block(firstTaskRow(tr), firstTaskRow(ts), taskRows(tr), taskRows(ts));
      ops.LambdaInv.block(ops.firstRow[s], ops.firstRow[r], taskRows(ts), taskRows(tr)) =
          block.block(firstTaskRow(tr), firstTaskRow(ts), taskRows(tr), taskRows(ts)).transpose();
    }
  }

  if (ops.base == BaseMode::FreeFloating) {
    // Λ⁻¹ = Γ_e⁻¹ − J_b H_b⁻¹ J_bᵀ (abiko §VI.C); J_b of a point = [E, −[p]×; 0, E] X_W,base.
    FloatingBase& fb = *ops.floating;
    computeGeneralizedBaseJacobianRecursive(model, data, fb);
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
