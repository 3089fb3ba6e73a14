// Nakanishi et al. 2008, controller 4 (§3.2.2): simplified acceleration-based control with the
// null-space term premultiplied by M. Hsu's null-space vector is replaced by a Liégeois-like
// posture gradient with joint damping at the acceleration level (39-40); the torque is the inverse
// dynamics of the resulting q̈_r (38), so M multiplies the null-space term (42).
#include "core/nakanishi_controllers.hpp"
#include "core/rnea.hpp"

namespace cosmos {

AccSimplifiedM::AccSimplifiedM(const Model& model, const ControllerConfig& config)
    : Controller(model, config), qddr_(VectorX::Zero(model.nv)) {}

void AccSimplifiedM::control(const VectorX& q, const VectorX& v, const TaskReference& reference,
                             VectorX& tau) {
  // ẍ_r = ẍ_d + K_d ė + K_p e, orientation rows (78) (77-79).
  referenceAcceleration(reference, x_, config_.gains, config_.task, xr_);
  // ξ₂ = −K_q,d q̇ − α ∇g (40).
  computeNullCommand(q, v, false);
  // q̈_r = J† (ẍ_r − J̇ q̇) + (I − J† J) ξ₂ (39).
  xr_ -= os_.h;
  qddr_.noalias() = Jpinv_ * xr_;
  qddr_.noalias() += nullPinv_ * nullCommand_;
  // τ = M q̈_r + C + g (38), by one RNEA.
  tau = rnea(model_, data_, q, v, qddr_);
}

}  // namespace cosmos
