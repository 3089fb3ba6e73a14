// The world-file reader's internals, shared by the files of loadWorld (world.hpp): the Parser
// that reads typed values and bounds with their locations, the values kept for the checks that
// need the robot model (Pending), and the section readers — world_robot.cpp (robot, simulation,
// controller, fields), world_scene.cpp (obstacles, goals, planner, trajectory, success) — and the
// model checks of world_checks.cpp. Internal to app/world/.
#pragma once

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

#include "app/output/format.hpp"
#include "app/world/world.hpp"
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

namespace cosmos::world_detail {

inline std::string formatVector(const Vector3& v) {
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
inline Matrix3 rotationFromRpy(const Vector3& rpy) {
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
    if (!finiteNumber(*n, value) && !readNumber(*n, r.path(key), p_, value)) return false;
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
    // Three numbers read in place; the name for the messages is built only for a problem.
    Vector3 v;
    const bool three = n->isSequence() && n->items.size() == 3 &&
                       finiteNumber(n->items[0], v.x()) && finiteNumber(n->items[1], v.y()) &&
                       finiteNumber(n->items[2], v.z());
    if (!three) {
      std::vector<double> unused;
      readNumbers(*n, r.path(key), p_, unused, 3);  // reports why not
      return false;
    }
    for (int k = 0; k < 3; ++k) {
      if (bound == Bound::NonNegative && v[k] < 0.0) {
        p_.add(n->items[k].where,
               r.path(key) + "[" + std::to_string(k) + "]: must be ≥ 0, got " + n->items[k].scalar);
        return false;
      }
    }
    out = v;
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
  std::vector<JointVector> goalJoints;     ///< per goal (not given: a task-space goal)
  std::vector<SourceLocation> goalAttach;  ///< per goal: its `attach` key (absent: empty)
  std::optional<BaseMode> baseMode;        ///< robot.base type, when given
  SourceLocation base;
  SourceLocation tasks;
  bool haveUrdf = false;
};

// world_robot.cpp: the robot, simulation, controller and fields sections.
void parseRobot(Parser& P, const WorldNode& node, RobotSpec& robot, Pending& pending);
void parseSimulation(Parser& P, const WorldNode& node, SimulationSpec& sim, Pending& pending);
void parseController(Parser& P, const WorldNode& node, ControllerSpec& c, Pending& pending);
void parseBarrier(Parser& P, MapReader& r, BarrierSpec& b, const std::string& etaUnit,
                  const std::string& rhoUnit, const std::string& capUnit);
void parseFields(Parser& P, const WorldNode& node, FieldSpec& f, Pending& pending);

// world_scene.cpp: the obstacles, goals, planner, trajectory and success sections.
void parseObstacle(Parser& P, const std::string& name, const WorldNode& node, ObstacleSpec& o);
void parseGoal(Parser& P, const WorldNode& node, const std::string& context, GoalSpec& g,
               Pending& pending);
void parsePlanner(Parser& P, const WorldNode& node, PlannerSpec& s);
void parseTrajectory(Parser& P, const WorldNode& node, TrajectorySpec& t);
void parseSuccess(Parser& P, const WorldNode& node, SuccessSpec& s);

// world_checks.cpp: the checks that need the robot model.
void checkWithModel(Parser& P, WorldSpec& w, const Pending& pending, const Model& model);
void checkControlModel(Problems& problems, const WorldSpec& w, const Pending& pending,
                       const Model& plant);
void checkStart(Problems& problems, const WorldSpec& w, const std::vector<bool>& valid,
                const Pending& pending, const Model& model, CollisionModel links, bool meshLinks);
void checkSolidThickness(WorldSpec& w, const Model& model);

}  // namespace cosmos::world_detail
