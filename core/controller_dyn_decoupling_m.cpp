// Nakanishi et al. 2008, controller 8 (§3.3.3): dynamical decoupling, variation 2. As controller 7
// with the null-space torque chosen as τ_null = M q̈₀ (63), a joint acceleration command, so that
// (I − Jᵀ J̄ᵀ) M q̈₀ = M (I − J̄ J) q̈₀ (64): task dynamics (67), null-space dynamics (68).
#include "core/nakanishi_controllers.hpp"

namespace cosmos {

DynDecouplingM::DynDecouplingM(const Model& model, const ControllerConfig& config)
    : Controller(model, config) {}

void DynDecouplingM::control(const VectorX& q, const VectorX& v, const TaskReference& reference,
                             VectorX& tau) {
  // ẍ_r = ẍ_d + K_d ė + K_p e, orientation rows (78) (77-79).
  referenceAcceleration(reference, x_, config_.gains, config_.task, xr_);
  // F = (J M⁻¹ Jᵀ)⁻¹ (ẍ_r − J̇ q̇) = Λ (ẍ_r − J̇ q̇) (65).
  xr_ -= os_.h;
  force_.noalias() = os_.Lambda * xr_;
  // q̈₀ = −K_q,d q̇ − α ∇g (66).
  computeNullCommand(q, v, false);
  // τ = C + g + Jᵀ F + M (I − J̄ J) q̈₀ (64).
  work2_.noalias() = os_.N * nullCommand_;
  tau = data_.nle;
  tau.noalias() += os_.J.transpose() * force_;
  tau.noalias() += data_.M * work2_;
}

}  // namespace cosmos
