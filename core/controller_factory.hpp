// Every controller in core/ by name, for command lines and world files.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/controller.hpp"

namespace cosmos {

/// "khatib", the eight laws of nakanishi §3 ("vel_integration", "vel_no_integration", "acc_hsu",
/// "acc_simplified_m", "acc_simplified", "gauss", "dyn_decoupling", "dyn_decoupling_m") and the
/// joint-space baselines "computed_torque" and "pd_gravity", and the constrained and underactuated
/// laws of mistry §II-III ("fa", "far", "uan", "uacf", "uapn").
const std::vector<std::string>& controllerNames();
/// The eight laws of nakanishi §3 in the paper's order (1-8).
const std::vector<std::string>& nakanishiControllerNames();

/// The five laws of mistry §IV in the paper's order: FA, FAR, UAN, UACF, UAPN.
const std::vector<std::string>& mistryControllerNames();

/// Makes the named controller. Throws std::invalid_argument naming the known ones otherwise.
std::unique_ptr<Controller> makeController(const std::string& name, const Model& model,
                                           const ControllerConfig& config);

}  // namespace cosmos
