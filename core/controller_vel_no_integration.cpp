// Nakanishi et al. 2008, controller 2 (§3.1.2): velocity-based control without joint velocity
// integration. The reference joint velocity of (10-11) is differentiated numerically (12) and
// tracked by inverse dynamics at the measured state with joint velocity feedback (23); no joint
// position reference is integrated, so nothing winds up.
#include "core/nakanishi_controllers.hpp"
#include "core/rnea.hpp"

namespace cosmos {

VelNoIntegration::VelNoIntegration(const Model& model, const ControllerConfig& config)
    : Controller(model, config),
      qdr_(VectorX::Zero(model.nv)),
      qdrPrev_(VectorX::Zero(model.nv)),
      qddr_(VectorX::Zero(model.nv)) {}

void VelNoIntegration::reset(const VectorX& q, const VectorX& v) {
  Controller::reset(q, v);
  qdrPrev_ = v;
  started_ = true;
}

void VelNoIntegration::control(const VectorX& q, const VectorX& v, const TaskReference& reference,
                               VectorX& tau) {
  if (!started_) {
    qdrPrev_ = v;
    started_ = true;
  }
  // ẋ_r = ẋ_d + K_p (x_d − x), orientation rows ω_d − K_o e_o (10, 74-76).
  referenceVelocity(reference, x_, config_.gains, config_.task, xr_);
  // q̇_r = J† ẋ_r − α (I − J† J) ∇g (11).
  computeNullGradient(q);
  qdr_.noalias() = Jpinv_ * xr_;
  qdr_.noalias() -= config_.alpha * (nullPinv_ * nullGradient_);
  // q̈_r = (q̇_r(t) − q̇_r(t − Δt)) / Δt (12).
  qddr_ = (qdr_ - qdrPrev_) / config_.servoPeriod;
  qdrPrev_ = qdr_;
  // τ = M(q) q̈_r + C(q, q̇) + g(q) + K_q,d (q̇_r − q̇) (23), the first three terms by one RNEA.
  tau = rnea(model_, data_, q, v, qddr_);
  tau += jointDampingScale() * config_.Kqd.cwiseProduct(qdr_ - v);
}

}  // namespace cosmos
