// The operational-space inverse inertia and bias of several operational points by articulated-body
// recursions, O(n) for a fixed number of points and without M⁻¹ (abiko §VI.B, the extension of
// Chang & Khatib 2000 to a floating base; Featherstone 2008, §7.3, for the articulated bodies).
//
// 1. Inward (abiko (35, 39)): the articulated-body inertias I^A_i with U_i = I^A_i S_i,
//    D_i = S_iᵀ U_i (β_i of the paper), and the bias forces pᵃ_i of zero joint torque — the
//    backward pass of the articulated-body algorithm (core/aba.hpp), run as it is.
// 2. (abiko (36)) The inverse inertia a body sees for a force applied to it,
//    Λ_i,i = S_i D_i⁻¹ S_iᵀ + P_i Λ_h,h P_iᵀ with P_i = (E − S_i D_i⁻¹ U_iᵀ) X_i,h = ^hLᵀ of the
//    paper, h = λ(i), and Λ_0,0 = 0 at the fixed root (a floating base, S = E, starts at
//    Λ_1,1 = (I^A_1)⁻¹ as in the paper). Unrolled: Λ_i,i = Σ_k Q_k S_k D_k⁻¹ S_kᵀ Q_kᵀ over i and
//    its ancestors k, Q_k = P_i P_λ(i) ⋯ up to k's child on the path (Q_i = E).
// 3. (abiko (37)) For points on bodies i and j with deepest common ancestor c,
//    Λ_i,j = T_i Λ_c,c T_jᵀ with T_i = P_i P_λ(i) ⋯ (the product down from c to i): unrolled the
//    same way, the sum over the common ancestors k of (Q_i,k S_k) D_k⁻¹ (Q_j,k S_k)ᵀ.
// 4. (abiko (38)) Γ_e⁻¹ blocks G_i Λ_i,j G_jᵀ, with G the map from a body's spatial acceleration
//    to the world-aligned acceleration of the point's frame origin.
//    Steps 2-4 run as one inward sweep without any 6×6 Λ_i,i: each point carries T = G Q X_k,0
//    (on world coordinates, its task rows on top) from its body to the root; at body k every
//    point at or below k forms y = T S_k, each pair of them adds y_r D_k⁻¹ y_sᵀ to its block, and
//    T moves on by the rank-NV update T − y D_k⁻¹ U_kᵀ (S_k, U_k on world coordinates).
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

  std::vector<Matrix6> T;        ///< per point: G Q X_k,0 of the sweep, task rows on top
  std::vector<Matrix6> Y;        ///< per point: T S_k at the current body (task rows × NV)
  std::vector<Matrix6> block;    ///< per pair (r, s ≥ r), index r·p + s: its block of Γ_e⁻¹
  std::vector<int> next;         ///< per point: the next body of the sweep on its path to the root
  std::vector<Motion> aGravity;  ///< per body: acceleration at rest, gravity folded in
  VectorX zero;                  ///< size nv: zero torque
  /// m×6: the points' rows of G X_i,0 = [E, −[p]×; 0, E] (J_b = Jb X_W,base of a floating base),
  /// and Jb X_W,base H_b⁻¹ X_W,baseᵀ
  Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxStackedTaskRows, 6> Jb, JbW;
};

/// ops.LambdaInv, ops.biasVelocity, ops.biasGravity by the recursions at (q, v), then Λ, μ, p
/// (computeOperationalPointForces), with ops.J and ops.Jtorque for its singularity test. Leaves J̄
/// and N untouched. Uses data's articulated-body
/// buffers, placements and velocities. Returns true when no direction was singular.
bool computeOperationalPointsRecursive(const Model& model, Data& data, const VectorX& q,
                                       const VectorX& v, OperationalPoints& ops,
                                       OperationalPointsRecursion& rec);

}  // namespace cosmos
