// Mistry & Righetti 2011, UACF: τ = Jᵀ F + (I − P) τ_C (mistry (23)), the added torque producing
// only constraint force, with τ_C chosen so that τ = B τ: (24), simplified by mistry §C to (25)
// and τ = [P B]⁺ Jᵀ F (26), here applied to τ_FA. P B τ = P τ_FA, so the joint motion is that of
// FA. Where the constraint force cannot reach a passive joint (the paper's Fig. 8) P B loses rank;
// the pseudo-inverse is faded there and the status is Singular.
#include "core/mistry_controllers.hpp"

namespace cosmos {

void UnderactuatedConstraintForce::computeResolution() {
  // [P B]⁺ (26) = (B P B)⁺ B P, as A⁺ = (Aᵀ A)⁺ Aᵀ with P, B symmetric and idempotent: B P B is
  // zero on the passive rows and columns, so only the actuated block is inverted.
  scratchA_.noalias() = notB_ * P_;
  scratchA_ = P_ - scratchA_;  // B P
  scratchB_.noalias() = scratchA_ * notB_;
  scratchB_ = scratchA_ - scratchB_;              // B P B
  pinvN_.computeSymmetric(scratchB_, scratchC_);  // (B P B)⁺
  R_.noalias() = scratchC_ * scratchA_;
}

}  // namespace cosmos
