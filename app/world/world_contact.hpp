// The contact keys of a world file (worlds/SCHEMA.md "Contact and force control"): solid
// obstacles and their contact material, force/torque sensors, and the force references of goals
// for the khatib law's force rows (khatib (17-19), Fig. 2). Parsed here and called from
// app/world/world.cpp's obstacle, goal and top-level readers.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/world/world_node.hpp"
#include "core/contact.hpp"

namespace cosmos {

namespace world_detail {
class Parser;
}

/// [m] Range of the contact query of solid obstacles (app/run/episode_contact.cpp): every physics
/// tick the link–solid pairs this close are the plant's contact candidates for the next step,
/// whose depth it evaluates at every stage; 5 steps of travel at 1 m/s and the default dt, so that
/// a contact that begins within a step is not missed (checkSolidThickness warns beyond).
constexpr double kContactRange = 5e-3;

/// A 6-axis force/torque sensor (core/contact.hpp ForceTorqueSensor) on a frame of the robot.
struct SensorSpec {
  std::string frame;       ///< URDF link or frame name
  double noise = 0.0;      ///< std-dev of every component [N], [N·m]
  double bandwidth = 0.0;  ///< first-order low-pass cut-off [Hz]; 0 = none
  SourceLocation where;
};

enum class ForceProfile {
  Constant,  ///< F_d from the goal's start
  Ramp,      ///< F_d (t − t₀) / time, then F_d
  Step,      ///< 0 until t₀ + time, then F_d
};

/// The force reference of a goal: the khatib law's force rows Ω̄ hold F_d (the force the hand
/// applies to the environment, world frame) closed around the first sensor, the other rows move.
struct ForceGoalSpec {
  Vector3 value = Vector3::Zero();  ///< F_d at full strength [N], world
  Vector3 axes = Vector3::Zero();   ///< 1 = force-controlled world axis (Ω̄), 0 = motion
  ForceProfile profile = ForceProfile::Constant;
  double time = 0.0;      ///< ramp duration or step delay from the goal's start [s]
  double gain = 1.0;      ///< K_f of the force error
  double damping = 20.0;  ///< k_vf on the force rows [1/s]
  double settle = 0.5;    ///< [s] after the first touch before the force error counts
  /// The task frame S of the force rows (rows: its axes in the world; `value` and `axes` are
  /// in it), Ω = Sᵀ Σ S: the world, a given rotation R (S = Rᵀ), or, with contactNormal, the
  /// world until the first touch and then the rotation taking z onto the contact normal.
  Matrix3 frame = Matrix3::Identity();
  bool contactNormal = false;
  SourceLocation where;
};

/// F_d of `force` at time `elapsed` [s] since its goal started.
Vector3 forceReference(const ForceGoalSpec& force, double elapsed);

/// Reads `solid` and `contact` of an obstacle map.
void parseObstacleContact(MapReader& r, bool& solid, ContactMaterial& material, Problems& problems);

/// Reads the `force` key of a goal map (absent: none).
std::optional<ForceGoalSpec> parseGoalForce(world_detail::Parser& P, MapReader& r);

/// Reads the top-level `sensors` list.
std::vector<SensorSpec> parseSensors(const WorldNode& node, Problems& problems);

}  // namespace cosmos
