// Nakanishi et al. 2008, controller 1 (§3.1.1): velocity-based control with joint velocity
// integration. The task reference velocity (10, 74-76) is resolved into a reference joint velocity
// by Liégeois' pseudo-inverse with the posture gradient in the null space (11); the reference
// joint acceleration and position follow by numerical differentiation and integration (12-13),
// and a computed torque at the reference state with joint PD feedback tracks them (14).
#include "core/kinematics.hpp"
#include "core/nakanishi_controllers.hpp"
#include "core/rnea.hpp"

namespace cosmos {

VelIntegration::VelIntegration(const Model& model, const ControllerConfig& config)
    : Controller(model, config),
      qr_(model.neutralConfiguration()),
      qdr_(VectorX::Zero(model.nv)),
      qdrPrev_(VectorX::Zero(model.nv)),
      qddr_(VectorX::Zero(model.nv)),
      step_(VectorX::Zero(model.nv)) {}

void VelIntegration::reset(const VectorX& q, const VectorX& v) {
  Controller::reset(q, v);
  qr_ = q;
  qdrPrev_ = v;
  started_ = true;
}

void VelIntegration::control(const VectorX& q, const VectorX& v, const TaskReference& reference,
                             VectorX& tau) {
  if (!started_) {
    qr_ = q;
    qdrPrev_ = v;
    started_ = true;
  }
  const double dt = config_.servoPeriod;
  // ẋ_r = ẋ_d + K_p (x_d − x), orientation rows ω_d − K_o e_o (10, 74-76).
  referenceVelocity(reference, x_, config_.gains, config_.task, xr_);
  // q̇_r = J† ẋ_r − α (I − J† J) ∇g (11).
  computeNullGradient(q);
  qdr_.noalias() = Jpinv_ * xr_;
  qdr_.noalias() -= config_.alpha * (nullPinv_ * nullGradient_);
  // q̈_r = (q̇_r(t) − q̇_r(t − Δt)) / Δt (12); q_r = q_r(t − Δt) ⊕ q̇_r(t) Δt (13).
  qddr_ = (qdr_ - qdrPrev_) / dt;
  qdrPrev_ = qdr_;
  step_ = qdr_ * dt;
  integrate(model_, qr_, step_, qr_);
  // τ = M(q_r) q̈_r + C(q_r, q̇_r) + g(q_r) + K_q,d (q̇_r − q̇) + K_q,p (q_r − q) (14). RNEA at the
  // reference state overwrites data_'s kinematics, no longer needed once x_ is measured.
  tau = rnea(model_, data_, qr_, qdr_, qddr_);
  tau += jointDampingScale() * config_.Kqd.cwiseProduct(qdr_ - v);
  // q_r − q joint by joint; a floating base gets no joint stiffness.
  for (int i = 1; i < model_.nbodies; ++i) {
    if (model_.jointType[i] == JointType::Floating) continue;
    const int iq = model_.idxQ[i], iv = model_.idxV[i];
    tau[iv] += config_.Kqp[iv] * (qr_[iq] - q[iq]);
  }
}

}  // namespace cosmos
