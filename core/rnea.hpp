// Recursive Newton-Euler inverse dynamics (Featherstone 2008, Table 5.1) and the joint-space terms
// it yields: τ = M(q) q̈ + C(q, q̇) q̇ + g(q) (khatib (12) with A = M, b = C q̇).
#pragma once

#include "core/data.hpp"

namespace cosmos {

/// τ = M q̈ + C q̇ + g with the model's gravity and armature. Writes data.tau and returns it.
const VectorX& rnea(const Model& model, Data& data, const VectorX& q, const VectorX& v,
                    const VectorX& a);
/// C(q, q̇) q̇ + g(q) = rnea(q, q̇, 0). Writes data.nle.
const VectorX& nonLinearEffects(const Model& model, Data& data, const VectorX& q, const VectorX& v);
/// g(q) = rnea(q, 0, 0), the torque that holds the robot still against gravity. Writes data.g.
const VectorX& computeGeneralizedGravity(const Model& model, Data& data, const VectorX& q);
/// data.nle = C q̇ + g and data.g = g in one backward sweep, from forwardKinematics(q, v, 0) in data
/// (placements, body velocities and velocity-product accelerations): the body forces are
/// f = I (a + a_g) + v ×* I v and f_g = I a_g with a_g = [−R_iᵀ g; 0], gravity seen in body i.
void computeNonLinearEffectsAndGravity(const Model& model, Data& data);

}  // namespace cosmos
