// Mistry & Righetti 2011, FA: the fully actuated constrained operational-space law
// τ = Jᵀ F + N τ_0 (mistry (13)), F from the projected dynamics (11-12).
#include "core/mistry_controllers.hpp"

namespace cosmos {

void FullyActuated::computeResolution() { R_.setIdentity(); }

}  // namespace cosmos
