// Workspace of every algorithm in core: all buffers sized once from a Model, so that the servo-rate
// functions allocate nothing. One Data per thread.
#pragma once

#include <vector>

#include "core/model.hpp"

namespace cosmos {

struct Data {
  explicit Data(const Model& model);

  // Kinematics (forwardKinematics, updateFramePlacements).
  std::vector<SE3> liMi;  ///< X_λ(i),i(q)
  std::vector<SE3> oMi;   ///< X_world,i(q)
  std::vector<SE3> oMf;   ///< X_world,frame(q)
  std::vector<Motion> v;  ///< body spatial velocity in the body frame
  std::vector<Motion> a;  ///< body spatial acceleration in the body frame (no gravity)

  // Inverse dynamics (rnea) and composite inertias (crba).
  std::vector<Motion> aGravity;  ///< a − X a_gravity: accelerations with gravity folded in
  std::vector<Force> f;          ///< body forces in the body frame
  std::vector<Inertia> Ycrb;     ///< composite rigid-body inertia of each subtree, body frame

  // Articulated bodies (aba, computeMinverse).
  std::vector<Matrix6> Ia;      ///< articulated-body inertia, body frame
  std::vector<Force> pa;        ///< articulated bias force, body frame; gravity forces in
                                ///< computeNonLinearEffectsAndGravity
  Matrix6X U;                   ///< U = Iᵃ S for each DOF
  MatrixX Dinv;                 ///< (Sᵀ Iᵃ S)⁻¹, block diagonal by joint
  VectorX u;                    ///< u = τ − Sᵀ pᵃ
  std::vector<Matrix6X> Fminv;  ///< per body: the force propagated upward by the M⁻¹ sweep
  std::vector<Matrix6X> Aminv;  ///< per body: the acceleration propagated downward by the sweep

  // Joint-space results.
  VectorX tau;   ///< rnea: τ [N·m]
  VectorX nle;   ///< nonLinearEffects: C(q, q̇) q̇ + g(q)
  VectorX g;     ///< computeGeneralizedGravity: g(q), the holding torque against gravity
  VectorX ddq;   ///< aba: q̈
  MatrixX M;     ///< crba: joint-space inertia, both triangles filled
  MatrixX Minv;  ///< computeMinverse: M⁻¹, both triangles filled
  Matrix6X J;    ///< computeJointJacobians: column k is joint k's motion axis in the world frame,
                 ///< at the world origin
};

/// Whether `data` is a workspace of `model`: every buffer has the size Data(model) gives it (a Data
/// built from another model, or resized since, is not). The entry points of core's algorithms
/// assert it in debug builds, with the sizes of q, q̇, q̈ and τ (Pinocchio's `model.check(data)`).
bool check(const Model& model, const Data& data);

}  // namespace cosmos
