// One episode of a world: everything a run needs built once from a WorldSpec instance, then the
// closed loop of DESIGN.md stepped at the plant's dt,
//
//   servo tick (RateSchedule, khatib §3, §7):
//     measure (q, q̇) → computeJointJacobians → computeProximity(t) → computeFields
//     → [coefficient tick: controller.updateCoefficients] → goal sequencer → reference
//     → controller.computeTorque(q, q̇, reference, extraTorque = field τ) → evaluation, recorder
//   every tick: [solid obstacles: computeProximity(5 mm) on the true state → plant.setContacts]
//     → plant.step(τ) (zero-order hold between servo ticks) → force/torque sensors
//
// Force goals (worlds/SCHEMA.md "Contact and force control"): the khatib law's force rows hold the
// goal's F_d closed around the first sensor (khatib (17-19)), the motion rows track the segment to
// the goal; the hand's FIRAS barrier against solid obstacles is off and its contact with them is
// intended (no collision, no clearance) until it lifts off.
//
// The goal sequencer makes the active goal the reference: the khatib law pulls the hand toward it
// with its velocity-limited attractor (khatib (20-21), speed ≤ V_max); every other law tracks a
// minimum-jerk segment (Hogan 1984, core/trajectory.hpp) from where the hand was when the goal
// became active to the goal, of duration T = 1.875 d / V_max so that its peak speed (15/8 d/T) is
// V_max. A goal is reached when the hand has been within its tolerance for its dwell time; the
// next goal then becomes active. A world with a trajectory tracks it instead (khatib (19) for the
// khatib law). A joint-space goal is reached when every joint is within its tolerance for its
// dwell; the attractor pulls the hand toward its pose there and the null-space posture is it.
//
// The planner (khatib §6, world `planner:`): at a goal's start (planner.enabled always, or auto
// when the straight joint-space route is blocked) and after a stall, OMPL plans from the measured
// state with the obstacles where they are; the route's intermediate goals go to a planner/
// GoalSequencer, which passes each by tolerance; the attractor targets the hand's pose at the
// current one and the null-space posture is its configuration. While the target is a
// configuration, the field's ranges are goal-consistent (fields addGoalRanges) so that neither
// end of the way to it is held off by the field. Stalls are detected by planner/ StallWatch: on
// the joint-space way to an intermediate goal (the sequencer's), or on the hand's distance to a
// goal approached directly (simulation.stall).
//
// Evaluation is done on the true state of the plant at servo ticks: the goal test, the contacts
// (any link geometry at distance ≤ 0 from an obstacle or from another link), the link–obstacle
// clearance, the stall detector. Without sensor noise the controller's measurement is the true
// state and one proximity query serves both; with noise a second query on the true state is made.
// Without the self-collision field the self pairs are only checked for contact (at 1 mm), in a
// query of their own: at the fields' range the neighbouring links of an arm would all reach the
// narrow phase (half the PUMA's step time).
//
// After construction, step() allocates nothing (tests/app/episode_test.cpp counts) except on the
// ticks where the planner runs (planning is the high level, outside the servo's budget; simulated
// time stands still while it plans and its wall time is reported): the recorder
// writes into buffers reserved for the whole episode (one sample per servo tick, or per
// `simulation.record_every`), with room for 8 active pairs per sample on average; only an episode
// with more active pairs than that grows the pair buffer (amortised doubling).
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/run/recording.hpp"
#include "app/world/world.hpp"
#include "collision/collision_model.hpp"
#include "core/controller.hpp"
#include "core/simulator.hpp"
#include "core/trajectory.hpp"
#include "fields/fields.hpp"
#include "fields/servo_step.hpp"

namespace cosmos {

struct EpisodeOptions {
  std::string controller;  ///< law overriding the world's (empty: the world's)
  bool record = false;     ///< keep the per-tick samples (cosmos run --out)
};

/// A held operational point of the world's `tasks:` (app/world/world_tasks.hpp): its largest
/// deviation from the value it holds, over the servo ticks, on the true state.
struct HeldTaskError {
  std::string frame;
  double position = 0.0;     ///< ‖p − p_hold‖ [m] (position and pose tasks)
  double orientation = 0.0;  ///< angle to the held orientation [rad] (orientation and pose tasks)
};

/// What a run reports (cosmos run's summary and its JSON; batch reports aggregate these).
struct EpisodeResult {
  std::string world;       ///< world name
  std::string file;        ///< world file
  std::string controller;  ///< law used
  std::uint64_t seed = 0;
  bool success = false;               ///< every success criterion held
  bool expectFailure = false;         ///< the world expects its criteria to fail
  std::vector<std::string> failures;  ///< each criterion that failed, in words

  int goals = 0;                  ///< goals in the world (0 with a trajectory)
  int reached = 0;                ///< goals reached
  std::vector<double> goalTimes;  ///< per reached goal: time it was reached [s]
  double timeToGoal = -1.0;       ///< time the last goal was reached [s], −1 if not
  int collisions = 0;             ///< contact onsets
  double minClearance = 0.0;      ///< smallest link–obstacle distance, capped at clearanceRange
  double clearanceRange = 0.0;    ///< distance up to which proximities are computed [m]
  std::string clearanceLink, clearanceObstacle;  ///< where minClearance happened ("" if capped)
  double clearanceTime = -1.0;                   ///< when [s]
  double minSelfDistance = 0.0;  ///< smallest link–link distance, capped at selfRange
  /// Self pairs' query range [m]: the fields' range, or 1 mm (contact only) without the
  /// self-collision field.
  double selfRange = 0.0;
  double peakTorque = 0.0;  ///< max |τ_i| applied [N·m]
  std::string peakTorqueJoint;
  BaseMode baseMode = BaseMode::Fixed;  ///< robot.base (the three keys below: floating bases)
  double maxBaseWrench = 0.0;  ///< largest |component| of the applied base wrench [N], [N·m]
  /// Largest ‖h − h(0)‖ of the total momentum's linear [kg·m/s] and angular (about the world
  /// origin) [kg·m²/s] parts along the run: round-off with zero gravity and no external force.
  double linearMomentumDrift = 0.0, angularMomentumDrift = 0.0;
  std::vector<HeldTaskError> heldTasks;  ///< per held task of `tasks:`, in order
  long saturations = 0;                  ///< joint-ticks clamped at the effort limit
  long jointStops = 0;  ///< joint-steps held at a position limit by the plant's stops
  /// The world has constraints; then max |φ| of the plant's constraints over the steps [m, rad].
  bool constrained = false;
  double maxConstraintViolation = 0.0;
  /// The world has passive joints; then the largest |command| a passive joint got [N·m], [N].
  bool passive = false;
  double maxPassiveTorque = 0.0;
  /// Servo ticks by the status servoStep returned (fields/servo_step.hpp, ServoStatus order).
  std::array<long, kServoStatusCount> servoStatusTicks{};
  int stalls = 0;
  std::vector<PlanRecord> plans;  ///< every planner call, in order
  int replans = 0;                ///< successful plans after a stall
  double planningTime = 0.0;      ///< [s] over every planner call
  double maxTrackingError = 0.0;  ///< max ‖p_d − p‖ at servo ticks [m]
  double rmsTrackingError = 0.0;  ///< [m]
  bool forceGoals = false;        ///< the world has force goals (the two keys below count)
  /// RMS over the servo ticks of force goals, from `settle` after their first touch, of
  /// ‖Ω̄ (F_d − F_s)‖ with F_s the first sensor's noise-free force [N].
  double forceRmsError = 0.0;
  int contactLost = 0;  ///< force goals: the hand left the surface after its first touch
  bool diverged = false;
  double simTime = 0.0;         ///< simulated time [s]
  double wallTime = 0.0;        ///< time spent stepping [s]
  double realTimeFactor = 0.0;  ///< simTime / wallTime
  std::vector<Event> events;
  long eventsDropped = 0;  ///< events beyond the reserved capacity (not kept)
  Recording recording;     ///< empty unless EpisodeOptions::record
};

/// An episode ready to run: models, plant, controller, collision world, fields, sequencer and
/// recorder, all allocated here.
class Episode {
 public:
  /// `world` must be an instance (instantiateWorld); its simulation.seed seeds the model error
  /// and the sensor noise. Throws LoadError for problems a WorldSpec from loadWorld cannot have.
  Episode(WorldSpec world, const EpisodeOptions& options = {});
  ~Episode();
  Episode(const Episode&) = delete;
  Episode& operator=(const Episode&) = delete;

  /// One physics tick (a servo tick when due). Returns false once the episode is over (duration,
  /// last goal reached with stop_at_goal, or a non-finite state). Allocates nothing.
  bool step();
  /// Steps to the end and returns the result (wall time measured around the steps).
  EpisodeResult run();
  /// The result so far (after the last step).
  EpisodeResult result() const;

  double time() const;
  const WorldSpec& world() const { return world_; }
  /// The plant's (true) model, the robot placed at its base pose.
  const Model& model() const;
  const CollisionModel& collisionModel() const;

 private:
  struct State;
  WorldSpec world_;
  std::unique_ptr<State> s_;
};

/// instantiateWorld(world, seed), then an Episode, run to the end.
EpisodeResult runEpisode(const WorldSpec& world, std::uint64_t seed,
                         const EpisodeOptions& options = {});

}  // namespace cosmos
