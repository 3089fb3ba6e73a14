// From a planned path to the goals the field visits in turn (khatib §6: the planner gives the
// global strategy as intermediate goals, the field reaches each one while avoiding obstacles),
// and the per-tick sequencer that switches goals by tolerance, decides when the final goal is
// reached, and detects a stall (a local minimum of the potential field) so that the caller plans
// again from the current state.
//
// Distances are joint-space: ‖q − g‖∞ [rad] for the tolerances (the MotionBenchMaker criterion:
// every joint within 0.05 rad), ‖q − g‖₂ [rad] for progress.
//
// Carrot (SequencerOptions::carrotSpeed > 0, time-parametrised following): instead of handing
// over each goal in turn, the sequencer slides a target configuration c (target()) along the
// polyline q_start → goals at carrotSpeed·(1 − ‖q − c‖∞ / waypointTolerance) [rad/s] in ‖·‖∞:
// full speed while the arm keeps up, slower as it falls behind, waiting at waypointTolerance. The
// arm then moves without slowing down at each dense goal, and never further than waypointTolerance
// behind the route. The current goal is the vertex the carrot heads for; passing one is a Switched
// event.
//
// Stall: the current goal is not reached and, for stallTime, either the attractor command stayed
// below stallCommand or ‖q − g‖₂ did not shrink by minProgress below its best value. Within the
// final goal's tolerance nothing stalls: the arm is holding.
//
// Use from an episode loop (update allocates nothing; setGoals and reportReplanFailure do):
//
//   GoalSequencer seq(options);
//   seq.setGoals(intermediateGoals(plan.path), t);
//   every tick:
//     switch (seq.update(t, q, commandNorm)) {
//       case SequencerStatus::Tracking:     attractor goal = seq.currentGoal(); break;
//       case SequencerStatus::ReplanNeeded: plan from q at t; on success
//                                           seq.setGoals(intermediateGoals(path), t),
//                                           else seq.reportReplanFailure(t); break;
//       case SequencerStatus::Reached:      done (success);
//       case SequencerStatus::Failed:       done (stalled with no replans left);
//     }
//   the run record takes seq.events().
#pragma once

#include <vector>

#include "core/data.hpp"

namespace cosmos {

/// Most goals intermediateGoals makes of a path with fewer vertices (a smaller step would only
/// make more goals than a sequencer can pass: 1000 goals are 0.01 rad apart over 10 rad).
inline constexpr int kMaxIntermediateGoals = 1000;

/// Throws LoadError (element "planner waypoint step") unless maxJointStep [rad] is 0 (no split)
/// or positive and finite.
void checkWaypointStep(double maxJointStep);

/// The goals of a path (start, …, goal): every vertex after the start, each segment split evenly
/// so that no joint moves more than maxJointStep [rad] between consecutive goals (0: no split),
/// the step raised where needed so that there are at most kMaxIntermediateGoals goals (or the
/// path's vertices after the start, if more). The last goal is path.back() exactly. Throws
/// std::invalid_argument for an empty path, LoadError for a bad step (checkWaypointStep).
std::vector<VectorX> intermediateGoals(const std::vector<VectorX>& path, double maxJointStep = 0.0);

/// X_WF of `frame` at each goal configuration: the same goals for a task-space attractor.
std::vector<SE3> goalPoses(const Model& model, int frame, const std::vector<VectorX>& goals);

/// Stall detection, shared by the sequencer and by an episode driving its attractor straight to
/// a goal: at time t the goal is stalled when, for `time`, either the activity (the attractor
/// command or the hand speed) stayed below `quiet`, or the distance to the goal (any norm, in
/// the caller's units) never dropped `minProgress` below its best value since the watch started.
struct StallOptions {
  double time = 1.0;          ///< [s]
  double quiet = 1e-3;        ///< activity threshold (the caller's units)
  double minProgress = 0.01;  ///< decrease of the distance that counts as progress
};

class StallWatch {
 public:
  /// A new goal (or a new plan) from time t [s].
  void restart(double t);
  /// One tick; true when stalled (and on every later tick until restart). Allocates nothing.
  bool update(double t, double distance, double activity, const StallOptions& options);

 private:
  double best_ = 0.0;          ///< smallest distance since the last progress
  double lastProgress_ = 0.0;  ///< [s]
  double quietSince_ = -1.0;   ///< [s] start of the current quiet interval, −1 if none
  bool fresh_ = true;          ///< no tick since restart
};

struct SequencerOptions {
  double waypointTolerance = 0.1;  ///< [rad] ‖q − g‖∞ at which an intermediate goal is passed;
                                   ///< with the carrot, ‖q − c‖∞ beyond which it waits
  double carrotSpeed = 0.0;         ///< [rad/s] the carrot's speed in ‖·‖∞; 0: no carrot
  double carrotDeceleration = 2.0;  ///< [rad/s²] the carrot brakes to rest at the final goal:
                                    ///< speed ≤ √(2 a · the route left)
  double goalTolerance = 0.05;      ///< [rad] ‖q − g‖∞ of the final goal
  double holdTime = 0.2;            ///< [s] within goalTolerance this long: reached
  double stallTime = 1.0;           ///< [s] without command or progress before a stall
  double stallCommand = 1e-3;       ///< attractor command magnitude below which the arm is not
                                    ///< driven (the caller's units, e.g. [m/s] or [rad/s])
  double minProgress = 0.01;        ///< [rad] decrease of ‖q − g‖₂ that counts as progress
  int maxReplans = 3;               ///< stalls answered by a new plan; the next one fails the run
};

enum class SequencerStatus {
  Tracking,      ///< follow currentGoal()
  ReplanNeeded,  ///< stalled: plan from the current state, then setGoals or reportReplanFailure
  Reached,       ///< the final goal was held within tolerance for holdTime (terminal)
  Failed,        ///< stalled with no replans left (terminal)
};

enum class SequencerEventType {
  Started,       ///< first goal list
  Switched,      ///< an intermediate goal was passed; `goal` is the new current goal
  Stalled,       ///< a replan was requested
  Replanned,     ///< a new goal list after a stall
  ReplanFailed,  ///< the caller found no plan and goes on with the current goals
  Reached,       ///< success
  GaveUp,        ///< a stall with no replans left
};

struct SequencerEvent {
  SequencerEventType type = SequencerEventType::Started;
  double time = 0.0;      ///< [s]
  int goal = 0;           ///< index of the current goal in the current list after the event
  int goals = 0;          ///< size of the current list
  double distance = 0.0;  ///< ‖q − g‖∞ to the current goal when the event was detected [rad];
                          ///< 0 for Started, Replanned and ReplanFailed
  int replans = 0;  ///< replans so far (after the event)
};

/// "started", "switched", "stalled", "replanned", "replan_failed", "reached", "gave_up".
const char* sequencerEventName(SequencerEventType type);

class GoalSequencer {
 public:
  explicit GoalSequencer(SequencerOptions options = {});

  /// A new goal list (each of the same size) from time t [s]; after a stall it counts as a replan.
  /// Allocates. Throws std::invalid_argument for an empty list.
  void setGoals(std::vector<VectorX> goals, double t);
  /// After ReplanNeeded when no plan was found: goes on with the current goals (a replan spent).
  void reportReplanFailure(double t);

  /// The carrot's speed [rad/s] from the next tick on: min(carrotSpeed, speed) (a caller bounding
  /// the speed of the frame it drives, e.g. the hand's at the velocity limit of its attractor).
  void limitCarrotSpeed(double speed) { carrotLimit_ = speed; }
  /// The carrot's speed [rad/s] in ‖·‖∞ at which no joint moves faster than its entry of
  /// `jointSpeed` [rad/s] (size of a goal) along the carrot's current segment: min_k
  /// jointSpeed_k ‖d‖∞ / |d_k| for the segment's direction d; ∞ at the final goal. Allocates
  /// nothing.
  double carrotSpeedWithin(const VectorX& jointSpeed) const;

  /// One tick at time t [s], configuration q, attractor command magnitude commandNorm.
  /// Allocates nothing.
  SequencerStatus update(double t, const VectorX& q, double commandNorm);

  SequencerStatus status() const { return status_; }
  const VectorX& currentGoal() const { return goals_[current_]; }
  /// The configuration to drive to: the carrot, or currentGoal() without one.
  const VectorX& target() const { return carrotOn() ? carrot_ : goals_[current_]; }
  int currentIndex() const { return current_; }
  int goalCount() const { return static_cast<int>(goals_.size()); }
  bool finalGoalActive() const { return current_ + 1 == goalCount(); }
  int replans() const { return replans_; }
  const SequencerOptions& options() const { return options_; }
  const std::vector<SequencerEvent>& events() const { return events_; }

 private:
  void record(SequencerEventType type, double t, double distance);
  void restartStallWatch(double t);
  bool carrotOn() const { return options_.carrotSpeed > 0.0; }
  /// Moves the carrot by carrotSpeed·(t − last tick) along the goals, passing those it reaches.
  void advanceCarrot(double t, const VectorX& q);

  SequencerOptions options_;
  std::vector<VectorX> goals_;
  std::vector<SequencerEvent> events_;
  SequencerStatus status_ = SequencerStatus::Tracking;
  int current_ = 0;
  int replans_ = 0;
  bool started_ = false;
  StallWatch stall_;          ///< on ‖q − g‖₂ to the current goal and the attractor command
  double holdSince_ = -1.0;   ///< [s] start of the current stay within goalTolerance, −1 if none
  VectorX carrot_;            ///< [rad] the carrot (sized by setGoals)
  double carrotTime_ = -1.0;  ///< [s] last carrot update, −1: placed at q on the next tick
  double carrotLimit_ = 0.0;  ///< [rad/s] limitCarrotSpeed's bound (reset by setGoals)
  std::vector<double> routeLeft_;  ///< [rad] per goal: ‖·‖∞ length of the route after it
};

}  // namespace cosmos
