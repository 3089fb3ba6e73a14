#include "app/output/run_file.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "app/output/atomic_file.hpp"
#include "app/output/format.hpp"
#include "app/output/json_file.hpp"
#include "collision/occupancy_map.hpp"
#include "core/error.hpp"

namespace cosmos {

using nlohmann::json;

namespace {

constexpr int kFormatVersion = 1;

json vec3(const Vector3& v) { return json::array({v.x(), v.y(), v.z()}); }

json quaternion(const Eigen::Quaterniond& q) { return json::array({q.w(), q.x(), q.y(), q.z()}); }

json pose(const SE3& X) {
  return {{"position", vec3(X.p)}, {"orientation", quaternion(Eigen::Quaterniond(X.R))}};
}

// Finite numbers as numbers, the rest (no value) as null.
json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

// A shape as the replay page draws it: the primitive's sizes, or a mesh's triangles inline.
json shapeJson(const Shape& shape) {
  json j;
  const Vector3& s = shape.size;
  switch (shape.type) {
    case ShapeType::Sphere:
      j = {{"type", "sphere"}, {"radius", s.x()}};
      break;
    case ShapeType::Box:
      j = {{"type", "box"}, {"size", vec3(2.0 * s)}};
      break;
    case ShapeType::Cylinder:
      j = {{"type", "cylinder"}, {"radius", s.x()}, {"length", s.z()}};
      break;
    case ShapeType::Capsule:
      j = {{"type", "capsule"}, {"radius", s.x()}, {"length", s.z()}};
      break;
    case ShapeType::Cone:
      j = {{"type", "cone"}, {"radius", s.x()}, {"height", s.z()}};
      break;
    case ShapeType::HalfSpace:
      j = {{"type", "half_space"}};
      break;
    case ShapeType::Mesh:
    case ShapeType::ConvexMesh: {
      json vertices = json::array(), triangles = json::array();
      for (const Vector3& v : shape.triangleMesh->vertices) vertices.push_back(vec3(v));
      for (const auto& t : shape.triangleMesh->triangles) {
        triangles.push_back({t[0], t[1], t[2]});
      }
      j = {{"type", shape.type == ShapeType::Mesh ? "mesh" : "convex_mesh"},
           {"vertices", vertices},
           {"triangles", triangles}};
      break;
    }
    case ShapeType::OccupancyMap:  // the map file, not its voxels
      j = {{"type", "occupancy_map"},
           {"file", shape.map->file},
           {"resolution", shape.map->resolution},
           {"threshold", shape.map->occupancyThreshold}};
      break;
  }
  return j;
}

json motionJson(const ObstacleMotion& m) {
  switch (m.type) {
    case MotionType::Fixed:
      return {{"type", "fixed"}};
    case MotionType::ConstantVelocity: {
      json j = {{"type", "constant_velocity"}, {"velocity", vec3(m.velocity)}};
      if (!m.angularVelocity.isZero()) j["angular_velocity"] = vec3(m.angularVelocity);
      return j;
    }
    case MotionType::Waypoints: {
      json points = json::array();
      for (const Waypoint& w : m.waypoints) {
        points.push_back({{"t", w.time}, {"position", vec3(w.position)}});
      }
      return {{"type", "waypoints"}, {"waypoints", points}};
    }
    case MotionType::Sinusoid:
      return {{"type", "sinusoid"},
              {"amplitude", vec3(m.amplitude)},
              {"frequency", m.frequency},
              {"phase", m.phase}};
  }
  return nullptr;
}

// Servo ticks per ServoStatus, by name ("ok": 9152, "saturated": 0, …).
json servoStatusJson(const EpisodeResult& r) {
  json counts = json::object();
  for (int k = 0; k < kServoStatusCount; ++k)
    counts[servoStatusName(static_cast<ServoStatus>(k))] = r.servoStatusTicks[k];
  return counts;
}

// The held tasks of `tasks:`: frame and largest deviations [m], [rad].
json heldTasksJson(const EpisodeResult& r) {
  json tasks = json::array();
  for (const HeldTaskError& e : r.heldTasks) {
    tasks.push_back({{"frame", e.frame},
                     {"max_position_error", e.position},
                     {"max_orientation_error", e.orientation}});
  }
  return tasks;
}

}  // namespace

json errorSummary(const WorldSpec& world, std::uint64_t seed, const std::string& message) {
  return {{"world", world.name},
          {"file", world.file},
          {"seed", seed},
          {"success", false},
          {"expect", world.success.expectFailure ? "fail" : "pass"},
          {"as_expected", false},
          {"error", message},
          {"failures", json::array({"error: " + message})}};
}

json summaryJson(const EpisodeResult& r) {
  json goalTimes = json::array();
  for (const double t : r.goalTimes) goalTimes.push_back(t);
  json failures = json::array();
  for (const std::string& f : r.failures) failures.push_back(f);
  return {
      {"world", r.world},
      {"file", r.file},
      {"seed", r.seed},
      {"controller", r.controller},
      {"success", r.success},
      {"expect", r.expectFailure ? "fail" : "pass"},
      {"as_expected", r.success != r.expectFailure},
      {"failures", failures},
      {"reached", r.reached},
      {"goals", r.goals},
      {"goal_times", goalTimes},
      {"time_to_goal", r.timeToGoal >= 0.0 ? json(r.timeToGoal) : json(nullptr)},
      {"collisions", r.collisions},
      {"min_clearance", r.minClearance},
      {"clearance_range", r.clearanceRange},
      {"clearance_link", r.clearanceLink.empty() ? json(nullptr) : json(r.clearanceLink)},
      {"clearance_obstacle",
       r.clearanceObstacle.empty() ? json(nullptr) : json(r.clearanceObstacle)},
      {"clearance_time", r.clearanceTime >= 0.0 ? json(r.clearanceTime) : json(nullptr)},
      {"min_self_distance", r.minSelfDistance},
      {"self_range", r.selfRange},
      {"peak_torque", r.peakTorque},
      {"peak_torque_joint", r.peakTorqueJoint},
      {"base", baseModeName(r.baseMode)},
      {"max_base_wrench", r.baseMode != BaseMode::Fixed ? json(r.maxBaseWrench) : json(nullptr)},
      {"momentum_drift", r.baseMode != BaseMode::Fixed ? json{{"linear", r.linearMomentumDrift},
                                                              {"angular", r.angularMomentumDrift}}
                                                       : json(nullptr)},
      {"saturations", r.saturations},
      {"joint_stops", r.jointStops},
      {"max_constraint_violation", r.constrained ? json(r.maxConstraintViolation) : json(nullptr)},
      {"max_passive_torque", r.passive ? json(r.maxPassiveTorque) : json(nullptr)},
      {"servo_status", servoStatusJson(r)},
      {"held_tasks", heldTasksJson(r)},
      {"stalls", r.stalls},
      {"plans", static_cast<int>(r.plans.size())},
      {"replans", r.replans},
      {"planning_time", r.planningTime},
      {"max_tracking_error", r.goals == 0 ? json(r.maxTrackingError) : json(nullptr)},
      {"rms_tracking_error", r.goals == 0 ? json(r.rmsTrackingError) : json(nullptr)},
      {"force_rms_error", r.forceGoals ? json(r.forceRmsError) : json(nullptr)},
      {"contact_lost", r.forceGoals ? json(r.contactLost) : json(nullptr)},
      {"diverged", r.diverged},
      {"sim_time", r.simTime},
      {"wall_time", r.wallTime},
      {"real_time_factor", r.realTimeFactor},
  };
}

std::string formatSummary(const EpisodeResult& r) {
  std::ostringstream s;
  s << "world       " << r.world << " (" << r.file << "), seed " << r.seed << ", controller "
    << r.controller << "\n";
  s << "result      " << (r.success ? "PASS" : "FAIL");
  if (r.expectFailure) s << (r.success ? " (expected to fail)" : " (expected)");
  s << "\n";
  for (const std::string& f : r.failures) s << "            - " << f << "\n";
  if (r.goals > 0) {
    s << "goals       " << r.reached << "/" << r.goals << " reached";
    for (std::size_t k = 0; k < r.goalTimes.size(); ++k) {
      s << (k == 0 ? ": " : ", ") << "#" << k + 1 << " at " << fixed(r.goalTimes[k], 3) << " s";
    }
    s << "\n";
  } else {
    s << "tracking    max " << fixed(r.maxTrackingError * 1e3, 2) << " mm, rms "
      << fixed(r.rmsTrackingError * 1e3, 2) << " mm\n";
  }
  if (r.forceGoals) {
    s << "force       rms error " << fixed(r.forceRmsError, 3) << " N, contact lost "
      << r.contactLost << " time" << (r.contactLost == 1 ? "" : "s") << "\n";
  }
  s << "collisions  " << r.collisions << "\n";
  s << "clearance   ";
  if (r.clearanceLink.empty()) {
    s << "≥ " << fixed(r.clearanceRange, 4) << " m (nothing came closer)";
  } else {
    s << fixed(r.minClearance, 4) << " m (" << r.clearanceLink << " to " << r.clearanceObstacle
      << " at " << fixed(r.clearanceTime, 3) << " s)";
  }
  s << ", self " << (r.minSelfDistance >= r.selfRange ? "≥ " : "") << fixed(r.minSelfDistance, 4)
    << " m\n";
  s << "torque      peak " << fixed(r.peakTorque, 2) << " N·m"
    << (r.peakTorqueJoint.empty() ? "" : " (" + r.peakTorqueJoint + ")") << ", " << r.saturations
    << " saturated joint-ticks\n";
  if (r.baseMode != BaseMode::Fixed) {
    s << "base        " << baseModeName(r.baseMode) << ", wrench ≤ " << fixed(r.maxBaseWrench, 3)
      << ", momentum drift " << formatNumber(r.linearMomentumDrift) << " kg·m/s, "
      << formatNumber(r.angularMomentumDrift) << " kg·m²/s\n";
  }
  if (r.constrained || r.passive) {
    s << "constraints max violation "
      << (r.constrained ? formatNumber(r.maxConstraintViolation) : "-") << " m, max passive torque "
      << (r.passive ? formatNumber(r.maxPassiveTorque) : "-") << " N·m\n";
  }
  if (r.stalls > 0) s << "stalls      " << r.stalls << "\n";
  if (!r.plans.empty()) {
    int failed = 0;
    for (const PlanRecord& p : r.plans) failed += p.success ? 0 : 1;
    s << "planner     " << r.plans.size() << " plan" << (r.plans.size() > 1 ? "s" : "") << " ("
      << r.replans << " after a stall, " << failed << " without a route), "
      << fixed(r.planningTime * 1e3, 1) << " ms planning\n";
  }
  s << "time        sim " << fixed(r.simTime, 3) << " s, wall " << fixed(r.wallTime, 3) << " s, "
    << fixed(r.realTimeFactor, 1) << "× real time\n";
  return s.str();
}

json runDocument(const Episode& episode, const EpisodeResult& r) {
  const WorldSpec& w = episode.world();
  const Model& model = episode.model();
  const CollisionModel& cmodel = episode.collisionModel();
  json joints = json::array();
  for (int k = 0; k < model.nv; ++k) joints.push_back(model.jointName[model.bodyOfDof[k]]);
  json links = json::array();
  for (int i = 0; i < model.nbodies; ++i) links.push_back(model.bodyName[i]);
  json geometry = json::array();
  for (const LinkGeometry& g : cmodel.geometries) {
    json j = shapeJson(g.shape);
    j["link"] = g.link;
    j["body"] = g.body;
    j["placement"] = pose(g.placement);
    geometry.push_back(j);
  }
  json obstacles = json::array();
  for (const ObstacleSpec& o : w.obstacles) {
    json j = shapeJson(o.shape);
    if (o.kind == ObstacleKind::Mesh) {
      j["file"] = o.file;
      j["scale"] = vec3(o.scale);
    }
    j["name"] = o.name;
    j["pose"] = pose(o.pose);
    j["motion"] = motionJson(o.motion);
    obstacles.push_back(j);
  }
  json goals = json::array();
  for (std::size_t k = 0; k < w.goals.size(); ++k) {
    const GoalSpec& g = w.goals[k];
    goals.push_back(
        {{"position", vec3(g.position)},
         {"orientation", g.orientation ? quaternion(*g.orientation) : json(nullptr)},
         {"joints", g.joints.size() > 0 ? json(std::vector<double>(
                                              g.joints.data(), g.joints.data() + g.joints.size()))
                                        : json(nullptr)},
         {"tolerance", g.joints.size() > 0 ? g.jointTolerance : g.tolerance},
         {"dwell", g.dwell},
         {"reached_at", k < r.goalTimes.size() ? json(r.goalTimes[k]) : json(nullptr)}});
  }
  json trajectory = nullptr;
  if (w.trajectory) {
    const TrajectorySpec& t = *w.trajectory;
    const char* type = t.kind == TrajectoryKind::Figure8 ? "figure8"
                       : t.kind == TrajectoryKind::Star  ? "star"
                                                         : "step";
    trajectory = {{"type", type},
                  {"center", vec3(t.center)},
                  {"period", t.period},
                  {"cycles", t.cycles},
                  {"size", t.size},
                  {"horizontal", vec3(t.horizontal)},
                  {"vertical", vec3(t.vertical)},
                  {"offset", vec3(t.offset)},
                  {"duration", t.duration}};
  }
  json events = json::array();
  for (const Event& e : r.events) {
    json j = {{"t", e.time}, {"type", eventTypeName(e.type)}};
    if (e.goal >= 0) j["goal"] = e.goal;
    if (e.body >= 0) j["link"] = model.bodyName[e.body];
    if (e.obstacle >= 0) j["obstacle"] = cmodel.obstacles[e.obstacle].name;
    if (e.otherBody >= 0) j["other_link"] = model.bodyName[e.otherBody];
    if (e.joint >= 0) j["joint"] = model.jointName[model.bodyOfDof[e.joint]];
    if (e.type != EventType::GoalReached && e.type != EventType::NonFinite) j["value"] = e.value;
    events.push_back(j);
  }

  json plans = json::array();
  for (const PlanRecord& p : r.plans) {
    json waypoints = json::array(), positions = json::array();
    for (const VectorX& q : p.waypoints)
      waypoints.push_back(std::vector<double>(q.data(), q.data() + q.size()));
    for (const Vector3& x : p.positions) positions.push_back(vec3(x));
    plans.push_back({{"t", p.time},
                     {"goal", p.goal},
                     {"after_stall", p.afterStall},
                     {"success", p.success},
                     {"status", p.status},
                     {"planning_time", p.planningTime},
                     {"clearance", p.clearance},
                     {"first_waypoint", p.firstWaypoint},
                     {"waypoints", waypoints},
                     {"positions", positions}});
  }

  const Recording& rec = r.recording;
  const int n = rec.samples();
  auto rows = [n](const std::vector<double>& flat, int width) {
    json out = json::array();
    for (int k = 0; k < n; ++k) {
      json row = json::array();
      for (int c = 0; c < width; ++c) row.push_back(number(flat[k * width + c]));
      out.push_back(row);
    }
    return out;
  };
  json pairs = json::array();
  for (int k = 0; k < n; ++k) {
    json row = json::array();
    for (int p = rec.pairBegin[k]; p < rec.pairBegin[k + 1]; ++p) {
      const RecordedPair& a = rec.pairs[p];
      row.push_back({a.body, a.obstacle, a.otherBody, a.distance, a.pointOnLink.x(),
                     a.pointOnLink.y(), a.pointOnLink.z(), a.pointOnOther.x(), a.pointOnOther.y(),
                     a.pointOnOther.z(), a.force.x(), a.force.y(), a.force.z()});
    }
    pairs.push_back(row);
  }
  json samples = {
      {"count", n},
      {"t", rec.t},
      {"q", rows(rec.q, rec.nq)},
      {"v", rows(rec.v, rec.nv)},
      {"tau", rows(rec.tau, rec.nv)},
      {"hand", rows(rec.hand, 7)},
      {"reference", rows(rec.reference, 3)},
      {"goal", rec.goal},
      {"waypoint", rec.waypoint},
      {"link_distance", rows(rec.bodyDistance, rec.nbodies)},
      {"pair_columns",
       {"link", "obstacle", "other_link", "distance", "link_x", "link_y", "link_z", "other_x",
        "other_y", "other_z", "force_x", "force_y", "force_z"}},
      {"pairs", pairs},
  };
  if (rec.sensors > 0) {
    samples["wrench"] = rows(rec.wrench, 6 * rec.sensors);
    samples["force_target"] = rows(rec.forceTarget, 3);
  }
  json doc = {
      {"format", "cosmos-run"},
      {"version", kFormatVersion},
      {"world", {{"name", w.name}, {"file", w.file}, {"description", w.description}}},
      {"seed", r.seed},
      {"controller", r.controller},
      {"robot",
       {{"urdf", w.robot.urdf},
        {"frame", w.robot.frame},
        {"base", pose(w.robot.base)},
        {"nq", model.nq},
        {"nv", model.nv},
        {"joints", joints},
        {"links", links},
        {"geometry", geometry},
        {"q0", std::vector<double>(w.robot.q0.data(), w.robot.q0.data() + w.robot.q0.size())}}},
      {"simulation",
       {{"dt", w.simulation.dt},
        {"duration", w.simulation.duration},
        {"servo_rate", w.simulation.rates.servoRate},
        {"coefficient_rate", w.simulation.rates.coefficientRate},
        {"record_every", rec.period},
        {"gravity", vec3(w.simulation.gravity)}}},
      {"obstacles", obstacles},
      {"goals", goals},
      {"trajectory", trajectory},
      {"summary", summaryJson(r)},
      {"events", events},
      {"plans", plans},
      {"samples", samples},
  };
  if (!w.sensors.empty()) {
    json sensors = json::array();
    for (const SensorSpec& sensor : w.sensors) {
      sensors.push_back({{"type", "force_torque"},
                         {"frame", sensor.frame},
                         {"noise", sensor.noise},
                         {"bandwidth", sensor.bandwidth}});
    }
    doc["sensors"] = sensors;
  }
  addPhysicsKeys(doc, episode, r);
  return doc;
}

json readRunFile(const std::string& path) {
  const json doc = readJsonFile(path);
  if (!doc.is_object() || doc.value("format", "") != "cosmos-run") {
    throw LoadError(path, 0, "format", "not a cosmos run file",
                    "write one with cosmos run WORLD.yaml --out RUN.json");
  }
  if (doc.value("version", 0) != kFormatVersion) {
    throw LoadError(path, 0, "version",
                    "unsupported run-file version " + jsonText(doc.value("version", json(0))),
                    "this cosmos reads version " + std::to_string(kFormatVersion));
  }
  const json& s = doc["samples"];
  for (const char* key :
       {"t", "q", "v", "tau", "hand", "reference", "goal", "link_distance", "pairs"}) {
    if (!s.contains(key) || !s[key].is_array() || s[key].size() != s["t"].size()) {
      throw LoadError(path, 0, std::string("samples.") + key, "missing or of the wrong length");
    }
  }
  return doc;
}

namespace {

// Shortest text that reads back as the same double (std::to_chars), empty for null.
void appendNumber(std::string& out, const json& x) {
  if (x.is_null()) return;
  if (x.is_number_integer()) {
    out += std::to_string(x.get<long long>());
    return;
  }
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), x.get<double>());
  out.append(buffer, result.ptr);
}

// A CSV field: quoted when it holds a comma, quote or line break (RFC 4180).
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

}  // namespace

std::vector<std::string> writeRunCsv(const json& doc, const std::string& path) {
  const json& s = doc.at("samples");
  const json& robot = doc.at("robot");
  const std::size_t n = s.at("t").size();
  std::vector<std::string> joints, links;
  for (const json& j : robot.at("joints")) joints.push_back(j.get<std::string>());
  for (const json& l : robot.at("links")) links.push_back(l.get<std::string>());
  const int nq = robot.at("nq").get<int>();

  // Samples.
  std::string text = "t";
  for (int k = 0; k < nq; ++k) {
    text += ",q_";
    text += nq == static_cast<int>(joints.size()) ? joints[k] : std::to_string(k);
  }
  for (const char* prefix : {",v_", ",tau_"}) {
    for (const std::string& j : joints) {
      text += prefix;
      text += j;
    }
  }
  for (const char* c : {"hand_x", "hand_y", "hand_z", "hand_qw", "hand_qx", "hand_qy", "hand_qz",
                        "ref_x", "ref_y", "ref_z", "goal", "waypoint"}) {
    text += ',';
    text += c;
  }
  for (const std::string& l : links) {
    text += ",dist_";
    text += l;
  }
  text += '\n';
  for (std::size_t k = 0; k < n; ++k) {
    appendNumber(text, s["t"][k]);
    for (const char* key : {"q", "v", "tau", "hand", "reference"}) {
      for (const json& x : s[key][k]) {
        text += ',';
        appendNumber(text, x);
      }
    }
    text += ',';
    appendNumber(text, s["goal"][k]);
    text += ',';
    appendNumber(text, s.contains("waypoint") ? s["waypoint"][k] : json(-1));
    for (const json& x : s["link_distance"][k]) {
      text += ',';
      appendNumber(text, x);
    }
    text += '\n';
  }

  // Pairs, long format.
  std::string pairs = "sample,t";
  for (const json& c : s.at("pair_columns")) {
    pairs += ',';
    pairs += c.get<std::string>();
  }
  pairs += '\n';
  const std::vector<std::string> obstacles = [&] {
    std::vector<std::string> names;
    for (const json& o : doc.at("obstacles")) names.push_back(o.at("name").get<std::string>());
    return names;
  }();
  for (std::size_t k = 0; k < n; ++k) {
    for (const json& p : s["pairs"][k]) {
      pairs += std::to_string(k);
      pairs += ',';
      appendNumber(pairs, s["t"][k]);
      const int link = p[0].get<int>(), obstacle = p[1].get<int>(), other = p[2].get<int>();
      pairs += ',';
      pairs += csvField(links.at(link));
      pairs += ',';
      if (obstacle >= 0) pairs += csvField(obstacles.at(obstacle));
      pairs += ',';
      if (other >= 0) pairs += csvField(links.at(other));
      for (std::size_t c = 3; c < p.size(); ++c) {
        pairs += ',';
        appendNumber(pairs, p[c]);
      }
      pairs += '\n';
    }
  }

  // Events.
  std::string events = "t,type,goal,link,obstacle,other_link,joint,value\n";
  for (const json& e : doc.at("events")) {
    appendNumber(events, e.at("t"));
    events += ',';
    events += e.at("type").get<std::string>();
    events += ',';
    if (e.contains("goal")) appendNumber(events, e["goal"]);
    for (const char* key : {"link", "obstacle", "other_link", "joint"}) {
      events += ',';
      if (e.contains(key)) events += csvField(e[key].get<std::string>());
    }
    events += ',';
    if (e.contains("value")) appendNumber(events, e["value"]);
    events += '\n';
  }

  const std::filesystem::path p(path);
  std::filesystem::path stem = p;
  stem.replace_extension();
  const std::string pairsPath = stem.string() + ".pairs.csv";
  const std::string eventsPath = stem.string() + ".events.csv";
  writeFileSetAtomically({{path, text}, {pairsPath, pairs}, {eventsPath, events}});
  return {path, pairsPath, eventsPath};
}

}  // namespace cosmos
