// The free-floating and multi-point keys of a world file (worlds/SCHEMA.md "Free-floating base and
// several operational points"): the base type robot.base (abiko §II: a free-floating base is
// unactuated, its motion follows from momentum conservation; a free-flying one has thrusters) and
// the `tasks:` list of operational points of core/multi_point_controller.hpp (abiko §VII). Parsed
// here and called from app/world/world.cpp's robot reader, top-level reader and model checks.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/world/world_node.hpp"
#include "core/model.hpp"
#include "core/operational_points.hpp"

namespace cosmos {

/// One operational point of the `tasks:` list.
struct TaskSpec {
  std::string frame;               ///< URDF link or frame name
  TaskType type = TaskType::Pose;  ///< position, orientation or pose rows
  bool hold = false;  ///< hold the frame's value at the start; else follow the world's goals
  SourceLocation where, frameWhere;
};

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

/// Reads the top-level `tasks` list.
std::vector<TaskSpec> parseTasks(const WorldNode& node, Problems& problems);

/// The tasks against the model: every frame exists; a task that follows the
/// goals is on `operationalFrame` and is the only one; the goals carry an orientation when that
/// task has orientation rows; the stack has no more rows than the actuated DOFs of `base`.
/// `goalsHaveOrientation`: every goal of the world has one.
void checkTasks(const Model& model, BaseMode base, const std::string& operationalFrame,
                bool goalsHaveOrientation, const std::vector<TaskSpec>& tasks,
                const SourceLocation& where, Problems& problems);

}  // namespace cosmos
