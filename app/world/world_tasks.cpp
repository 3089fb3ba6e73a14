// The free-floating keys of a world file (world_tasks.hpp, worlds/SCHEMA.md).
#include "app/world/world_tasks.hpp"

#include <algorithm>

namespace cosmos {

const char* baseModeName(BaseMode mode) {
  switch (mode) {
    case BaseMode::Fixed:
      return "fixed";
    case BaseMode::FreeFlying:
      return "free_flying";
    case BaseMode::FreeFloating:
      return "free_floating";
  }
  return "fixed";
}

std::optional<BaseMode> parseBaseMode(const WorldNode& node, const std::string& name,
                                      Problems& problems) {
  std::string text;
  if (!readString(node, name, problems, text)) return std::nullopt;
  for (const BaseMode m : {BaseMode::Fixed, BaseMode::FreeFlying, BaseMode::FreeFloating}) {
    if (text == baseModeName(m)) return m;
  }
  problems.add(node.where,
               name + ": expected free_floating, free_flying or fixed, got '" + text + "'");
  return std::nullopt;
}

BaseMode resolveBaseMode(const Model& model, const std::optional<BaseMode>& given,
                         const SourceLocation& where, Problems& problems) {
  const bool floating = model.hasFloatingBase();
  if (!given) return floating ? BaseMode::FreeFloating : BaseMode::Fixed;
  if (*given != BaseMode::Fixed && !floating) {
    problems.add(where, std::string("robot.base: ") + baseModeName(*given) +
                            " needs a floating root joint, and the URDF has none (give its "
                            "root link a <joint type=\"floating\"> from `world`, or use fixed)");
  } else if (*given == BaseMode::Fixed && floating) {
    problems.add(where, "robot.base: fixed, but the URDF's root joint '" + model.jointName[1] +
                            "' is floating (use free_floating or free_flying, or make the "
                            "joint fixed in the URDF)");
  }
  return *given;
}

std::vector<TaskSpec> parseTasks(const WorldNode& node, Problems& problems) {
  std::vector<TaskSpec> tasks;
  if (!node.isSequence()) {
    problems.add(node.where, "tasks: expected a list of operational points");
    return tasks;
  }
  for (std::size_t k = 0; k < node.items.size(); ++k) {
    const std::string name = "tasks[" + std::to_string(k) + "]";
    MapReader r(node.items[k], name, problems);
    TaskSpec t;
    t.where = node.items[k].where;
    if (const WorldNode* n = r.require("frame")) {
      readString(*n, name + ".frame", problems, t.frame);
      t.frameWhere = n->where;
    }
    std::string type;
    if (const WorldNode* n = r.get("type");
        n != nullptr && readString(*n, name + ".type", problems, type)) {
      if (type == "position") {
        t.type = TaskType::Position;
      } else if (type == "orientation") {
        t.type = TaskType::Orientation;
      } else if (type != "pose") {
        problems.add(n->where,
                     name + ".type: expected position, orientation or pose, got '" + type + "'");
      }
    }
    if (const WorldNode* n = r.get("hold")) readBool(*n, name + ".hold", problems, t.hold);
    tasks.push_back(t);
  }
  return tasks;
}

void checkTasks(const Model& model, BaseMode base, const std::string& operationalFrame,
                bool goalsHaveOrientation, const std::vector<TaskSpec>& tasks,
                const SourceLocation& where, Problems& problems) {
  int rows = 0;
  int followers = 0;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const TaskSpec& t = tasks[k];
    const std::string name = "tasks[" + std::to_string(k) + "]";
    rows += taskRows(t.type);
    if (model.frameIndex(t.frame) < 0) {
      problems.add(t.frameWhere, name + ".frame: no link or frame '" + t.frame + "' in the URDF");
    }
    if (t.hold) continue;
    if (++followers > 1) {
      problems.add(t.where, name +
                                ": a second task follows the goals (only the one on robot.frame "
                                "may; give the others hold: true)");
    } else if (t.frame != operationalFrame) {
      problems.add(t.where, name + ": follows the goals, but its frame '" + t.frame +
                                "' is not robot.frame '" + operationalFrame +
                                "' (give it hold: true, or make it robot.frame)");
    } else if (t.type != TaskType::Position && !goalsHaveOrientation) {
      problems.add(t.where, name + ": has orientation rows, so every goal needs an orientation");
    }
  }
  // Free-floating: the stack acts through the n joints alone (abiko (8-11)).
  const int dof = base == BaseMode::FreeFloating ? model.nv - 6 : model.nv;
  if (rows > dof) {
    problems.add(where, "tasks: " + std::to_string(rows) + " task rows, more than the robot's " +
                            std::to_string(dof) + " actuated DOF" +
                            (base == BaseMode::FreeFloating ? " (the base is free-floating)" : ""));
  }
}

}  // namespace cosmos
