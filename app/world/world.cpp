// loadWorld and instantiateWorld (world.hpp): a world file read section by section
// (world_robot.cpp, world_scene.cpp and the contact, constraint and task readers) into a WorldSpec,
// checked against its robot model (world_checks.cpp), every problem reported at once; and a
// WorldSpec instance with its random values drawn from a seed. placeRobotBase and reachBound, used
// by both.

#include "app/world/world.hpp"

#include "app/world/world_parser.hpp"

namespace cosmos {

using namespace world_detail;

void placeRobotBase(Model& model, const SE3& base) {
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.parent[i] == 0) model.jointPlacement[i] = base * model.jointPlacement[i];
  }
  for (Frame& f : model.frames) {
    if (f.body == 0) f.placement = base * f.placement;
  }
}

std::pair<Vector3, double> reachBound(const Model& model, int frame) {
  const Frame& f = model.frames[frame];
  double reach = f.placement.p.norm();
  int body = f.body;
  Vector3 origin = f.placement.p;
  while (body > 0) {
    if (model.jointType[body] == JointType::Prismatic) {
      const int k = model.idxQ[body];
      reach += std::max(std::abs(model.lowerPosition[k]), std::abs(model.upperPosition[k]));
    } else if (model.jointType[body] == JointType::Floating) {
      reach = std::numeric_limits<double>::infinity();
    }
    if (model.parent[body] == 0) {
      origin = model.jointPlacement[body].p;
      break;
    }
    reach += model.jointPlacement[body].p.norm();
    body = model.parent[body];
  }
  return {origin, reach};
}

namespace {

// An attached goal's world pose at t = 0 from its obstacle's pose X_WO: X_WO · offset.
void placeAttachedGoal(GoalSpec& g, const SE3& X_WO) {
  const SE3 X = X_WO * g.offset;
  g.position = X.p;
  if (g.orientation) g.orientation = Eigen::Quaterniond(X.R);
}

}  // namespace

WorldSpec loadWorld(const std::string& path) {
  Problems problems(path);
  const WorldNode root = loadWorldTree(path, problems);
  WorldSpec w;
  w.file = path;
  w.name = std::filesystem::path(path).stem().string();
  Parser P(problems, path);
  Pending pending;
  std::vector<bool> obstacleRead;
  if (root.isMap()) {
    MapReader top(root, "", problems);
    P.string(top, "name", w.name);
    P.string(top, "description", w.description);
    if (const WorldNode* n = top.require("robot")) parseRobot(P, *n, w.robot, pending);
    if (const WorldNode* n = top.require("simulation")) {
      parseSimulation(P, *n, w.simulation, pending);
    }
    if (const WorldNode* n = top.get("controller")) parseController(P, *n, w.controller, pending);
    if (const WorldNode* n = top.get("fields")) parseFields(P, *n, w.fields, pending);
    if (const WorldNode* n = top.get("obstacles")) {
      if (!n->isMap()) {
        problems.add(n->where, "obstacles: expected a map from obstacle names to obstacles, got " +
                                   n->describe());
      } else {
        w.obstacles.reserve(n->keys.size());
        obstacleRead.reserve(n->keys.size());
        for (std::size_t k = 0; k < n->keys.size(); ++k) {
          if (n->items[k].isNull()) continue;
          ObstacleSpec o;
          const std::size_t before = problems.list().size();
          parseObstacle(P, n->keys[k], n->items[k], o);
          obstacleRead.push_back(problems.list().size() == before);
          w.obstacles.push_back(std::move(o));
        }
      }
    }
    if (const WorldNode* n = top.get("goals")) {
      if (!n->isSequence()) {
        problems.add(n->where, "goals: expected a list of goals, got " + n->describe());
      } else {
        for (std::size_t k = 0; k < n->items.size(); ++k) {
          GoalSpec g;
          parseGoal(P, n->items[k], "goals[" + std::to_string(k) + "]", g, pending);
          w.goals.push_back(g);
        }
      }
    }
    if (const WorldNode* n = top.get("trajectory")) {
      TrajectorySpec t;
      parseTrajectory(P, *n, t);
      w.trajectory = t;
    }
    if (const WorldNode* n = top.get("planner")) parsePlanner(P, *n, w.planner);
    if (const WorldNode* n = top.get("success")) parseSuccess(P, *n, w.success);
    if (const WorldNode* n = top.get("sensors")) w.sensors = parseSensors(*n, problems);
    if (const WorldNode* n = top.get("tasks")) {
      w.tasks = parseTasks(*n, problems);
      pending.tasks = n->where;
    }
    if (const WorldNode* n = top.get("constraints")) w.constraints = parseConstraints(*n, problems);
    top.finish();

    // Cross-section checks.
    // Attached goals (worlds/SCHEMA.md "goals"): their obstacle by name; what they give as
    // position and orientation is their pose in its frame.
    for (std::size_t k = 0; k < w.goals.size(); ++k) {
      GoalSpec& g = w.goals[k];
      if (g.attach.empty()) continue;
      std::vector<std::string> names;
      for (const ObstacleSpec& o : w.obstacles) names.push_back(o.name);
      const auto found = std::find(names.begin(), names.end(), g.attach);
      if (found == names.end()) {
        const std::string guess = closestMatch(g.attach, names);
        problems.add(pending.goalAttach[k],
                     "goals[" + std::to_string(k) + "].attach: no obstacle '" + g.attach + "'" +
                         (guess.empty() ? " (obstacles: " + joinList(names) + ")"
                                        : " (did you mean '" + guess + "'?)"));
        continue;
      }
      g.attachObstacle = static_cast<int>(found - names.begin());
      g.offset = SE3{g.orientation.value_or(Eigen::Quaterniond::Identity()).toRotationMatrix(),
                     g.position};
      placeAttachedGoal(g, w.obstacles[static_cast<std::size_t>(g.attachObstacle)].pose);
    }
    if (w.goals.empty() == !w.trajectory.has_value()) {
      problems.add(root.where, w.goals.empty()
                                   ? "the world needs 'goals' (positions to reach) or a "
                                     "'trajectory' to track"
                                   : "give either 'goals' or a 'trajectory', not both");
    }
    const auto& laws = controllerNames();
    if (std::find(laws.begin(), laws.end(), w.controller.law) == laws.end()) {
      const std::string list = joinList(laws);
      const std::string guess = closestMatch(w.controller.law, laws);
      problems.add(pending.law, "controller.law: unknown law '" + w.controller.law + "'" +
                                    (guess.empty() ? " (known: " + list + ")"
                                                   : " (did you mean '" + guess + "'?)"));
    } else if (w.controller.law == "computed_torque" || w.controller.law == "pd_gravity") {
      problems.add(pending.law, "controller.law: '" + w.controller.law +
                                    "' is a joint-space baseline; worlds give task-space goals "
                                    "(use khatib or one of the nakanishi laws)");
    }
    if ((!w.constraints.empty() || !w.robot.passive.joints.empty()) &&
        constrainedLawFor(w.controller.law).empty()) {
      problems.add(pending.law, "controller.law: '" + w.controller.law +
                                    "' does not know constraints or passive joints (use fa, far, "
                                    "uan, uacf or uapn; khatib and gauss run as fa)");
    }
    if (w.controller.task == TaskType::Pose) {
      for (std::size_t k = 0; k < w.goals.size(); ++k) {
        if (!w.goals[k].orientation && !pending.goalJoints[k].given) {
          problems.add(w.goals[k].where, "goals[" + std::to_string(k) +
                                             "]: the pose task needs an orientation "
                                             "(orientation: [w, x, y, z] or rpy: [r, p, y])");
        }
      }
      if (w.trajectory && !w.trajectory->orientation) {
        problems.add(w.trajectory->where, "trajectory: the pose task needs an orientation");
      }
    }
    for (std::size_t k = 0; k < w.goals.size(); ++k) {
      const std::optional<ForceGoalSpec>& force = w.goals[k].force;
      const std::string name = "goals[" + std::to_string(k) + "].force: ";
      if (force && w.sensors.empty()) {
        problems.add(force->where, name +
                                       "a force goal closes on a force/torque sensor (add "
                                       "sensors: [{type: force_torque, frame: LINK}])");
      }
      if (force && w.controller.law != "khatib") {
        problems.add(force->where, name + "only the khatib law has force rows (controller.law)");
      }
    }
    if (w.success.within && w.simulation.duration > 0.0 &&
        *w.success.within > w.simulation.duration + 1e-12) {
      problems.add(root.find("success")->find("within")->where,
                   "success.within: " + formatNumber(*w.success.within) +
                       " s is longer than simulation.duration (" +
                       formatNumber(w.simulation.duration) + " s)");
    }
    if (w.trajectory) {
      const TrajectorySpec& t = *w.trajectory;
      if (std::abs(t.horizontal.dot(t.vertical)) > 1e-9) {
        problems.add(t.where, "trajectory: horizontal and vertical must be orthogonal");
      }
    }
    for (std::size_t k = 0; k < w.obstacles.size(); ++k) {
      // Shapes and motions that already had a problem are not checked again.
      if (!obstacleRead[k]) continue;
      const ObstacleSpec& o = w.obstacles[k];
      try {
        checkShape(o.shape, "obstacles." + o.name);
        checkMotion(o.motion, "obstacles." + o.name + ".motion");
      } catch (const LoadError& e) {
        problems.add(o.where, e.what());
        obstacleRead[k] = false;  // nor placed for the start check
      }
    }
  } else if (problems.empty()) {
    problems.add({path, 0, 0}, "the world file is empty");
  }

  // The robot: the URDF and its collision geometry must load, then the model-sized checks.
  if (pending.haveUrdf) {
    try {
      Model model = loadUrdf(w.robot.urdf);
      placeRobotBase(model, w.robot.base);
      CollisionOptions options;
      options.disabledLinkPairs = w.fields.disabledPairs;
      std::optional<CollisionModel> links;
      bool meshLinks = false;
      try {
        links = loadCollisionModel(model, w.robot.urdf, options);
        // The occupancy-map query handles primitive link geometry only (collision/occupancy_map).
        const auto mesh = std::find_if(
            links->geometries.begin(), links->geometries.end(), [](const LinkGeometry& g) {
              return g.shape.type == ShapeType::Mesh || g.shape.type == ShapeType::ConvexMesh;
            });
        meshLinks = mesh != links->geometries.end();
        for (const ObstacleSpec& o : w.obstacles) {
          if (o.kind == ObstacleKind::OccupancyMap && meshLinks) {
            problems.add(o.where, "obstacles." + o.name +
                                      ": an OctoMap obstacle is checked "
                                      "against primitive link geometry only, and link '" +
                                      mesh->link +
                                      "' has a mesh (give it primitive <collision> "
                                      "shapes)");
          }
        }
      } catch (const LoadError& e) {
        problems.add(pending.urdf, std::string("robot.urdf: collision geometry: ") + e.what());
      }
      checkWithModel(P, w, pending, model);
      checkSolidThickness(w, model);
      w.robot.baseMode = resolveBaseMode(model, pending.baseMode, pending.base, problems);
      if (!w.tasks.empty()) {
        const bool oriented =
            std::all_of(w.goals.begin(), w.goals.end(),
                        [](const GoalSpec& g) { return g.orientation.has_value(); }) &&
            (!w.trajectory || w.trajectory->orientation.has_value());
        checkTasks(model, w.robot.baseMode, w.robot.frame, oriented, w.tasks, pending.tasks,
                   problems);
      }
      if (!w.robot.controlModel.empty()) checkControlModel(problems, w, pending, model);
      if (links) {
        checkStart(problems, w, obstacleRead, pending, model, std::move(*links), meshLinks);
      }
    } catch (const LoadError& e) {
      problems.add(pending.urdf, std::string("robot.urdf: ") + e.what());
    }
  }
  problems.throwIfAny();
  return w;
}

WorldSpec instantiateWorld(WorldSpec spec, std::uint64_t seed) {
  WorldSpec w = std::move(spec);
  w.simulation.seed = seed;
  // A stream of its own ("worl"), so the sensor noise and model-error draws stay independent.
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         0x776f726cU};
  std::mt19937_64 rng(sequence);
  // Uniform on (−h, h) from the raw 64-bit output (not a std distribution, whose algorithm is
  // implementation-defined): the same draw on every platform.
  auto draw = [&rng](double halfWidth) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    return (2.0 * u - 1.0) * halfWidth;
  };
  for (int k = 0; k < w.robot.q0.size(); ++k) {
    w.robot.q0[k] =
        std::clamp(w.robot.q0[k] + draw(w.robot.q0Range[k]), w.robot.qLower[k], w.robot.qUpper[k]);
  }
  w.robot.q0Range.setZero();
  for (ObstacleSpec& o : w.obstacles) {
    Vector3 dp, drpy;
    for (int k = 0; k < 3; ++k) dp[k] = draw(o.positionRange[k]);
    for (int k = 0; k < 3; ++k) drpy[k] = draw(o.rpyRange[k]);
    o.pose.p += dp;
    o.pose.R = o.pose.R * rotationFromRpy(drpy);
    // Waypoints are absolute positions: the drawn offset moves the whole path.
    for (Waypoint& w : o.motion.waypoints) w.position += dp;
    o.positionRange.setZero();
    o.rpyRange.setZero();
  }
  for (GoalSpec& g : w.goals) {
    Vector3 dp;
    for (int k = 0; k < 3; ++k) dp[k] = draw(g.positionRange[k]);
    g.positionRange.setZero();
    if (g.attachObstacle < 0) {
      g.position += dp;
      continue;
    }
    // An attached goal's draw moves its offset (obstacle frame); it follows the drawn obstacle.
    g.offset.p += dp;
    placeAttachedGoal(g, w.obstacles[static_cast<std::size_t>(g.attachObstacle)].pose);
  }
  return w;
}

}  // namespace cosmos
