// Nakanishi et al. 2008, controller 6 (§3.3.1): the Gauss controller, Khatib's 1987 operational-
// space law. The desired task dynamics M̄ ẍ + C̄ + ḡ = F (49-52) with M̄ = Λ, C̄ = μ, ḡ = p are
// imposed by F = Λ ẍ_r + μ + p (53-54); the posture torque passes through the dynamically
// consistent projector I − Jᵀ J̄ᵀ = Nᵀ (55-56), so it produces no task acceleration (57).
#include "core/nakanishi_controllers.hpp"

namespace cosmos {

Gauss::Gauss(const Model& model, const ControllerConfig& config) : Controller(model, config) {}

void Gauss::control(const VectorX& q, const VectorX& v, const TaskReference& reference,
                    VectorX& tau) {
  // ẍ_r = ẍ_d + K_d ė + K_p e, orientation rows (78) (54, 77-79).
  referenceAcceleration(reference, x_, config_.gains, config_.task, xr_);
  // F = M̄ ẍ_r + C̄ + ḡ = Λ ẍ_r + μ + p (53).
  force_.noalias() = os_.Lambda * xr_;
  force_ += os_.mu + os_.p;
  // τ_null = −K_q,d q̇ − α ∇g (§3.3.1).
  computeNullCommand(q, v, true);
  // τ = Jᵀ F + (I − Jᵀ J̄ᵀ) τ_null (55).
  tau.noalias() = os_.J.transpose() * force_;
  tau.noalias() += os_.N.transpose() * nullCommand_;
}

}  // namespace cosmos
