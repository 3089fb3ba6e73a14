// A free-floating base and its generalized Jacobian (abiko §II, §V).
//
// The root joint is floating (body 1, velocity indices 0-5, base twist ẋ_b = [v; ω] in the base
// body frame) and carries the whole robot; φ are the n = nv − 6 joints. With the joint-space
// inertia partitioned as M = [[H_b, H_bm], [H_bmᵀ, H_m]] (abiko (6)):
//   L_0 = H_b ẋ_b + H_bm φ̇, the total momentum about the base frame          abiko (1)
//   ẋ_b = J*_b φ̇ + H_b⁻¹ L_0,  J*_b = −H_b⁻¹ H_bm                           abiko (2-3)
//   ẋ_e = J*_m φ̇ + J_b H_b⁻¹ L_0,  J*_m = J_m − J_b H_b⁻¹ H_bm = J_m + J_b J*_b  abiko (4-5)
//   H* = H_m − H_bmᵀ H_b⁻¹ H_bm, the generalized inertia                      abiko (7)
// with J = [J_b, J_m] the frame Jacobian split into base and joint columns. With no external force
// L_0 is conserved, so a robot starting at rest moves its hand by ẋ_e = J*_m φ̇ alone.
//
// Recursive form (abiko (23-26)): H_b = I^C_0 is the composite inertia of the whole robot about the
// base, and column k of H_bm is X*_0k I^C_k S_k, the composite inertia of joint k's subtree moved
// by its axis, carried to the base frame — O(n) from the composite inertias, without M.
#pragma once

#include <Eigen/Cholesky>

#include "core/data.hpp"

namespace cosmos {

/// Workspace of the free-floating quantities, sized once from a model with a floating base.
struct FloatingBase {
  /// Throws std::invalid_argument unless the model's root joint is floating and carries every
  /// other body.
  explicit FloatingBase(const Model& model);

  int n;                      ///< joint DOFs, nv − 6
  Matrix6 Hb;                 ///< H_b = I^C_0, base frame [kg, kg·m, kg·m²]
  Eigen::LLT<Matrix6> HbLlt;  ///< Cholesky factor of H_b
  Matrix6X Hbm;               ///< H_bm, 6×n
  Matrix6X JbStar;            ///< J*_b, 6×n: base twist (base frame) per joint velocity
  MatrixX Hstar;              ///< H*, n×n
  Matrix6X J6;                ///< scratch: a 6×nv frame Jacobian
};

/// J*_b = −H_b⁻¹ H_bm from the blocks of data.M (crba). Returns fb.JbStar.
const Matrix6X& computeGeneralizedBaseJacobian(const Model& model, const Data& data,
                                               FloatingBase& fb);
/// J*_b by the recursion on composite inertias, from the placements data.liMi and data.oMi
/// (forwardKinematics(q)); writes data.Ycrb. Returns fb.JbStar.
const Matrix6X& computeGeneralizedBaseJacobianRecursive(const Model& model, Data& data,
                                                        FloatingBase& fb);
/// J*_m = J_m + J_b J*_b of a frame at its origin, 6×n, rows [linear; angular] world-aligned like
/// frameJacobian; reads data.J (computeJointJacobians) and fb.JbStar.
void computeGeneralizedFrameJacobian(const Model& model, const Data& data, FloatingBase& fb,
                                     int frame, Matrix6X& Jstar);
/// H* = H_m + H_bmᵀ J*_b from data.M (crba) and fb.Hbm, fb.JbStar. Returns fb.Hstar.
const MatrixX& computeGeneralizedInertia(const Model& model, const Data& data, FloatingBase& fb);

/// Total spatial momentum Σ X*_0i I_i v_i of the moving bodies, [linear; angular] in the world
/// frame about the world origin [kg·m/s, kg·m²/s], from forwardKinematics(q, v). Rotor armature
/// carries none. Conserved when no external force acts (zero gravity, no base wrench).
Force spatialMomentum(const Model& model, const Data& data);

}  // namespace cosmos
