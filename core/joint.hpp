// Joint models shared by the algorithms: the joint transform X_J(q) and the motion subspace S.
#pragma once

#include <Eigen/Cholesky>

#include "core/data.hpp"

namespace cosmos {

/// X_λ(i),i(q) = jointPlacement[i] · X_J(q_i) (Featherstone (4.9), in pose form).
inline SE3 placementInParent(const Model& model, int i, const VectorX& q) {
  const SE3& X0 = model.jointPlacement[i];
  const int iq = model.idxQ[i];
  switch (model.jointType[i]) {
    case JointType::Revolute:
      return {X0.R * axisAngle(model.axis[i], q[iq]), X0.p};
    case JointType::Prismatic:
      return {X0.R, X0.p + X0.R * (model.axis[i] * q[iq])};
    case JointType::Floating: {
      // q = [x y z qw qx qy qz]; the quaternion is normalised here so a drifting one stays a
      // rotation.
      const Eigen::Quaterniond quat(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6]);
      const SE3 XJ{quat.normalized().toRotationMatrix(), q.segment<3>(iq)};
      return X0 * XJ;
    }
  }
  return X0;
}

/// The motion subspace S of body i as a 6×NV matrix in the body frame (NV = 1 or 6).
template <int NV>
Eigen::Matrix<double, 6, NV> motionSubspace(const Model& model, int i) {
  Eigen::Matrix<double, 6, NV> S;
  for (int k = 0; k < NV; ++k) S.col(k) = model.motionSubspace[model.idxV[i] + k];
  return S;
}

/// Root of the forward sweeps of RNEA and ABA: v₀ = 0 and a₀ = −g, gravity folded in as a
/// fictitious base acceleration (Featherstone 2008, §5.3).
inline void setRootWithGravity(const Model& model, Data& data) {
  data.v[0].setZero();
  data.aGravity[0].head<3>() = -model.gravity;
  data.aGravity[0].tail<3>().setZero();
}

/// S x for body i's slice of a velocity-sized vector x (x = q̇: the joint velocity S q̇; x = q̈: S q̈),
/// body frame.
inline Motion jointMotion(const Model& model, int i, const VectorX& x) {
  Motion m = Motion::Zero();
  const int iv = model.idxV[i];
  for (int k = 0; k < model.nvJoint[i]; ++k) m += model.motionSubspace[iv + k] * x[iv + k];
  return m;
}

/// The articulated-body terms of body i's joint (Featherstone 2008, Table 7.1):
/// U = Iᵃ S and D⁻¹ = (Sᵀ U + armature)⁻¹, written to data.U and data.Dinv. Reads data.Ia[i].
template <int NV>
void computeArticulatedJointTerms(const Model& model, Data& data, int i) {
  using MatD = Eigen::Matrix<double, NV, NV>;
  const int iv = model.idxV[i];
  const Eigen::Matrix<double, 6, NV> U = data.Ia[i] * motionSubspace<NV>(model, i);
  MatD D = motionSubspace<NV>(model, i).transpose() * U;
  D.diagonal() += model.armature.segment<NV>(iv);
  data.U.middleCols<NV>(iv) = U;
  if constexpr (NV == 1) {
    data.Dinv(iv, iv) = 1.0 / D(0, 0);
  } else {
    data.Dinv.block<NV, NV>(iv, iv) = D.llt().solve(MatD::Identity());
  }
}

}  // namespace cosmos
