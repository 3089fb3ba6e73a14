// Operational-space quantities of several operational points at once (abiko (8-11)), for a fixed,
// a free-flying or a free-floating base.
//
// The p points (a frame each, with a task type: position, orientation or pose rows) stack into one
// task x = [x_1; …; x_p] of m rows with Jacobian J (m×nv) and J̇ q̇ = h. Under torques Γ = J_τᵀ F
// the task obeys Λ ẍ + μ + p = F, with
// - fixed base (no floating joint) and free-flying base (floating joint actuated: thrusters), every
//   DOF actuated: J_τ = J and Λ⁻¹ = Γ_e⁻¹ = J M⁻¹ Jᵀ (abiko (8-10), khatib (27));
// - free-floating base (floating joint unactuated, abiko (11)): only the n = nv − 6 joints act,
//   J_τ = J*_m (abiko (5), core/floating_base.hpp) and Λ⁻¹ = J*_m H*⁻¹ J*_mᵀ = Γ_e⁻¹ − J_b H_b⁻¹
//   J_bᵀ, where H*⁻¹ J*_mᵀ is the joint block of M⁻¹ Jᵀ.
// In both, ẍ = Λ⁻¹ F + a_bias with the bias a_bias = h − J M⁻¹ (C q̇ + g) of the motion under zero
// torque (and no base wrench), so μ = Λ ((M⁻¹ Jᵀ)ᵀ (nle − g) − h) and p = Λ (M⁻¹ Jᵀ)ᵀ g;
// Γ_e μ = μ_e of abiko (11). J̄ = M⁻¹ Jᵀ Λ (free-floating: H*⁻¹ J*_mᵀ Λ) and N = E − J̄ J_τ give the
// null space of the torques: Nᵀ Γ₀ moves no operational point.
//
// Λ⁻¹ is inverted with the singularity treatment of one point (core/operational_space.hpp, khatib
// §5) on the whole stack: rows that conflict or that no joint moves are faded out, never NaN.
#pragma once

#include <optional>
#include <vector>

#include "core/floating_base.hpp"
#include "core/operational_space.hpp"

namespace cosmos {

enum class BaseMode {
  Fixed,         ///< no floating joint: every DOF a joint
  FreeFlying,    ///< floating joint actuated (thrusters, reaction wheels): torques on all nv DOFs
  FreeFloating,  ///< floating joint unactuated: torques on the n = nv − 6 joints only
};

/// Rows of a task type: 6 for a pose, 3 otherwise.
inline int taskRows(TaskType type) { return type == TaskType::Pose ? 6 : 3; }
/// Its first row in a frame's [linear; angular] rows: 3 for an orientation, 0 otherwise.
inline int firstTaskRow(TaskType type) { return type == TaskType::Orientation ? 3 : 0; }

/// One operational point: a frame's origin and which of its rows are commanded.
struct OperationalPoint {
  int frame = 0;
  TaskType type = TaskType::Pose;
};

/// The stacked task of several operational points and its quantities, sized once.
struct OperationalPoints {
  /// Throws std::invalid_argument for no points, more than kMaxStackedTaskRows rows, a frame that
  /// does not exist, or a base mode the model does not have (Fixed with a floating joint, the
  /// others without one).
  OperationalPoints(const Model& model, std::vector<OperationalPoint> points, BaseMode base,
                    const OperationalSpaceOptions& options = {});

  std::vector<OperationalPoint> points;
  std::vector<int> firstRow;  ///< per point: its first row in the stack
  BaseMode base;
  int m;          ///< stacked task rows
  int nActuated;  ///< nv, or nv − 6 for a free-floating base

  MatrixX J;        ///< m×nv stacked Jacobian, each point world-aligned at its frame origin
  VectorX h;        ///< J̇ q̇, size m
  MatrixX Jtorque;  ///< m×nActuated: J, or J*_m for a free-floating base (Γ = J_τᵀ F)
  StackedTaskMatrix LambdaInv;  ///< m×m: J M⁻¹ Jᵀ, or J*_m H*⁻¹ J*_mᵀ for a free-floating base
  StackedTaskMatrix Lambda;    ///< Λ, m×m
  StackedTaskVector mu;        ///< μ, size m
  StackedTaskVector p;         ///< p, size m
  MatrixX Jbar;                ///< nActuated×m dynamically consistent generalized inverse
  MatrixX N;                   ///< nActuated×nActuated null-space projector E − J̄ J_τ
  int singularDirections = 0;  ///< directions faded out at the last evaluation
  /// The points' acceleration under zero torque (and no base wrench), split into its velocity
  /// part h − J M⁻¹ C q̇ and its gravity part −J M⁻¹ g, size m each.
  StackedTaskVector biasVelocity, biasGravity;

  // Scratch, sized at construction.
  Matrix6X J6;
  MatrixX MinvJt;                        ///< nv×m, M⁻¹ Jᵀ
  std::optional<FloatingBase> floating;  ///< the generalized Jacobian (free-floating only)
  BasicTaskMatrixInverse<StackedTaskMatrix> inverse;
};

/// J, h, J_τ of the stacked points from data.oMi, data.v, data.a and data.J (the forward
/// kinematics of computeDynamicCoefficients); for a free-floating base also J*_b (writes
/// data.Ycrb).
void computeOperationalPointJacobians(const Model& model, Data& data, OperationalPoints& ops);

/// Λ, μ = −Λ biasVelocity and p = −Λ biasGravity from ops.LambdaInv and the biases. Returns true
/// when no direction was singular.
bool computeOperationalPointForces(OperationalPoints& ops);

/// Every quantity above but J̄ and N (left untouched), directly from the dynamic coefficients in
/// data (computeDynamicCoefficients: M⁻¹, nle, g, data.J): what computeOperationalPointsRecursive
/// computes. Returns true when no direction was singular.
bool computeOperationalPointDynamics(const Model& model, Data& data, OperationalPoints& ops);

/// Every quantity above, directly from the dynamic coefficients in data
/// (computeDynamicCoefficients: M⁻¹, nle, g, data.J). Returns true when no direction was singular.
bool computeOperationalPoints(const Model& model, Data& data, OperationalPoints& ops);

}  // namespace cosmos
