// Mistry & Righetti 2011, UACF: τ = Jᵀ F + (I − P) τ_C (mistry (23)), the added torque producing
// only constraint force, with τ_C chosen so that τ = B τ: (24), simplified by mistry §C to (25)
// and τ = [P B]⁺ Jᵀ F (26), here applied to τ_FA. P B τ = P τ_FA, so the joint motion is that of
// FA. Where the constraint force cannot reach a passive joint (the paper's Fig. 8) P B loses rank;
// the pseudo-inverse is faded there and the status is Singular.
#include "core/mistry_controllers.hpp"

namespace cosmos {

void UnderactuatedConstraintForce::computeResolution() {
  scratchA_.noalias() = P_ * notB_;
  scratchA_ = P_ - scratchA_;     // P B
  pinvN_.compute(scratchA_, R_);  // [P B]⁺ (26)
}

}  // namespace cosmos
