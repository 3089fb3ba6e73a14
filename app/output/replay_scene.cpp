// The replay scene (replay.hpp) of a run: recorded tick by tick from a live episode
// (makeReplayScene, recordReplayTick), or read back from a run document (replaySceneOfRun,
// worlds/RUN_FORMAT.md): the robot's and the obstacles' shapes, the poses, the plots and the
// events.

#include "app/output/replay.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/output/format.hpp"
#include "app/output/replay_physics.hpp"
#include "app/world/world.hpp"
#include "collision/collision_model.hpp"
#include "collision/mesh.hpp"
#include "collision/obstacle_motion.hpp"
#include "collision/occupancy_map.hpp"
#include "core/error.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"
namespace cosmos {

namespace {

using json = nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Quaterniond toQuaternion(const Matrix3& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one of ±q, for stable files
  return q;
}

ReplayPose toPose(const SE3& X) {
  const Eigen::Quaterniond q = toQuaternion(X.R);
  return {{X.p.x(), X.p.y(), X.p.z()}, {q.w(), q.x(), q.y(), q.z()}};
}

ReplayShape toReplayShape(const Shape& s) {
  ReplayShape r;
  switch (s.type) {
    case ShapeType::Sphere:
      r.type = ReplayShapeType::Sphere;
      break;
    case ShapeType::Box:
      r.type = ReplayShapeType::Box;
      break;
    case ShapeType::Cylinder:
      r.type = ReplayShapeType::Cylinder;
      break;
    case ShapeType::Capsule:
      r.type = ReplayShapeType::Capsule;
      break;
    case ShapeType::Cone:
      r.type = ReplayShapeType::Cone;
      break;
    case ShapeType::HalfSpace:
      r.type = ReplayShapeType::HalfSpace;
      break;
    case ShapeType::Mesh:
    case ShapeType::ConvexMesh:
      r.type = ReplayShapeType::Mesh;
      break;
    case ShapeType::OccupancyMap:  // drawn as voxels (replayVoxels), never as one shape
      throw std::logic_error("toReplayShape: an occupancy map is drawn as voxels");
  }
  r.size = {s.size.x(), s.size.y(), s.size.z()};
  if (r.type == ReplayShapeType::Mesh && s.triangleMesh) {
    for (const Vector3& v : s.triangleMesh->vertices)
      r.vertices.insert(r.vertices.end(), {static_cast<float>(v.x()), static_cast<float>(v.y()),
                                           static_cast<float>(v.z())});
    for (const std::array<int, 3>& t : s.triangleMesh->triangles)
      for (int k : t) r.triangles.push_back(static_cast<std::uint32_t>(k));
  }
  return r;
}

// A map's occupied leaves, without poses yet.
ReplayVoxels replayVoxels(const std::string& name, const OccupancyMap& map) {
  ReplayVoxels v;
  v.name = name;
  for (const OccupiedLeaf& leaf : occupiedLeafCubes(map)) {
    v.centres.push_back({leaf.center.x(), leaf.center.y(), leaf.center.z()});
    v.edges.push_back(leaf.edge);
  }
  return v;
}

// Degrees of freedom with a plotted joint: all but a floating base's six.
int firstJointDof(const Model& model) { return model.hasFloatingBase() ? 6 : 0; }
int firstJointQ(const Model& model) { return model.hasFloatingBase() ? 7 : 0; }

// The first four plots of ReplayPlotIndex, series empty.
void addJointPlots(ReplayScene& scene, const Model& model) {
  const double rho0 = scene.rho0;
  scene.plots.resize(4);
  ReplayPlot& error = scene.plots[kTaskErrorPlot];
  error = {"task_error", "Task-space error", "m", {{"error", {}, -kInf, kInf}}, {}, {}};
  ReplayPlot& clearance = scene.plots[kClearancePlot];
  clearance = {"clearance", "Minimum clearance per link", "m", {}, rho0, "ρ0"};
  for (const ReplayBody& b : scene.bodies)
    if (!b.parts.empty()) clearance.series.push_back({b.name, {}, -kInf, kInf});
  ReplayPlot& torque = scene.plots[kTorquePlot];
  torque = {"torque", "Joint torques", "N·m", {}, {}, {}};
  ReplayPlot& position = scene.plots[kJointPositionPlot];
  position = {"joint_position", "Joint positions", "rad", {}, {}, {}};
  for (int k = firstJointDof(model), iq = firstJointQ(model); k < model.nv; ++k, ++iq) {
    const std::string& joint = model.jointName[model.bodyOfDof[k]];
    torque.series.push_back({joint, {}, -model.effortLimit[k], model.effortLimit[k]});
    position.series.push_back({joint, {}, model.lowerPosition[iq], model.upperPosition[iq]});
  }
}

}  // namespace

ReplayScene makeReplayScene(const Model& model, const CollisionModel& collision, double rho0,
                            std::string title) {
  ReplayScene scene;
  scene.title = std::move(title);
  scene.rho0 = rho0;
  scene.bodies.resize(model.nbodies);
  for (int i = 0; i < model.nbodies; ++i) scene.bodies[i].name = model.bodyName[i];
  for (const LinkGeometry& g : collision.geometries)
    scene.bodies[g.body].parts.push_back({g.name, toReplayShape(g.shape), toPose(g.placement)});
  for (const Obstacle& o : collision.obstacles) {
    if (o.shape.type == ShapeType::OccupancyMap)
      scene.voxels.push_back(replayVoxels(o.name, *o.shape.map));
    else
      scene.obstacles.push_back({o.name, toReplayShape(o.shape), {}});
  }
  addJointPlots(scene, model);
  scene.plots.push_back({"energy", "Field energy", "J", {{"energy", {}, -kInf, kInf}}, {}, {}});
  return scene;
}

void recordReplayTick(ReplayScene& scene, const Model& model, const Data& robotData,
                      const CollisionModel& collision, const CollisionData& collisionData,
                      int endEffectorFrame, const ReplayTickValues& values) {
  const std::string element = "replay tick at t = " + std::to_string(values.time) + " s";
  if (values.q.size() != static_cast<std::size_t>(model.nq) ||
      values.tau.size() != static_cast<std::size_t>(model.nv))
    throw LoadError("", 0, element,
                    "q has " + std::to_string(values.q.size()) + " and τ " +
                        std::to_string(values.tau.size()) + " entries, the model nq = " +
                        std::to_string(model.nq) + " and nv = " + std::to_string(model.nv));
  if (scene.bodies.size() != static_cast<std::size_t>(model.nbodies) ||
      scene.obstacles.size() + scene.voxels.size() != collision.obstacles.size() ||
      scene.plots.size() != 5)
    throw LoadError("", 0, element, "the scene was not made by makeReplayScene for this model");
  if (endEffectorFrame < 0 || endEffectorFrame >= static_cast<int>(model.frames.size()))
    throw LoadError(
        "", 0, element,
        "end-effector frame " + std::to_string(endEffectorFrame) + " is not a frame of the model");

  const std::size_t previous = scene.times.size();  // index of the last tick, if any
  scene.times.push_back(values.time);
  for (int i = 0; i < model.nbodies; ++i) scene.bodies[i].poses.push_back(toPose(robotData.oMi[i]));
  for (std::size_t k = 0, shape = 0, map = 0; k < collision.obstacles.size(); ++k) {
    const bool isMap = collision.obstacles[k].shape.type == ShapeType::OccupancyMap;
    std::vector<ReplayPose>& poses =
        isMap ? scene.voxels[map++].poses : scene.obstacles[shape++].poses;
    if (collision.obstacles[k].motion.moving() || poses.empty())
      poses.push_back(toPose(collisionData.oMo[k]));
  }
  const Vector3 hand = framePlacement(model, robotData, endEffectorFrame).p;
  scene.endEffector.push_back({hand.x(), hand.y(), hand.z()});
  scene.activeGoal.push_back(values.activeGoal);

  // Pairs closer than ρ0 (obstacle and self pairs), each body's clearance to the obstacles, and
  // the deepest penetration of any pair.
  const bool wasColliding =
      !scene.pairs.empty() && std::any_of(scene.pairs.back().begin(), scene.pairs.back().end(),
                                          [](const ReplayPair& p) { return p.distance < 0.0; });
  std::vector<double> bodyMin(model.nbodies, kInf);
  double deepest = kInf;
  int deepestBody = -1;
  std::vector<ReplayPair>& drawn = scene.pairs.emplace_back();
  for (int k = 0; k < collisionData.count; ++k) {
    const Proximity& p = collisionData.proximities[k];
    if (p.obstacle >= 0) bodyMin[p.body] = std::min(bodyMin[p.body], p.distance);
    if (p.distance < deepest) {
      deepest = p.distance;
      deepestBody = p.body;
    }
    if (p.distance < scene.rho0)
      drawn.push_back({{p.pointOnLink.x(), p.pointOnLink.y(), p.pointOnLink.z()},
                       {p.pointOnOther.x(), p.pointOnOther.y(), p.pointOnOther.z()},
                       p.distance});
  }
  if (deepest < 0.0 && !wasColliding)
    scene.events.push_back(
        {values.time,
         ReplayEventKind::Collision,
         model.bodyName[deepestBody] + " penetrates by " + formatMillimetres(-deepest),
         {}});
  std::vector<ReplaySeries>& clearance = scene.plots[kClearancePlot].series;
  std::size_t s = 0;
  for (int i = 0; i < model.nbodies; ++i) {
    if (scene.bodies[i].parts.empty()) continue;
    clearance[s++].values.push_back(std::isfinite(bodyMin[i]) ? bodyMin[i] : kNaN);
    if (std::isfinite(bodyMin[i]) &&
        (!scene.minClearance || bodyMin[i] < scene.minClearance->value))
      scene.minClearance = ReplayMinimum{bodyMin[i], values.time, model.bodyName[i]};
  }

  std::vector<ReplaySeries>& torque = scene.plots[kTorquePlot].series;
  std::vector<ReplaySeries>& position = scene.plots[kJointPositionPlot].series;
  for (int k = firstJointDof(model), iq = firstJointQ(model), j = 0; k < model.nv; ++k, ++iq, ++j) {
    const double limit = model.effortLimit[k];
    const bool saturated = std::abs(values.tau[k]) >= limit;
    if (saturated && (previous == 0 || std::abs(torque[j].values[previous - 1]) < limit)) {
      std::ostringstream text;
      text << torque[j].name << " at its effort limit " << limit << " N·m";
      scene.events.push_back({values.time, ReplayEventKind::Saturation, text.str(), {}});
    }
    torque[j].values.push_back(values.tau[k]);
    position[j].values.push_back(values.q[iq]);
  }
  scene.plots[kTaskErrorPlot].series[0].values.push_back(values.taskError);
  scene.plots[kFieldEnergyPlot].series[0].values.push_back(values.fieldEnergy);
}
// ---- a scene from a run document -----------------------------------------------------------

namespace {

// Reading app/output/run_file.hpp's layout (worlds/RUN_FORMAT.md); json::at throws json::exception
// for a missing key or a wrong type, which replaySceneOfRun turns into a LoadError naming the
// element.

Vector3 runVector(const json& a) {
  if (!a.is_array() || a.size() != 3) throw std::invalid_argument("expected [x, y, z]");
  return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()};
}

SE3 runPose(const json& pose) {
  const json& o = pose.at("orientation");
  if (!o.is_array() || o.size() != 4) throw std::invalid_argument("expected [w, x, y, z]");
  Eigen::Quaterniond q(o[0].get<double>(), o[1].get<double>(), o[2].get<double>(),
                       o[3].get<double>());
  if (!(q.norm() > 0.0)) throw std::invalid_argument("zero quaternion");
  q.normalize();
  return {q.toRotationMatrix(), runVector(pose.at("position"))};
}

ReplayShape runShape(const json& j) {
  const std::string type = j.at("type").get<std::string>();
  ReplayShape r;
  if (type == "sphere") {
    r = {ReplayShapeType::Sphere, {j.at("radius").get<double>(), 0.0, 0.0}, {}, {}};
  } else if (type == "box") {
    const Vector3 half = 0.5 * runVector(j.at("size"));  // the run file gives full edges
    r = {ReplayShapeType::Box, {half.x(), half.y(), half.z()}, {}, {}};
  } else if (type == "cylinder" || type == "capsule") {
    r = {type == "cylinder" ? ReplayShapeType::Cylinder : ReplayShapeType::Capsule,
         {j.at("radius").get<double>(), 0.0, j.at("length").get<double>()},
         {},
         {}};
  } else if (type == "cone") {
    r = {ReplayShapeType::Cone,
         {j.at("radius").get<double>(), 0.0, j.at("height").get<double>()},
         {},
         {}};
  } else if (type == "half_space") {
    r.type = ReplayShapeType::HalfSpace;
  } else if (type == "mesh" || type == "convex_mesh") {
    r.type = ReplayShapeType::Mesh;
    for (const json& v : j.at("vertices"))
      for (double c : runVector(v)) r.vertices.push_back(static_cast<float>(c));
    for (const json& t : j.at("triangles"))
      for (const json& k : t) r.triangles.push_back(k.get<std::uint32_t>());
  } else {
    throw std::invalid_argument("unknown shape type '" + type + "'");
  }
  return r;
}

ObstacleMotion runMotion(const json& j) {
  ObstacleMotion m;
  const std::string type = j.at("type").get<std::string>();
  if (type == "fixed") {
    m.type = MotionType::Fixed;
  } else if (type == "constant_velocity") {
    m.type = MotionType::ConstantVelocity;
    m.velocity = runVector(j.at("velocity"));
    if (j.contains("angular_velocity")) m.angularVelocity = runVector(j.at("angular_velocity"));
  } else if (type == "waypoints") {
    m.type = MotionType::Waypoints;
    for (const json& w : j.at("waypoints"))
      m.waypoints.push_back({w.at("t").get<double>(), runVector(w.at("position"))});
  } else if (type == "sinusoid") {
    m.type = MotionType::Sinusoid;
    m.amplitude = runVector(j.at("amplitude"));
    m.frequency = j.at("frequency").get<double>();
    m.phase = j.at("phase").get<double>();
  } else {
    throw std::invalid_argument("unknown motion type '" + type + "'");
  }
  return m;
}

// An event of the run file in words; any type the page does not know keeps its name and lists
// its fields.
ReplayEvent runEvent(const json& e) {
  const std::string type = e.at("type").get<std::string>();
  ReplayEvent r{e.at("t").get<double>(), replayEventKindOf(type), {}, {}};
  auto goal = [&] { return "goal #" + std::to_string(e.at("goal").get<int>() + 1); };
  std::ostringstream text;
  switch (r.kind) {
    case ReplayEventKind::GoalReached:
      text << goal() << " reached";
      break;
    case ReplayEventKind::Collision:
      text << e.at("link").get<std::string>() << " touches "
           << (e.contains("obstacle") ? e["obstacle"] : e.at("other_link")).get<std::string>()
           << " (distance " << formatMillimetres(e.at("value").get<double>()) << ")";
      break;
    case ReplayEventKind::Saturation:
      text << e.at("joint").get<std::string>() << " at its effort limit (command "
           << e.at("value").get<double>() << " N·m)";
      break;
    case ReplayEventKind::Stall:
      text << "the arm stalled short of " << goal() << " (distance to its target "
           << e.at("value").get<double>() << ")";
      break;
    case ReplayEventKind::Replan:
      text << "new route to " << goal() << " after a stall (planned in "
           << fixed(1e3 * e.at("value").get<double>(), 1) << " ms)";
      break;
    case ReplayEventKind::Other: {
      r.name = type;
      const char* separator = "";
      for (const auto& [key, value] : e.items()) {
        if (key == "t" || key == "type") continue;
        text << separator << key << " "
             << (value.is_string() ? value.get<std::string>() : jsonText(value));
        separator = ", ";
      }
      break;
    }
  }
  r.text = text.str();
  if (r.text.empty()) r.text = type;
  return r;
}

}  // namespace

ReplayScene replaySceneOfRun(const json& run, const std::string& file) {
  std::string element = "format";
  try {
    if (!run.is_object() || run.value("format", "") != "cosmos-run")
      throw LoadError(file, 0, element, "not a cosmos run file",
                      "write one with cosmos run WORLD.yaml --out RUN.json");
    element = "robot.urdf";
    const json& robot = run.at("robot");
    const std::string urdf = robot.at("urdf").get<std::string>();
    std::error_code error;
    if (!std::filesystem::is_regular_file(urdf, error))
      throw LoadError(file, 0, element, "the robot '" + urdf + "' is not found",
                      "the paths in a run file are as the run saw them: replay from the folder "
                      "the run was made in");
    Model model = loadUrdf(urdf);
    element = "robot.base";
    placeRobotBase(model, runPose(robot.at("base")));
    element = "robot.links";
    const json& links = robot.at("links");
    bool same = robot.at("nq").get<int>() == model.nq && robot.at("nv").get<int>() == model.nv &&
                links.size() == static_cast<std::size_t>(model.nbodies);
    for (int i = 0; same && i < model.nbodies; ++i)
      same = links[i].get<std::string>() == model.bodyName[i];
    if (!same)
      throw LoadError(file, 0, element, "'" + urdf + "' is no longer the robot of the run",
                      "its bodies or joints changed since the run was recorded");

    ReplayScene scene;
    const json& summary = run.at("summary");
    element = "summary.clearance_range";
    scene.rho0 = summary.at("clearance_range").get<double>();
    element = "world.name";
    std::ostringstream title;
    title << run.at("world").at("name").get<std::string>() << " — seed "
          << run.at("seed").get<std::uint64_t>() << ", " << run.at("controller").get<std::string>();
    scene.title = title.str();
    scene.bodies.resize(model.nbodies);
    for (int i = 0; i < model.nbodies; ++i) scene.bodies[i].name = model.bodyName[i];
    element = "robot.geometry";
    for (const json& g : robot.at("geometry")) {
      const int body = g.at("body").get<int>();
      if (body < 0 || body >= model.nbodies)
        throw LoadError(file, 0, element, "body " + std::to_string(body) + " is not a link");
      scene.bodies[body].parts.push_back(
          {g.at("link").get<std::string>(), runShape(g), toPose(runPose(g.at("placement")))});
    }

    // Obstacles and maps, with where each one is at t = 0 and how it moves.
    struct Placed {
      SE3 X0;
      ObstacleMotion motion;
      std::vector<ReplayPose>* poses;
    };
    std::vector<Placed> placed;
    const json& obstacles = run.at("obstacles");
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      const json& o = obstacles[k];
      element = "obstacles[" + std::to_string(k) + "]";
      const std::string name = o.at("name").get<std::string>();
      if (o.at("type") == "occupancy_map") {
        const auto map =
            loadOccupancyMap(o.at("file").get<std::string>(), "obstacle '" + name + "'",
                             o.at("threshold").get<double>());
        scene.voxels.push_back(replayVoxels(name, *map));
      } else {
        scene.obstacles.push_back({name, runShape(o), {}});
      }
      placed.push_back({runPose(o.at("pose")), runMotion(o.at("motion")), nullptr});
    }
    for (std::size_t k = 0, shape = 0, map = 0; k < obstacles.size(); ++k)
      placed[k].poses = obstacles[k].at("type") == "occupancy_map"
                            ? &scene.voxels[map++].poses
                            : &scene.obstacles[shape++].poses;
    element = "goals";
    const json& goals = run.at("goals");
    for (std::size_t k = 0; k < goals.size(); ++k) {
      const Vector3 p = runVector(goals[k].at("position"));
      ReplayGoal g{"goal #" + std::to_string(k + 1), {p.x(), p.y(), p.z()}, std::nullopt, false};
      if (!goals[k].at("orientation").is_null()) {
        const Eigen::Quaterniond q(runPose(goals[k]).R);
        g.orientation = std::array{q.w(), q.x(), q.y(), q.z()};
      }
      scene.goals.push_back(g);
    }
    // The planner's intermediate goals (the hand at each waypoint), numbered across the plans
    // as the samples' `waypoint` is.
    element = "plans";
    const int worldGoals = static_cast<int>(scene.goals.size());
    if (run.contains("plans")) {
      for (const json& plan : run.at("plans")) {
        const json& positions = plan.at("positions");
        for (std::size_t j = 0; j < positions.size(); ++j) {
          const Vector3 p = runVector(positions[j]);
          scene.goals.push_back({"goal #" + std::to_string(plan.at("goal").get<int>() + 1) +
                                     " waypoint " + std::to_string(j + 1),
                                 {p.x(), p.y(), p.z()},
                                 std::nullopt,
                                 true});
        }
      }
    }
    addJointPlots(scene, model);
    scene.plots.push_back({"force",
                           "Repulsive force (sum over the active pairs)",
                           "N",
                           {{"force", {}, -kInf, kInf}},
                           {},
                           {}});

    const json& s = run.at("samples");
    const std::size_t n = s.at("t").size();
    for (const char* key : {"q", "tau", "hand", "reference", "goal", "link_distance", "pairs"}) {
      element = std::string("samples.") + key;
      if (s.at(key).size() != n)
        throw LoadError(
            file, 0, element,
            std::to_string(s[key].size()) + " rows for " + std::to_string(n) + " samples");
    }
    Data data(model);
    VectorX q(model.nq);
    std::vector<ReplaySeries>& clearance = scene.plots[kClearancePlot].series;
    std::vector<ReplaySeries>& torque = scene.plots[kTorquePlot].series;
    std::vector<ReplaySeries>& position = scene.plots[kJointPositionPlot].series;
    for (std::size_t k = 0; k < n; ++k) {
      element = "samples (sample " + std::to_string(k) + ")";
      const json &qk = s["q"][k], &tauk = s["tau"][k], &handk = s["hand"][k];
      for (int i = 0; i < model.nq; ++i) q[i] = runNumber(qk.at(i));
      Vector3 hand(runNumber(handk.at(0)), runNumber(handk.at(1)), runNumber(handk.at(2)));
      if (!q.allFinite() || !hand.allFinite()) break;  // a diverged run: replayed up to here
      const double t = s["t"][k].get<double>();
      forwardKinematics(model, data, q);
      scene.times.push_back(t);
      for (int i = 0; i < model.nbodies; ++i) scene.bodies[i].poses.push_back(toPose(data.oMi[i]));
      for (const Placed& p : placed)
        if (p.motion.moving() || p.poses->empty())
          p.poses->push_back(toPose(obstaclePoseAt(p.X0, p.motion, t)));
      scene.endEffector.push_back({hand.x(), hand.y(), hand.z()});
      const int waypoint = s.contains("waypoint") ? s["waypoint"][k].get<int>() : -1;
      const int goal = waypoint >= 0 ? worldGoals + waypoint : s["goal"][k].get<int>();
      if (goal < -1 || goal >= static_cast<int>(scene.goals.size()))
        throw LoadError(file, 0, element, "goal " + std::to_string(goal) + " is not a goal");
      scene.activeGoal.push_back(goal);
      std::vector<ReplayPair>& drawn = scene.pairs.emplace_back();
      double force = 0.0;
      for (const json& p : s["pairs"][k]) {
        drawn.push_back({{p.at(4).get<double>(), p.at(5).get<double>(), p.at(6).get<double>()},
                         {p.at(7).get<double>(), p.at(8).get<double>(), p.at(9).get<double>()},
                         p.at(3).get<double>()});
        force +=
            Vector3(p.at(10).get<double>(), p.at(11).get<double>(), p.at(12).get<double>()).norm();
      }
      const json& distance = s["link_distance"][k];
      std::size_t c = 0;
      for (int i = 0; i < model.nbodies; ++i)
        if (!scene.bodies[i].parts.empty())
          clearance[c++].values.push_back(runNumber(distance.at(i)));
      for (int d = firstJointDof(model), iq = firstJointQ(model), j = 0; d < model.nv;
           ++d, ++iq, ++j) {
        torque[j].values.push_back(runNumber(tauk.at(d)));
        position[j].values.push_back(q[iq]);
      }
      scene.plots[kTaskErrorPlot].series[0].values.push_back(
          (runVector(s["reference"][k]) - hand).norm());
      scene.plots[kFieldEnergyPlot].series[0].values.push_back(force);
    }

    addRunPhysics(scene, run, model, element);
    element = "events";
    for (const json& e : run.at("events")) scene.events.push_back(runEvent(e));
    element = "summary.min_clearance";
    if (!summary.at("clearance_link").is_null())
      scene.minClearance = ReplayMinimum{summary.at("min_clearance").get<double>(),
                                         summary.at("clearance_time").get<double>(),
                                         summary.at("clearance_link").get<std::string>() + " to " +
                                             summary.at("clearance_obstacle").get<std::string>()};
    checkReplayScene(scene);
    return scene;
  } catch (const json::exception& e) {
    throw LoadError(file, 0, element, std::string("malformed run file: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw LoadError(file, 0, element, e.what());
  }
}

}  // namespace cosmos
