// Mistry & Righetti 2011, UAN: the passive joints take no torque, τ = B τ (mistry (15)), when
// τ_0 solves (I − B)(τ_FA + N τ_0) = 0 (16-17); the minimum-norm τ_0 = −[(I − B) N]⁺ (I − B) τ_FA
// (18) gives τ = (I − N [(I − B) N]⁺ (I − B)) τ_FA (19) = (I − N [(I − B) N]⁺) τ_FA (20), by
// mistry §C with I − B symmetric. With a secondary task N is N_a: mistry (22).
#include "core/mistry_controllers.hpp"

namespace cosmos {

void UnderactuatedNullSpace::computeResolution() {
  scratchA_.noalias() = notB_ * N_;      // (I − B) N
  pinvN_.compute(scratchA_, scratchB_);  // [(I − B) N]⁺
  R_.setIdentity();
  R_.noalias() -= N_ * scratchB_;  // (20)
}

}  // namespace cosmos
