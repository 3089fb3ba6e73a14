// The free-floating keys of a world file (world_tasks.hpp, worlds/SCHEMA.md).
#include "app/world_tasks.hpp"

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

}  // namespace cosmos
