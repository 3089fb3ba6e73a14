#include "core/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/aba.hpp"
#include "core/jacobian.hpp"
#include "core/operational_space.hpp"
#include "core/rnea.hpp"

namespace cosmos {

RateSchedule::RateSchedule(double dt, const RateOptions& rates)
    : rates_(rates), tolerance_(1e-6 * dt) {
  if (!(dt > 0.0 && std::isfinite(dt))) {
    throw std::invalid_argument("RateSchedule: the physics step dt must be > 0, got " +
                                std::to_string(dt));
  }
  if (!(rates.servoRate >= 0.0 && std::isfinite(rates.servoRate)) ||
      !(rates.coefficientRate >= 0.0 && std::isfinite(rates.coefficientRate))) {
    throw std::invalid_argument(
        "RateSchedule: rates must be finite and >= 0 [Hz] (0 = every tick)");
  }
  servo_.period = rates.servoRate > 0.0 ? 1.0 / rates.servoRate : 0.0;
  coefficients_.period = rates.coefficientRate > 0.0 ? 1.0 / rates.coefficientRate : 0.0;
}

void RateSchedule::reset() {
  servo_.ticks = 0;
  coefficients_.ticks = 0;
}

bool RateSchedule::Clock::due(double t, double tolerance) {
  if (period <= 0.0) return true;
  if (ticks == 0) {
    origin = t;
    ticks = 1;
    return true;
  }
  // The next due time is origin + ticks · period (computed from the origin, not accumulated, so
  // round-off does not build up); the tolerance absorbs the round-off of t itself.
  if (t < origin + static_cast<double>(ticks) * period - tolerance) return false;
  // Skip the due times already passed, so that a late caller does not fire on every tick.
  ticks = static_cast<long>(std::floor((t - origin + tolerance) / period)) + 1;
  return true;
}

namespace {
void demand(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument("Plant: " + message);
}
// The torque noise's generator is seeded with seed ^ this ("torq"): a stream apart from the
// sensors'.
constexpr std::uint64_t kTorqueNoiseStream = 0x746f7271;
}  // namespace

Plant::Plant(const Model& model, const PlantOptions& options)
    : model_(model),
      options_(options),
      data_(model_),
      q_(model_.neutralConfiguration()),
      v_(VectorX::Zero(model_.nv)),
      tauApplied_(VectorX::Zero(model_.nv)),
      tau_(VectorX::Zero(model_.nv)),
      acceleration_(VectorX::Zero(model_.nv)),
      constraints_(model_, options.constraints),
      constrained_(model_, constraints_.rows()),
      lambda_(VectorX::Zero(constraints_.rows())),
      violation_(VectorX::Zero(constraints_.rows())),
      lambdaStage_(VectorX::Zero(constraints_.rows())),
      violationStage_(VectorX::Zero(constraints_.rows())),
      passive_(model_.nv, 0),
      pushActive_(options.pushes.size(), 0),
      Jpoint_(Matrix6X::Zero(6, model_.nv)),
      qNext_(VectorX::Zero(model_.nq)),
      vNext_(VectorX::Zero(model_.nv)),
      qStage_(VectorX::Zero(model_.nq)),
      vStage_(VectorX::Zero(model_.nv)),
      theta_(VectorX::Zero(model_.nv)),
      rng_(options.seed),
      noise_(VectorX::Zero(model_.nv)),
      tauLag_(VectorX::Zero(model_.nv)),
      tauLagNext_(VectorX::Zero(model_.nv)),
      torqueRng_(options.seed ^ kTorqueNoiseStream) {
  demand(options.dt > 0.0 && std::isfinite(options.dt),
         "dt must be > 0 [s], got " + std::to_string(options.dt));
  const auto nFriction = options.viscousFriction.size();
  demand(nFriction == 0 || nFriction == model_.nv,
         "viscousFriction has " + std::to_string(nFriction) +
             " entries, expected 0 or nv = " + std::to_string(model_.nv));
  demand(nFriction == 0 || (options.viscousFriction.array() >= 0.0).all(),
         "viscousFriction must be >= 0 [N·m·s/rad] (a negative one adds energy)");
  demand(options.noiseQ >= 0.0 && options.noiseV >= 0.0,
         "sensor noise standard deviations must be >= 0");
  for (std::size_t k = 0; k < options.pushes.size(); ++k) {
    const Push& p = options.pushes[k];
    const std::string name = "push " + std::to_string(k) + ": ";
    demand(p.body >= 1 && p.body < model_.nbodies, name + "body " + std::to_string(p.body) +
                                                       " is not a moving body (1.." +
                                                       std::to_string(model_.nbodies - 1) + ")");
    demand(p.point.allFinite() && p.force.allFinite(), name + "point and force must be finite");
    demand(std::isfinite(p.start) && std::isfinite(p.end) && p.start <= p.end,
           name + "the window needs finite start <= end [s]");
  }
  demand(options.constraintOmega >= 0.0 && std::isfinite(options.constraintOmega),
         "constraintOmega must be finite and >= 0 [1/s]");
  for (int j : options.passiveJoints) {
    demand(j >= 0 && j < model_.nv, "passive joint index " + std::to_string(j) +
                                        " is not a joint (0.." + std::to_string(model_.nv - 1) +
                                        ")");
    passive_[j] = 1;
  }
  for (auto& k : kq_) k = VectorX::Zero(model_.nv);
  for (auto& k : kv_) k = VectorX::Zero(model_.nv);
  demand(options.actuatorBandwidth >= 0.0 && std::isfinite(options.actuatorBandwidth),
         "actuatorBandwidth must be finite and >= 0 [Hz] (0 = no lag)");
  demand(options.torqueNoise >= 0.0 && std::isfinite(options.torqueNoise),
         "torqueNoise must be finite and >= 0 [N·m]");
  demand(options.delaySteps >= 0,
         "delaySteps must be >= 0, got " + std::to_string(options.delaySteps));
  if (options.actuatorBandwidth > 0.0) {
    lagGain_ = -std::expm1(-2.0 * M_PI * options.actuatorBandwidth * options.dt);
  }
  if (options.delaySteps > 0) {
    qDelayed_.assign(options.delaySteps + 1, q_);
    vDelayed_.assign(options.delaySteps + 1, v_);
  }
}

void Plant::reset(const VectorX& q, const VectorX& v, double t) {
  demand(q.size() == model_.nq && v.size() == model_.nv,
         "reset: q and v need sizes nq = " + std::to_string(model_.nq) +
             " and nv = " + std::to_string(model_.nv));
  q_ = q;
  v_ = v;
  t0_ = t;
  steps_ = 0;
  saturations_ = 0;
  limitStops_ = 0;
  passiveCommands_ = 0;
  maxPassiveCommand_ = 0.0;
  lambda_.setZero();
  violation_.setZero();
  tauApplied_.setZero();
  acceleration_.setZero();
  rng_.seed(options_.seed);
  normal_.reset();
  tauLag_.setZero();
  torqueRng_.seed(options_.seed ^ kTorqueNoiseStream);
  torqueNormal_.reset();
  for (VectorX& qk : qDelayed_) qk = q;
  for (VectorX& vk : vDelayed_) vk = v;
  delayHead_ = 0;
}

long Plant::saturateCommand(const VectorX& tauCommand) {
  long n = 0;
  passiveStage_ = 0;
  maxPassiveStage_ = maxPassiveCommand_;
  for (int k = 0; k < model_.nv; ++k) {
    double tk = tauCommand[k];
    if (passive_[k]) {
      // No actuator (mistry (15)): the command is reported, not applied.
      passiveStage_ += std::abs(tk) > kPassiveTolerance ? 1 : 0;
      maxPassiveStage_ = std::max(maxPassiveStage_, std::abs(tk));
      tk = 0.0;
    } else if (options_.limitEffort) {
      const double limit = model_.effortLimit[k];
      if (tk > limit) {
        tk = limit;
        ++n;
      } else if (tk < -limit) {
        tk = -limit;
        ++n;
      }
    }
    tauApplied_[k] = tk;
  }
  return n;
}

void Plant::applyActuator() {
  if (options_.actuatorBandwidth > 0.0) {
    // The exact discretisation of the first-order lag (simulator.hpp); committed by step().
    tauLagNext_ = tauLag_ + lagGain_ * (tauApplied_ - tauLag_);
    tauApplied_ = tauLagNext_;
  }
  if (options_.torqueNoise > 0.0) {
    for (int k = 0; k < model_.nv; ++k) {
      if (!passive_[k]) tauApplied_[k] += options_.torqueNoise * torqueNormal_(torqueRng_);
    }
  }
}

long Plant::applyJointStops() {
  // Inelastic stops (simulator.hpp): back onto the limit, the velocity into it zeroed.
  long n = 0;
  for (int i = 1; i < model_.nbodies; ++i) {
    if (model_.jointType[i] == JointType::Floating) continue;
    const int iq = model_.idxQ[i];
    double& q = qNext_[iq];
    double& v = vNext_[model_.idxV[i]];
    if (q > model_.upperPosition[iq]) {
      q = model_.upperPosition[iq];
      v = std::min(v, 0.0);
      ++n;
    } else if (q < model_.lowerPosition[iq]) {
      q = model_.lowerPosition[iq];
      v = std::max(v, 0.0);
      ++n;
    }
  }
  return n;
}

bool Plant::computeAcceleration(const VectorX& q, const VectorX& v, VectorX& a) {
  tau_ = tauApplied_;
  if (options_.viscousFriction.size() > 0) {
    tau_.array() -= options_.viscousFriction.array() * v.array();
  }
  if (anyPushActive_) {
    // τ_push = J_pᵀ F, the linear rows of the point Jacobian at the current q.
    computeJointJacobians(model_, data_, q);
    for (std::size_t k = 0; k < options_.pushes.size(); ++k) {
      if (!pushActive_[k]) continue;
      const Push& p = options_.pushes[k];
      bodyPointJacobian(model_, data_, p.body, data_.oMi[p.body].actPoint(p.point), Jpoint_);
      tau_.noalias() += Jpoint_.topRows<3>().transpose() * p.force;
    }
  }
  // The step's first stage with contacts is at q = q_, where computeContactMobility has just
  // left the placements, the joint Jacobians and M⁻¹ in data_.
  const bool mobilityAtQ = writeContacts_ && !contacts_.empty();
  if (!contacts_.empty()) {
    // τ_contact = Σ J_Pᵀ f at this stage's (q, q̇) (core/contact.hpp).
    if (!anyPushActive_ && !mobilityAtQ) computeJointJacobians(model_, data_, q);
    for (ContactPoint& c : contacts_) {
      const Vector3 p = data_.oMi[c.body].actPoint(c.point);
      bodyPointJacobian(model_, data_, c.body, p, Jpoint_);
      double depth = 0.0;
      const Vector3 f = contactForce(c, p, Jpoint_.topRows<3>() * v, depth);
      tau_.noalias() += Jpoint_.topRows<3>().transpose() * f;
      if (writeContacts_) {
        c.position = p;
        c.force = f;
        c.depth = depth;
      }
    }
  }
  writeContacts_ = false;
  if (constraints_.rows() == 0 && mobilityAtQ) {
    // M⁻¹ at hand: q̈ = M⁻¹ (τ − C q̇ − g), one RNEA sweep instead of the articulated-body
    // algorithm.
    tau_ -= nonLinearEffects(model_, data_, q, v);
    a.noalias() = data_.Minv * tau_;
    return a.allFinite();
  }
  if (constraints_.rows() == 0) {
    a = aba(model_, data_, q, v, tau_);
    return a.allFinite();
  }
  computeDynamicCoefficients(model_, data_, q, v);  // M⁻¹, h, and the kinematics J_c needs
  constraints_.compute(model_, data_);
  return constrainedForwardDynamics(data_, v, tau_, constraints_, options_.constraintOmega,
                                    constrained_, a);
}

void Plant::keepConstraintStage() {
  if (constraints_.rows() == 0) return;
  lambdaStage_ = constrained_.lambda;
  violationStage_ = constraints_.violation;
}

bool Plant::stepSemiImplicitEuler() {
  const double h = options_.dt;
  if (!computeAcceleration(q_, v_, kv_[0])) return false;
  keepConstraintStage();
  vNext_ = v_ + h * kv_[0];
  theta_ = h * vNext_;
  integrate(model_, q_, theta_, qNext_);
  return true;
}

namespace {
// The configuration part of a stage derivative: ξ (the stage velocity) on the joints, and
// dexp⁻¹_{−Θ}(ξ) = ξ + ½ [Θ, ξ] + 1/12 [Θ, [Θ, ξ]] on a floating base, whose configuration is
// X₀ exp(Θ) with body-frame twists (Munthe-Kaas 1999).
void configurationDerivative(const Model& model, const VectorX& theta, const VectorX& xi,
                             VectorX& k) {
  k = xi;
  if (!model.hasFloatingBase()) return;
  const int iv = model.idxV[1];
  const Motion Theta = theta.segment<6>(iv);
  const Motion bracket = crossMotion(Theta, xi.segment<6>(iv));
  k.segment<6>(iv) += 0.5 * bracket + (1.0 / 12.0) * crossMotion(Theta, bracket);
}
}  // namespace

bool Plant::stepRungeKutta4() {
  const double h = options_.dt;
  // Stage 1 at (q, q̇), Θ₁ = 0.
  if (!computeAcceleration(q_, v_, kv_[0])) return false;
  keepConstraintStage();
  kq_[0] = v_;
  // Stages 2-4: Θ_j = c_j h k_{j−1}, with c = (½, ½, 1).
  constexpr std::array<double, 3> c{0.5, 0.5, 1.0};
  for (int j = 1; j < 4; ++j) {
    theta_ = (c[j - 1] * h) * kq_[j - 1];
    vStage_ = v_ + (c[j - 1] * h) * kv_[j - 1];
    integrate(model_, q_, theta_, qStage_);
    if (!computeAcceleration(qStage_, vStage_, kv_[j])) return false;
    configurationDerivative(model_, theta_, vStage_, kq_[j]);
  }
  theta_ = (h / 6.0) * (kq_[0] + 2.0 * kq_[1] + 2.0 * kq_[2] + kq_[3]);
  vNext_ = v_ + (h / 6.0) * (kv_[0] + 2.0 * kv_[1] + 2.0 * kv_[2] + kv_[3]);
  integrate(model_, q_, theta_, qNext_);
  return true;
}

StepStatus Plant::step(const VectorX& tauCommand) {
  const long saturated = saturateCommand(tauCommand);
  applyActuator();
  const double midpoint = time() + 0.5 * options_.dt;
  anyPushActive_ = false;
  for (std::size_t k = 0; k < options_.pushes.size(); ++k) {
    const Push& p = options_.pushes[k];
    pushActive_[k] = p.start <= midpoint && midpoint < p.end;
    anyPushActive_ = anyPushActive_ || pushActive_[k];
  }
  // The constraints active at the step's midpoint, as the pushes (core/constraint.hpp).
  if (constraints_.rows() > 0) constraints_.activate(model_, data_, q_, midpoint);
  writeContacts_ = true;
  if (!contacts_.empty())
    computeContactMobility(model_, data_, q_, options_.dt, contacts_, Jpoint_);
  const bool ok =
      options_.integrator == Integrator::RungeKutta4 ? stepRungeKutta4() : stepSemiImplicitEuler();
  if (!ok || !qNext_.allFinite() || !vNext_.allFinite()) return StepStatus::NonFinite;
  if (constraints_.rows() > 0) {
    projectOnConstraints(model_, data_, constraints_, constrained_, qNext_, vNext_);
    if (!qNext_.allFinite() || !vNext_.allFinite()) return StepStatus::NonFinite;
  }
  // Checked before the stops, so that a joint slamming into one is reported too.
  if ((vNext_.array().abs() > kDivergenceSpeed).any()) return StepStatus::Diverged;
  limitStops_ += applyJointStops();
  acceleration_ = kv_[0];
  q_.swap(qNext_);
  v_.swap(vNext_);
  ++steps_;
  saturations_ += saturated;
  passiveCommands_ += passiveStage_;
  maxPassiveCommand_ = maxPassiveStage_;
  lambda_.swap(lambdaStage_);
  violation_.swap(violationStage_);
  if (options_.actuatorBandwidth > 0.0) tauLag_.swap(tauLagNext_);
  if (!qDelayed_.empty()) {
    delayHead_ = (delayHead_ + 1) % qDelayed_.size();
    qDelayed_[delayHead_] = q_;
    vDelayed_[delayHead_] = v_;
  }
  return StepStatus::Ok;
}

void Plant::measure(VectorX& q, VectorX& v) {
  // With a delay, the oldest entry of the ring: the state delaySteps steps ago.
  const std::size_t oldest = qDelayed_.empty() ? 0 : (delayHead_ + 1) % qDelayed_.size();
  const VectorX& qSeen = qDelayed_.empty() ? q_ : qDelayed_[oldest];
  const VectorX& vSeen = vDelayed_.empty() ? v_ : vDelayed_[oldest];
  if (options_.noiseQ > 0.0) {
    for (int k = 0; k < model_.nv; ++k) noise_[k] = options_.noiseQ * normal_(rng_);
    integrate(model_, qSeen, noise_, q);
  } else {
    q = qSeen;
  }
  v = vSeen;
  if (options_.noiseV > 0.0) {
    for (int k = 0; k < model_.nv; ++k) v[k] += options_.noiseV * normal_(rng_);
  }
}

}  // namespace cosmos
