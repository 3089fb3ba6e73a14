#include "core/jacobian.hpp"

#include <cassert>

#include "core/kinematics.hpp"

namespace cosmos {

const Matrix6X& computeJointJacobians(const Model& model, Data& data, const VectorX& q) {
  forwardKinematics(model, data, q);
  return computeJointJacobians(model, data);
}

const Matrix6X& computeJointJacobians(const Model& model, Data& data) {
  assert(check(model, data));
  for (int k = 0; k < model.nv; ++k) {
    data.J.col(k) = data.oMi[model.bodyOfDof[k]].actMotion(model.motionSubspace[k]);
  }
  return data.J;
}

namespace {
// A world-frame motion column [v_O; ω] (at the world origin) seen at the point p: [v_O + ω × p; ω].
template <typename Col>
void shiftToPoint(const Col& m, const Vector3& p, Eigen::Block<Matrix6X, 6, 1, true> out) {
  out.head<3>() = m.template head<3>() + m.template tail<3>().cross(p);
  out.tail<3>() = m.template tail<3>();
}
}  // namespace

void bodyPointJacobian(const Model& model, const Data& data, int body, const Vector3& p_W,
                       Matrix6X& J) {
  J.setZero();
  for (int b = body; b > 0; b = model.parent[b]) {
    for (int k = model.idxV[b]; k < model.idxV[b] + model.nvJoint[b]; ++k) {
      shiftToPoint(data.J.col(k), p_W, J.col(k));
    }
  }
}

void frameJacobian(const Model& model, const Data& data, int frame, Matrix6X& J) {
  const int body = model.frames[frame].body;
  bodyPointJacobian(model, data, body, framePlacement(model, data, frame).p, J);
}

void computeFrameJacobian(const Model& model, Data& data, const VectorX& q, int frame,
                          Matrix6X& J) {
  forwardKinematics(model, data, q);
  const int body = model.frames[frame].body;
  const Vector3 p = framePlacement(model, data, frame).p;
  J.setZero();
  for (int b = body; b > 0; b = model.parent[b]) {
    for (int k = model.idxV[b]; k < model.idxV[b] + model.nvJoint[b]; ++k) {
      shiftToPoint(data.oMi[b].actMotion(model.motionSubspace[k]), p, J.col(k));
    }
  }
}

Motion frameVelocity(const Model& model, const Data& data, int frame) {
  const Frame& F = model.frames[frame];
  const Motion vf =
      F.placement.actInvMotion(data.v[F.body]);  // in frame coordinates, at its origin
  const Matrix3 R = data.oMi[F.body].R * F.placement.R;
  Motion out;
  out.head<3>() = R * vf.head<3>();
  out.tail<3>() = R * vf.tail<3>();
  return out;
}

Motion frameClassicalAcceleration(const Model& model, const Data& data, int frame) {
  const Frame& F = model.frames[frame];
  const Motion vf = F.placement.actInvMotion(data.v[F.body]);
  const Motion af = F.placement.actInvMotion(data.a[F.body]);
  const Matrix3 R = data.oMi[F.body].R * F.placement.R;
  Motion out;
  out.head<3>() = R * (af.head<3>() + vf.tail<3>().cross(vf.head<3>()));
  out.tail<3>() = R * af.tail<3>();
  return out;
}

}  // namespace cosmos
