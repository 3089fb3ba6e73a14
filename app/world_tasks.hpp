// The free-floating keys of a world file (worlds/SCHEMA.md "Free-floating base"): the base type
// robot.base (abiko §II: a free-floating base is unactuated, its motion follows from momentum
// conservation; a free-flying one has thrusters). Parsed here and called from app/world.cpp's
// robot reader and model checks.
#pragma once

#include <optional>
#include <string>

#include "app/world_node.hpp"
#include "core/model.hpp"
#include "core/operational_points.hpp"

namespace cosmos {

/// "fixed", "free_flying", "free_floating".
const char* baseModeName(BaseMode mode);

/// Reads a base type (`free_floating`, `free_flying` or `fixed`) at `node`, named `name` in
/// messages; nullopt with a problem for another value.
std::optional<BaseMode> parseBaseMode(const WorldNode& node, const std::string& name,
                                      Problems& problems);

/// The robot's base type: `given`, or from the URDF (a floating root joint is free-floating, else
/// fixed). A problem at `where` when the given type does not fit the URDF: a free base without a
/// floating joint, or `fixed` with one.
BaseMode resolveBaseMode(const Model& model, const std::optional<BaseMode>& given,
                         const SourceLocation& where, Problems& problems);

}  // namespace cosmos
