// Jacobians of body points and frames, and the velocity-product acceleration J̇ q̇.
//
// Convention (DESIGN.md): rows [linear; angular], expressed in a frame aligned with the world and
// located at the point — ẋ = J q̇ gives the point's velocity and the body's angular velocity in
// world coordinates.
#pragma once

#include "core/data.hpp"

namespace cosmos {

/// data.J: column k = S_k mapped to the world frame at the world origin (forwardKinematics(q) is
/// run first). Returns data.J.
const Matrix6X& computeJointJacobians(const Model& model, Data& data, const VectorX& q);
/// The same at the placements data.oMi already holds (from any forwardKinematics at this q).
const Matrix6X& computeJointJacobians(const Model& model, Data& data);

/// 6×nv Jacobian of a point fixed on a body, the point given in world coordinates p_W [m], from
/// data.J (computeJointJacobians). Columns of joints that do not move the body are zero.
void bodyPointJacobian(const Model& model, const Data& data, int body, const Vector3& p_W,
                       Matrix6X& J);
/// 6×nv Jacobian of a frame at its origin, from data.J and data.oMi.
void frameJacobian(const Model& model, const Data& data, int frame, Matrix6X& J);
/// Forward kinematics plus the frame Jacobian, computing only the columns of the frame's supporting
/// joints (the cheapest way to get one frame's Jacobian from q).
void computeFrameJacobian(const Model& model, Data& data, const VectorX& q, int frame, Matrix6X& J);

/// Frame velocity [ṗ; ω] in world-aligned coordinates, from forwardKinematics(q, v).
Motion frameVelocity(const Model& model, const Data& data, int frame);
/// Classical acceleration [p̈; ω̇] of the frame origin in world-aligned coordinates, from
/// forwardKinematics(q, v, a): p̈ = a_f + ω_f × v_f in the frame's own coordinates, rotated to the
/// world. With a = 0 it is J̇ q̇ (khatib (14), h(q, q̇)).
Motion frameClassicalAcceleration(const Model& model, const Data& data, int frame);

}  // namespace cosmos
