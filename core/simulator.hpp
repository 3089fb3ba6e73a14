// The closed-loop plant: the robot's true dynamics, integrated at a fixed step, with its own Model
// and Data so that the controller's model may differ (core/model_error.hpp).
//
// One step of dt holds the commanded torque τ_c (zero-order hold) and computes
//   τ = sat(τ_c) − B q̇ + Σ_pushes J_p(q)ᵀ F + τ_contact,   q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q)),
// with sat the clamp to ±effortLimit, B = diag(viscousFriction), J_p the linear rows of the push
// point's Jacobian, and q̈ by the articulated-body algorithm (Featherstone 2008, Table 7.1). A push
// acts on every step whose midpoint t + dt/2 lies in [start, end), so a window whose ends are
// multiples of dt delivers exactly the impulse F (end − start). τ_contact = Σ J_Pᵀ f of the
// compliant contact of core/contact.hpp at the candidates of the last setContacts(), at every
// stage.
//
// Integrators on the state (q, q̇), with q ⊕ w = cosmos::integrate (the floating base moves on
// SE(3), X ← X exp(w), w a body-frame twist):
// - semi-implicit (symplectic) Euler: q̇' = q̇ + dt q̈(q, q̇), q' = q ⊕ dt q̇' (Hairer, Lubich &
//   Wanner, "Geometric Numerical Integration", 2nd ed. 2006, §VI.3); first order, and symplectic
//   only for a constant M: on an articulated robot its energy error grows O(dt) over a fixed time
//   (tests/core/simulator_test.cpp), so prefer RK4 where energy matters;
// - the classical fourth-order Runge-Kutta method (Hairer, Nørsett & Wanner, "Solving Ordinary
//   Differential Equations I", 2nd ed. 1993, §II.1) in its Runge-Kutta-Munthe-Kaas form on the
//   Lie group (H. Munthe-Kaas, "High order Runge-Kutta methods on manifolds", Appl. Numer. Math.
//   29, 1999; Hairer, Lubich & Wanner ch. IV, Lie group methods): stage Θ_j in the Lie algebra,
//   stage state q ⊕ Θ_j, stage derivative of the configuration dexp⁻¹_{−Θ_j}(q̇_j) with
//   dexp⁻¹_{−Θ}(ξ) = ξ + ½ [Θ, ξ] + 1/12 [Θ, [Θ, ξ]] (truncated after the terms order four needs,
//   [·,·] the se(3) bracket crossMotion, zero on the joint coordinates). It is plain RK4 on a
//   fixed-base robot; the bracket terms keep it fourth order on the floating base.
//
// Joint stops: the position limits of revolute and prismatic joints are hard stops. After each
// integration step a joint the step carried past a limit is put back on it and its velocity into
// the limit is zeroed: a perfectly inelastic stop (restitution 0). The stop acts on that joint
// alone: there is no impact impulse or constraint torque through M⁻¹, so the other joints keep
// their velocities and, while a joint rests on its stop, move as if it were free to accelerate
// into it. Exact for one joint, an approximation for coupled ones (an active-set constrained
// q̈ would be the physical model); it keeps every joint in its range. Continuous joints and the
// floating base have no limits, hence no stops.
//
// Divergence: a step is refused as Diverged when a joint speed would exceed
// Plant::kDivergenceSpeed = 1000 rad/s (m/s): ~10 000 rpm, beyond any robot joint, and a radian per
// step at the default 1 ms, where the step no longer resolves the motion. An unstable loop grows
// exponentially and passes it within a few steps, long before it overflows. Not 10 × the URDF
// velocity limit: the plant has no drive speed limit, and the rigid-body dynamics under the URDF's
// own effort limits passes that within milliseconds (the Panda at q = 0 under saturated torques:
// joint 3 at 10 × its limit after 3 ms), which is no divergence.
//
// Rates (khatib §3, §7): the plant steps at dt; RateSchedule tells the loop on which physics ticks
// the servo and the dynamic coefficients are due — the COSMOS two-level architecture ran the servo
// at 225 Hz and the coefficients at 100 Hz.
//
// Holonomic constraints (core/constraint.hpp): with any in PlantOptions::constraints, q̈ is the
// constrained forward dynamics of mistry (1) (Schur complement, Baumgarte rate constraintOmega) in
// the one place the step computes it (Plant::computeAcceleration), followed after each step by the
// projection of (q, q̇) onto the constraints (projectOnConstraints), and the plant reports λ. A
// constraint acts on the steps whose midpoint lies in its [from, until), with λ = 0 on the others.
// Passive joints (mistry (2, 15), the selection B): their actuator is off, so the applied torque is
// zero whatever the command; the plant counts the joint-ticks whose command exceeded
// kPassiveTolerance and keeps the largest |command| there.
//
// Plant imperfections (PlantOptions, all off by default, and then bit-identical to a plant without
// them): an actuator of bandwidth f_c, the first-order lag τ̇_a = ω_c (sat(τ_c) − τ_a), ω_c = 2π
// f_c, discretised exactly under the zero-order hold of the command, τ_a ← τ_a + (1 − e^{−ω_c dt})
// (sat(τ_c) − τ_a), its value at the end of the step held over the step (a constant command gives
// τ_a(k dt) = τ_c (1 − e^{−ω_c k dt}) from τ_a = 0 at reset); Gaussian torque noise added to τ_a
// on the actuated joints (a generator of its own, so the sensor noise draws do not depend on it);
// and a measurement delay: measure() sees the state of delaySteps physics steps ago (the state at
// reset until that many steps have passed), from a ring buffer sized at construction.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "core/constraint.hpp"
#include "core/contact.hpp"
#include "core/data.hpp"

namespace cosmos {

enum class Integrator {
  SemiImplicitEuler,  ///< first order, symplectic: q̇ first, then q with the new q̇
  RungeKutta4,        ///< classical RK4 (Munthe-Kaas form on the floating base), fourth order
};

/// A force at a point of a body over a time window.
struct Push {
  int body = 1;                     ///< body index, ≥ 1
  Vector3 point = Vector3::Zero();  ///< point of application on the body, body frame [m]
  Vector3 force = Vector3::Zero();  ///< force, world frame [N]
  double start = 0.0;               ///< [s]
  double end = 0.0;                 ///< [s], acts on steps whose midpoint is in [start, end)
};

struct PlantOptions {
  double dt = 1e-3;  ///< physics step [s]
  Integrator integrator = Integrator::SemiImplicitEuler;
  VectorX viscousFriction;  ///< b, size nv or empty (= none): τ_f = −b ⊙ q̇ [N·m·s/rad], [N·s/m]
  bool limitEffort = true;  ///< saturate the command to ±model.effortLimit and count saturations
  double noiseQ = 0.0;      ///< std-dev of the measured configuration's noise [rad], [m]
  double noiseV = 0.0;      ///< std-dev of the measured velocity's noise [rad/s], [m/s]
  std::uint64_t seed = 0;   ///< seed of the sensor-noise generator
  std::vector<Push> pushes;
  std::vector<PointConstraint> constraints;  ///< holonomic constraints of the plant
  double constraintOmega = 50.0;   ///< Baumgarte rate ω [1/s] of the constraint drift, ≥ 0
  std::vector<int> passiveJoints;  ///< velocity indices of joints without actuator
  double actuatorBandwidth = 0.0;  ///< f_c of the first-order actuator lag [Hz], 0 = no lag
  double torqueNoise = 0.0;        ///< std-dev of the noise on the applied torque [N·m], [N]
  int delaySteps = 0;              ///< the sensors see the state this many physics steps late
};

enum class StepStatus {
  Ok,
  NonFinite,  ///< q̈ or the new state was not finite: the state was left unchanged
  Diverged,   ///< a joint speed exceeded Plant::kDivergenceSpeed: the state was left unchanged
};

/// Servo and coefficient-update rates of the control loop (khatib §3, §7).
struct RateOptions {
  double servoRate = 0.0;        ///< [Hz], 0 = every physics tick
  double coefficientRate = 0.0;  ///< [Hz], 0 = every physics tick
  /// The COSMOS 1987 implementation: 225 Hz servo, 100 Hz dynamic coefficients (khatib §7).
  static RateOptions cosmos1987() { return {225.0, 100.0}; }
  /// The coefficients update less often than the servo runs, which holds them in between.
  bool holdsCoefficients() const {
    return coefficientRate > 0.0 && (servoRate <= 0.0 || coefficientRate < servoRate);
  }
};

/// Decides, physics tick by physics tick, when the servo and the coefficient update are due.
class RateSchedule {
 public:
  /// dt: the physics step [s]. Throws std::invalid_argument for dt ≤ 0 or a negative rate.
  RateSchedule(double dt, const RateOptions& rates);
  /// True on the ticks where the servo is due, by time t [s]: the first call is always due, then
  /// the k-th tick after it is due at t ≥ t₀ + k / servoRate. Every tick when the rate is 0.
  bool servoDue(double t) { return servo_.due(t, tolerance_); }
  /// The same for the dynamic-coefficient update at coefficientRate.
  bool coefficientsDue(double t) { return coefficients_.due(t, tolerance_); }
  /// Forgets the history: the next call of each is due.
  void reset();
  const RateOptions& rates() const { return rates_; }

 private:
  struct Clock {
    double period = 0.0;  ///< 1 / rate [s], 0 = always due
    double origin = 0.0;  ///< time of the first due tick [s]
    long ticks = 0;       ///< due ticks so far
    bool due(double t, double tolerance);
  };
  RateOptions rates_;
  double tolerance_;  ///< round-off allowance on the due time [s]
  Clock servo_, coefficients_;
};

/// The plant: true dynamics, actuator limits, friction, pushes and sensor noise. Everything is
/// allocated in the constructor; step() and measure() allocate nothing. The same model, options
/// and seed give a bit-identical trajectory.
class Plant {
 public:
  /// The joint speed past which a step is Diverged [rad/s], [m/s] (see the top of this file).
  static constexpr double kDivergenceSpeed = 1e3;

  /// Copies the model. Starts at the neutral configuration at rest, t = 0. Throws
  /// std::invalid_argument for inconsistent options (dt ≤ 0, friction of the wrong size or
  /// negative, negative noise, a push on a body that does not exist or with end < start, a
  /// negative bandwidth or delay).
  Plant(const Model& model, const PlantOptions& options);

  /// Restarts at (q, v) (sizes nq, nv) and time t [s]; the saturation and stop counts and the noise
  /// generators restart too (reseeded with options.seed), the actuator lag at zero torque and the
  /// delay line filled with (q, v). Throws std::invalid_argument on sizes. A
  /// joint outside its limits is put on them by the next step.
  void reset(const VectorX& q, const VectorX& v, double t = 0.0);

  /// One physics step of dt with tauCommand (size nv) [N·m], [N] held over the step, then the joint
  /// stops. On NonFinite or Diverged the state, the time and the counts are unchanged.
  StepStatus step(const VectorX& tauCommand);

  /// The contact candidates of the following steps, until the next call (core/contact.hpp): each
  /// step applies their forces at every stage and writes their outputs (position, force, depth at
  /// the state it starts from). The storage must outlive those steps; an empty span: no contact.
  void setContacts(std::span<ContactPoint> contacts) { contacts_ = contacts; }

  /// The state as the sensors see it, delaySteps steps late: q ⊕ n_q (n_q ∈ ℝ^nv, so a floating
  /// base's quaternion stays unit) and q̇ + n_v with n_q ~ N(0, noiseQ² E), n_v ~ N(0, noiseV² E);
  /// exact when the noise is 0. Allocates nothing when q and v already have sizes nq and nv.
  void measure(VectorX& q, VectorX& v);

  double time() const { return t0_ + static_cast<double>(steps_) * options_.dt; }  ///< [s]
  const VectorX& q() const { return q_; }                                          ///< size nq
  const VectorX& v() const { return v_; }                                          ///< size nv
  /// The torque of the last step() call after saturation, the actuator lag and the torque noise,
  /// before friction and pushes, size nv.
  const VectorX& appliedTorque() const { return tauApplied_; }
  /// q̈ at the state the last accepted step started from, under its torques, size nv.
  const VectorX& acceleration() const { return acceleration_; }
  /// Joint-ticks whose command exceeded the effort limit since the last reset.
  long saturations() const { return saturations_; }
  /// Joint-steps on which a joint stop acted (a joint put back on its limit) since the last reset.
  long limitStops() const { return limitStops_; }
  /// Constraint forces λ (size k, core/constraint.hpp) [N, N·m] and the violation φ [m, rad] at the
  /// state the last accepted step started from.
  const VectorX& constraintForces() const { return lambda_; }
  const VectorX& constraintViolation() const { return violation_; }
  /// |command| above which a passive joint's command counts [N·m], [N].
  static constexpr double kPassiveTolerance = 1e-9;
  /// Joint-ticks since the last reset whose command on a passive joint exceeded kPassiveTolerance,
  /// and the largest |command| a passive joint received [N·m], [N].
  long passiveCommands() const { return passiveCommands_; }
  double maxPassiveCommand() const { return maxPassiveCommand_; }
  const Model& model() const { return model_; }
  const PlantOptions& options() const { return options_; }
  /// The plant's workspace: after step() it holds the last dynamics evaluation (not necessarily at
  /// the current state).
  Data& data() { return data_; }

 private:
  /// q̈ at (q, v) under tauApplied_, friction and the pushes active this step, into a. The one
  /// place the dynamics are evaluated. Returns false when q̈ is not finite.
  bool computeAcceleration(const VectorX& q, const VectorX& v, VectorX& a);
  /// λ and φ of the first stage, kept for the step's report.
  void keepConstraintStage();
  bool stepSemiImplicitEuler();
  bool stepRungeKutta4();
  /// Saturates tauCommand into tauApplied_ (zero on passive joints, whose command is recorded);
  /// returns the number of joints that saturated.
  long saturateCommand(const VectorX& tauCommand);
  /// The actuator lag and the torque noise on tauApplied_ (the lag's next state in tauLagNext_).
  void applyActuator();
  /// The joint stops on (qNext_, vNext_); returns the number of joints put back on a limit.
  long applyJointStops();

  Model model_;
  PlantOptions options_;
  Data data_;
  VectorX q_, v_;
  double t0_ = 0.0;
  long steps_ = 0;
  long saturations_ = 0;
  long limitStops_ = 0;
  VectorX tauApplied_, tau_, acceleration_;
  ConstraintSet constraints_;
  ConstrainedDynamics constrained_;
  VectorX lambda_, violation_;  ///< λ and φ of the last accepted step's first stage
  VectorX lambdaStage_, violationStage_;
  std::vector<char> passive_;  ///< per joint: no actuator
  long passiveCommands_ = 0, passiveStage_ = 0;
  double maxPassiveCommand_ = 0.0, maxPassiveStage_ = 0.0;
  std::vector<char> pushActive_;  ///< per push: acts during the current step
  bool anyPushActive_ = false;
  Matrix6X Jpoint_;  ///< 6×nv push- or contact-point Jacobian
  std::span<ContactPoint> contacts_;
  bool writeContacts_ = false;  ///< the next dynamics evaluation is the step's first stage
  // Integrator scratch: next state, stage state, Lie-algebra increment, RK4 stage derivatives.
  VectorX qNext_, vNext_, qStage_, vStage_, theta_;
  std::array<VectorX, 4> kq_, kv_;
  // Sensor noise.
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  VectorX noise_;
  // Actuator lag and torque noise: the lag's state τ_a, its value after this step, 1 − e^{−ω_c dt}.
  VectorX tauLag_, tauLagNext_;
  double lagGain_ = 1.0;
  std::mt19937_64 torqueRng_;
  std::normal_distribution<double> torqueNormal_;
  // Measurement delay: the last delaySteps + 1 states, the newest at delayHead_ (empty: no delay).
  std::vector<VectorX> qDelayed_, vDelayed_;
  std::size_t delayHead_ = 0;
};

}  // namespace cosmos
