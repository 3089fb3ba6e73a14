#include "app/world.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

#include "app/format.hpp"
#include "collision/collision_model.hpp"
#include "collision/mesh.hpp"
#include "collision/occupancy_map.hpp"
#include "core/controller_factory.hpp"
#include "core/error.hpp"
#include "core/identification.hpp"
#include "core/joint_drives.hpp"
#include "core/kinematics.hpp"
#include "core/trajectory.hpp"
#include "core/urdf.hpp"
#include "planner/goal_sequencer.hpp"
#include "planner/ik.hpp"

namespace cosmos {

namespace {

std::string formatVector(const Vector3& v) {
  std::string s(1, '[');
  s += formatNumber(v.x());
  s += ", ";
  s += formatNumber(v.y());
  s += ", ";
  s += formatNumber(v.z());
  s += ']';
  return s;
}

// URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll).
Matrix3 rotationFromRpy(const Vector3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vector3::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Vector3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vector3::UnitX()))
      .toRotationMatrix();
}

enum class Bound { Any, Positive, NonNegative };

// The most plant steps a run may take: hours of wall time at the measured real-time factors, and
// far below the range of the episode's step counter.
constexpr double kMaxSteps = 1e9;

// A number or a list of numbers whose size is only known once the URDF is loaded.
struct JointVector {
  bool given = false;
  bool scalar = false;
  std::vector<double> values;
  SourceLocation where;
  std::string name;
};

class Parser {
 public:
  Parser(Problems& problems, const std::string& file) : p_(problems), file_(file) {}

  Problems& problems() { return p_; }

  bool number(MapReader& r, const std::string& key, double& out, Bound bound = Bound::Any,
              const std::string& unit = "") {
    const WorldNode* n = r.get(key);
    if (n == nullptr) return false;
    double value = 0.0;
    if (!readNumber(*n, r.path(key), p_, value)) return false;
    const bool bad = (bound == Bound::Positive && !(value > 0.0)) ||
                     (bound == Bound::NonNegative && value < 0.0);
    if (bad) {
      p_.add(n->where, r.path(key) + ": must be " + (bound == Bound::Positive ? "> 0" : "≥ 0") +
                           (unit.empty() ? "" : " " + unit) + ", got " + n->scalar);
      return false;
    }
    out = value;
    return true;
  }

  bool optionalNumber(MapReader& r, const std::string& key, std::optional<double>& out,
                      Bound bound = Bound::Any, const std::string& unit = "") {
    double value = 0.0;
    if (!number(r, key, value, bound, unit)) return false;
    out = value;
    return true;
  }

  bool boolean(MapReader& r, const std::string& key, bool& out) {
    const WorldNode* n = r.get(key);
    return n != nullptr && readBool(*n, r.path(key), p_, out);
  }

  bool string(MapReader& r, const std::string& key, std::string& out) {
    const WorldNode* n = r.get(key);
    return n != nullptr && readString(*n, r.path(key), p_, out);
  }

  bool vector3(MapReader& r, const std::string& key, Vector3& out, Bound bound = Bound::Any) {
    const WorldNode* n = r.get(key);
    if (n == nullptr) return false;
    std::vector<double> v;
    if (!readNumbers(*n, r.path(key), p_, v, 3)) return false;
    for (int k = 0; k < 3; ++k) {
      if (bound == Bound::NonNegative && v[k] < 0.0) {
        p_.add(n->items[k].where,
               r.path(key) + "[" + std::to_string(k) + "]: must be ≥ 0, got " + n->items[k].scalar);
        return false;
      }
    }
    out = Vector3(v[0], v[1], v[2]);
    return true;
  }

  // A unit vector (normalised; a zero vector is an error).
  bool direction(MapReader& r, const std::string& key, Vector3& out) {
    Vector3 v;
    if (!vector3(r, key, v)) return false;
    if (v.norm() < 1e-9) {
      p_.add(r.node().find(key)->where, r.path(key) + ": a direction cannot be zero");
      return false;
    }
    out = v.normalized();
    return true;
  }

  // [w, x, y, z], unit to within 1e-3 (then normalised).
  bool quaternion(MapReader& r, const std::string& key, Eigen::Quaterniond& out) {
    const WorldNode* n = r.get(key);
    if (n == nullptr) return false;
    std::vector<double> v;
    if (!readNumbers(*n, r.path(key), p_, v, 4)) return false;
    const Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
    if (std::abs(q.norm() - 1.0) > 1e-3) {
      p_.add(n->where, r.path(key) + ": not a unit quaternion (norm " + formatNumber(q.norm()) +
                           "); write [w, x, y, z] with w² + x² + y² + z² = 1, or use rpy");
      return false;
    }
    out = q.normalized();
    return true;
  }

  // Roll, pitch, yaw [rad], each within [−2π, 2π].
  bool rpy(MapReader& r, const std::string& key, Vector3& out) {
    const WorldNode* n = r.get(key);
    if (n == nullptr) return false;
    std::vector<double> v;
    if (!readNumbers(*n, r.path(key), p_, v, 3)) return false;
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(v[k]) > 2.0 * std::numbers::pi + 1e-9) {
        p_.add(n->items[k].where, r.path(key) + "[" + std::to_string(k) + "]: angle " +
                                      n->items[k].scalar +
                                      " out of range [−2π, 2π] (angles are in radians)");
        ok = false;
      }
    }
    if (ok) out = Vector3(v[0], v[1], v[2]);
    return ok;
  }

  // An orientation given as `orientation: [w, x, y, z]` or `rpy: [r, p, y]`, not both.
  std::optional<Eigen::Quaterniond> orientation(MapReader& r) {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    Vector3 angles = Vector3::Zero();
    const bool hasQ = quaternion(r, "orientation", q);
    const bool hasRpy = rpy(r, "rpy", angles);
    if (r.node().find("orientation") != nullptr && r.node().find("rpy") != nullptr) {
      p_.add(r.node().find("rpy")->where,
             r.context() + ": give the orientation either as 'orientation' or as 'rpy', not both");
      return std::nullopt;
    }
    if (hasQ) return q;
    if (hasRpy) return Eigen::Quaterniond(rotationFromRpy(angles));
    return std::nullopt;
  }

  SE3 pose(MapReader& r) {
    SE3 X;
    vector3(r, "position", X.p);
    if (const auto q = orientation(r)) X.R = q->toRotationMatrix();
    return X;
  }

  JointVector jointVector(MapReader& r, const std::string& key, Bound bound = Bound::Any,
                          bool scalarAllowed = false) {
    JointVector jv;
    const WorldNode* n = r.get(key);
    if (n == nullptr) return jv;
    jv.where = n->where;
    jv.name = r.path(key);
    if (scalarAllowed && n->isScalar()) {
      double s = 0.0;
      if (!readNumber(*n, jv.name, p_, s)) return jv;
      jv.scalar = true;
      jv.values = {s};
    } else if (!readNumbers(*n, jv.name, p_, jv.values)) {
      return jv;
    }
    for (std::size_t k = 0; k < jv.values.size(); ++k) {
      if (bound == Bound::NonNegative && jv.values[k] < 0.0) {
        p_.add(n->isSequence() ? n->items[k].where : n->where, jv.name + ": must be ≥ 0");
        return jv;
      }
    }
    jv.given = true;
    return jv;
  }

  // A joint vector ≥ 0, or the name of a joint-drives preset (core/joint_drives.hpp) whose
  // `field` it takes.
  JointVector drivesVector(MapReader& r, const std::string& key, VectorX JointDrives::*field) {
    const WorldNode* n = r.get(key);
    if (n == nullptr || !n->isScalar() || n->scalar.empty() ||
        (!n->quoted && std::isdigit(static_cast<unsigned char>(n->scalar.front())) != 0))
      return jointVector(r, key, Bound::NonNegative);
    JointVector jv;
    jv.where = n->where;
    const std::optional<JointDrives> drives = jointDrivesPreset(n->scalar);
    if (!drives) {
      std::string known;
      for (const std::string& name : jointDrivesPresetNames())
        known += (known.empty() ? "" : ", ") + name;
      p_.add(n->where, r.path(key) + ": expected a list of numbers (one per joint) or a preset (" +
                           known + "), got '" + n->scalar + "'");
      return jv;
    }
    const VectorX& values = (*drives).*field;
    jv.name = r.path(key) + " (preset " + n->scalar + ")";
    jv.values.assign(values.data(), values.data() + values.size());
    jv.given = true;
    return jv;
  }

  // The size-checked vector of a JointVector, or empty.
  VectorX resolve(const JointVector& jv, int size, const std::string& what) {
    if (!jv.given) return {};
    if (jv.scalar) return VectorX::Constant(size, jv.values[0]);
    if (static_cast<int>(jv.values.size()) != size) {
      p_.add(jv.where, jv.name + ": expected " + std::to_string(size) + " numbers (" + what +
                           "), got " + std::to_string(jv.values.size()));
      return {};
    }
    return Eigen::Map<const VectorX>(jv.values.data(), size);
  }

  std::string resolvePath(const WorldNode& node, const std::string& relative) const {
    namespace fs = std::filesystem;
    const fs::path p(relative);
    if (p.is_absolute()) return p.lexically_normal().string();
    return (fs::path(node.where.file).parent_path() / p).lexically_normal().string();
  }

 private:
  Problems& p_;
  std::string file_;
};

// Everything read before the model-dependent checks, with the locations they need.
struct Pending {
  JointVector q0, v0, q0Range, friction, posture, postureWeight, jointDamping, jointStiffness;
  JointVector armature, robotFriction;
  SourceLocation urdf, frame, law, task, controlModel;
  std::vector<SourceLocation> pushLinks;
  std::vector<SourceLocation> disabledPairs;
  std::vector<JointVector> goalJoints;  ///< per goal (not given: a task-space goal)
  std::optional<BaseMode> baseMode;     ///< robot.base type, when given
  SourceLocation base;
  SourceLocation tasks;
  bool haveUrdf = false;
};

void parseRobot(Parser& P, const WorldNode& node, RobotSpec& robot, Pending& pending) {
  MapReader r(node, "robot", P.problems());
  robot.where = node.where;
  if (const WorldNode* n = r.require("urdf")) {
    std::string relative;
    if (readString(*n, "robot.urdf", P.problems(), relative)) {
      robot.urdf = P.resolvePath(*n, relative);
      pending.urdf = n->where;
      pending.haveUrdf = true;
    }
  }
  if (const WorldNode* n = r.get("frame")) {
    readString(*n, "robot.frame", P.problems(), robot.frame);
    pending.frame = n->where;
  }
  if (const WorldNode* n = r.get("base")) {
    pending.base = n->where;
    if (n->isScalar()) {
      pending.baseMode = parseBaseMode(*n, "robot.base", P.problems());
    } else {
      MapReader b(*n, "robot.base", P.problems());
      if (const WorldNode* type = b.get("type")) {
        pending.baseMode = parseBaseMode(*type, "robot.base.type", P.problems());
      }
      robot.base = P.pose(b);
    }
  }
  pending.q0 = P.jointVector(r, "q0");
  pending.v0 = P.jointVector(r, "v0");
  double s = 0.0;
  if (P.number(r, "model_error", s, Bound::NonNegative)) {
    if (s >= 1.0) {
      P.problems().add(
          node.find("model_error")->where,
          "robot.model_error: must be in [0, 1) (a relative scale), got " + formatNumber(s));
    } else {
      robot.modelError = s;
    }
  }
  if (const WorldNode* n = r.get("control_model")) {
    std::string relative;
    if (readString(*n, "robot.control_model", P.problems(), relative)) {
      robot.controlModel = P.resolvePath(*n, relative);
      pending.controlModel = n->where;
    }
  }
  if (const WorldNode* n = r.get("payload")) {
    MapReader pr(*n, "robot.payload", P.problems());
    PayloadSpec payload;
    if (pr.require("mass") != nullptr)
      P.number(pr, "mass", payload.mass, Bound::NonNegative, "[kg]");
    P.vector3(pr, "com", payload.com);
    P.boolean(pr, "known", payload.known);
    robot.payload = payload;
  }
  pending.armature = P.drivesVector(r, "armature", &JointDrives::armature);
  pending.robotFriction = P.drivesVector(r, "friction", &JointDrives::viscousFriction);
  if (const WorldNode* n = r.get("random")) {
    MapReader rr(*n, "robot.random", P.problems());
    pending.q0Range = P.jointVector(rr, "q0", Bound::NonNegative);
  }
  if (const WorldNode* n = r.get("passive")) robot.passive = parsePassive(*n, P.problems());
}

void parseSimulation(Parser& P, const WorldNode& node, SimulationSpec& sim, Pending& pending) {
  MapReader r(node, "simulation", P.problems());
  pending.friction = P.jointVector(r, "friction", Bound::NonNegative, true);
  P.number(r, "dt", sim.dt, Bound::Positive, "[s]");
  if (r.require("duration") != nullptr &&
      P.number(r, "duration", sim.duration, Bound::Positive, "[s]") &&
      sim.duration / sim.dt > kMaxSteps) {
    P.problems().add(node.find("duration")->where,
                     "simulation.duration: " + formatNumber(sim.duration) +
                         " s at dt = " + formatNumber(sim.dt) + " s is " +
                         formatNumber(sim.duration / sim.dt) + " steps, more than the " +
                         formatNumber(kMaxSteps) + " a run may take (shorten it or raise dt)");
  }
  std::string integrator;
  if (P.string(r, "integrator", integrator)) {
    if (integrator == "semi_implicit_euler" || integrator == "euler") {
      sim.integrator = Integrator::SemiImplicitEuler;
    } else if (integrator == "rk4") {
      sim.integrator = Integrator::RungeKutta4;
    } else {
      const std::string guess = closestMatch(integrator, {"semi_implicit_euler", "euler", "rk4"});
      P.problems().add(node.find("integrator")->where,
                       "simulation.integrator: unknown integrator '" + integrator + "'" +
                           (guess.empty() ? " (known: semi_implicit_euler, rk4)"
                                          : " (did you mean '" + guess + "'?)"));
    }
  }
  if (const WorldNode* n = r.get("rates")) {
    if (n->isScalar()) {
      if (n->scalar == "cosmos1987") {
        sim.rates = RateOptions::cosmos1987();
      } else {
        P.problems().add(n->where,
                         "simulation.rates: expected cosmos1987 or {servo: Hz, "
                         "coefficients: Hz}, got " +
                             n->describe());
      }
    } else {
      MapReader rates(*n, "simulation.rates", P.problems());
      P.number(rates, "servo", sim.rates.servoRate, Bound::NonNegative, "[Hz]");
      P.number(rates, "coefficients", sim.rates.coefficientRate, Bound::NonNegative, "[Hz]");
    }
    const double physics = 1.0 / sim.dt;
    for (const double rate : {sim.rates.servoRate, sim.rates.coefficientRate}) {
      if (rate > physics * (1.0 + 1e-9)) {
        P.problems().add(n->where, "simulation.rates: " + formatNumber(rate) +
                                       " Hz is faster than the physics step (1/dt = " +
                                       formatNumber(physics) + " Hz)");
      }
    }
  }
  std::string proximity;
  if (const WorldNode* n = r.get("proximity");
      n != nullptr && readString(*n, "simulation.proximity", P.problems(), proximity)) {
    if (proximity == "servo" || proximity == "coefficients") {
      sim.proximityWithCoefficients = proximity == "coefficients";
    } else {
      P.problems().add(n->where, "simulation.proximity: expected servo or coefficients, got '" +
                                     proximity + "'");
    }
  }
  P.vector3(r, "gravity", sim.gravity);
  if (const WorldNode* n = r.get("seed")) {
    long seed = 0;
    if (readInteger(*n, "simulation.seed", P.problems(), seed)) {
      if (seed < 0) {
        P.problems().add(n->where, "simulation.seed: must be ≥ 0");
      } else {
        sim.seed = static_cast<std::uint64_t>(seed);
      }
    }
  }
  P.boolean(r, "limit_effort", sim.limitEffort);
  if (const WorldNode* n = r.get("noise")) {
    MapReader noise(*n, "simulation.noise", P.problems());
    P.number(noise, "q", sim.noiseQ, Bound::NonNegative, "[rad]");
    P.number(noise, "v", sim.noiseV, Bound::NonNegative, "[rad/s]");
  }
  P.number(r, "actuator_bandwidth", sim.actuatorBandwidth, Bound::NonNegative, "[Hz]");
  P.number(r, "torque_noise", sim.torqueNoise, Bound::NonNegative, "[N·m]");
  P.number(r, "delay", sim.delay, Bound::NonNegative, "[s]");
  if (const WorldNode* n = r.get("pushes")) {
    if (!n->isSequence()) {
      P.problems().add(n->where,
                       "simulation.pushes: expected a list of pushes, got " + n->describe());
    } else {
      for (std::size_t k = 0; k < n->items.size(); ++k) {
        const std::string name = "simulation.pushes[" + std::to_string(k) + "]";
        MapReader pr(n->items[k], name, P.problems());
        PushSpec push;
        pending.pushLinks.push_back(n->items[k].where);
        if (const WorldNode* link = pr.require("link")) {
          readString(*link, pr.path("link"), P.problems(), push.link);
          pending.pushLinks.back() = link->where;
        }
        P.vector3(pr, "point", push.point);
        if (pr.require("force") != nullptr) P.vector3(pr, "force", push.force);
        P.number(pr, "start", push.start, Bound::NonNegative, "[s]");
        if (pr.require("end") != nullptr) P.number(pr, "end", push.end, Bound::NonNegative, "[s]");
        if (push.end < push.start) {
          P.problems().add(n->items[k].where, name + ": end " + formatNumber(push.end) +
                                                  " s is before start " + formatNumber(push.start) +
                                                  " s");
        }
        sim.pushes.push_back(push);
      }
    }
  }
  if (const WorldNode* n = r.get("stall")) {
    MapReader st(*n, "simulation.stall", P.problems());
    P.number(st, "speed", sim.stallSpeed, Bound::NonNegative, "[m/s]");
    P.number(st, "time", sim.stallTime, Bound::Positive, "[s]");
    P.number(st, "progress", sim.stallProgress, Bound::Positive, "[m]");
  }
  P.boolean(r, "stop_at_goal", sim.stopAtGoal);
  P.number(r, "record_every", sim.recordEvery, Bound::NonNegative, "[s]");
}

std::optional<Vector3> gain(Parser& P, MapReader& r, const std::string& key) {
  const WorldNode* n = r.get(key);
  if (n == nullptr) return std::nullopt;
  Vector3 g;
  if (n->isScalar()) {
    double s = 0.0;
    if (!readNumber(*n, r.path(key), P.problems(), s)) return std::nullopt;
    g = Vector3::Constant(s);
  } else {
    std::vector<double> v;
    if (!readNumbers(*n, r.path(key), P.problems(), v, 3)) return std::nullopt;
    g = Vector3(v[0], v[1], v[2]);
  }
  if ((g.array() < 0.0).any()) {
    P.problems().add(n->where, r.path(key) + ": gains must be ≥ 0");
    return std::nullopt;
  }
  return g;
}

void parseController(Parser& P, const WorldNode& node, ControllerSpec& c, Pending& pending) {
  MapReader r(node, "controller", P.problems());
  if (const WorldNode* n = r.get("law")) {
    readString(*n, "controller.law", P.problems(), c.law);
    pending.law = n->where;
  }
  std::string task;
  if (const WorldNode* n = r.get("task");
      n != nullptr && readString(*n, "controller.task", P.problems(), task)) {
    pending.task = n->where;
    if (task == "position") {
      c.task = TaskType::Position;
    } else if (task == "pose") {
      c.task = TaskType::Pose;
    } else {
      P.problems().add(n->where, "controller.task: expected position or pose, got '" + task + "'");
    }
  }
  if (const WorldNode* n = r.get("gains")) {
    MapReader g(*n, "controller.gains", P.problems());
    c.kp = gain(P, g, "kp");
    c.kd = gain(P, g, "kd");
    c.ko = gain(P, g, "ko");
    c.ka = gain(P, g, "ka");
  }
  P.number(r, "xi", c.xi, Bound::NonNegative, "[1/s]");
  bool nullSpaceGravity = false;
  if (P.boolean(r, "null_space_gravity", nullSpaceGravity)) c.nullSpaceGravity = nullSpaceGravity;
  if (const WorldNode* n = r.get("posture")) {
    MapReader pr(*n, "controller.posture", P.problems());
    pending.posture = P.jointVector(pr, "q");
    P.number(pr, "omega", c.postureOmega, Bound::Positive, "[rad/s]");
    pending.postureWeight = P.jointVector(pr, "weight", Bound::NonNegative, true);
    P.number(pr, "gain", c.postureGain, Bound::NonNegative);
    pending.jointDamping = P.jointVector(pr, "damping", Bound::NonNegative, true);
    pending.jointStiffness = P.jointVector(pr, "stiffness", Bound::NonNegative, true);
  }
}

void parseBarrier(Parser& P, MapReader& r, BarrierSpec& b, const std::string& etaUnit,
                  const std::string& rhoUnit, const std::string& capUnit) {
  P.optionalNumber(r, "eta", b.eta, Bound::NonNegative, etaUnit);
  P.optionalNumber(r, "rho0", b.rho0, Bound::Positive, rhoUnit);
  P.optionalNumber(r, "force_cap", b.forceCap, Bound::Positive, capUnit);
}

void parseFields(Parser& P, const WorldNode& node, FieldSpec& f, Pending& pending) {
  MapReader r(node, "fields", P.problems());
  parseBarrier(P, r, f.obstacle, "[N·m³]", "[m]", "[N]");
  std::string mapping;
  if (const WorldNode* n = r.get("mapping");
      n != nullptr && readString(*n, "fields.mapping", P.problems(), mapping)) {
    if (mapping == "jacobian" || mapping == "decoupled") {
      f.decoupled = mapping == "decoupled";
    } else {
      P.problems().add(n->where,
                       "fields.mapping: expected jacobian or decoupled, got '" + mapping + "'");
    }
  }
  P.optionalNumber(r, "decoupled_force_max", f.decoupledForceMax, Bound::Positive, "[N]");
  P.optionalNumber(r, "damping", f.damping, Bound::NonNegative, "[N·s/m]");
  P.optionalNumber(r, "stiffness_bound", f.stiffnessBound, Bound::NonNegative);
  P.number(r, "v_max", f.vMax, Bound::Positive, "[m/s]");
  P.optionalNumber(r, "w_max", f.wMax, Bound::Positive, "[rad/s]");
  if (const WorldNode* n = r.get("joint_limits")) {
    if (n->isScalar()) {
      bool on = true;
      if (readBool(*n, "fields.joint_limits", P.problems(), on)) f.jointLimits = on;
    } else {
      MapReader j(*n, "fields.joint_limits", P.problems());
      bool on = true;
      parseBarrier(P, j, f.jointLimit, "[N·m·rad²]", "[rad]", "[N·m]");
      f.jointLimits = P.boolean(j, "enabled", on) ? on : true;
    }
  }
  if (const WorldNode* n = r.get("self_collision")) {
    if (n->isScalar()) {
      bool on = true;
      if (readBool(*n, "fields.self_collision", P.problems(), on)) f.selfCollision = on;
    } else {
      MapReader s(*n, "fields.self_collision", P.problems());
      // `enabled`, else on when a barrier key is given; disabled_pairs alone changes nothing
      // else (they also apply to contact detection).
      bool on = true;
      parseBarrier(P, s, f.self, "[N·m³]", "[m]", "[N]");
      if (P.boolean(s, "enabled", on)) {
        f.selfCollision = on;
      } else if (f.self.eta || f.self.rho0 || f.self.forceCap) {
        f.selfCollision = true;
      }
      if (const WorldNode* pairs = s.get("disabled_pairs")) {
        if (!pairs->isSequence()) {
          P.problems().add(pairs->where,
                           "fields.self_collision.disabled_pairs: expected a list "
                           "of [link, link] pairs, got " +
                               pairs->describe());
        } else {
          for (const WorldNode& pair : pairs->items) {
            if (!pair.isSequence() || pair.items.size() != 2 || !pair.items[0].isScalar() ||
                !pair.items[1].isScalar()) {
              P.problems().add(pair.where,
                               "fields.self_collision.disabled_pairs: expected "
                               "[link, link], got " +
                                   pair.describe());
              continue;
            }
            f.disabledPairs.emplace_back(pair.items[0].scalar, pair.items[1].scalar);
            pending.disabledPairs.push_back(pair.where);
          }
        }
      }
    }
  }
}

void parseMotion(Parser& P, const WorldNode& node, const std::string& context,
                 ObstacleMotion& motion) {
  MapReader r(node, context, P.problems());
  std::string type;
  if (const WorldNode* n = r.require("type")) readString(*n, r.path("type"), P.problems(), type);
  if (type == "constant_velocity") {
    motion.type = MotionType::ConstantVelocity;
    if (r.require("velocity") != nullptr) P.vector3(r, "velocity", motion.velocity);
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

const std::vector<std::string>& obstacleTypes() {
  static const std::vector<std::string> types = {
      "sphere", "box", "cylinder", "capsule", "cone", "plane", "half_space", "mesh", "octomap"};
  return types;
}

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
  if (pending.goalJoints.back().given) {
    for (const char* key : {"position", "orientation", "rpy", "random"}) {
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
  if (r.require("position") != nullptr) P.vector3(r, "position", g.position);
  g.orientation = P.orientation(r);
  P.number(r, "tolerance", g.tolerance, Bound::Positive, "[m]");
  P.number(r, "orientation_tolerance", g.orientationTolerance, Bound::Positive, "[rad]");
  P.number(r, "dwell", g.dwell, Bound::NonNegative, "[s]");
  if (const WorldNode* n = r.get("random")) {
    MapReader rr(*n, r.path("random"), P.problems());
    P.vector3(rr, "position", g.positionRange, Bound::NonNegative);
  }
  g.force = parseGoalForce(r, P.problems());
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

// ---- checks that need the robot model -----------------------------------------------------

// A task-space goal that no configuration within the joint limits reaches — closer than the sum of
// the link lengths, yet out of reach of this arm's joints — is a problem that says by how much it
// misses: damped-least-squares IK (planner/ik.hpp) from q0 and 31 random starts, the goal counted
// reachable when the closest attempt ends within its tolerance and random range.
void checkGoalByIk(const Model& model, int frame, const WorldSpec& w, std::size_t k,
                   Problems& problems) {
  const GoalSpec& g = w.goals[k];
  IkOptions options;
  options.orientation = w.controller.task == TaskType::Pose && g.orientation.has_value();
  options.attempts = 32;
  options.maxIterations = 300;
  const SE3 target{g.orientation ? g.orientation->toRotationMatrix() : Matrix3::Identity(),
                   g.position};
  const IkReach r = ikReach(model, frame, target, w.robot.q0, options);
  if (r.converged) return;
  const std::string goal = "goals[" + std::to_string(k) + "]: ";
  const double slack = g.tolerance + g.positionRange.norm();
  if (r.positionError > slack) {
    problems.add(g.where, goal + "no configuration within the joint limits puts " + w.robot.frame +
                              " at " + formatVector(g.position) + ": the closest misses it by " +
                              formatNumber(r.positionError) + " m (IK from 32 starts; tolerance " +
                              formatNumber(slack) + " m)");
  } else if (options.orientation && r.orientationError > g.orientationTolerance) {
    problems.add(g.where, goal + w.robot.frame + " reaches " + formatVector(g.position) +
                              " but not the orientation: the closest is " +
                              formatNumber(r.orientationError) + " rad off (IK from 32 starts)");
  }
}

void checkWithModel(Parser& P, WorldSpec& w, const Pending& pending, const Model& model) {
  Problems& problems = P.problems();
  // Operational frame.
  int frame = static_cast<int>(model.frames.size()) - 1;
  if (!w.robot.frame.empty()) {
    frame = model.frameIndex(w.robot.frame);
    if (frame < 0) {
      std::vector<std::string> names;
      for (const Frame& f : model.frames) names.push_back(f.name);
      const std::string guess = closestMatch(w.robot.frame, names);
      problems.add(pending.frame, "robot.frame: the URDF has no frame '" + w.robot.frame + "'" +
                                      (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
    }
  } else if (frame >= 0) {
    w.robot.frame = model.frames[frame].name;
  }
  // Joint vectors.
  w.robot.q0 = P.resolve(pending.q0, model.nq, "one per configuration coordinate");
  if (!pending.q0.given) w.robot.q0 = model.neutralConfiguration();
  if (w.robot.q0.size() == model.nq) {
    for (int k = 0; k < model.nq; ++k) {
      const double lo = model.lowerPosition[k], hi = model.upperPosition[k], x = w.robot.q0[k];
      if (x < lo - 1e-9 || x > hi + 1e-9) {
        int body = 1;
        while (body + 1 < model.nbodies && model.idxQ[body + 1] <= k) ++body;
        // Not given: the neutral configuration, reported at the robot section.
        problems.add(pending.q0.given ? pending.q0.where : w.robot.where,
                     std::string(pending.q0.given ? "" : "robot.q0 not given: the default ") +
                         "robot.q0[" + std::to_string(k) + "]: " + formatNumber(x) +
                         " is outside the limits [" + formatNumber(lo) + ", " + formatNumber(hi) +
                         "] of " + model.jointName[body] + " (angles are in radians)");
      }
    }
  }
  w.robot.v0 = P.resolve(pending.v0, model.nv, "one per joint velocity");
  if (!pending.v0.given) w.robot.v0 = VectorX::Zero(model.nv);
  w.robot.q0Range = P.resolve(pending.q0Range, model.nq, "one per configuration coordinate");
  if (!pending.q0Range.given) w.robot.q0Range = VectorX::Zero(model.nq);
  w.robot.qLower = model.lowerPosition;
  w.robot.qUpper = model.upperPosition;
  w.robot.armature = P.resolve(pending.armature, model.nv, "one per joint");
  w.simulation.friction = P.resolve(pending.friction, model.nv, "one per joint");
  if (pending.robotFriction.given && pending.friction.given) {
    problems.add(pending.robotFriction.where,
                 "robot.friction: simulation.friction is given too (at line " +
                     std::to_string(pending.friction.where.line) + "): give one");
  } else if (pending.robotFriction.given) {
    w.simulation.friction = P.resolve(pending.robotFriction, model.nv, "one per joint");
  }
  w.controller.posture = P.resolve(pending.posture, model.nv, "one per joint");
  w.controller.postureWeight = P.resolve(pending.postureWeight, model.nv, "one per joint");
  w.controller.jointDamping = P.resolve(pending.jointDamping, model.nv, "one per joint");
  w.controller.jointStiffness = P.resolve(pending.jointStiffness, model.nv, "one per joint");
  // Pushes: the link must exist and move.
  for (std::size_t k = 0; k < w.simulation.pushes.size(); ++k) {
    const PushSpec& push = w.simulation.pushes[k];
    if (push.link.empty()) continue;
    const int f = model.frameIndex(push.link);
    if (f < 0 || model.frames[f].body == 0) {
      std::vector<std::string> names;
      for (const Frame& fr : model.frames) names.push_back(fr.name);
      const std::string guess = closestMatch(push.link, names);
      problems.add(pending.pushLinks[k],
                   "simulation.pushes[" + std::to_string(k) + "].link: " +
                       (f < 0 ? "no link '" + push.link + "' in the URDF"
                              : "'" + push.link + "' does not move (it is fixed to the base)") +
                       (f < 0 && !guess.empty() ? " (did you mean '" + guess + "'?)" : ""));
    }
  }
  for (const SensorSpec& sensor : w.sensors) {
    if (!sensor.frame.empty() && model.frameIndex(sensor.frame) < 0) {
      problems.add(sensor.where, "sensors: the URDF has no frame '" + sensor.frame + "'");
    }
  }
  for (std::size_t k = 0; k < w.fields.disabledPairs.size(); ++k) {
    for (const std::string& link :
         {w.fields.disabledPairs[k].first, w.fields.disabledPairs[k].second}) {
      if (model.frameIndex(link) < 0) {
        problems.add(pending.disabledPairs[k],
                     "fields.self_collision.disabled_pairs: no link '" + link + "' in the URDF");
      }
    }
  }
  // Joint-space goals: sizes and limits, then the frame's pose there.
  for (std::size_t k = 0; k < w.goals.size(); ++k) {
    GoalSpec& g = w.goals[k];
    const JointVector& joints = pending.goalJoints[k];
    if (!joints.given) continue;
    g.joints = P.resolve(joints, model.nq, "one per configuration coordinate");
    if (g.joints.size() != model.nq) continue;
    for (int i = 0; i < model.nq; ++i) {
      const double lo = model.lowerPosition[i], hi = model.upperPosition[i], x = g.joints[i];
      if (x < lo - 1e-9 || x > hi + 1e-9) {
        problems.add(joints.where, "goals[" + std::to_string(k) + "].joints[" + std::to_string(i) +
                                       "]: " + formatNumber(x) + " is outside the limits [" +
                                       formatNumber(lo) + ", " + formatNumber(hi) + "]");
      }
    }
    if (frame < 0) continue;
    Data data(model);
    forwardKinematics(model, data, g.joints);
    const SE3 pose = framePlacement(model, data, frame);
    g.position = pose.p;
    g.orientation = Eigen::Quaterniond(pose.R);
  }
  // Reach of every goal.
  if (frame >= 0) {
    const auto [origin, reach] = reachBound(model, frame);
    for (std::size_t k = 0; k < w.goals.size(); ++k) {
      const GoalSpec& g = w.goals[k];
      const double d = (g.position - origin).norm();
      if (d - g.positionRange.norm() > reach) {
        problems.add(g.where, "goals[" + std::to_string(k) + "]: " + formatVector(g.position) +
                                  " is " + formatNumber(d) + " m from the first joint at " +
                                  formatVector(origin) + ", beyond the reach of " + w.robot.frame +
                                  " (" + formatNumber(reach) + " m, the sum of the link lengths)");
      } else if (g.joints.size() == 0 && std::isfinite(reach) && w.robot.q0.size() == model.nq) {
        checkGoalByIk(model, frame, w, k, problems);
      }
    }
  }
  if (!w.constraints.empty() || !w.robot.passive.joints.empty()) {
    checkConstraints(model, frame, w.controller.task, w.robot.q0, w.robot.q0Range, w.constraints,
                     w.robot.passive, w.robot.where, problems);
  }
}

/// robot.control_model must load and have robot.urdf's kinematics: it may differ in its inertias
/// only (an identified model, app/identify_command.hpp).
void checkControlModel(Problems& problems, const WorldSpec& w, const Pending& pending,
                       const Model& plant) {
  try {
    Model control = loadUrdf(w.robot.controlModel);
    placeRobotBase(control, w.robot.base);
    if (!sameKinematics(plant, control)) {
      problems.add(pending.controlModel, "robot.control_model: " + w.robot.controlModel +
                                             " has other joints than robot.urdf (it may differ "
                                             "in its inertias only)");
    }
  } catch (const LoadError& e) {
    problems.add(pending.controlModel, std::string("robot.control_model: ") + e.what());
  }
}

/// The start configuration (robot.q0, the base placed) against the obstacles whose shape and
/// motion were read without a problem (`valid`) and the self pairs the episode checks: a pair
/// inside another there is a problem, the deepest one per obstacle (at the obstacle) and per pair
/// of links (at robot.q0). The pairs no configuration changes (CollisionModel::invariantPair: a
/// base standing in the floor) are not: no motion could avoid them, and the run leaves them out.
/// `links` holds the robot's geometry only; an OctoMap obstacle is skipped beside mesh links
/// (already a problem).
void checkStart(Problems& problems, const WorldSpec& w, const std::vector<bool>& valid,
                const Pending& pending, const Model& model, CollisionModel links, bool meshLinks) {
  if (w.robot.q0.size() != model.nq || !w.robot.q0.allFinite()) return;
  std::vector<const ObstacleSpec*> specOf;
  for (std::size_t k = 0; k < w.obstacles.size(); ++k) {
    const ObstacleSpec& o = w.obstacles[k];
    if (!valid[k] || (o.kind == ObstacleKind::OccupancyMap && meshLinks)) continue;
    links.addObstacle(o.name, o.shape, o.pose, o.motion);
    specOf.push_back(&o);
  }
  CollisionData cdata(links);
  Data data(model);
  forwardKinematics(model, data, w.robot.q0);
  computeProximity(links, cdata, data, 0.0);  // ρ0 = 0: the pairs with a negative distance
  std::vector<const Proximity*> deepest(specOf.size(), nullptr);
  std::map<std::pair<std::string, std::string>, double> selfDepth;
  for (int k = 0; k < cdata.count; ++k) {
    const Proximity& p = cdata.proximities[static_cast<std::size_t>(k)];
    const std::string& link = links.geometries[static_cast<std::size_t>(p.geometry)].link;
    if (p.obstacle >= 0) {
      const Proximity*& d = deepest[static_cast<std::size_t>(p.obstacle)];
      if (d == nullptr || p.distance < d->distance) d = &p;
    } else {
      const std::string& other = links.geometries[static_cast<std::size_t>(p.otherGeometry)].link;
      double& depth = selfDepth[std::minmax(link, other)];
      depth = std::max(depth, -p.distance);
    }
  }
  for (std::size_t o = 0; o < specOf.size(); ++o) {
    if (deepest[o] == nullptr) continue;
    const std::string& link = links.geometries[static_cast<std::size_t>(deepest[o]->geometry)].link;
    problems.add(specOf[o]->where, "obstacles." + specOf[o]->name +
                                       ": the start configuration puts link '" + link + "' " +
                                       formatNumber(-deepest[o]->distance) +
                                       " m inside this obstacle (robot.q0)");
  }
  for (const auto& [pair, depth] : selfDepth) {
    problems.add(pending.q0.given ? pending.q0.where : w.robot.where,
                 "robot.q0: the start configuration puts links '" + pair.first + "' and '" +
                     pair.second + "' " + formatNumber(depth) + " m inside each other");
  }
}

}  // namespace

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

WorldSpec instantiateWorld(const WorldSpec& spec, std::uint64_t seed) {
  WorldSpec w = spec;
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
    for (int k = 0; k < 3; ++k) g.position[k] += draw(g.positionRange[k]);
    g.positionRange.setZero();
  }
  return w;
}

}  // namespace cosmos
