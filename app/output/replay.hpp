// The replay page: everything a person needs to watch a run in a browser — the arm's bodies and
// their poses, the obstacles, the goals, the hand's trace, the proximity pairs the fields act on,
// and the curves a control engineer checks — gathered in a plain ReplayScene, turned into JSON
// with a stated decimation for display, and written as ONE self-contained HTML file (data, page
// script and three.js inline; no server, no network when viewing). app/output/replay_page/README.md
// documents the JSON keys and how the page is built and embedded.
//
// A scene holds the run at its recorded rate (one tick per recorder sample); the JSON keeps at
// most ReplayDecimation::viewRate ticks per second for the 3-D view and, for the plots,
// ReplayDecimation::plotRate buckets per second, each keeping its minimum and maximum so that a
// one-tick torque spike or clearance dip stays visible.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace cosmos {

struct Model;
struct Data;
struct CollisionModel;
struct CollisionData;

using ReplayPoint = std::array<double, 3>;  ///< world [m]

/// A rigid pose: position [m] and unit quaternion [w, x, y, z] (DESIGN.md conventions).
struct ReplayPose {
  ReplayPoint position{0.0, 0.0, 0.0};
  std::array<double, 4> orientation{1.0, 0.0, 0.0, 0.0};
};

/// The shapes of collision/geometry.hpp (same size conventions) plus triangle meshes.
enum class ReplayShapeType { Sphere, Box, Cylinder, Capsule, Cone, HalfSpace, Mesh };

struct ReplayShape {
  ReplayShapeType type = ReplayShapeType::Sphere;
  /// Sphere (radius, 0, 0); Box (half-extents x, y, z); Cylinder and Capsule (radius, 0, length
  /// of the axis segment); Cone (base radius, 0, height, apex at +height/2); all centred with
  /// axis z; HalfSpace: the solid z ≤ 0, size unused [m].
  std::array<double, 3> size{0.0, 0.0, 0.0};
  std::vector<float> vertices;           ///< Mesh: x y z per vertex, shape frame [m]
  std::vector<std::uint32_t> triangles;  ///< Mesh: three vertex indices per triangle
};

/// One piece of geometry rigidly attached to a body.
struct ReplayPart {
  std::string name;
  ReplayShape shape;
  ReplayPose placement;  ///< X_body,shape
};

struct ReplayBody {
  std::string name;
  std::vector<ReplayPart> parts;  ///< may be empty (a body without geometry)
  std::vector<ReplayPose> poses;  ///< X_world,body, one per tick
};

struct ReplayObstacle {
  std::string name;
  ReplayShape shape;
  std::vector<ReplayPose> poses;  ///< X_world,shape: one (fixed obstacle) or one per tick
};

/// An occupancy map drawn as instanced cubes: its occupied leaves (collision/occupancy_map.hpp
/// occupiedLeafCubes), axis-aligned cubes of the map frame. Centres and edges are multiples of
/// half the smallest edge, as an octree's are (the JSON stores them as integers of that unit).
struct ReplayVoxels {
  std::string name;
  std::vector<ReplayPoint> centres;  ///< leaf centres, map frame [m]
  std::vector<double> edges;         ///< per leaf: its edge [m]
  std::vector<ReplayPose> poses;     ///< X_world,map: one (fixed map) or one per tick
};

struct ReplayGoal {
  std::string name;
  ReplayPoint position{0.0, 0.0, 0.0};               ///< world [m]
  std::optional<std::array<double, 4>> orientation;  ///< [w, x, y, z] when the goal has one
  bool intermediate = false;                         ///< planner sub-goal
};

/// A proximity pair closer than ρ0 at one tick.
struct ReplayPair {
  ReplayPoint pointOnLink{0.0, 0.0, 0.0};
  ReplayPoint pointOnOther{0.0, 0.0, 0.0};
  double distance = 0.0;  ///< signed [m]
};

/// A force at a point, drawn as an arrow from the point along the force.
struct ReplayArrow {
  ReplayPoint point{0.0, 0.0, 0.0};  ///< world [m]
  ReplayPoint force{0.0, 0.0, 0.0};  ///< world [N]
};

/// A holonomic constraint of the plant (core/constraint.hpp): the world-aligned directions of its
/// frame's origin held at `anchor`. Drawn as the set the origin may move on: a plane through the
/// anchor normal to one held direction, a line along the free one of two, a point for three.
struct ReplayConstraint {
  std::string name;                   ///< the frame
  ReplayPoint anchor{0.0, 0.0, 0.0};  ///< world [m]
  std::array<bool, 3> held{};         ///< x, y, z held
};

/// The event kinds the page colours; any other kind (a run file's "non_finite", a planner's
/// "plan_failed", …) is Other and keeps its name.
enum class ReplayEventKind { GoalReached, Replan, Saturation, Collision, Stall, Other };

/// "goal_reached", "replan", "saturation", "collision", "stall" or "other".
const char* replayEventKindName(ReplayEventKind kind);
/// The kind named `name` (as replayEventKindName), Other for any other name.
ReplayEventKind replayEventKindOf(const std::string& name);

struct ReplayEvent {
  double time = 0.0;  ///< [s]
  ReplayEventKind kind = ReplayEventKind::GoalReached;
  std::string text;
  std::string name;  ///< Other: the kind as the page shows it (e.g. "plan_failed")
};

/// One curve of a plot, one value per tick (NaN: no value, drawn as a gap), with the limits it is
/// checked against (drawn dashed when finite).
struct ReplaySeries {
  std::string name;
  std::vector<double> values;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

struct ReplayPlot {
  std::string id;  ///< HTML id suffix: the page draws it in #plot-ID
  std::string title;
  std::string unit;
  std::vector<ReplaySeries> series;
  std::optional<double> reference;  ///< a dashed horizontal line (the clearance plot's ρ0)
  std::string referenceLabel;
};

/// The lowest clearance between a link and an obstacle over the whole run (every recorded tick,
/// not only displayed ones).
struct ReplayMinimum {
  double value = std::numeric_limits<double>::infinity();  ///< [m]
  double time = 0.0;                                       ///< [s]
  std::string link;
};

struct ReplayScene {
  std::string title;
  double rho0 = 0.0;          ///< FIRAS region of influence [m]
  std::vector<double> times;  ///< tick times [s], increasing
  std::vector<ReplayBody> bodies;
  std::vector<ReplayObstacle> obstacles;
  std::vector<ReplayVoxels> voxels;
  std::vector<ReplayGoal> goals;
  std::vector<int> activeGoal;                 ///< per tick: index into goals, −1 for none
  std::vector<ReplayPoint> endEffector;        ///< per tick: the hand, world [m]
  std::vector<std::vector<ReplayPair>> pairs;  ///< per tick: pairs closer than rho0
  std::vector<ReplayPlot> plots;               ///< series values per tick
  std::vector<ReplayEvent> events;
  std::optional<ReplayMinimum> minClearance;  ///< none when no pair came within query range
  /// Per tick (or empty: none): the plant's contact points and forces on the robot.
  std::vector<std::vector<ReplayArrow>> contacts;
  std::vector<ReplayConstraint> constraints;
  /// Per tick (or empty: none): the constraint forces on the robot at their frames' origins.
  std::vector<std::vector<ReplayArrow>> constraintForces;
};

/// How much of a scene the page gets.
struct ReplayDecimation {
  double viewRate = 50.0;   ///< at most this many 3-D frames per second of run [Hz]
  double plotRate = 100.0;  ///< plot buckets per second [Hz]; each keeps its min and max
};

/// Throws LoadError naming the element when a per-tick array does not have one entry per tick,
/// times are not increasing, an index is out of range or a number the page draws is not finite.
void checkReplayScene(const ReplayScene& scene);

/// The scene as the page's JSON (format in app/output/replay_page/README.md), decimated as stated.
/// Checks the scene first.
std::string replaySceneJson(const ReplayScene& scene, const ReplayDecimation& decimation = {});

/// True when this build embeds the page (Node.js and npm were found at configure time).
bool replayPageAvailable();

/// Throws LoadError naming `path` and `element` (the option) unless `path` ends in .html or .htm
/// and this build embeds the page: checked before a run, so that no run is wasted on a page that
/// cannot be written.
void checkReplayPagePath(const std::string& path, const std::string& element = "--html");

/// Writes the self-contained replay page for `scene` to `path` atomically. Throws LoadError for a
/// bad scene or an unwritable path, and std::runtime_error when replayPageAvailable() is false.
void writeReplayHtml(const ReplayScene& scene, const std::string& path,
                     const ReplayDecimation& decimation = {});

// Building a scene from the libraries' own data, tick by tick, as a recorder does.

/// Indices of the plots made by makeReplayScene.
enum ReplayPlotIndex : int {
  kTaskErrorPlot = 0,  ///< one series "error" [m]
  kClearancePlot,      ///< one series per body with geometry, reference ρ0 [m]
  kTorquePlot,         ///< one series per joint, limits ±effort [N·m]
  kJointPositionPlot,  ///< one series per joint, position limits [rad or m]
  kFieldEnergyPlot,    ///< one series "energy" [J] (replaySceneOfRun: "force" [N], below)
};

/// An empty scene (no ticks) for `model`: one ReplayBody per Model body (body i ↔ bodies[i])
/// carrying the link geometry of `collision`, its obstacles (shapes, no poses yet; occupancy maps
/// go to scene.voxels, in the order of the obstacles), and the five plots of ReplayPlotIndex. A
/// floating base (7 configuration entries) gets no joint series.
ReplayScene makeReplayScene(const Model& model, const CollisionModel& collision, double rho0,
                            std::string title);

/// What a recorder knows at one tick besides the kinematic and proximity data.
struct ReplayTickValues {
  double time = 0.0;            ///< [s]
  std::span<const double> q;    ///< joint positions, size model.nq
  std::span<const double> tau;  ///< applied joint torques, size model.nv [N·m]
  double taskError = std::numeric_limits<double>::quiet_NaN();    ///< [m]
  double fieldEnergy = std::numeric_limits<double>::quiet_NaN();  ///< [J]
  int activeGoal = -1;  ///< index into scene.goals, −1 for none
};

/// Appends one tick to a scene made by makeReplayScene: body poses from robotData.oMi (call
/// forwardKinematics first), the hand from frame `endEffectorFrame`, obstacle poses from
/// collisionData.oMo and the pairs from collisionData.proximities (call computeProximity at
/// values.time first). Drawn pairs: obstacle and self pairs closer than scene.rho0. Clearance
/// plot: each body's minimum distance to the obstacles (NaN when none was within the query
/// radius; a radius larger than ρ0 gives values beyond ρ0). Then q, τ, task error and field
/// energy. Adds a collision event when any pair starts penetrating and a saturation event when
/// |τ| reaches a joint's effort limit (on the tick where it starts); updates scene.minClearance.
void recordReplayTick(ReplayScene& scene, const Model& model, const Data& robotData,
                      const CollisionModel& collision, const CollisionData& collisionData,
                      int endEffectorFrame, const ReplayTickValues& values);

// Building a scene from a run document.

/// The scene of a run document (app/output/run_file.hpp: runDocument, or readRunFile of `cosmos run
/// --out RUN.json`). The robot is loaded from the URDF the document names and placed at its base;
/// per sample: body poses by forwardKinematics of the recorded q, the hand and the active field
/// pairs as recorded, obstacle poses from their recorded motion, occupancy maps (loaded from the
/// files named) as voxels. Goals and the active goal as recorded; events from the document's
/// (unknown types as ReplayEventKind::Other). ρ0 is the summary's clearance_range (the largest
/// field ρ0, or the success criterion's clearance when larger). Plots: task error ‖reference −
/// hand‖ [m], the recorded link_distance per body with geometry [m] (reference ρ0), torques
/// against ±effort, joint positions against their limits, and — a run file records forces, not
/// energies — the summed magnitude of the active pairs' repulsive forces [N] (id "force"); then,
/// from the run's contact, constraint and floating-base keys, the contact and constraint-force
/// arrows, the constraints, and the plots contact_force, constraint_force, kinetic_energy, momentum
/// and angular_momentum (app/output/replay_physics.hpp). The
/// recorded minimum clearance is the summary's. A diverged run is replayed up to its last finite
/// sample. Throws LoadError naming `file` (the run file, "" for a document in memory) and the
/// element for a document that is not a run, a URDF that is missing or no longer matches the
/// recorded robot, a missing map or mesh data.
ReplayScene replaySceneOfRun(const nlohmann::json& run, const std::string& file);

}  // namespace cosmos
