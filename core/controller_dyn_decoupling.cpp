// Nakanishi et al. 2008, controller 7 (§3.3.2): dynamical decoupling, variation 1. Coriolis and
// gravity are compensated in joint space (so the null-space command is not fighting gravity), the
// task acceleration is imposed by F = Λ (ẍ_r − J̇ q̇) (59), and the posture torque (60) passes
// through the dynamically consistent projector I − Jᵀ J̄ᵀ (58): task dynamics (61), null-space
// dynamics (62).
#include "core/nakanishi_controllers.hpp"

namespace cosmos {

DynDecoupling::DynDecoupling(const Model& model, const ControllerConfig& config)
    : Controller(model, config) {}

void DynDecoupling::control(const VectorX& q, const VectorX& v, const TaskReference& reference,
                            VectorX& tau) {
  // ẍ_r = ẍ_d + K_d ė + K_p e, orientation rows (78) (77-79).
  referenceAcceleration(reference, x_, config_.gains, config_.task, xr_);
  // F = (J M⁻¹ Jᵀ)⁻¹ (ẍ_r − J̇ q̇) = Λ (ẍ_r − J̇ q̇) (59).
  xr_ -= os_.h;
  force_.noalias() = os_.Lambda * xr_;
  // τ_null = −K_q,d q̇ − α ∇g (60).
  computeNullCommand(q, v, true);
  // τ = C + g + Jᵀ F + (I − Jᵀ J̄ᵀ) τ_null (58).
  tau = data_.nle;
  tau.noalias() += os_.J.transpose() * force_;
  tau.noalias() += os_.N.transpose() * nullCommand_;
}

}  // namespace cosmos
