// A world scenario: the robot, the simulation, the controller, the fields, the obstacles, the goals
// (or a trajectory), the planner section and the success criteria, as read from a YAML world file
// (worlds/SCHEMA.md documents every key, unit and default).
//
// loadWorld() parses and checks everything a run needs before it starts — the URDF loads and has
// the operational frame, the vectors have the robot's sizes, the obstacle shapes and motions are
// valid, the goals are within reach — and reports every problem at once as a WorldError, one
// `file:line:column: message` per line. A WorldSpec that loaded is valid: an episode built from
// it does not fail on input.
//
// Randomisation: obstacle poses, the start configuration and the goals may carry half-widths of
// uniform ranges; instantiateWorld(spec, seed) draws them from the seed, so the same world and
// seed always give the same instance (and, the simulation being deterministic, the same run).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/world/world_constraints.hpp"
#include "app/world/world_contact.hpp"
#include "app/world/world_node.hpp"
#include "app/world/world_tasks.hpp"
#include "collision/geometry.hpp"
#include "collision/obstacle_motion.hpp"
#include "core/model.hpp"
#include "core/simulator.hpp"
#include "core/task.hpp"
#include "planner/planner.hpp"

namespace cosmos {

/// A load held by the operational frame: a point mass (worlds/SCHEMA.md robot.payload).
struct PayloadSpec {
  double mass = 0.0;              ///< [kg]
  Vector3 com = Vector3::Zero();  ///< centre of mass in the operational frame [m]
  bool known = true;              ///< the controller's model carries it too
};

struct RobotSpec {
  std::string urdf;         ///< path of the URDF, resolved against the world file's folder
  std::string frame;        ///< operational frame name (default: the model's last frame)
  SE3 base;                 ///< X_world,base: pose of the URDF root in the world
  VectorX q0;               ///< start configuration, size nq (default: neutral)
  VectorX v0;               ///< start velocity, size nv (default: rest)
  VectorX q0Range;          ///< half-widths of a uniform draw around q0 [rad], [m], size nq
  VectorX qLower, qUpper;   ///< the URDF's position limits, size nq (filled by loadWorld)
  double modelError = 0.0;  ///< s of ModelErrorSpec for the controller's model (0 = exact)
  std::optional<PayloadSpec> payload;  ///< on the plant's model (and the controller's if known)
  /// Reflected rotor inertia per joint (Model::armature, core/joint_drives.hpp), size nv or empty;
  /// on the plant's and the controller's model alike.
  VectorX armature;
  SourceLocation where;  ///< the robot section
  /// robot.control_model: the controller's URDF (resolved); empty = the plant's `urdf`
  std::string controlModel;
  /// robot.base type (app/world/world_tasks.hpp; filled by loadWorld: by default from the URDF)
  BaseMode baseMode = BaseMode::Fixed;
  PassiveSpec passive;  ///< robot.passive: joints without actuator
};

struct PushSpec {
  std::string link;                 ///< URDF link the force acts on
  Vector3 point = Vector3::Zero();  ///< point of application in the link frame [m]
  Vector3 force = Vector3::Zero();  ///< world frame [N]
  double start = 0.0, end = 0.0;    ///< [s]
};

struct SimulationSpec {
  double dt = 1e-3;  ///< plant step [s]
  Integrator integrator = Integrator::SemiImplicitEuler;
  RateOptions rates;  ///< servo / coefficient rates [Hz], 0 = every tick
  /// Compute the proximity set and the fields with the coefficients instead of every servo tick
  /// (their torques are held in between).
  bool proximityWithCoefficients = false;
  double duration = 0.0;                       ///< episode length [s] (required)
  Vector3 gravity = Vector3(0.0, 0.0, -9.81);  ///< [m/s²], world frame
  std::uint64_t seed = 0;                      ///< default seed (cosmos run --seed overrides)
  /// Viscous friction per joint, size nv or empty (robot.friction, or simulation.friction).
  VectorX friction;
  bool limitEffort = true;  ///< saturate torques at the URDF effort limits
  double noiseQ = 0.0;      ///< measured-configuration noise std-dev [rad], [m]
  double noiseV = 0.0;      ///< measured-velocity noise std-dev [rad/s], [m/s]
  /// Plant imperfections (core/simulator.hpp): actuator lag bandwidth [Hz] (0 = none),
  /// applied-torque noise std-dev [N·m], [N], measurement delay [s] (rounded to physics steps).
  double actuatorBandwidth = 0.0;
  double torqueNoise = 0.0;
  double delay = 0.0;
  std::vector<PushSpec> pushes;
  /// Stall (a local minimum of the field), goal not reached: for stallTime, the hand slower than
  /// stallSpeed or its distance to the goal never stallProgress below its best (planner/
  /// StallWatch); a planned route watches its joint-space progress (planner.stall_progress).
  double stallSpeed = 0.005;    ///< [m/s]
  double stallTime = 1.0;       ///< [s]
  double stallProgress = 0.01;  ///< [m]
  bool stopAtGoal = true;       ///< end the episode once the last goal is reached (and dwelt)
  double recordEvery = 0.0;     ///< recorder period [s]; 0 = every servo tick
};

struct ControllerSpec {
  std::string law = "khatib";  ///< a name of controllerNames()
  TaskType task = TaskType::Position;
  /// Task gains; unset entries take the law family's defaults (see worlds/SCHEMA.md).
  std::optional<Vector3> kp, kd, ko, ka;
  double xi = 10.0;            ///< khatib null-space damping ξ_q [1/s]
  VectorX posture;             ///< null-space rest posture, size nv (default: the start q)
  double postureOmega = 10.0;  ///< ω of the default K_w [rad/s] (app/run/posture_gains.hpp)
  VectorX postureWeight;       ///< K_w, size nv (default: from postureOmega)
  double postureGain = 1.0;    ///< α
  /// khatib law: gravity compensated in the null space too (KhatibOptions::nullSpaceGravity);
  /// unset: on when the world plans or has joint-space goals (the posture is then a target).
  std::optional<bool> nullSpaceGravity;
  VectorX jointDamping;    ///< K_q,d, size nv (default: from postureOmega)
  VectorX jointStiffness;  ///< K_q,p of the velocity-based law (14), size nv (default: idem)
};

/// Overrides of one FIRAS barrier of fields/ (η, ρ0, F_max); unset entries keep FieldOptions'
/// defaults.
struct BarrierSpec {
  std::optional<double> eta;       ///< gain η [N·m³] (joint limits: [N·m·rad²])
  std::optional<double> rho0;      ///< region of influence ρ0 [m] (joint limits: [rad])
  std::optional<double> forceCap;  ///< F_max [N] (joint limits: [N·m])
};

/// The fields section: every entry optional, applied over fields/ FieldOptions defaults.
struct FieldSpec {
  BarrierSpec obstacle;                     ///< FIRAS barrier of every obstacle pair
  std::optional<bool> decoupled;            ///< mapping Γ = J_pᵀ Λ_p F* instead of J_pᵀ F
  std::optional<double> decoupledForceMax;  ///< [N]
  std::optional<double> damping;            ///< approach damping gain [N·s/m]; 0 switches it off
  /// κ of the barriers' stiffness bound κ m_eff / T² at the servo period T; 0 switches it off.
  std::optional<double> stiffnessBound;
  double vMax = 0.3;  ///< attractor speed limit V_max [m/s] (khatib (20-21))
  /// Attractor angular speed limit W_max [rad/s] of the khatib law's orientation rows; unset = ∞.
  std::optional<double> wMax;
  std::optional<bool> selfCollision;
  BarrierSpec self;
  /// Link-name pairs never checked for self-collision.
  std::vector<std::pair<std::string, std::string>> disabledPairs;
  std::optional<bool> jointLimits;
  BarrierSpec jointLimit;  ///< revolute joints
};

enum class ObstacleKind { Primitive, Mesh, OccupancyMap };

struct ObstacleSpec {
  std::string name;
  ObstacleKind kind = ObstacleKind::Primitive;
  Shape shape;                      ///< primitives
  std::string file;                 ///< mesh or octomap file, resolved
  Vector3 scale = Vector3::Ones();  ///< mesh scale
  bool convex = false;              ///< mesh: use its convex hull
  double threshold = 0.5;           ///< octomap occupancy probability threshold
  SE3 pose;                         ///< X_world,shape at t = 0
  ObstacleMotion motion;
  Vector3 positionRange = Vector3::Zero();  ///< half-widths of a uniform position draw [m]
  Vector3 rpyRange = Vector3::Zero();       ///< half-widths of a uniform roll-pitch-yaw draw [rad]
  std::optional<BarrierSpec> field;         ///< this obstacle's own barrier (over `fields`)
  bool solid = false;       ///< the plant's links touch it (core/contact.hpp), not only the field
  ContactMaterial contact;  ///< its contact law (solid obstacles)
  SourceLocation where;
};

struct GoalSpec {
  Vector3 position = Vector3::Zero();             ///< world [m]
  std::optional<Eigen::Quaterniond> orientation;  ///< pose tasks
  /// A joint-space goal (size nq; empty for a task-space goal): reached when ‖q − joints‖∞ ≤
  /// jointTolerance for `dwell`. position and orientation are then the operational frame's pose
  /// at `joints` (filled by loadWorld) and give the attractor its target.
  VectorX joints;
  double jointTolerance = 0.05;        ///< [rad]
  double tolerance = 0.01;             ///< [m]
  double orientationTolerance = 0.05;  ///< [rad]
  double dwell = 0.0;  ///< time to stay within tolerance before the goal counts as reached [s]
  Vector3 positionRange = Vector3::Zero();  ///< half-widths of a uniform draw [m]
  std::optional<ForceGoalSpec> force;       ///< force rows of the khatib law (task-space goals)
  /// `attach`: the obstacle the goal moves with (its name; empty: fixed in the world) and its index
  /// in WorldSpec::obstacles (−1: none). `offset` is the goal's pose in that obstacle's frame, as
  /// written; position and orientation are then its world pose at t = 0 (loadWorld,
  /// instantiateWorld), the episode places it at the obstacle's pose of each servo tick.
  std::string attach;
  int attachObstacle = -1;
  SE3 offset;
  SourceLocation where;
};

enum class TrajectoryKind { Figure8, Star, Step };

/// A nakanishi §6.1 benchmark trajectory to track instead of goals (core/trajectory.hpp).
struct TrajectorySpec {
  TrajectoryKind kind = TrajectoryKind::Figure8;
  Vector3 center = Vector3::Zero();       ///< figure 8 / star centre, step start [m]
  double period = 4.0;                    ///< figure 8 cycle; star segment time [s]
  int cycles = 1;                         ///< figure 8 cycles
  double size = 0.225;                    ///< figure 8 width = height; star radius [m]
  Vector3 horizontal = Vector3::UnitY();  ///< in-plane axes
  Vector3 vertical = Vector3::UnitZ();
  Vector3 offset = Vector3(0.0, 0.05, 0.0);  ///< step offset [m]
  double duration = 3.0;                     ///< step duration [s]
  std::optional<Eigen::Quaterniond> orientation;
  SourceLocation where;
};

/// When the episode asks the planner for intermediate goals (khatib §6).
enum class PlannerMode {
  Never,   ///< the field alone
  Auto,    ///< when the straight joint-space route to a goal is blocked, or after a stall
  Always,  ///< for every goal
};

/// The `planner:` section (planner/ does the planning; worlds/SCHEMA.md lists the keys).
struct PlannerSpec {
  PlannerMode mode = PlannerMode::Never;  ///< `enabled`; auto when the section is given
  /// algorithm, time_limit, clearance, resolution, range, simplify, smooth, seed (0 in the file:
  /// derived from the episode seed, so that a seed reproduces its plans).
  PlannerOptions options;
  int maxReplans = 3;              ///< plans after stalls, per goal
  double waypointStep = 0.15;      ///< [rad] longest joint step between intermediate goals
  double waypointTolerance = 0.2;  ///< [rad] ‖q − g‖∞ at which an intermediate goal is passed
                                   ///< (with waypointSpeed: how far the carrot runs ahead)
  /// [rad/s] the target slides along the route at this joint speed (‖·‖∞) while the arm keeps
  /// within waypointTolerance of it (planner/ GoalSequencer's carrot); 0: waypoint by waypoint.
  double waypointSpeed = 0.0;
  double stallProgress = 0.02;  ///< [rad] progress toward an intermediate goal (stall watch)
  /// Goal-consistent ranges (fields addGoalRanges): each pair's range is this fraction of its
  /// distance at the targeted configuration; 0 keeps every ρ0.
  double goalRangeFraction = 0.5;
  SourceLocation where;
};

struct SuccessSpec {
  bool reachGoals = true;                  ///< every goal reached, in order
  std::optional<double> within;            ///< ... by this time [s] (default: the duration)
  bool noCollision = true;                 ///< no contact (distance ≤ 0) with obstacles or itself
  std::optional<double> minClearance;      ///< smallest obstacle distance ≥ this [m]
  bool noSaturation = false;               ///< no torque ever clamped at the effort limit
  std::optional<double> maxTrackingError;  ///< trajectories: max ‖p_d − p‖ ≤ this [m]
  std::optional<double> rmsTrackingError;  ///< trajectories: RMS of ‖p_d − p‖ ≤ this [m]
  std::optional<double> maxForceRmsError;  ///< force goals: RMS of ‖Ω̄ (F_d − F_s)‖ ≤ this [N]
  bool expectFailure = false;  ///< the criteria are expected to fail (e.g. a trap without planner)
  std::string expectReason;    ///< why, for reports
};

struct WorldSpec {
  std::string file;  ///< the world file
  std::string name;  ///< the file's stem, or `name:`
  std::string description;
  RobotSpec robot;
  SimulationSpec simulation;
  ControllerSpec controller;
  FieldSpec fields;
  std::vector<ObstacleSpec> obstacles;
  std::vector<GoalSpec> goals;
  std::optional<TrajectorySpec> trajectory;
  PlannerSpec planner;
  SuccessSpec success;
  std::vector<SensorSpec> sensors;  ///< force/torque sensors; force goals close on the first
  /// Operational points of the multi-point controller (app/world/world_tasks.hpp); empty: the law's
  /// single operational frame.
  std::vector<TaskSpec> tasks;
  std::vector<ConstraintSpec> constraints;  ///< holonomic constraints of the plant
  /// Inputs that load and run but may not do what they say (`cosmos validate` prints them):
  /// a solid obstacle too thin for the contact to stop a link at fields.v_max
  /// (worlds/SCHEMA.md "Contact and force control").
  std::vector<Problem> warnings;
};

/// Reads and checks a world file. Throws WorldError listing every problem.
WorldSpec loadWorld(const std::string& path);

/// The instance of `spec` for `seed`: every range drawn (uniformly, from a generator seeded with
/// the seed and independent of the sensor noise and model-error draws), ranges set to zero,
/// simulation.seed = seed. q0 is clamped to the joint limits. Deterministic on every platform; the
/// number of draws per item is fixed (nq for the start, 3 + 3 per obstacle, 3 per goal), so adding
/// a range to one item does not change the others' draws. `spec` must come from loadWorld; taken by
/// value, so that a caller done with it moves it in (a world may hold 10⁵ obstacles).
WorldSpec instantiateWorld(WorldSpec spec, std::uint64_t seed);

/// Applies robot.base to a loaded model: the joints on the root body and the frames fixed to it
/// are placed by X_world,base, so that world-frame algorithms see the robot where the world puts
/// it. Gravity is set from the simulation section by the caller.
void placeRobotBase(Model& model, const SE3& base);

/// An upper bound of the distance the operational frame can reach from the first joint's axis
/// origin: Σ ‖translation‖ of the joint placements after the first on the frame's chain, plus the
/// frame offset and the travel of prismatic joints (triangle inequality). Returns (origin in the
/// world, bound); the bound is infinite with an unbounded prismatic joint.
std::pair<Vector3, double> reachBound(const Model& model, int frame);

}  // namespace cosmos
