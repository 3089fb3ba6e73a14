// Holonomic constraints on operational points and the constrained forward dynamics of the plant
// (mistry (1)): M q̈ + h = B τ + J_cᵀ λ with J_c q̈ + J̇_c q̇ = 0 at the constrained points.
//
// A constraint holds selected world-aligned directions of a frame: any of x, y, z of its origin and
// any of the rotations about x, y, z (e.g. a hand's x on a wall line; a point in 3-D; a 6-D weld).
// Its rows of J_c are the selected rows of the frame Jacobian (core/jacobian.hpp), λ the force
// [N] and moment [N·m] the constraint applies to the robot along them. The violation φ is the
// selected rows of p − p_held and of the rotation vector of R R_heldᵀ [m, rad].
//
// Forward dynamics by the Schur complement of the KKT system [M −J_cᵀ; J_c 0] [q̈; λ] = [τ − h; γ]:
//   q̈_free = M⁻¹ (τ − h),   A = J_c M⁻¹ J_cᵀ,   λ = A⁺ (γ − J_c q̈_free),   q̈ = q̈_free + M⁻¹ J_cᵀ λ,
// with Baumgarte stabilisation γ = −J̇_c q̇ − 2 ω J_c q̇ − ω² φ (J. Baumgarte, "Stabilization of
// constraints and integrals of motion in dynamical systems", Comput. Methods Appl. Mech. Eng. 1,
// 1972), so that a drift φ decays as a critically damped e^{−ωt} instead of growing. A⁺ is the
// truncated pseudo-inverse of core/pseudo_inverse.hpp: redundant constraints (rank-deficient J_c)
// give the minimum-norm λ and the same q̈, never a NaN.
//
// Projection after each step (projectOnConstraints) bounds the drift of any integrator: one
// Gauss-Newton step q ← q ⊕ (−M⁻¹ J_cᵀ A⁺ φ) and the impulse q̇ ← q̇ − M⁻¹ J_cᵀ A⁺ J_c q̇ (the
// velocity change of least kinetic energy that makes J_c q̇ = 0). Both depend on the state only, not
// on the torque, so two torques differing by J_cᵀ μ (pure constraint load, mistry (14)) still give
// the same motion; with a zero-order-hold torque that holds only for a single-stage integrator
// (semi-implicit Euler): RK4's later stages see J_c at other configurations.
//
// A constraint acts over [from, until) only: while inactive its rows of J_c, J̇_c q̇ and φ are zero,
// so the truncated A⁺ gives it λ = 0 and the projection leaves its rows free, with k fixed.
#pragma once

#include <array>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "core/data.hpp"
#include "core/operational_space.hpp"
#include "core/pseudo_inverse.hpp"

namespace cosmos {

/// One constraint on an operational frame.
struct PointConstraint {
  int frame = -1;  ///< Model::frameIndex
  /// Held world-aligned rows: x, y, z of the frame origin, then rotations about x, y, z.
  std::array<bool, 6> axes{true, true, true, false, false, false};
  Vector3 position = Vector3::Zero();  ///< where the origin is held, world [m] (selected rows)
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< held orientation
  double from = 0.0;                                                ///< start of the action [s]
  double until = std::numeric_limits<double>::infinity();           ///< end of the action [s]
  /// On becoming active, hold the frame's placement of that moment instead of position and
  /// orientation (a contact made where the frame is).
  bool anchorOnActivation = false;
};

/// Whether constraint c holds row `row` of a `task` on `frame`: c is on that frame and holds the
/// row's world-aligned direction (Orientation rows are the rotations).
bool holdsTaskRow(const PointConstraint& c, int frame, TaskType task, int row);

/// What the constrained and underactuated laws (core/mistry_controllers.hpp) know beyond the task.
struct ConstrainedControl {
  /// The controller's model of the constraints, each held over its [from, until) as in the plant
  /// (Controller::activateConstraints).
  std::vector<PointConstraint> constraints;
  std::vector<int> passiveJoints;  ///< velocity indices of joints without actuator
  /// Controlled rows of the task, i.e. of OperationalSpace::J (Position: x, y, z; Pose: then the
  /// rotations about x, y, z; Orientation: the rotations), less those an active constraint on
  /// the task's frame holds (holdsTaskRow) while it is active.
  std::array<bool, 6> taskAxes{true, true, true, true, true, true};
  /// Rows of the same frame forming a secondary task (mistry (21-22)); none = one task.
  std::array<bool, 6> secondaryAxes{};
};

/// J_c, J̇_c q̇ and φ of a list of constraints, sized once.
class ConstraintSet {
 public:
  /// The constraints active at t = 0 start active. Throws std::invalid_argument for a frame
  /// that does not exist, a constraint without axes or one with until ≤ from.
  ConstraintSet(const Model& model, std::vector<PointConstraint> constraints);
  /// k, the number of constraint rows.
  int rows() const { return static_cast<int>(Jc.rows()); }
  const std::vector<PointConstraint>& constraints() const { return constraints_; }
  /// Makes active the constraints with from ≤ t < until, and anchors each that becomes active
  /// with anchorOnActivation at its frame's placement at q (data's kinematics are then at q).
  /// Returns whether the active set changed. Allocates nothing.
  bool activate(const Model& model, Data& data, const VectorX& q, double t);
  /// Makes active the constraints with from ≤ t < until without anchoring any (for a model that
  /// uses J_c and J̇_c q̇ only). Returns whether the active set changed. Allocates nothing.
  bool select(double t);
  /// Whether constraint c (an index into constraints()) is active.
  bool active(std::size_t c) const { return active_[c] != 0; }
  /// The rows of the active constraints.
  int activeRows() const { return activeRows_; }
  /// J_c (k×nv), J̇_c q̇ and φ from data after forwardKinematics(q, v, 0) and
  /// computeJointJacobians, zero on the rows of inactive constraints. Allocates nothing.
  void compute(const Model& model, const Data& data);

  MatrixX Jc;         ///< k×nv constraint Jacobian
  VectorX JcDotV;     ///< J̇_c q̇ [m/s², rad/s²]
  VectorX violation;  ///< φ [m, rad]

 private:
  std::vector<PointConstraint> constraints_;
  std::vector<char> active_;  ///< per constraint
  int activeRows_ = 0;
  Matrix6X J6_;
};

/// Workspace and results of constrainedForwardDynamics, sized once.
struct ConstrainedDynamics {
  ConstrainedDynamics(const Model& model, int k);
  VectorX lambda;  ///< λ, size k [N, N·m]
  int rank = 0;    ///< rank of A = J_c M⁻¹ J_cᵀ: k unless constraints are redundant
  MatrixX MinvJct, A, Apinv;
  VectorX qddFree, work, gamma, impulse;
  VectorX q;  ///< configuration scratch, size nq
  PseudoInverse pinv;
};

/// q̈ of the constrained dynamics above, from data.Minv and data.nle at (q, q̇) (the dynamic
/// coefficients of core/operational_space.hpp) and constraints computed at the same state; tau
/// is every applied joint torque. omega: the Baumgarte rate ω [1/s] (0 = none). Returns false
/// when q̈ or λ is not finite. Allocates nothing.
bool constrainedForwardDynamics(const Data& data, const VectorX& v, const VectorX& tau,
                                const ConstraintSet& constraints, double omega,
                                ConstrainedDynamics& cd, VectorX& qdd);

/// The projection above on (q, v) after a step, at the configuration q: data gets the dynamic
/// coefficients at (q, v). Allocates nothing.
void projectOnConstraints(const Model& model, Data& data, ConstraintSet& constraints,
                          ConstrainedDynamics& cd, VectorX& q, VectorX& v);

}  // namespace cosmos
