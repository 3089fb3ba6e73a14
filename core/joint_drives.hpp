// The joint drives of robots as built: the motor's rotor inertia and friction reflected through the
// gear to the joint. A rotor of inertia J_m behind a gear of ratio G (motor turns per joint turn)
// adds J_m G² to the joint's diagonal of M(q) (Model::armature; Corke, "Robotics, Vision and
// Control", 2nd ed. 2017, §9.1.2), and a motor-side viscous friction B adds B G² at the joint.
//
// Presets:
// - "puma560": Corke's consensus Puma560 motor and gear table (shared/robots/README.md §1.4):
//   J_m = 200e-6 / 200e-6 / 200e-6 / 33e-6 / 33e-6 / 33e-6 kg·m², G = −62.6111 / 107.815 /
//   −53.7063 / 76.0364 / 71.923 / 76.686, B = 1.48e-3 / 0.817e-3 / 1.38e-3 / 71.2e-6 / 82.6e-6 /
//   36.7e-6 N·m·s/rad; with them M(qn) is Corke's inertia(qn) (tests/core/dynamics_test.cpp).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/model.hpp"

namespace cosmos {

struct JointDrives {
  VectorX armature;         ///< reflected rotor inertia J_m G² per joint [kg·m²]
  VectorX viscousFriction;  ///< reflected viscous friction B G² per joint [N·m·s/rad]
};

/// The drives of a named robot (see the presets above), or nullopt for an unknown name.
std::optional<JointDrives> jointDrivesPreset(std::string_view name);

/// The preset names, for messages.
std::vector<std::string> jointDrivesPresetNames();

}  // namespace cosmos
