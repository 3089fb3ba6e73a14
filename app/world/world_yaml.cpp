#include "app/world/world_yaml.hpp"

#include <charconv>
#include <filesystem>
#include <set>
#include <sstream>

#include "app/output/format.hpp"
#include "core/error.hpp"

namespace cosmos {

namespace {

// The shortest text that reads back (std::from_chars, as the loader does) to the same double.
std::string number(double x) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, end);
}

template <class Vector>
std::string list(const Vector& v) {
  std::string s = "[";
  for (Eigen::Index k = 0; k < v.size(); ++k) s += (k > 0 ? ", " : "") + number(v[k]);
  return s + "]";
}

// A JSON string is a YAML double-quoted scalar.
std::string quoted(const std::string& s) { return jsonText(nlohmann::json(s)); }

std::string flag(bool b) { return b ? "true" : "false"; }

std::string quaternion(const Eigen::Quaterniond& q) {
  return list(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()));  // [w, x, y, z]
}

std::string pose(const SE3& X) {
  return "position: " + list(X.p) + ", orientation: " + quaternion(Eigen::Quaterniond(X.R));
}

std::string shape(const Shape& s) {
  switch (s.type) {
    case ShapeType::Sphere:
      return "type: sphere, radius: " + number(s.size.x());
    case ShapeType::Box:
      return "type: box, size: " + list(Vector3(2.0 * s.size));  // the file gives full edges
    case ShapeType::Cylinder:
      return "type: cylinder, radius: " + number(s.size.x()) + ", length: " + number(s.size.z());
    case ShapeType::Capsule:
      return "type: capsule, radius: " + number(s.size.x()) + ", length: " + number(s.size.z());
    case ShapeType::Cone:
      return "type: cone, radius: " + number(s.size.x()) + ", height: " + number(s.size.z());
    case ShapeType::HalfSpace:
      return "type: plane";
    default:
      return "";
  }
}

void checkWritable(const WorldSpec& w) {
  auto refuse = [&](const std::string& element, const std::string& what) {
    throw LoadError(w.file, 0, element, what + " is not written by the world writer",
                    "worldYaml writes goal worlds with fixed primitive obstacles");
  };
  if (w.trajectory) refuse("trajectory", "a trajectory");
  if (!w.robot.q0Range.isZero()) refuse("robot.random.q0", "a random start");
  std::set<std::string> names;
  for (const ObstacleSpec& o : w.obstacles) {
    const std::string element = "obstacles." + o.name;
    if (!names.insert(o.name).second) refuse(element, "a second obstacle of the same name");
    if (o.kind != ObstacleKind::Primitive || shape(o.shape).empty())
      refuse(element, "a mesh or map obstacle");
    if (o.motion.type != MotionType::Fixed) refuse(element + ".motion", "an obstacle motion");
    if (o.field) refuse(element + ".field", "an obstacle's own field");
    if (!o.positionRange.isZero() || !o.rpyRange.isZero())
      refuse(element + ".random", "a random obstacle pose");
  }
  for (std::size_t k = 0; k < w.goals.size(); ++k) {
    if (!w.goals[k].positionRange.isZero())
      refuse("goals[" + std::to_string(k) + "].random", "a random goal");
    if (w.goals[k].attachObstacle >= 0)
      refuse("goals[" + std::to_string(k) + "].attach", "a goal attached to an obstacle");
  }
}

const char* plannerMode(PlannerMode mode) {
  return mode == PlannerMode::Always ? "always" : mode == PlannerMode::Auto ? "auto" : "never";
}

}  // namespace

std::string worldYaml(const WorldSpec& w) {
  checkWritable(w);
  std::ostringstream s;
  s << "# Written by cosmos (app/world/world_yaml.hpp); keys and units in worlds/SCHEMA.md.\n";
  s << "name: " << quoted(w.name) << "\n";
  if (!w.description.empty()) s << "description: " << quoted(w.description) << "\n";

  s << "robot:\n  urdf: " << quoted(std::filesystem::absolute(w.robot.urdf).string()) << "\n";
  if (!w.robot.frame.empty()) s << "  frame: " << quoted(w.robot.frame) << "\n";
  if (!w.robot.base.R.isIdentity(0.0) || !w.robot.base.p.isZero(0.0))
    s << "  base: {" << pose(w.robot.base) << "}\n";
  if (w.robot.q0.size() > 0) s << "  q0: " << list(w.robot.q0) << "\n";
  if (w.robot.v0.size() > 0) s << "  v0: " << list(w.robot.v0) << "\n";
  if (w.robot.modelError > 0.0) s << "  model_error: " << number(w.robot.modelError) << "\n";
  if (w.robot.armature.size() > 0) s << "  armature: " << list(w.robot.armature) << "\n";
  if (w.simulation.friction.size() > 0) s << "  friction: " << list(w.simulation.friction) << "\n";
  if (!w.robot.controlModel.empty()) {
    s << "  control_model: " << quoted(std::filesystem::absolute(w.robot.controlModel).string())
      << "\n";
  }
  if (w.robot.payload)
    s << "  payload: {mass: " << number(w.robot.payload->mass)
      << ", com: " << list(w.robot.payload->com) << ", known: " << flag(w.robot.payload->known)
      << "}\n";

  s << "simulation:\n  duration: " << number(w.simulation.duration)
    << "\n  dt: " << number(w.simulation.dt) << "\n  seed: " << w.simulation.seed << "\n";

  s << "controller:\n  law: " << quoted(w.controller.law)
    << "\n  task: " << (w.controller.task == TaskType::Pose ? "pose" : "position") << "\n";

  s << "fields:\n  v_max: " << number(w.fields.vMax) << "\n";
  if (w.fields.wMax) s << "  w_max: " << number(*w.fields.wMax) << "\n";
  if (!w.fields.disabledPairs.empty()) {
    s << "  self_collision:\n    disabled_pairs:\n";
    for (const auto& [a, b] : w.fields.disabledPairs)
      s << "      - [" << quoted(a) << ", " << quoted(b) << "]\n";
  }

  if (!w.obstacles.empty()) s << "obstacles:\n";
  for (const ObstacleSpec& o : w.obstacles)
    s << "  " << quoted(o.name) << ": {" << shape(o.shape) << ", " << pose(o.pose) << "}\n";

  s << "goals:\n";
  for (const GoalSpec& g : w.goals) {
    if (g.joints.size() > 0) {
      s << "  - {joints: " << list(g.joints) << ", joint_tolerance: " << number(g.jointTolerance);
    } else {
      s << "  - {position: " << list(g.position);
      if (g.orientation) s << ", orientation: " << quaternion(*g.orientation);
      s << ", tolerance: " << number(g.tolerance)
        << ", orientation_tolerance: " << number(g.orientationTolerance);
    }
    s << ", dwell: " << number(g.dwell) << "}\n";
  }

  if (w.planner.mode != PlannerMode::Never) {
    const PlannerSpec& p = w.planner;
    s << "planner:\n  enabled: " << plannerMode(p.mode)
      << "\n  algorithm: " << quoted(p.options.algorithm)
      << "\n  time_limit: " << number(p.options.timeLimit)
      << "\n  clearance: " << number(p.options.clearance)
      << "\n  resolution: " << number(p.options.resolution)
      << "\n  verify_resolution: " << number(p.options.verifyResolution)
      << "\n  range: " << number(p.options.range) << "\n  simplify: " << flag(p.options.simplify)
      << "\n  smooth: " << flag(p.options.smooth) << "\n  seed: " << p.options.seed
      << "\n  max_replans: " << p.maxReplans << "\n  waypoint_step: " << number(p.waypointStep)
      << "\n  waypoint_tolerance: " << number(p.waypointTolerance)
      << "\n  waypoint_speed: " << number(p.waypointSpeed)
      << "\n  stall_progress: " << number(p.stallProgress)
      << "\n  goal_range_fraction: " << number(p.goalRangeFraction) << "\n";
  }

  s << "success:\n  reach_goals: " << flag(w.success.reachGoals)
    << "\n  no_collision: " << flag(w.success.noCollision) << "\n";
  if (w.success.within) s << "  within: " << number(*w.success.within) << "\n";
  if (w.success.minClearance) s << "  min_clearance: " << number(*w.success.minClearance) << "\n";
  return s.str();
}

}  // namespace cosmos
