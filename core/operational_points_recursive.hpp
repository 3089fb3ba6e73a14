// The operational-space inverse inertia and bias of several operational points by articulated-body
// recursions, O(n) for a fixed number of points and without M⁻¹ (abiko §VI.B, the extension of
// Chang & Khatib 2000 to a floating base; Featherstone 2008, §7.3, for the articulated bodies).
//
// 1. Inward (abiko (35, 39)): the articulated-body inertias I^A_i with U_i = I^A_i S_i,
//    D_i = S_iᵀ U_i (β_i of the paper), and the bias forces pᵃ_i of zero joint torque — the
//    backward pass of the articulated-body algorithm (core/aba.hpp), run as it is.
// 2. Outward (abiko (36)): the inverse inertia a body sees for a force applied to it,
//    Λ_i,i = S_i D_i⁻¹ S_iᵀ + P_i Λ_h,h P_iᵀ with P_i = (E − S_i D_i⁻¹ U_iᵀ) X_i,h = ^hLᵀ of the
//    paper, h = λ(i); Λ_0,0 = 0 at the fixed root, so that a floating base (S = E) starts at
//    Λ_1,1 = (I^A_1)⁻¹ as in the paper. P_i is never formed: the congruence and the rank-NV
//    projection are applied in turn.
// 3. Cross-coupling (abiko (37)): for points on bodies i and j with deepest common ancestor c,
//    Λ_i,j = T_i Λ_c,c T_jᵀ with T_i = P_i P_λ(i) ⋯ (the product down from c to i). Each point's
//    G T is built once, on its task rows only, from its body down to its highest common ancestor,
//    and kept at every common ancestor it passes.
// 4. (abiko (38)) Γ_e⁻¹ blocks G_i Λ_i,j G_jᵀ, with G the map from a body's spatial acceleration
//    to the world-aligned acceleration of the point's frame origin.
// 5. Bias (abiko (40-42)): the outward pass of the articulated-body algorithm under zero torque
//    gives every body's spatial acceleration a_i; the point's classical acceleration is
//    G a_i + [ω × v; 0], split into its gravity part (the outward pass alone, at rest) and its
//    velocity part.
// A free-floating base subtracts J_b H_b⁻¹ J_bᵀ (abiko §VI.C, with H_b = I^C_0 from
// core/floating_base.hpp); Λ, μ, p follow as in core/operational_points.hpp. Serial arms are the
// special case of one branch; the inverted-chain recursion of abiko §VI.A for a single serial arm
// is not implemented separately.
#pragma once

#include <vector>

#include "core/operational_points.hpp"

namespace cosmos {

/// Scratch of the recursions, sized once for a model and a set of points.
struct OperationalPointsRecursion {
  OperationalPointsRecursion(const Model& model, const OperationalPoints& ops);

  /// per body: Λ_i,i, body frame [1/kg, 1/(kg·m²)], on the bodies of aboveAPoint only
  std::vector<Matrix6> Omega;
  /// per pair (r, s), index r·p + s: point r's task rows of G_r T_r (abiko (37-38)) at the
  /// deepest common ancestor of the two points' bodies, in the top rows
  std::vector<Matrix6> T;
  std::vector<int> ancestor;      ///< per pair (r, s): that common ancestor
  std::vector<int> top;           ///< per point: the highest of its common ancestors
  std::vector<bool> aboveAPoint;  ///< per body: a point's body or one of its ancestors
  std::vector<Motion> aGravity;   ///< per body: acceleration at rest, gravity folded in
  VectorX zero;                   ///< size nv: zero torque
  Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxStackedTaskRows, 6> Jb;  ///< m×6: J_b stacked
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxStackedTaskRows> HbInvJbt;  ///< H_b⁻¹ J_bᵀ
};

/// ops.LambdaInv, ops.biasVelocity, ops.biasGravity by the recursions at (q, v), then Λ, μ, p
/// (computeOperationalPointForces), with ops.J and ops.Jtorque for its singularity test. Leaves J̄
/// and N untouched. Uses data's articulated-body
/// buffers, placements and velocities. Returns true when no direction was singular.
bool computeOperationalPointsRecursive(const Model& model, Data& data, const VectorX& q,
                                       const VectorX& v, OperationalPoints& ops,
                                       OperationalPointsRecursion& rec);

}  // namespace cosmos
