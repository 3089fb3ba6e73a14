// The record of an episode: its events (goals reached, collisions, saturation, stalls, plans), the
// samples a run file stores column by column (true state, torque, hand, reference, per-body
// distances, active field pairs, sensor wrenches), and the planner calls (khatib §6). Written by
// app/run/recording.cpp, read by app/output/ (run files, replay pages).
#pragma once

#include <string>
#include <vector>

#include "core/spatial.hpp"

namespace cosmos {

enum class EventType {
  GoalReached,  ///< goal `goal` reached (time: when the hand entered its tolerance)
  Collision,    ///< contact began: `body` with obstacle `obstacle` or with `otherBody`
  Saturation,   ///< joint `joint` began saturating at its effort limit
  Stall,        ///< the arm stalled short of goal `goal` (value: distance to its target)
  NonFinite,    ///< the plant or the controller produced a non-finite value: episode ended
  Plan,         ///< intermediate goals for goal `goal` from the planner (value: planning time)
  Replan,       ///< the same after a stall, from the current state
  PlanFailed,   ///< the planner found no route to goal `goal` (the field goes on alone)
};

/// "goal_reached", "collision", "saturation", "stall", "non_finite", "plan", "replan",
/// "plan_failed".
const char* eventTypeName(EventType type);

struct Event {
  double time = 0.0;  ///< [s]
  EventType type = EventType::GoalReached;
  int goal = -1;
  int body = -1;
  int obstacle = -1;
  int otherBody = -1;
  int joint = -1;
  double value = 0.0;  ///< collision: the distance [m]; saturation: the command [N·m]
};

/// One active field pair of a recorded sample.
struct RecordedPair {
  int body = 0;                            ///< link body
  int obstacle = -1;                       ///< obstacle index, −1 for a self pair
  int otherBody = -1;                      ///< other link body of a self pair, −1 for an obstacle
  double distance = 0.0;                   ///< signed [m]
  Vector3 pointOnLink = Vector3::Zero();   ///< world [m]
  Vector3 pointOnOther = Vector3::Zero();  ///< world [m]
  Vector3 force = Vector3::Zero();         ///< repulsive force applied at pointOnLink, world [N]
};

/// A contact of the plant at a recorded sample (core/contact.hpp): one pushing (δ > 0) in the plant
/// step from the sample's state.
struct RecordedContact {
  int body = 0;                     ///< link body
  int obstacle = -1;                ///< world obstacle index
  Vector3 point = Vector3::Zero();  ///< p_P, world [m]
  Vector3 force = Vector3::Zero();  ///< f_n n + f_t on the body, world [N]
};

/// The samples of an episode, stored column by column in flat arrays (row k of a quantity of
/// width w is [k w, (k + 1) w)).
struct Recording {
  double period = 0.0;  ///< requested recording period [s]; 0 = every servo tick
  int nq = 0, nv = 0, nbodies = 0;
  std::vector<double> t;          ///< [s]
  std::vector<double> q, v, tau;  ///< true state (nq, nv) and applied torque (nv)
  std::vector<double> hand;       ///< operational frame [x y z qw qx qy qz], 7 per sample
  std::vector<double> reference;  ///< reference position [x y z], 3 per sample
  std::vector<int> goal;          ///< active goal index (−1: trajectory or all reached)
  /// Active intermediate goal: index into the waypoints of EpisodeResult::plans, numbered across
  /// the plans in order (−1: the attractor goes straight to the goal).
  std::vector<int> waypoint;
  std::vector<double> bodyDistance;  ///< per body: smallest distance to anything, +∞ = none
  std::vector<int> pairBegin;        ///< pairs of sample k: [pairBegin[k], pairBegin[k + 1])
  std::vector<RecordedPair> pairs;
  int sensors = 0;  ///< force/torque sensors of the world
  /// Per sensor: the measured wrench [fx fy fz mx my mz] (world axes at the sensor frame, the
  /// force the robot applies) [N], [N·m], 6 · sensors per sample.
  std::vector<double> wrench;
  std::vector<double> forceTarget;  ///< F_d of the active force goal [N], 3 per sample (0: none)
  /// Worlds with solid obstacles: the contacts of sample k, [contactBegin[k], contactBegin[k + 1]),
  /// written by the plant step that follows the sample (none when the episode ended before it).
  bool contact = false;
  std::vector<int> contactBegin;
  std::vector<RecordedContact> contacts;
  /// Constraint forces λ of the plant (core/constraint.hpp) at the sample's state [N, N·m],
  /// constraintRows per sample (NaN when the episode ended before the step that computes them).
  int constraintRows = 0;
  std::vector<double> constraintForce;
  int samples() const { return static_cast<int>(t.size()); }
};

/// One call of the planner (khatib §6): the route it gave the field, or why there was none.
struct PlanRecord {
  double time = 0.0;        ///< [s]
  int goal = 0;             ///< the world goal planned for
  bool afterStall = false;  ///< a replan from the state where the arm stalled
  bool success = false;
  std::string status;         ///< OMPL's status or why the query was invalid
  double planningTime = 0.0;  ///< [s] the whole query (wall clock; simulated time stands still)
  double clearance = 0.0;     ///< [m] the clearance planned with
  int firstWaypoint = 0;      ///< index of waypoints[0] in Recording::waypoint's numbering
  std::vector<VectorX> waypoints;  ///< intermediate goals, joint space (the last: the goal's)
  std::vector<Vector3> positions;  ///< the operational frame at each waypoint, world [m]
};

}  // namespace cosmos
