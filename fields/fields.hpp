// Artificial potential fields (khatib §6; Khatib 1986; DESIGN.md "Fields"): joint torques that keep
// the arm away from obstacles, from itself and from its joint limits. One stage of the step
//
//   computeJointJacobians → computeProximity(proximityRange(options)) → computeFields → controller
//
// with the controller's computeTorque(q, v, reference, fieldData.tau, τ) adding the field torques.
//
// FIRAS obstacle repulsion. Each proximity k (a link geometry and an obstacle closer than the
// obstacle's ρ0) gets the barrier of fields/barrier.hpp on its signed distance ρ_k, applied at the
// link's closest point p_k along the unit normal n_k (which points away from the obstacle):
//   F_k = f(ρ_k) n_k,   f = −dU/dρ,   U_k = U(ρ_k).
// Mapping to joint torques (FieldOptions::mapping):
//   Jacobian:   Γ_k = J_pᵀ F_k, J_p the 3×nv Jacobian of p_k (a point fixed on the link). For a
//               convex link and a convex obstacle ∂ρ/∂q = nᵀ J_p at the closest points, so
//               Σ Γ_k = −∂(Σ U_k)/∂q: the field torques are the gradient of the field energy.
//   Decoupled:  Γ_k = J_pᵀ Λ_p F*_k, Λ_p = (J_p M⁻¹ J_pᵀ)⁻¹ (khatib (27) for the 3-D point), so
//   the
//               point accelerates by J_p M⁻¹ Γ_k = F*_k: the barrier output is then an acceleration
//               [m/s²] and η, F_max take those units. Singular directions of Λ_p (points near a
//               joint axis) are dropped as for the hand (core TaskMatrixInverse, khatib §5), and
//               the force Λ_p F* is capped at FieldOptions::decoupledForceMax.
// Direction-aware damping (FieldOptions::damping): with ρ̇ = n·(v_p − v_o) the rate of the
// distance (v_o = Proximity::otherVelocity, the obstacle's velocity at its closest point; the other
// link's point velocity for a self pair), F_d = −k_d a(ρ) min(0, ρ̇) n with the activation
// a(ρ) = (1 − max(ρ, 0)/ρ0)² (0 at ρ0, 1 at contact) and |F_d| ≤ F_max: only approach is damped,
// moving away is never slowed, and F_d switches on continuously as a pair enters ρ0.
// Self-collision (FieldOptions::selfCollision): a self pair (links a and b) gets the force F on a's
// point and −F on b's: Γ = J_aᵀ F − J_bᵀ F = (J_a − J_b)ᵀ F (decoupled: J_a − J_b is the Jacobian
// of the relative motion, Λ from it).
// Joint limits (FieldOptions::jointLimits): the same barrier in joint space on ρ = q − q_lower and
// ρ = q_upper − q of every revolute and prismatic joint with finite limits (Khatib 1986), Γ_i =
// f(q − q_lower) − f(q_upper − q) = −∂U/∂q_i.
// The sampled loop's bound (FieldOptions::servoPeriod T, stiffnessBound κ). The torques are held
// for T between servo ticks (zero-order hold). A spring k on a mass m sampled so is stable only
// with a damping c in kT/2 < c < 2m/T (energy × (1 + kT²/2m − cT/m) per tick), so kT²/m < 4 at
// best, while the barrier's slope |df/dρ| grows without bound towards contact and a light link
// (the PUMA's wrist: 1e-4..1e-3 kg·m²) has a tiny m. Each pair's slope is therefore limited to
//   k_max = κ m_eff / T²,   m_eff = 1 / (nᵀ J_p M⁻¹ J_pᵀ n),
// the point's effective mass along the force (J_p the relative Jacobian of a self pair; 1 under the
// decoupled mapping, whose F* is an acceleration); each joint-limit barrier's to κ / (T² (M⁻¹)_ii);
// and the damping gain to the critical damping of that spring, 2 √κ m_eff / T. Below ρ_k, where
// the slope reaches k_max, the barrier goes on as a spring of slope k_max (barrier.hpp), so a tick
// moves the point by about ½ κ of its depth below ρ_k at most, never through the barrier. κ = 1
// keeps a factor 4 to the undamped limit for pairs that add up, the hold rounded to the plant's
// dt and model error (worlds/puma_oscillating at 225 Hz: κ = 8 diverges, 4 passes just; see
// fields/README.md). Beyond ρ_k nothing changes (f = −dU/dρ exactly); within, m_eff(q) makes the
// field no longer the exact gradient in q, as the cap does (PairField::limited).
//
// Braking look-ahead: a point approaching at u = −ρ̇ > 0 (ρ̇ = n·(v_p − v_o)) gets its barrier at
// ρ − s, s = m_eff u² / (2 (1 − σ) F_max), the distance it needs to stop on the share of the cap
// the law leaves the barrier (σ = yieldShare, fields/barrier_yield.hpp): a barrier compressed to a
// millimetre by a goal-consistent range still acts in time (fields/README.md "Clutter"). At rest
// and moving away s = 0, so equilibria and f = −dU/dρ are unchanged.
//
// The goal attractor is the Khatib controller's velocity-limited mode (khatib (20-21),
// core/controller_khatib.hpp, KhatibOptions::attractor): the fields never pull the hand. See
// fields/README.md for how the two combine.
#pragma once

#include <limits>
#include <span>
#include <vector>

#include "collision/collision_model.hpp"
#include "core/operational_space.hpp"
#include "fields/barrier.hpp"

namespace cosmos {

enum class FieldMapping {
  Jacobian,   ///< Γ = J_pᵀ F, F a force [N]
  Decoupled,  ///< Γ = J_pᵀ Λ_p F*, F* an acceleration of the link point [m/s²]
};

/// A barrier of its own for one obstacle.
struct ObstacleBarrier {
  int obstacle = 0;  ///< CollisionModel::obstacles index
  Barrier barrier;
};

/// Every field's parameters. Barriers are validated when made (Barrier's constructor).
struct FieldOptions {
  /// FIRAS barrier on every obstacle pair: η [N·m³], ρ0 [m], F_max [N] (decoupled: η [m⁴/s²],
  /// F_max [m/s²]). The default makes f = 20 N at 5 cm and caps it at 200 N (ρ_min ≈ 2.5 cm).
  Barrier obstacle{0.005, 0.1, 200.0, "obstacle barrier"};
  /// Barriers that replace `obstacle` for the obstacles they name; looked up per active pair.
  std::vector<ObstacleBarrier> obstacleOverrides;
  FieldMapping mapping = FieldMapping::Jacobian;
  /// Decoupled mapping: cap on |Λ_p F*| [N], which grows without bound near a joint axis.
  double decoupledForceMax = 500.0;

  bool damping = false;      ///< direction-aware damping of approach (see the file comment)
  double dampingGain = 50.;  ///< k_d [N·s/m] (decoupled: [1/s])

  bool selfCollision = false;  ///< repulsion between the self pairs of the CollisionModel
  Barrier self{0.005, 0.05, 200.0, "self-collision barrier"};  ///< η [N·m³], ρ0 [m], F_max [N]

  /// Period T [s] at which the field torques are recomputed and held (the servo period, or the
  /// coefficient period when the fields run with the coefficients) and κ: each barrier's slope is
  /// at most κ m_eff / T² (see the file comment). κ = 0 or T = 0: no bound.
  double servoPeriod = 1e-3;
  double stiffnessBound = 1.0;

  /// σ of yieldToBarriers (fields/barrier_yield.hpp): the law pushes a link point of an active
  /// pair toward its obstacle with at most σ of the force its barrier resists; 0: no limit.
  double yieldShare = 0.5;

  bool jointLimits = true;  ///< joint-limit repulsion
  /// Revolute joints: η [N·m·rad²], ρ0 [rad], cap [N·m]. Default 5 N·m at 0.05 rad, cap 50 N·m.
  Barrier jointRevolute{1.25e-3, 0.1, 50.0, "revolute joint-limit barrier"};
  /// Prismatic joints: η [N·m³], ρ0 [m], cap [N]. Default 50 N at 1 cm, cap 500 N.
  Barrier jointPrismatic{5e-5, 0.02, 500.0, "prismatic joint-limit barrier"};
};

/// Throws LoadError for an override naming an obstacle the world does not have, a repeated
/// override, a non-positive or non-finite decoupledForceMax, dampingGain < 0, or a yieldShare
/// outside [0, 1).
void checkFieldOptions(const FieldOptions& options, const CollisionModel& cmodel);

/// The largest ρ0 any pair can use: pass it to computeProximity so that no active pair is missed.
double proximityRange(const FieldOptions& options);

/// One pair whose field was active (ρ < its ρ0) at the last computeFields.
struct PairField {
  int proximity = 0;                  ///< index into CollisionData::proximities
  int geometry = 0;                   ///< link geometry
  int body = 0;                       ///< its body
  int obstacle = -1;                  ///< obstacle index, −1 for a self pair
  int otherGeometry = -1;             ///< the other geometry of a self pair, −1 for an obstacle
  int otherBody = -1;                 ///< its body, −1 for an obstacle
  double distance = 0.0;              ///< ρ, signed [m]
  Vector3 point = Vector3::Zero();    ///< link point p (Proximity::pointOnLink), world [m]
  Vector3 normal = Vector3::UnitZ();  ///< n, world
  double potential = 0.0;             ///< U(ρ)
  double barrierForce = 0.0;          ///< f(ρ) ≥ 0 [N] (decoupled: [m/s²])
  double forceMax = 0.0;              ///< the barrier's cap F_max, same units
  double dampingForce = 0.0;          ///< |F_d| ≥ 0 along n, same units
  /// The force applied at p, world [N]: (f + |F_d|) n (Jacobian), Λ_p (f + |F_d|) n (decoupled).
  /// A self pair applies −force at the other link's point.
  Vector3 force = Vector3::Zero();
  bool saturated = false;  ///< the barrier is at its cap
  bool limited = false;    ///< the barrier's slope is at the loop's bound (servoPeriod)
};

/// What a run checks every tick.
struct FieldStatus {
  double energy = 0.0;            ///< Σ U over every field [J] (decoupled: η's units)
  double obstacleEnergy = 0.0;    ///< Σ U of the obstacle pairs
  double selfEnergy = 0.0;        ///< Σ U of the self pairs
  double jointLimitEnergy = 0.0;  ///< Σ U of the joint limits
  /// Smallest signed distance to an obstacle over every proximity computeProximity reported
  /// [m]; +∞ when none was within its range.
  double minDistance = std::numeric_limits<double>::infinity();
  double minSelfDistance = std::numeric_limits<double>::infinity();  ///< the same over self pairs
  /// Per body (size nbodies): smallest signed distance of its geometry to any obstacle or other
  /// link reported by computeProximity [m], +∞ when none.
  std::vector<double> bodyDistance;
  int activePairs = 0;           ///< valid entries of FieldData::forces
  int saturatedPairs = 0;        ///< active pairs at the barrier cap
  int limitedPairs = 0;          ///< active pairs whose slope is at the loop's bound
  int penetratingPairs = 0;      ///< pairs with ρ ≤ 0 and a barrier (range > 0)
  int activeJointLimits = 0;     ///< joint-limit barriers with ρ < ρ0
  int nonFiniteProximities = 0;  ///< proximities skipped for a non-finite distance, point or normal
};

enum class FieldResult {
  Ok,
  Saturated,    ///< some barrier at its cap (near contact), no penetration
  Penetration,  ///< some pair with ρ ≤ 0
  /// A proximity with a non-finite distance, point or normal was skipped (the other pairs act), or
  /// q, v or the torque was not finite (the torque is then zero).
  NonFinite,
};

/// Workspace of computeFields, sized once from the robot and the collision world.
struct FieldData {
  /// `singular`: thresholds for the singular directions of Λ_p (decoupled mapping).
  FieldData(const Model& model, const CollisionModel& cmodel,
            const OperationalSpaceOptions& singular = {});

  VectorX tau;                    ///< field joint torques Σ Γ, size nv [N·m], [N]
  std::vector<PairField> forces;  ///< capacity: every pair of the world; first status.activePairs
  FieldStatus status;
  /// Range r of each obstacle pair's barrier, at geometry · nobstacles + obstacle: +∞ keeps the
  /// barrier's ρ0; a smaller r compresses it (addGoalRanges).
  std::vector<double> pairRange;
  /// Ranges of the joint-limit barriers at the lower and upper limits, size nq (idem,
  /// addGoalJointRanges; 0: no barrier on that side).
  std::vector<double> lowerRange, upperRange;
  /// Column k: J_relᵀ n of active pair forces[k], the joint direction of its normal (nv × the
  /// capacity of forces; fields/barrier_yield.hpp).
  MatrixX normalJacobians;
  /// Column k: M⁻¹ J_relᵀ n of active pair forces[k], with the M⁻¹ computeFields used (same size).
  MatrixX inverseInertiaNormals;

  // Scratch.
  Matrix6X Ja, Jb;               ///< point Jacobians of the two points of a pair
  Matrix3X Jrel;                 ///< J_a − J_b (linear rows), 3×nv
  MatrixX MinvJt;                ///< M⁻¹ J_relᵀ, nv×3
  VectorX Jn, MinvJn;            ///< J_relᵀ n and M⁻¹ J_relᵀ n, size nv (m_eff)
  TaskMatrix LambdaInv, Lambda;  ///< J M⁻¹ Jᵀ and Λ_p, 3×3
  TaskMatrixInverse lambdaInverse;
  Data dynamics;  ///< M⁻¹ when the caller does not supply one
};

/// The fields at state (q, v): writes fieldData.tau, fieldData.forces and fieldData.status.
/// Preconditions: robotData holds computeJointJacobians(model, robotData, q) (placements and
/// joint Jacobians at q); cdata holds computeProximity(cmodel, cdata, robotData, r, t) with
/// r ≥ proximityRange(options). `Minv`: M⁻¹(q) (decoupled mapping, stiffness bound), e.g. the
/// controller's Controller::data().Minv after updateCoefficients; when null, computeFields
/// computes it once if an active pair or joint limit needs it.
/// Allocates nothing; the torque is finite and bounded whatever the state.
FieldResult computeFields(const Model& model, const Data& robotData, const CollisionModel& cmodel,
                          const CollisionData& cdata, const FieldOptions& options,
                          FieldData& fieldData, const VectorX& q, const VectorX& v,
                          const MatrixX* Minv = nullptr);

/// Goal-consistent ranges, for the goal-nonreachable-with-obstacles-nearby problem of potential
/// fields (Ge & Cui, IEEE Trans. Robot. Autom. 16(5), 2000): a goal closer to an obstacle than ρ0
/// is not an equilibrium of attractor + repulsion, so the field holds the arm away from it. Given
/// the proximities `atGoal` of the goal configuration (computeProximity at a range ≥
/// proximityRange(options)), each pair with a fixed obstacle at distance d_g < ρ0 / fraction
/// there gets the range r = max(fraction · d_g, 1 mm), its barrier compressed to it:
///
///   f_r(ρ) = f(ρ ρ0 / r),   U_r(ρ) = (r / ρ0) U(ρ ρ0 / r)   (f_r = −dU_r/dρ, f_r ≤ F_max),
///
/// so no pair acts near the goal while every pair keeps a barrier to contact. The other pairs,
/// and every pair with a moving obstacle, keep their ρ0; a pair that already has a smaller range
/// keeps it (the ranges of several goals combine: call clearGoalRanges first for one goal alone).
/// `fraction` > 0 (below 1 leaves every pair inactive at the goal). Allocates nothing.
void addGoalRanges(const CollisionModel& cmodel, const CollisionData& atGoal,
                   const FieldOptions& options, double fraction, FieldData& fieldData);
/// The same for the joint limits at goal configuration `goal`: each joint-limit barrier whose
/// limit is within ρ0 / fraction of the goal gets the range fraction · (distance of the goal to
/// the limit), none — not even past the limit — when the goal is on the limit, closer than
/// ρ0 / 100 (MotionBenchMaker goals are). Allocates nothing.
void addGoalJointRanges(const Model& model, const VectorX& goal, const FieldOptions& options,
                        double fraction, FieldData& fieldData);
/// Every pair and joint limit back to its barrier's ρ0. Allocates nothing.
void clearGoalRanges(FieldData& fieldData);

/// The joint-limit field alone: adds Γ_i = f(q − q_lower) − f(q_upper − q) to tau (size nv) and
/// returns Σ U; `active` counts barriers with ρ < ρ0. Ranges per configuration coordinate
/// (FieldData::lowerRange, upperRange) compress the barriers; empty: none. `Minv`: M⁻¹(q) for
/// the stiffness bound (options.servoPeriod); null: no bound. Allocates nothing.
double addJointLimitField(const Model& model, const FieldOptions& options, const VectorX& q,
                          VectorX& tau, int& active, std::span<const double> lowerRange = {},
                          std::span<const double> upperRange = {}, const MatrixX* Minv = nullptr);

}  // namespace cosmos
