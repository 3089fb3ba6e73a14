// `cosmos dynamics ROBOT.urdf --states STATES.json [--frame NAME] [--out OUT.json]
// [--floating-base] [--generalized]`: evaluates the joint-space and operational-space dynamics of a
// robot at given states and reports them as JSON. --generalized adds, for a floating base, the
// generalized Jacobian "Jstar" of the frame (6 × n joints, abiko (5)) and the generalized inertia
// "Hstar" (n × n, abiko (7)).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/model.hpp"

namespace cosmos {

/// STATES.json text → results JSON (the layout documented in README.md). `statesFile` names the
/// input in errors. `generalized` adds "Jstar" and "Hstar" per state. Throws LoadError for bad
/// input (and for `generalized` on a model without a floating base).
nlohmann::json dynamicsReport(const Model& model, const std::string& frameName,
                              const nlohmann::json& states, const std::string& statesFile,
                              bool generalized = false);

}  // namespace cosmos
