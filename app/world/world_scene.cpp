// The obstacles (shapes, meshes, maps, motion), goals, planner, trajectory and success sections of
// a world file (worlds/SCHEMA.md) read into their specs, every problem at its place.
#include "app/world/world_parser.hpp"

namespace cosmos::world_detail {

namespace {

void parseMotion(Parser& P, const WorldNode& node, const std::string& context,
                 ObstacleMotion& motion) {
  MapReader r(node, context, P.problems());
  std::string type;
  if (const WorldNode* n = r.require("type")) readString(*n, r.path("type"), P.problems(), type);
  if (type == "constant_velocity") {
    motion.type = MotionType::ConstantVelocity;
    if (r.require("velocity") != nullptr) P.vector3(r, "velocity", motion.velocity);
    P.vector3(r, "angular_velocity", motion.angularVelocity);  // optional: a tumble [rad/s]
  } else if (type == "waypoints") {
    motion.type = MotionType::Waypoints;
    if (const WorldNode* list = r.require("waypoints")) {
      if (!list->isSequence() || list->items.empty()) {
        P.problems().add(
            list->where,
            r.path("waypoints") + ": expected a list of {t, position}, got " + list->describe());
      } else {
        for (std::size_t k = 0; k < list->items.size(); ++k) {
          MapReader w(list->items[k], r.path("waypoints") + "[" + std::to_string(k) + "]",
                      P.problems());
          Waypoint wp;
          if (w.require("t") != nullptr) P.number(w, "t", wp.time, Bound::NonNegative, "[s]");
          if (w.require("position") != nullptr) P.vector3(w, "position", wp.position);
          if (!motion.waypoints.empty() && wp.time <= motion.waypoints.back().time) {
            P.problems().add(list->items[k].where, r.path("waypoints") + "[" + std::to_string(k) +
                                                       "]: times must strictly increase");
          }
          motion.waypoints.push_back(wp);
        }
      }
    }
  } else if (type == "sinusoid") {
    motion.type = MotionType::Sinusoid;
    if (r.require("amplitude") != nullptr) P.vector3(r, "amplitude", motion.amplitude);
    if (r.require("frequency") != nullptr) {
      P.number(r, "frequency", motion.frequency, Bound::NonNegative, "[Hz]");
    }
    P.number(r, "phase", motion.phase, Bound::Any, "[rad]");
  } else if (!type.empty()) {
    const std::vector<std::string> known = {"constant_velocity", "waypoints", "sinusoid"};
    const std::string guess = closestMatch(type, known);
    P.problems().add(node.find("type")->where,
                     r.path("type") + ": unknown motion '" + type + "'" +
                         (guess.empty() ? " (known: constant_velocity, waypoints, sinusoid)"
                                        : " (did you mean '" + guess + "'?)"));
  }
}

}  // namespace

namespace {

const std::vector<std::string>& obstacleTypes() {
  static const std::vector<std::string> types = {
      "sphere", "box", "cylinder", "capsule", "cone", "plane", "half_space", "mesh", "octomap"};
  return types;
}

}  // namespace

namespace {

// Primitive dimensions beyond 10 km: the distance computations (GJK, FCL) work in doubles on the
// shapes' coordinates, and a 1e9 m box leaves millimetres below round-off.
void checkObstacleScale(Parser& P, MapReader& r, const std::string& key, double value) {
  constexpr double kMaxDimension = 1e4;  // [m]
  if (value <= kMaxDimension) return;
  P.problems().add(r.node().find(key)->where,
                   r.path(key) + ": " + formatNumber(value) + " m is beyond the " +
                       formatNumber(kMaxDimension) +
                       " m an obstacle may measure (distances would lose their precision); a "
                       "floor or a wall is type: plane");
}

}  // namespace

void parseObstacle(Parser& P, const std::string& name, const WorldNode& node, ObstacleSpec& o) {
  const std::string context = "obstacles." + name;
  MapReader r(node, context, P.problems());
  o.name = name;
  o.where = node.where;
  std::string type;
  if (const WorldNode* n = r.require("type")) readString(*n, r.path("type"), P.problems(), type);
  double radius = 0.0, length = 0.0;
  if (type == "sphere") {
    if (r.require("radius") != nullptr) P.number(r, "radius", radius, Bound::Positive, "[m]");
    o.shape = Shape::sphere(radius);
    checkObstacleScale(P, r, "radius", radius);
  } else if (type == "box") {
    Vector3 size = Vector3::Zero();
    if (r.require("size") != nullptr) P.vector3(r, "size", size);
    if (r.node().find("size") != nullptr && (size.array() <= 0.0).any()) {
      P.problems().add(r.node().find("size")->where,
                       r.path("size") + ": box edge lengths must be > 0 [m]");
    }
    o.shape = Shape::box(size.x() / 2, size.y() / 2, size.z() / 2);
    checkObstacleScale(P, r, "size", size.maxCoeff());
  } else if (type == "cylinder" || type == "capsule" || type == "cone") {
    const std::string lengthKey = type == "cone" ? "height" : "length";
    if (r.require("radius") != nullptr) P.number(r, "radius", radius, Bound::Positive, "[m]");
    if (r.require(lengthKey) != nullptr) P.number(r, lengthKey, length, Bound::Positive, "[m]");
    o.shape = type == "cylinder"  ? Shape::cylinder(radius, length)
              : type == "capsule" ? Shape::capsule(radius, length)
                                  : Shape::cone(radius, length);
    checkObstacleScale(P, r, "radius", radius);
    checkObstacleScale(P, r, lengthKey, length);
  } else if (type == "plane" || type == "half_space") {
    o.shape = Shape::halfSpace();
  } else if (type == "mesh") {
    o.kind = ObstacleKind::Mesh;
    const WorldNode* fileNode = r.require("file");
    if (fileNode != nullptr) {
      std::string file;
      if (readString(*fileNode, r.path("file"), P.problems(), file)) {
        o.file = P.resolvePath(*fileNode, file);
      }
    }
    bool scaleOk = true;
    if (const WorldNode* n = r.get("scale")) {
      if (n->isScalar()) {
        double s = 1.0;
        scaleOk = readNumber(*n, r.path("scale"), P.problems(), s);
        if (scaleOk) o.scale = Vector3::Constant(s);
      } else {
        scaleOk = P.vector3(r, "scale", o.scale);
      }
      if (scaleOk && (o.scale.array() == 0.0).any()) {
        P.problems().add(n->where, r.path("scale") + ": a scale factor cannot be zero");
        scaleOk = false;
      }
    }
    P.boolean(r, "convex", o.convex);
    if (!o.file.empty() && scaleOk) {
      // The mesh is read here, once: every episode (and every batch thread) shares it.
      try {
        const std::string element = "obstacles." + name;
        std::shared_ptr<const TriangleMesh> mesh = loadMesh(o.file, o.scale, element);
        o.shape = o.convex ? Shape::convexMesh(convexHull(*mesh, element, o.file))
                           : Shape::mesh(std::move(mesh));
      } catch (const LoadError& e) {
        P.problems().add(fileNode->where, r.path("file") + ": " + e.what());
      }
    }
  } else if (type == "octomap") {
    o.kind = ObstacleKind::OccupancyMap;
    if (const WorldNode* n = r.require("file")) {
      std::string file;
      if (readString(*n, r.path("file"), P.problems(), file)) o.file = P.resolvePath(*n, file);
    }
    bool thresholdOk = true;
    if (P.number(r, "threshold", o.threshold, Bound::Positive) && o.threshold >= 1.0) {
      P.problems().add(node.find("threshold")->where,
                       r.path("threshold") + ": an occupancy probability must be in (0, 1)");
      thresholdOk = false;
    }
    if (!o.file.empty() && thresholdOk) {
      // Read here, once: every episode (and every batch thread) shares the map.
      try {
        o.shape =
            Shape::occupancyMap(loadOccupancyMap(o.file, "obstacle '" + name + "'", o.threshold));
      } catch (const LoadError& e) {
        P.problems().add(node.find("file")->where, r.path("file") + ": " + e.what());
      }
    }
  } else if (!type.empty()) {
    const std::string guess = closestMatch(type, obstacleTypes());
    const std::string list = joinList(obstacleTypes());
    P.problems().add(
        node.find("type")->where,
        r.path("type") + ": unknown obstacle type '" + type + "'" +
            (guess.empty() ? " (known: " + list + ")" : " (did you mean '" + guess + "'?)"));
  }
  o.pose = P.pose(r);
  if (const WorldNode* n = r.get("motion")) parseMotion(P, *n, r.path("motion"), o.motion);
  if (const WorldNode* n = r.get("field")) {
    MapReader f(*n, r.path("field"), P.problems());
    o.field.emplace();
    parseBarrier(P, f, *o.field, "[N·m³]", "[m]", "[N]");
  }
  parseObstacleContact(r, o.solid, o.contact, P.problems());
  if (const WorldNode* n = r.get("random")) {
    MapReader rr(*n, r.path("random"), P.problems());
    P.vector3(rr, "position", o.positionRange, Bound::NonNegative);
    P.vector3(rr, "rpy", o.rpyRange, Bound::NonNegative);
  }
}

void parseGoal(Parser& P, const WorldNode& node, const std::string& context, GoalSpec& g,
               Pending& pending) {
  MapReader r(node, context, P.problems());
  g.where = node.where;
  pending.goalJoints.push_back(P.jointVector(r, "joints"));
  pending.goalAttach.emplace_back();
  if (pending.goalJoints.back().given) {
    for (const char* key : {"position", "orientation", "rpy", "random", "attach"}) {
      if (const WorldNode* n = r.get(key)) {
        P.problems().add(n->where, r.path(key) +
                                       ": a joint-space goal ('joints') takes its pose "
                                       "from the configuration; remove '" +
                                       key + "'");
      }
    }
    P.number(r, "joint_tolerance", g.jointTolerance, Bound::Positive, "[rad]");
    P.number(r, "dwell", g.dwell, Bound::NonNegative, "[s]");
    return;
  }
  if (const WorldNode* n = r.get("attach");
      n != nullptr && readString(*n, r.path("attach"), P.problems(), g.attach)) {
    pending.goalAttach.back() = n->where;
  }
  if (r.require("position") != nullptr) P.vector3(r, "position", g.position);
  g.orientation = P.orientation(r);
  P.number(r, "tolerance", g.tolerance, Bound::Positive, "[m]");
  P.number(r, "orientation_tolerance", g.orientationTolerance, Bound::Positive, "[rad]");
  P.number(r, "dwell", g.dwell, Bound::NonNegative, "[s]");
  if (const WorldNode* n = r.get("random")) {
    MapReader rr(*n, r.path("random"), P.problems());
    P.vector3(rr, "position", g.positionRange, Bound::NonNegative);
  }
  g.force = parseGoalForce(P, r);
}

void parsePlanner(Parser& P, const WorldNode& node, PlannerSpec& s) {
  MapReader r(node, "planner", P.problems());
  s.where = node.where;
  s.mode = PlannerMode::Auto;
  s.options.seed = 0;
  s.options.clearance = 0.02;  // [m] worlds/SCHEMA.md "planner"
  std::string mode;
  if (const WorldNode* n = r.get("enabled");
      n != nullptr && readString(*n, "planner.enabled", P.problems(), mode)) {
    if (mode == "auto") {
      s.mode = PlannerMode::Auto;
    } else if (mode == "always") {
      s.mode = PlannerMode::Always;
    } else if (mode == "never") {
      s.mode = PlannerMode::Never;
    } else {
      P.problems().add(n->where,
                       "planner.enabled: expected auto, always or never, got '" + mode + "'");
    }
  }
  if (const WorldNode* n = r.get("algorithm");
      n != nullptr && readString(*n, "planner.algorithm", P.problems(), s.options.algorithm)) {
    const std::vector<std::string>& names = plannerNames();
    if (std::find(names.begin(), names.end(), s.options.algorithm) == names.end()) {
      const std::string guess = closestMatch(s.options.algorithm, names);
      P.problems().add(n->where, "planner.algorithm: unknown OMPL planner '" + s.options.algorithm +
                                     "'" +
                                     (guess.empty() ? " (known: " + joinList(names) + ")"
                                                    : " (did you mean '" + guess + "'?)"));
    }
  }
  P.number(r, "time_limit", s.options.timeLimit, Bound::Positive, "[s]");
  P.number(r, "clearance", s.options.clearance, Bound::NonNegative, "[m]");
  P.number(r, "resolution", s.options.resolution, Bound::Positive, "[rad]");
  P.number(r, "verify_resolution", s.options.verifyResolution, Bound::NonNegative, "[rad]");
  P.number(r, "range", s.options.range, Bound::NonNegative, "[rad]");
  P.boolean(r, "simplify", s.options.simplify);
  P.boolean(r, "smooth", s.options.smooth);
  if (const WorldNode* n = r.get("seed")) {
    long seed = 0;
    if (readInteger(*n, "planner.seed", P.problems(), seed)) {
      if (seed < 0 || seed > 0xffffffffL) {
        P.problems().add(n->where,
                         "planner.seed: must be in [0, 2^32 - 1] (0: from the episode "
                         "seed)");
      } else {
        s.options.seed = static_cast<std::uint32_t>(seed);
      }
    }
  }
  if (const WorldNode* n = r.get("max_replans")) {
    long replans = 0;
    if (readInteger(*n, "planner.max_replans", P.problems(), replans)) {
      if (replans < 0) {
        P.problems().add(n->where, "planner.max_replans: must be ≥ 0");
      } else {
        s.maxReplans = static_cast<int>(std::min(replans, 1000L));
      }
    }
  }
  P.number(r, "waypoint_step", s.waypointStep, Bound::NonNegative, "[rad]");
  P.number(r, "waypoint_tolerance", s.waypointTolerance, Bound::Positive, "[rad]");
  P.number(r, "waypoint_speed", s.waypointSpeed, Bound::NonNegative, "[rad/s]");
  P.number(r, "stall_progress", s.stallProgress, Bound::Positive, "[rad]");
  P.number(r, "goal_range_fraction", s.goalRangeFraction, Bound::NonNegative);
  // The planner's own ranges (planner/ checkPlannerOptions, checkWaypointStep), at their key: the
  // element "planner time limit" is the key time_limit. An unknown algorithm is reported above.
  const std::vector<std::string>& known = plannerNames();
  if (std::find(known.begin(), known.end(), s.options.algorithm) == known.end()) return;
  try {
    checkPlannerOptions(s.options);
    checkWaypointStep(s.waypointStep);
  } catch (const LoadError& e) {
    std::string key = e.element().substr(e.element().find(' ') + 1);
    std::replace(key.begin(), key.end(), ' ', '_');
    const WorldNode* at = node.isMap() ? node.find(key) : nullptr;
    P.problems().add(at != nullptr ? at->where : node.where, "planner." + key + ": " + e.reason());
  }
}

void parseTrajectory(Parser& P, const WorldNode& node, TrajectorySpec& t) {
  MapReader r(node, "trajectory", P.problems());
  t.where = node.where;
  std::string type;
  if (const WorldNode* n = r.require("type");
      n != nullptr && readString(*n, "trajectory.type", P.problems(), type)) {
    if (type == "figure8") {
      t.kind = TrajectoryKind::Figure8;
    } else if (type == "star") {
      t.kind = TrajectoryKind::Star;
      t.size = 0.1;
      t.period = 1.0;
    } else if (type == "step") {
      t.kind = TrajectoryKind::Step;
    } else {
      const std::string guess = closestMatch(type, {"figure8", "star", "step"});
      P.problems().add(n->where, "trajectory.type: unknown trajectory '" + type + "'" +
                                     (guess.empty() ? " (known: figure8, star, step)"
                                                    : " (did you mean '" + guess + "'?)"));
    }
  }
  if (r.require("center") != nullptr) P.vector3(r, "center", t.center);
  if (t.kind != TrajectoryKind::Step) {
    P.number(r, "period", t.period, Bound::Positive, "[s]");
    P.number(r, "size", t.size, Bound::Positive, "[m]");
    P.direction(r, "horizontal", t.horizontal);
    P.direction(r, "vertical", t.vertical);
  }
  if (t.kind == TrajectoryKind::Figure8) {
    if (const WorldNode* n = r.get("cycles")) {
      long cycles = 1;
      if (readInteger(*n, "trajectory.cycles", P.problems(), cycles)) {
        if (cycles < 1) {
          P.problems().add(n->where, "trajectory.cycles: must be ≥ 1");
        } else {
          t.cycles = static_cast<int>(cycles);
        }
      }
    }
  }
  if (t.kind == TrajectoryKind::Step) {
    P.vector3(r, "offset", t.offset);
    P.number(r, "duration", t.duration, Bound::Positive, "[s]");
  }
  t.orientation = P.orientation(r);
}

void parseSuccess(Parser& P, const WorldNode& node, SuccessSpec& s) {
  MapReader r(node, "success", P.problems());
  P.boolean(r, "reach_goals", s.reachGoals);
  P.optionalNumber(r, "within", s.within, Bound::Positive, "[s]");
  P.boolean(r, "no_collision", s.noCollision);
  P.optionalNumber(r, "min_clearance", s.minClearance, Bound::Any, "[m]");
  P.boolean(r, "no_saturation", s.noSaturation);
  P.optionalNumber(r, "max_tracking_error", s.maxTrackingError, Bound::Positive, "[m]");
  P.optionalNumber(r, "rms_tracking_error", s.rmsTrackingError, Bound::Positive, "[m]");
  P.optionalNumber(r, "max_force_rms_error", s.maxForceRmsError, Bound::Positive, "[N]");
  std::string expect;
  if (const WorldNode* n = r.get("expect");
      n != nullptr && readString(*n, "success.expect", P.problems(), expect)) {
    if (expect == "pass") {
      s.expectFailure = false;
    } else if (expect == "fail") {
      s.expectFailure = true;
    } else {
      P.problems().add(n->where, "success.expect: expected pass or fail, got '" + expect + "'");
    }
  }
  P.string(r, "reason", s.expectReason);
}

}  // namespace cosmos::world_detail
