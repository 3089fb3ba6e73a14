#include "app/run/posture_gains.hpp"

namespace cosmos {

bool accelerationNullSpace(const std::string& law) {
  return law == "acc_simplified_m" || law == "dyn_decoupling_m" || law == "acc_hsu";
}

void setPostureGains(const std::string& law, const VectorX& Mdiag, double omega,
                     ControllerConfig& config) {
  const VectorX stiffness = omega * omega * Mdiag;
  const VectorX damping = 2.0 * omega * Mdiag;
  if (law.rfind("vel_", 0) == 0) {
    config.Kqp = stiffness;
    config.Kqd = damping;
    config.Kw = VectorX::Ones(Mdiag.size());
  } else if (accelerationNullSpace(law)) {
    config.Kw = VectorX::Constant(Mdiag.size(), omega * omega);
    config.Kqd = VectorX::Constant(Mdiag.size(), 2.0 * omega);
  } else {
    config.Kw = stiffness;
    config.Kqd = damping;
  }
}

}  // namespace cosmos
