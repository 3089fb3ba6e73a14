// Forward kinematics: placements, velocities and accelerations of every body (Featherstone 2008,
// §4.1, the recursive forward pass of Table 5.1), and frame placements.
#pragma once

#include "core/data.hpp"

namespace cosmos {

/// Body placements: data.liMi = X_λ(i),i(q), data.oMi = X_world,i(q).
void forwardKinematics(const Model& model, Data& data, const VectorX& q);
/// Placements and body velocities: data.v[i] = X_i,λ v_λ + S_i q̇_i (body frame).
void forwardKinematics(const Model& model, Data& data, const VectorX& q, const VectorX& v);
/// Placements, velocities and accelerations without gravity:
/// data.a[i] = X_i,λ a_λ + S_i q̈_i + v_i × S_i q̇_i (Featherstone (5.7)). With q̈ = 0 these are
/// the velocity-product accelerations, J̇ q̇ in spatial form.
void forwardKinematics(const Model& model, Data& data, const VectorX& q, const VectorX& v,
                       const VectorX& a);
/// The velocities and accelerations of forwardKinematics(q, v, a) on the placements data
/// already holds from a forwardKinematics at q: many velocities at one configuration without
/// recomputing the joint transforms.
void forwardMotion(const Model& model, Data& data, const VectorX& v, const VectorX& a);
/// data.oMf from data.oMi (call after forwardKinematics).
void updateFramePlacements(const Model& model, Data& data);
/// Placement of one frame from data.oMi.
SE3 framePlacement(const Model& model, const Data& data, int frame);

}  // namespace cosmos
