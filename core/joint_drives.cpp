#include "core/joint_drives.hpp"

namespace cosmos {

namespace {

// Motor-referenced values → joint: J_m G², B G².
JointDrives reflect(const VectorX& rotorInertia, const VectorX& gearRatio,
                    const VectorX& motorViscous) {
  const VectorX g2 = gearRatio.cwiseAbs2();
  return {rotorInertia.cwiseProduct(g2), motorViscous.cwiseProduct(g2)};
}

}  // namespace

std::optional<JointDrives> jointDrivesPreset(std::string_view name) {
  if (name == "puma560") {
    return reflect(
        (VectorX(6) << 200e-6, 200e-6, 200e-6, 33e-6, 33e-6, 33e-6).finished(),
        (VectorX(6) << -62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686).finished(),
        (VectorX(6) << 1.48e-3, 0.817e-3, 1.38e-3, 71.2e-6, 82.6e-6, 36.7e-6).finished());
  }
  return std::nullopt;
}

std::vector<std::string> jointDrivesPresetNames() { return {"puma560"}; }

}  // namespace cosmos
