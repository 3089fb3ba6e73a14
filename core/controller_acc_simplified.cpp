// Nakanishi et al. 2008, controller 5 (§3.2.3): simplified acceleration-based control without M
// in the null space. The task part is the inverse dynamics of q̈_r = J† (ẍ_r − J̇ q̇) (45); the
// posture gradient and joint damping enter as a torque projected by I − J† J (43-44, 46), which is
// robust to errors in M but not dynamically consistent: it drives the task error (47-48).
#include "core/nakanishi_controllers.hpp"
#include "core/rnea.hpp"

namespace cosmos {

AccSimplified::AccSimplified(const Model& model, const ControllerConfig& config)
    : Controller(model, config), qddr_(VectorX::Zero(model.nv)) {}

void AccSimplified::control(const VectorX& q, const VectorX& v, const TaskReference& reference,
                            VectorX& tau) {
  // ẍ_r = ẍ_d + K_d ė + K_p e, orientation rows (78) (77-79).
  referenceAcceleration(reference, x_, config_.gains, config_.task, xr_);
  // q̈_r = J† (ẍ_r − J̇ q̇) (45).
  xr_ -= os_.h;
  qddr_.noalias() = Jpinv_ * xr_;
  // ξ₂ = −K_q,d q̇ − α ∇g (46).
  computeNullCommand(q, v, true);
  // τ = M q̈_r + C + g + (I − J† J) ξ₂ (43-44): RNEA, then the projected torque.
  tau = rnea(model_, data_, q, v, qddr_);
  tau.noalias() += nullPinv_ * nullCommand_;
}

}  // namespace cosmos
