// Mistry & Righetti 2011, FAR: τ = P Jᵀ F + P N τ_0 + (I − P) τ_C with τ_C = 0 (mistry (14)).
// (I − P) τ only loads the constraint, so dropping it leaves the joint motion of FA and, P being
// an orthogonal projection, ‖P τ‖ ≤ ‖τ‖.
#include "core/mistry_controllers.hpp"

namespace cosmos {

void FullyActuatedReduced::computeResolution() { R_ = P_; }

}  // namespace cosmos
