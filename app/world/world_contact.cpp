// The contact keys of a world file (world_contact.hpp, worlds/SCHEMA.md).
#include "app/world/world_contact.hpp"

#include <algorithm>

#include "app/world/world_parser.hpp"

namespace cosmos {

namespace {

// A number under `key` that must be > 0 (positive) or ≥ 0; false when absent or wrong.
bool readBounded(MapReader& r, const std::string& key, bool positive, const std::string& unit,
                 Problems& problems, double& out) {
  const WorldNode* n = r.get(key);
  if (n == nullptr) return false;
  double value = 0.0;
  if (!readNumber(*n, r.path(key), problems, value)) return false;
  if (positive ? !(value > 0.0) : !(value >= 0.0)) {
    problems.add(n->where, r.path(key) + ": must be " + (positive ? "> 0" : "≥ 0") +
                               (unit.empty() ? "" : " " + unit) + ", got " + n->scalar);
    return false;
  }
  out = value;
  return true;
}

bool readVector3(MapReader& r, const std::string& key, Problems& problems, Vector3& out) {
  const WorldNode* n = r.get(key);
  std::vector<double> v;
  if (n == nullptr || !readNumbers(*n, r.path(key), problems, v, 3)) return false;
  out = Vector3(v[0], v[1], v[2]);
  return true;
}

}  // namespace

Vector3 forceReference(const ForceGoalSpec& force, double elapsed) {
  switch (force.profile) {
    case ForceProfile::Constant:
      return force.value;
    case ForceProfile::Ramp:
      return force.time > 0.0 ? std::clamp(elapsed / force.time, 0.0, 1.0) * force.value
                              : force.value;
    case ForceProfile::Step:
      return elapsed >= force.time ? force.value : Vector3::Zero();
  }
  return force.value;
}

void parseObstacleContact(MapReader& r, bool& solid, ContactMaterial& material,
                          Problems& problems) {
  if (const WorldNode* n = r.get("solid")) readBool(*n, r.path("solid"), problems, solid);
  const WorldNode* n = r.get("contact");
  if (n == nullptr) return;
  if (!solid) {
    problems.add(n->where,
                 r.path("contact") + ": only a solid obstacle has contact (add 'solid: true')");
  }
  MapReader c(*n, r.path("contact"), problems);
  readBounded(c, "stiffness", true, "[N/m^1.5]", problems, material.stiffness);
  readBounded(c, "damping", false, "[s/m]", problems, material.damping);
  readBounded(c, "friction", false, "", problems, material.friction);
  readBounded(c, "slip_speed", true, "[m/s]", problems, material.slipSpeed);
}

std::optional<ForceGoalSpec> parseGoalForce(world_detail::Parser& P, MapReader& r) {
  Problems& problems = P.problems();
  const WorldNode* n = r.get("force");
  if (n == nullptr) return std::nullopt;
  MapReader f(*n, r.path("force"), problems);
  ForceGoalSpec force;
  force.where = n->where;
  if (f.require("value") != nullptr) readVector3(f, "value", problems, force.value);
  force.axes = (force.value.array() != 0.0).cast<double>();
  if (readVector3(f, "axes", problems, force.axes) &&
      (force.axes.array() * (1.0 - force.axes.array()) != 0.0).any()) {
    problems.add(f.node().find("axes")->where,
                 f.path("axes") + ": each entry is 1 (force-controlled axis) or 0 (motion)");
  }
  if (force.axes.isZero()) {
    problems.add(n->where,
                 r.path("force") + ": no force-controlled axis (give a nonzero value or 'axes')");
  }
  std::string profile;
  if (const WorldNode* p = f.get("profile");
      p != nullptr && readString(*p, f.path("profile"), problems, profile)) {
    if (profile == "constant") {
      force.profile = ForceProfile::Constant;
    } else if (profile == "ramp") {
      force.profile = ForceProfile::Ramp;
    } else if (profile == "step") {
      force.profile = ForceProfile::Step;
    } else {
      problems.add(p->where,
                   f.path("profile") + ": expected constant, ramp or step, got '" + profile + "'");
    }
  }
  readBounded(f, "time", false, "[s]", problems, force.time);
  readBounded(f, "gain", false, "", problems, force.gain);
  readBounded(f, "damping", false, "[1/s]", problems, force.damping);
  readBounded(f, "settle", false, "[s]", problems, force.settle);
  // The task frame: `world`, `contact_normal` or a rotation [w, x, y, z].
  if (const WorldNode* fr = f.get("frame"); fr != nullptr && fr->isSequence()) {
    Eigen::Quaterniond q;
    if (P.quaternion(f, "frame", q)) force.frame = q.toRotationMatrix().transpose();
  } else if (std::string name; fr != nullptr && readString(*fr, f.path("frame"), problems, name)) {
    force.contactNormal = name == "contact_normal";
    if (name != "world" && name != "contact_normal") {
      problems.add(fr->where, f.path("frame") +
                                  ": expected world, contact_normal or a quaternion [w, x, y, z], "
                                  "got '" +
                                  name + "'");
    }
  }
  return force;
}

std::vector<SensorSpec> parseSensors(const WorldNode& node, Problems& problems) {
  std::vector<SensorSpec> sensors;
  if (!node.isSequence()) {
    problems.add(node.where, "sensors: expected a list of sensors, got " + node.describe());
    return sensors;
  }
  for (std::size_t k = 0; k < node.items.size(); ++k) {
    MapReader r(node.items[k], "sensors[" + std::to_string(k) + "]", problems);
    SensorSpec s;
    s.where = node.items[k].where;
    std::string type;
    if (const WorldNode* t = r.require("type");
        t != nullptr && readString(*t, r.path("type"), problems, type) && type != "force_torque") {
      problems.add(t->where,
                   r.path("type") + ": unknown sensor '" + type + "' (known: force_torque)");
    }
    if (const WorldNode* f = r.require("frame")) {
      readString(*f, r.path("frame"), problems, s.frame);
      s.where = f->where;
    }
    readBounded(r, "noise", false, "[N]", problems, s.noise);
    readBounded(r, "bandwidth", false, "[Hz]", problems, s.bandwidth);
    sensors.push_back(s);
  }
  return sensors;
}

}  // namespace cosmos
