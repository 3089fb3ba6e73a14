// The private state of an Episode (episode.hpp), shared by the files that compute it:
// episode_build.cpp builds the models, the plant, the servo step and the recorder once from the
// world; episode.cpp steps the loop (servo tick, plant step); goal_driver.cpp turns the goals and
// the planner's routes into the reference; episode_contact.cpp finds the plant's contact candidates
// and the force goals' references; evaluation.cpp measures the true state (contacts, clearance,
// held tasks, the floating base's momentum) and the success criteria; recording.cpp keeps the
// events and the samples. Internal to app/run/.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/run/episode.hpp"
#include "core/controller_khatib.hpp"
#include "core/controller_multi_point.hpp"
#include "fields/servo_step.hpp"
#include "planner/goal_sequencer.hpp"

namespace cosmos {

struct Episode::State {
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  // episode_build.cpp: the models, the plant, the controller, the contact world.
  State(const WorldSpec& w, const EpisodeOptions& options);
  void buildContact(const WorldSpec& w);

  // episode.cpp: the loop.
  void servoTick(double t);
  bool step();

  // goal_driver.cpp: goals, planner calls, intermediate goals.
  void goalReference(double t);
  void updateGoals(double t, const SE3& hand);
  void placeAttachedGoal(double t, std::size_t k);
  void carryByAttachedGoal(const GoalSpec& g);
  void holdLastGoal(double t);
  void addGoalEvent(double t, EventType type, double value);
  const GoalSpec& currentGoal() const { return goals[static_cast<std::size_t>(activeGoal)]; }
  const VectorX* targetConfiguration() const;
  void addRangesAt(const VectorX& c, double t);
  void findGoalConfigurations(const VectorX& q0);
  void targetChanged(double t, const Vector3& handPosition);
  JointSpacePlanner contactChecker() const;
  std::vector<VectorX> jointGoals(JointSpacePlanner& contactCheck, double t) const;
  bool straightRouteBlocked(double t);
  void plan(double t, bool afterStall, const Vector3& handPosition);
  void startGoal(double t, const Vector3& handPosition);
  void sequenceGoals(double t, const SE3& hand);

  // episode_contact.cpp: contact candidates and force goals.
  void updateContacts(double t);
  bool intendedContact(const Proximity& p) const;
  void updateForce(double t, bool goalMode);

  // evaluation.cpp: the true state's distances, held tasks, the floating base.
  void evaluateProximities(double t, const CollisionData& c, const CollisionData* self);
  void trackHeldTasks();
  void trackBase(const VectorX& a);

  // recording.cpp: events and samples.
  void addEvent(const Event& e);
  void recordSample(double t, const SE3& hand);
  void recordStepOutputs();
  Model model;
  Model controlModel;
  std::string law;
  int frame;
  Plant plant;
  CollisionModel cmodel, selfModel;
  CollisionData truthCdata, selfData, truthSelfData;
  FieldOptions fieldOptions;
  Data truthData;
  std::optional<Trajectory> trajectory;
  std::unique_ptr<Controller> controller;
  ServoModel servoModel;
  ServoData servo;       ///< the controller's Data at the measured state, proximities, fields
  FieldData& fieldData;  ///< servo.fields: the goal driver sets its ranges
  std::vector<GoalSpec> goals;

  bool separateTruth = false;
  bool separateSelf = false;  ///< self pairs in selfModel, checked for contact only
  double selfRange = 0.0;     ///< [m]
  double range = 0.0, duration = 0.0, vMax = 0.3;
  double wMax = kInf;  ///< [rad/s] fields.w_max
  /// The fraction of a joint's velocity limit at which the carrot moves it (the rest is the
  /// controller's margin to catch up with a carrot it lags).
  static constexpr double kCarrotJointSpeedFraction = 0.5;
  /// The carrot's hand speed bound over the attractor's v_max, w_max (khatib law): the route is
  /// planned and the carrot stays near the arm, a goal approached directly is neither (MBM
  /// table_pick/0001 and /0016: × 1, 4.6 and 6.4 s; × 2, 2.4 and 4.0 s; × 3, joint 2 saturated
  /// for 280 ticks in /0016; unbounded, a link 10 cm into the table there).
  static constexpr double kCarrotHandSpeedFactor = 2.0;
  VectorX carrotJointSpeed;  ///< [rad/s] kCarrotJointSpeedFraction × the joint velocity limits
  /// [rad/s] the slowest the carrot's joint speed toward a joint limit is braked to.
  static constexpr double kCarrotLimitCreep = 0.05;
  /// The share of every joint's effort limit that gravity must leave free for the carrot's full
  /// bounds, and the least fraction of them it keeps.
  static constexpr double kCarrotHeadroom = 0.5, kCarrotSlowest = 0.2;
  VectorX carrotJointBound;  ///< [rad/s] this tick's joint speed bounds of the carrot
  StallOptions stall;
  bool stopAtGoal = true, record = false;
  long totalSteps = 0, steps = 0;

  VectorX q, v;
  TaskReference reference;

  // Goals.
  int activeGoal = 0;
  double insideSince = -1.0;
  Vector3 segmentStart = Vector3::Zero();
  double segmentTime = 0.0;
  Vector3 segmentGoal = Vector3::Zero();  ///< an attached goal's position at segmentTime
  /// The active attached goal's velocity, acceleration and angular velocity at this tick.
  Vector3 goalVelocity = Vector3::Zero(), goalAcceleration = Vector3::Zero();
  Vector3 goalAngularVelocity = Vector3::Zero();
  std::vector<double> goalTimes;
  VectorX restPosture;  ///< the world's null-space posture (task-space goals approached directly)
  /// Per goal: the IK configuration nearest the previous goal's (q0 for the first) of a task-space
  /// goal, where its goal-consistent ranges are taken; empty for a joint goal or without IK.
  std::vector<VectorX> goalConfigurations;
  bool goalStarted = false;  ///< startGoal ran for activeGoal
  StallWatch directStall;    ///< a goal approached directly
  bool directStalled = false;
  int stalls = 0;

  // Planner (khatib §6) and the intermediate goals of the current plan.
  PlannerSpec plannerSpec;
  std::optional<CollisionModel> planCollision;
  std::uint32_t plannerSeed = 1;
  GoalSequencer sequencer;
  bool following = false;  ///< the attractor follows the sequencer's intermediate goals
  bool straight = false;   ///< … those of the straight joint segment, no plan's waypoints
  bool gaveUp = false;     ///< stalled on the plan with no replans left
  int goalReplans = 0;     ///< plans after a stall for activeGoal
  std::vector<SE3> waypointPoses;
  SE3 lastCarrot;            ///< the carrot's pose at the last tick (its velocity feed-forward)
  double carrotTime = -1.0;  ///< [s] that tick; −1: none since the last plan
  VectorX lastCarrotQ;       ///< the carrot's configuration at that tick
  int waypointCount = 0;     ///< waypoints of every plan so far
  int followedFirst = 0;     ///< numbering of the followed plan's first waypoint
  std::vector<PlanRecord> plans;
  int replans = 0;
  double planningTime = 0.0;
  Data targetData;            ///< kinematics at a target configuration (goal ranges)
  CollisionData targetCdata;  ///< its proximities

  // Evaluation.
  struct Clearance {
    double distance = 0.0;
    int geometry = -1, obstacle = -1;
    double time = -1.0;
  } clearance;
  double selfDistance = 0.0;
  bool inContact = false;
  int collisions = 0;
  std::vector<double> bodyDistance;
  double peakTorque = 0.0;
  double maxViolation = 0.0;  ///< max |φ| over the plant steps [m, rad]
  int peakJoint = -1;
  // Floating base: the largest applied base wrench component and the momentum's drift from its
  // start (conserved with zero gravity and no external force, abiko (1-2)), on momentumData.
  Data momentumData;
  Force momentum0 = Force::Zero();
  double maxBaseWrench = 0.0, linearMomentumDrift = 0.0, angularMomentumDrift = 0.0;
  std::vector<char> saturatedLast;
  double maxTrackingError = 0.0, sumSquaredError = 0.0;
  long trackingSamples = 0;
  long nonFiniteTicks = 0;
  std::array<long, kServoStatusCount> servoStatusTicks{};
  bool diverged = false;
  bool finished = false;

  std::vector<Event> events;
  long eventsDropped = 0;
  Recording recording;
  double nextRecord = 0.0;
  bool stepOutputsPending = false;  ///< a sample waits for the next plant step's contacts and λ
  double wallTime = 0.0;

  // Contact in the plant, sensors and force goals (worlds/SCHEMA.md "Contact and force control").
  std::vector<int> contactObstacle;              ///< contactModel's obstacle → world obstacle
  std::vector<ContactMaterial> contactMaterial;  ///< per contactModel obstacle
  CollisionModel contactModel;  ///< plant-model link geometry and the solid obstacles
  std::unique_ptr<CollisionData> contactData;
  std::vector<ContactPoint> contacts;  ///< capacity: every contact pair; the first contactCount
  int contactCount = 0;
  std::vector<char> solidObstacle;  ///< per world obstacle
  std::vector<ForceTorqueSensor> sensors;
  std::vector<Vector3> sensorOrigins;  ///< each sensor frame's origin at the step's start [m]
  KhatibController* khatib = nullptr;  ///< the law, when it is the khatib law
  const MultiPointLaw* multiPoint = nullptr;  ///< the law, when the world has `tasks:`
  std::vector<HeldTaskError> heldTasks;
  std::vector<int> heldTaskIndex, heldTaskFrame;  ///< per held task: its task, its plant frame
  std::vector<TaskType> heldTaskType;
  int handBegin = 0, handEnd = 0;  ///< the operational frame's body subtree [begin, end)
  bool forceGoals = false;
  const ForceGoalSpec* forceActive = nullptr;  ///< the active goal's force reference
  TaskVector forceSelection, forceReferenceRows, forceSensedRows;
  Vector3 forceTarget = Vector3::Zero();     ///< F_d now [N]
  Matrix3 forceFrame = Matrix3::Identity();  ///< S of the force rows (rows: axes in the world)
  double forceStart = 0.0, touchTime = 0.0;
  bool touched = false, touching = false;
  bool handNear = false;  ///< from a force goal until the hand leaves the contact range
  double forceSquaredError = 0.0;
  long forceSamples = 0;
  int contactLost = 0;
};

}  // namespace cosmos
