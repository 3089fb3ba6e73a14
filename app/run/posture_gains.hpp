// Joint-space gains of the null-space posture term of every law in core (the cost g = ½ (q −
// q_rest)ᵀ K_w (q − q_rest) of nakanishi (9), its damping K_q,d, and the joint PD K_q,p of the
// velocity-based law, nakanishi (14)), chosen so that each joint, alone, is a critically damped
// oscillator of natural frequency ω about the rest posture:
// - laws whose posture command is a torque (acc_simplified, gauss, dyn_decoupling, khatib): K_w =
//   ω² M_ii, K_q,d = 2 ω M_ii [N·m/rad, N·m·s/rad] with M_ii the diagonal of the joint-space
//   inertia at the rest posture (a uniform torque gain would make light wrist joints far stiffer
//   than the shoulder, and unstable at a slow servo rate). The khatib law damps the null space with
//   its own −ξ_q M q̇, khatib (34-38); K_q,d is then unused and ω = ξ_q / 2 gives critical damping.
// - laws whose posture command is an acceleration (acc_hsu, acc_simplified_m, dyn_decoupling_m):
//   K_w = ω², K_q,d = 2 ω [1/s², 1/s];
// - the velocity-based laws (vel_*): the joint PD K_q,p = ω² M_ii, K_q,d = 2 ω M_ii, K_w = 1.
#pragma once

#include <string>

#include "core/controller.hpp"

namespace cosmos {

/// True for the laws whose null-space command is an acceleration (K_w, K_q,d in 1/s², 1/s).
bool accelerationNullSpace(const std::string& law);

/// Sets config.Kw, config.Kqd and config.Kqp for `law` as described above. Mdiag: diagonal of
/// M(q_rest), size nv; ω [rad/s] > 0.
void setPostureGains(const std::string& law, const VectorX& Mdiag, double omega,
                     ControllerConfig& config);

}  // namespace cosmos
