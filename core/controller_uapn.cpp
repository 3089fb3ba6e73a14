// Mistry & Righetti 2011, UAPN: the underactuation resolved by null-space motion only,
// τ = (I − P N [(I − B) P N]⁺) Jᵀ F (mistry (28)), here applied to τ_FA: τ_FA + P N τ_0 with the
// minimum-norm τ_0 zeroing the passive joints' torque, as (27) does for a joint-space command.
#include "core/mistry_controllers.hpp"

namespace cosmos {

void UnderactuatedNullMotion::computeResolution() {
  scratchA_.noalias() = P_ * N_;            // P N
  scratchB_.noalias() = notB_ * scratchA_;  // (I − B) P N
  pinvN_.compute(scratchB_, scratchC_);     // [(I − B) P N]⁺
  R_.setIdentity();
  R_.noalias() -= scratchA_ * scratchC_;  // (28)
}

}  // namespace cosmos
