// The controller interface: given the controller's own model and data, the measured state, the task
// reference and any extra joint torques from fields, return joint torques.
//
// Two rates, as in the COSMOS architecture (khatib §3, §7): updateCoefficients() evaluates the
// dynamic coefficients (M, M⁻¹, C q̇ + g, g, J, J̇ q̇, Λ, μ, p, J̄, N and the pseudo-inverse J†) at
// the low rate; computeTorque() is the servo, which measures the operational point at the current
// state and applies the law with the latest coefficients. By default both run every tick.
//
// The terms quadratic in q̇ — μ, C q̇ and J̇ q̇ — are not held between coefficient updates when
// ControllerConfig::velocityProducts is set: the coefficient level evaluates their matrices of
// velocity products at q_c, khatib (22-23) with Appendix I (A1, A3),
//   C(q_c) q̇ q̇ = B(q_c) [q̇q̇] + C(q_c) [q̇²],  J̇ q̇ = H₁ [q̇q̇] + H₂ [q̇²],
//   μ = J̄ᵀ C q̇ − Λ J̇ q̇ = B̃ [q̇q̇] + C̃ [q̇²]  (in operational space: Jᵀ μ is khatib's b̃),
// [q̇²] = (q̇₁², …, q̇ₙ²), [q̇q̇] = (q̇₁q̇₂, q̇₁q̇₃, …, q̇ₙ₋₁q̇ₙ), and the servo multiplies them by the
// products of the measured q̇ (khatib (24)): μ(q_c, q̇) exactly, whatever q̇ is now. The columns
// come from n (n + 1) / 2 evaluations at unit velocities (polarisation: the [q̇ᵢq̇ⱼ] column is
// f(eᵢ + eⱼ) − f(eᵢ) − f(eⱼ)), so a coefficient update costs that many RNEA passes more.
#pragma once

#include <string>

#include "core/constraint.hpp"
#include "core/operational_space.hpp"
#include "core/task.hpp"

namespace cosmos {

/// What every law in core/ is configured with. Vectors of size nv; empty means "use the default".
struct ControllerConfig {
  int frame = -1;                  ///< operational frame (Model::frameIndex)
  TaskType task = TaskType::Pose;  ///< Position or Pose
  TaskGains gains;                 ///< task-space gains (nakanishi (74-78))
  VectorX qRest;  ///< rest posture q_rest of the null-space cost, nakanishi (9); default q at reset
  VectorX Kw;     ///< diagonal weights of that cost [N·m/rad]; default 1
  double alpha = 1.0;  ///< null-space cost gain α (nakanishi (11, 60, 66))
  /// Null-space / joint damping K_q,d; default 1. A torque gain [N·m·s/rad] for the laws whose
  /// null-space term is a torque (5, 6, 7, khatib, the baselines) and in (14), (23); an
  /// acceleration gain [1/s] where the term is an acceleration (3 as K_N, 4, 8). α K_w changes
  /// units the same way.
  VectorX Kqd;
  VectorX Kqp;  ///< joint stiffness K_q,p of the velocity-based law (14) [N·m/rad]; default 0
  double servoPeriod = 1e-3;  ///< Δt of nakanishi (12-13), numerical derivative and integral [s]
  OperationalSpaceOptions singular;  ///< singular-direction thresholds (khatib §5)
  /// μ, C q̇ and J̇ q̇ at the servo from the coefficient level's velocity-product matrices
  /// (khatib (22-24), top of this file) instead of held values: for coefficients slower than the
  /// servo (RateOptions::holdsCoefficients).
  bool velocityProducts = false;
  /// Scale the joint and null-space torque gains to what one held servo step takes
  /// (computeNullCommand, jointDampingScale); false applies the laws' gains as written.
  bool servoGainBound = true;
  ConstrainedControl constrained;  ///< constraints, passive joints, task rows (mistry laws)
};

enum class ControlStatus {
  Ok,
  Singular,   ///< some task direction was treated as singular (finite torques all the same)
  NonFinite,  ///< the law produced a non-finite torque: replaced by joint damping −K_q,d q̇
};

class Controller {
 public:
  Controller(const Model& model, const ControllerConfig& config);
  virtual ~Controller() = default;
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  /// Short name, e.g. "gauss".
  virtual std::string name() const = 0;
  /// Whether the law uses J† and I − J† J: updateCoefficients computes them only then (nakanishi
  /// laws 1-5).
  virtual bool usesPseudoInverse() const { return false; }
  /// Restarts at state (q, v): internal integrators and differentiators, the rest posture if
  /// none was configured, and the coefficients.
  virtual void reset(const VectorX& q, const VectorX& v);
  /// A new rest posture q_rest of the null-space cost (nakanishi (9)), size nq, e.g. the
  /// configuration of a planner's intermediate goal (khatib §6). Allocates nothing; kept by reset.
  void setRestPosture(const VectorX& qRest);
  /// Makes active the constraints of the law's model (ControllerConfig::constrained) that act at
  /// the time t [s] of the coming tick, from ≤ t < until. Returns whether the active set changed:
  /// the coefficients must then be updated at this tick. Laws without constraints: false.
  /// Allocates nothing.
  virtual bool activateConstraints(double /*t*/) { return false; }
  /// The low-rate level: dynamic coefficients at (q, v), including M(q) in data_.M.
  void updateCoefficients(const VectorX& q, const VectorX& v);
  /// The servo-rate kinematics at (q, v) in the workspace: placements, body velocities and the
  /// joint Jacobian columns data().J, unless a pass at this state already left them there (the
  /// coefficient pass of this tick). data() is then the robot Data of the measured state that the
  /// other stages of the step read (fields/servo_step.hpp), and computeTorque at (q, v) does not
  /// measure again. Allocates nothing.
  const Data& computeKinematics(const VectorX& q, const VectorX& v);
  /// The servo: joint torques τ (size nv) for the measured (q, v) toward `reference`, plus
  /// `extraTorque` (size nv, or empty) such as potential-field torques Σ J_pᵀ F. Allocates nothing.
  ControlStatus computeTorque(const VectorX& q, const VectorX& v, const TaskReference& reference,
                              const VectorX& extraTorque, VectorX& tau);

  /// Adds torques of lower priority than the law (computeTorque's extraTorque, size nv, such as
  /// the fields') to the law's τ of the last computeTorque: as they are, by default; a law with
  /// tasks to keep undisturbed projects them (MultiPointLaw). Allocates nothing.
  virtual void addExtraTorque(const VectorX& extraTorque, VectorX& tau) { tau += extraTorque; }

  const Model& model() const { return model_; }
  /// Coefficient updates since construction: laws that differentiate a coefficient use it to
  /// know when a new value arrived.
  long coefficientUpdates() const { return coefficientUpdates_; }
  const ControllerConfig& config() const { return config_; }
  const OperationalSpace& operationalSpace() const { return os_; }
  /// The operational point as measured by the last computeTorque().
  const TaskState& taskState() const { return x_; }
  /// The controller's workspace. After updateCoefficients(q, v) it holds M⁻¹(q) in Minv; after
  /// computeKinematics(q, v) the placements, velocities and joint Jacobians at (q, v), until
  /// computeTorque (laws may run RNEA at other states in it).
  const Data& data() const { return data_; }

 protected:
  /// Coefficients of the law itself, at the end of updateCoefficients (data_ and os_ at (q, v)).
  virtual void updateLawCoefficients() {}
  /// The control law proper; data_ holds forwardKinematics(q, v) and x_ the measured task.
  virtual void control(const VectorX& q, const VectorX& v, const TaskReference& reference,
                       VectorX& tau) = 0;

  /// The velocity-product matrices of C q̇, J̇ q̇ and μ at q (top of this file); clobbers data_'s
  /// kinematics and nle.
  void computeVelocityProducts(const VectorX& q);
  /// data_.nle, os_.h and os_.mu at the measured q̇ from those matrices (khatib (24)).
  void applyVelocityProducts(const VectorX& v);

  /// ∇g = K_w (q − q_rest) of the null-space cost (nakanishi (9)), into nullGradient_.
  void computeNullGradient(const VectorX& q);
  /// The posture command −K_q,d q̇ − α ∇g of nakanishi (46, 60, 66), into nullCommand_; updates
  /// nullGradient_. An acceleration command is used as is. A torque command (`torque`) through the
  /// null space is held over the servo period T, where a self-motion of small inertia sees far
  /// larger gains than K_ii / M_ii suggest (the Panda's joints 1 and 3 near q2 = 0): the motion it
  /// produces, N M⁻¹ τ₀ (N M⁻¹ = M⁻¹ Nᵀ, symmetric), has the rates of N M⁻¹ K, real, ≥ 0 and at
  /// most r = Σ K_ii (N M⁻¹)_ii. The damping is scaled by min(1, 1 / (r_d T)) and the stiffness
  /// α K_w by min(1, 1 / (r_k T²)), so that each stays within what one held step can take
  /// (r T ≤ 1, ω T ≤ 1 for the mode); at 1 kHz neither scale acts on the bundled arms.
  void computeNullCommand(const VectorX& q, const VectorX& v, bool torque);
  /// min(1, 1 / (r T)) for a joint damping torque K_q,d (q̇_r − q̇) in every joint: the rates of
  /// M⁻¹ K_q,d are at most r = Σ K_ii M⁻¹_ii (as computeNullCommand, without the projector).
  double jointDampingScale() const { return gainScales_.joint; }

  const Model& model_;
  ControllerConfig config_;
  Data data_;
  OperationalSpace os_;
  TaskState x_;
  MatrixX Jpinv_;            ///< Moore-Penrose J† = Jᵀ (J Jᵀ)⁻¹, nv×m (usesPseudoInverse)
  MatrixX nullPinv_;         ///< I − J† J, nv×nv (usesPseudoInverse)
  TaskMatrix JJt_, JJtInv_;  ///< J Jᵀ and its inverse
  TaskMatrixInverse pinvInverse_;  ///< (J Jᵀ)⁻¹ with the singular-direction treatment
  VectorX nullGradient_;           ///< ∇g
  VectorX nullCommand_;            ///< −K_q,d q̇ − α ∇g
  TaskVector xr_;                  ///< reference acceleration or velocity, scratch
  TaskVector force_;               ///< operational force, scratch
  VectorX work_, work2_;           ///< nv scratch
  // Velocity products (config_.velocityProducts): columns [q̇²] then [q̇q̇], n (n + 1) / 2 of them.
  MatrixX coriolisProducts_;  ///< nv × P: C q̇ = coriolisProducts_ z(q̇)
  MatrixX hProducts_;         ///< m × P: J̇ q̇
  MatrixX muProducts_;        ///< m × P: μ
  VectorX products_;          ///< z(q̇), size P

 private:
  /// Whether data_ holds forwardKinematics at (q, v) from a pass since the last computeTorque.
  bool kinematicsAt(const VectorX& q, const VectorX& v) const;

  long coefficientUpdates_ = 0;
  VectorX qKinematics_, vKinematics_;  ///< the state of the last coefficient or kinematics pass
  bool kinematicsCurrent_ = false;     ///< data_ still holds forwardKinematics at that state
  bool restGiven_ = false;  ///< qRest came with the config (else it is the reset posture)
  /// The servo gain bounds of computeNullCommand and jointDampingScale: functions of M⁻¹, J̄ and
  /// the gains only, so evaluated with the coefficients (1 with servoGainBound off).
  struct GainScales {
    double nullDamping = 1.0, nullStiffness = 1.0, joint = 1.0;
  } gainScales_;
  void updateGainScales();
};

}  // namespace cosmos
