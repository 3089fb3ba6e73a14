// The goal driver of an episode: the reference at a servo tick from the goal sequence, the goal
// test, the goal-consistent field ranges of a new target, and the planner (khatib §6): when to
// plan, the plans and replans after a stall, and the intermediate goals the attractor follows.

#include "app/run/episode_state.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "collision/obstacle_motion.hpp"
#include "core/kinematics.hpp"
#include "planner/goal_sequencer.hpp"
#include "planner/ik.hpp"

namespace cosmos {

// The reference at time t (goal mode): the pose at the sequencer's target (the current
// intermediate goal's, or the carrot's), or the goal's once the target is the final goal; the
// null-space posture at that target.
void Episode::State::goalReference(double t) {
  const GoalSpec& g = currentGoal();
  const bool carrot = following && sequencer.options().carrotSpeed > 0.0;
  const bool waypoint = following && (!sequencer.finalGoalActive() ||
                                      (carrot && sequencer.target() != sequencer.currentGoal()));
  SE3 carrotPose;
  if (khatib != nullptr) khatib->setSpeedLimits(vMax, wMax);  // the world's, but for a carrot
  if (waypoint && carrot) {
    forwardKinematics(controlModel, targetData, sequencer.target());
    carrotPose = framePlacement(controlModel, targetData, frame);
    controller->setRestPosture(sequencer.target());
    // Velocity feed-forward through the attractor (khatib (20)): its command is
    // ẋ_d = (Kp/Kd)(x_ref − x), so x_ref = x_c + (Kd/Kp) ẋ_c gives ẋ_d = ẋ_c + (Kp/Kd)(x_c − x)
    // and the hand keeps up with the moving carrot instead of trailing it by (Kd/Kp) ẋ_c; the
    // same on the angular rows. ẋ_c, ω_c: the carrot pose's change since the last tick.
    // A carrot placed anew (a new plan starts it at the arm) has no velocity: no feed-forward
    // from a step longer than the carrot moves in dt.
    const SE3 now = carrotPose;
    const double dt = t - carrotTime;
    const double moved = (sequencer.target() - lastCarrotQ).cwiseAbs().maxCoeff();
    // The carrot moves no joint faster than kCarrotJointSpeedFraction of its velocity limit, nor
    // toward a joint limit faster than √(2 a s), a the carrot's deceleration and s the measured
    // joint's distance to that limit, or kCarrotLimitCreep: a goal on a limit (table_under_pick/
    // 0061's joint 3) was otherwise hit at 0.38 rad/s, the arm's joint ahead of the carrot's, and
    // the law diverged with the joint on its stop (a link 12 cm into the table) …
    const double a = sequencer.options().carrotDeceleration;
    for (int j = 0; j < controlModel.nv; ++j) {
      const double toward = sequencer.currentGoal()[j] - sequencer.target()[j];
      const double gap = toward > 0.0 ? controlModel.upperPosition[j] - q[j]
                                      : q[j] - controlModel.lowerPosition[j];
      carrotJointBound[j] =
          std::min(carrotJointSpeed[j],
                   std::max(kCarrotLimitCreep, std::sqrt(2.0 * a * std::max(gap, 0.0))));
    }
    // … all of them scaled by the effort gravity leaves, h = min_k (1 − |g_k(q)| / τ_max,k), as
    // h / kCarrotHeadroom (at least kCarrotSlowest) where h < kCarrotHeadroom (3 kg at the
    // Panda's hand over a table takes ≈ 80 of joint 2's 87 N·m; at full bounds the carrot's
    // accelerations saturated it: 39 of the 689 MBM runs touched, 8 went non-finite) …
    double headroom = 1.0;
    for (int j = 0; j < controlModel.nv; ++j) {
      const double effort = controlModel.effortLimit[j];
      if (effort > 0.0 && std::isfinite(effort))
        headroom = std::min(headroom, 1.0 - std::abs(controller->data().g[j]) / effort);
    }
    const double scale = std::clamp(headroom / kCarrotHeadroom, kCarrotSlowest, 1.0);
    carrotJointBound *= scale;
    double carrotLimit = sequencer.carrotSpeedWithin(carrotJointBound);
    if (carrotTime >= 0.0 && dt > 0.0 &&
        moved <= sequencer.options().carrotSpeed * dt * (1.0 + 1e-9)) {
      const TaskGains& k = controller->config().gains;
      const Vector3 velocity = (now.p - lastCarrot.p) / dt;
      carrotPose.p += k.Kd.cwiseQuotient(k.Kp).cwiseProduct(velocity);
      const Eigen::AngleAxisd turn(Matrix3(now.R * lastCarrot.R.transpose()));
      // … and its pose no faster than kCarrotHandSpeedFactor × (v_max, w_max) along its
      // direction (the khatib law; other laws' references move at v_max: × 1), at the joint speed
      // where it would move at those speeds.
      const double factor = (khatib != nullptr ? kCarrotHandSpeedFactor : 1.0) * scale;
      if (moved > 0.0) {
        const double linear = (now.p - lastCarrot.p).norm() / moved;  // [m/rad]
        const double angular = turn.angle() / moved;                  // [rad/rad]
        carrotLimit = std::min({carrotLimit, linear > 0.0 ? factor * vMax / linear : kInf,
                                angular > 0.0 ? factor * wMax / angular : kInf});
      }
      // khatib (20-21) then bounds the pull toward the carrot, not the carrot's own motion: V_max
      // and W_max above the carrot's speeds, so that ν < 1 only where the way back to the route
      // would be faster than V_max (W_max).
      if (khatib != nullptr)
        khatib->setSpeedLimits(vMax + velocity.norm(), wMax + turn.angle() / dt);
      // On the angular rows ω_d = −(K_o/K_a) e_o with e_o of nakanishi (72) ≈ −sin(θ/2) about
      // the axis of the rotation θ to the reference, half its angle: the lead that asks for ω_c
      // turns the pose by θ = 2 asin(‖(K_a/K_o) ω_c‖) (θ = (K_a/K_o) ω_c left the hand a steady
      // (K_a/K_o) ω_c behind the carrot, 0.15 rad at 0.75 rad/s, and the carrot waiting for it).
      const Vector3 lead = k.Ka.cwiseQuotient(k.Ko).cwiseProduct(turn.angle() * turn.axis()) / dt;
      if (lead.norm() > 0.0)
        carrotPose.R =
            Eigen::AngleAxisd(2.0 * std::asin(std::min(1.0, lead.norm())), lead.normalized()) *
            now.R;
    }
    sequencer.limitCarrotSpeed(carrotLimit);
    lastCarrot = now;
    lastCarrotQ = sequencer.target();
    carrotTime = t;
  }
  const SE3* pose = !waypoint ? nullptr
                    : carrot  ? &carrotPose
                              : &waypointPoses[static_cast<std::size_t>(sequencer.currentIndex())];
  const Vector3& target = pose != nullptr ? pose->p : g.position;
  if (law != "khatib" && pose == nullptr && g.attachObstacle >= 0) {
    // A goal moving with its obstacle: the minimum-jerk segment runs from the hand's offset to
    // the goal at the segment's start down to zero, carried by the goal, with its velocity and
    // acceleration fed forward.
    const double d = (segmentGoal - segmentStart).norm();
    reference =
        minimumJerk(segmentStart - segmentGoal, Vector3::Zero(), 1.875 * d / vMax, t - segmentTime);
    carryByAttachedGoal(g);
    return;
  }
  // A force goal's motion rows track the segment (khatib (19)), so that a stroke along a surface
  // stays on its line against friction; the attractor re-aims at the goal from wherever a
  // disturbance put the hand.
  if (law == "khatib" && !g.force) {
    reference = TaskReference{};
    reference.p = target;
  } else {
    const double d = (target - segmentStart).norm();
    reference = minimumJerk(segmentStart, target, 1.875 * d / vMax, t - segmentTime);
  }
  reference.orientation = pose != nullptr && g.orientation
                              ? Eigen::Quaterniond(pose->R)
                              : g.orientation.value_or(Eigen::Quaterniond::Identity());
}

// The active goal, when attached to an obstacle (worlds/SCHEMA.md "goals"), at its obstacle's
// pose at time t: X_WO(t) · offset, moving at v_O + ω × r with r from the obstacle's origin, and
// (constant v, ω: the turning motion) accelerating at ω × (ω × r); the other motions' own
// accelerations are not fed forward.
void Episode::State::placeAttachedGoal(double t, std::size_t k) {
  if (k >= goals.size()) return;
  GoalSpec& g = goals[k];
  if (g.attachObstacle < 0) return;
  const Obstacle& o = cmodel.obstacles[static_cast<std::size_t>(g.attachObstacle)];
  const SE3 X_WO = obstaclePoseAt(o.pose, o.motion, t);
  const SE3 X = X_WO * g.offset;
  g.position = X.p;
  if (g.orientation) g.orientation = Eigen::Quaterniond(X.R);
  const Vector3 w = obstacleAngularVelocityAt(o.motion, t);
  const Vector3 r = X.p - X_WO.p;
  goalVelocity = obstacleVelocityAt(o.motion, t) + w.cross(r);
  goalAcceleration = w.cross(w.cross(r));
  goalAngularVelocity = w;
}

// The reference (a relative offset from the goal) carried by the attached goal g: its pose,
// velocity and acceleration added, its orientation and angular velocity.
void Episode::State::carryByAttachedGoal(const GoalSpec& g) {
  reference.p += g.position;
  reference.pd += goalVelocity;
  reference.pdd += goalAcceleration;
  reference.orientation = g.orientation.value_or(Eigen::Quaterniond::Identity());
  reference.w = goalAngularVelocity;
}

// After the last goal: the hand keeps hold of a goal that moves with its obstacle (a grasp).
void Episode::State::holdLastGoal(double t) {
  if (goals.empty() || goals.back().attachObstacle < 0) return;
  placeAttachedGoal(t, goals.size() - 1);
  reference = TaskReference{};
  carryByAttachedGoal(goals.back());
}

// The goal test at a servo tick (worlds/SCHEMA.md "goals"); advances the active goal (and places
// an attached one at t, before and after).
void Episode::State::updateGoals(double t, const SE3& hand) {
  placeAttachedGoal(t, static_cast<std::size_t>(activeGoal));
  if (activeGoal >= static_cast<int>(goals.size())) return;
  const GoalSpec& g = goals[static_cast<std::size_t>(activeGoal)];
  // A force goal's motion axes in its task frame (the measured one once it is active).
  const Matrix3 S = !g.force                   ? Matrix3::Identity()
                    : forceActive == &*g.force ? forceFrame
                                               : g.force->frame;
  bool inside =
      g.joints.size() > 0
          ? (plant.q() - g.joints).cwiseAbs().maxCoeff() <= g.jointTolerance
          : (g.force ? (S * (hand.p - g.position)).cwiseProduct(Vector3::Ones() - g.force->axes)
                     : Vector3(hand.p - g.position))
                    .norm() <= g.tolerance;
  if (inside && g.joints.size() == 0 && g.orientation &&
      controller->config().task == TaskType::Pose) {
    inside = Eigen::Quaterniond(hand.R).angularDistance(*g.orientation) <= g.orientationTolerance;
  }
  if (!inside) {
    insideSince = -1.0;
    return;
  }
  if (insideSince < 0.0) insideSince = t;
  if (t - insideSince < g.dwell - 1e-12) return;
  goalTimes.push_back(insideSince);
  Event e;
  e.time = insideSince;
  e.type = EventType::GoalReached;
  e.goal = activeGoal;
  addEvent(e);
  ++activeGoal;
  insideSince = -1.0;
  goalStarted = false;
  placeAttachedGoal(t, static_cast<std::size_t>(activeGoal));
}

void Episode::State::addGoalEvent(double t, EventType type, double value) {
  Event e;
  e.time = t;
  e.type = type;
  e.goal = activeGoal;
  e.value = value;
  addEvent(e);
}

// The joint configuration the attractor is heading for: the current intermediate goal, or a
// joint-space goal; null for a task-space goal approached directly.
const VectorX* Episode::State::targetConfiguration() const {
  if (following) return &sequencer.currentGoal();
  const GoalSpec& g = currentGoal();
  return g.joints.size() > 0 ? &g.joints : nullptr;
}

// Goal-consistent ranges (fields addGoalRanges, addGoalJointRanges) at configuration c.
void Episode::State::addRangesAt(const VectorX& c, double t) {
  forwardKinematics(controlModel, targetData, c);
  computeProximity(cmodel, targetCdata, targetData, range, t);
  addGoalRanges(cmodel, targetCdata, fieldOptions, plannerSpec.goalRangeFraction, fieldData);
  addGoalJointRanges(controlModel, c, fieldOptions, plannerSpec.goalRangeFraction, fieldData);
}

// The configurations of the task-space goals for their goal-consistent ranges, each the IK
// solution (planner/ik.hpp) nearest the configuration of the goal before, free of collision when
// the world plans (a solution through a post would compress that post's barrier to nothing): the
// field's equilibrium near a surface is then the goal itself (a goal 9 cm above a table with ρ0 =
// 12 cm was held 4 cm off). Before the loop, since IK allocates.
void Episode::State::findGoalConfigurations(const VectorX& q0) {
  VectorX previous = q0;
  std::optional<JointSpacePlanner> contactCheck;  // built at the first task-space goal
  for (const GoalSpec& g : goals) {
    goalConfigurations.emplace_back();
    if (g.joints.size() > 0) {
      previous = g.joints;
      continue;
    }
    // A goal moving with its obstacle: a configuration at its start pose says nothing of the
    // pairs when it is reached.
    if (g.attachObstacle >= 0) continue;
    IkOptions ik;
    ik.orientation = controller->config().task == TaskType::Pose && g.orientation.has_value();
    const SE3 pose{g.orientation.value_or(Eigen::Quaterniond::Identity()).toRotationMatrix(),
                   g.position};
    if (planCollision && !contactCheck) contactCheck.emplace(contactChecker());
    const std::vector<VectorX> solutions =
        contactCheck ? validIkSolutions(*contactCheck, model, frame, pose, previous, ik, 0.0)
                     : ikSolutions(model, frame, pose, previous, ik);
    if (solutions.empty()) continue;
    goalConfigurations.back() = solutions.front();
    previous = solutions.front();
  }
}

// A new target (goal or intermediate goal) from time t: the null-space posture is its
// configuration (the world's rest posture for a task-space goal); the min-jerk segment starts
// at the hand; the field's ranges are made consistent with both ends of the way to it, the
// configuration now and the target's (a task-space goal's IK configuration), so that neither
// is held off by the field. Both ends at once: a range that grew back to ρ0 while a link sits
// inside it would be a step in force that a light wrist at 225 Hz cannot take.
void Episode::State::targetChanged(double t, const Vector3& handPosition) {
  segmentStart = handPosition;
  segmentGoal = currentGoal().position;
  segmentTime = t;
  const VectorX* target = targetConfiguration();
  controller->setRestPosture(target != nullptr ? *target : restPosture);
  clearGoalRanges(fieldData);
  const bool taskGoal = target == nullptr && !goalConfigurations.empty() &&
                        goalConfigurations[static_cast<std::size_t>(activeGoal)].size() > 0;
  if (taskGoal) target = &goalConfigurations[static_cast<std::size_t>(activeGoal)];
  if (target != nullptr && plannerSpec.goalRangeFraction > 0.0) {
    addRangesAt(q, t);
    addRangesAt(*target, t);
  }
  // A force goal's contact is intended: the hand's pairs with the solid obstacles lose their
  // FIRAS barrier (it would push the hand off the surface it is to press on); every other link
  // keeps its barrier, and the hand keeps those of the field-only obstacles.
  if (currentGoal().force) {
    const std::size_t nobstacles = cmodel.obstacles.size();
    for (std::size_t g = 0; g < cmodel.geometries.size(); ++g) {
      const int body = cmodel.geometries[g].body;
      if (body < handBegin || body >= handEnd) continue;
      for (std::size_t o = 0; o < nobstacles; ++o)
        if (solidObstacle[o] != 0) fieldData.pairRange[g * nobstacles + o] = 0.0;
    }
  }
  // An occupancy map is one obstacle for a whole room: its distance at a task-space goal (the
  // table under the hand) says nothing of the parts passed on the way (a pillar), which must
  // keep their full barrier. Waypoints, 0.15 rad apart, keep the compression local.
  if (taskGoal) {
    const std::size_t nobstacles = cmodel.obstacles.size();
    for (std::size_t o = 0; o < nobstacles; ++o) {
      if (cmodel.obstacles[o].shape.type != ShapeType::OccupancyMap) continue;
      for (std::size_t g = 0; g < cmodel.geometries.size(); ++g)
        fieldData.pairRange[g * nobstacles + o] = kInf;
    }
  }
}

// A planner checking contact only (clearance 0): what a start, goal or IK solution must keep
// clear of, the planner's own clearance being tried first and then given up, as plan() does.
JointSpacePlanner Episode::State::contactChecker() const {
  PlannerOptions o = plannerSpec.options;
  o.clearance = 0.0;
  return JointSpacePlanner(model, *planCollision, o);
}

// The joint-space goals of the current goal: itself, or the IK solutions of its pose free of
// contact at time t by `contactCheck` (contactChecker), nearest first (planner/ik.hpp
// validIkSolutions; position only for a position task or a goal without orientation).
std::vector<VectorX> Episode::State::jointGoals(JointSpacePlanner& contactCheck, double t) const {
  const GoalSpec& g = currentGoal();
  if (g.joints.size() > 0) return {g.joints};
  IkOptions ik;
  ik.orientation = controller->config().task == TaskType::Pose && g.orientation.has_value();
  ik.seed = plannerSeed;
  const SE3 pose{g.orientation.value_or(Eigen::Quaterniond::Identity()).toRotationMatrix(),
                 g.position};
  return validIkSolutions(contactCheck, model, frame, pose, q, ik, t);
}

// auto mode: is the straight joint-space segment to the (nearest) joint goal blocked?
bool Episode::State::straightRouteBlocked(double t) {
  JointSpacePlanner planner = contactChecker();
  const std::vector<VectorX> targets = jointGoals(planner, t);
  if (targets.empty()) return false;  // no IK solution: nothing to check, the field goes
  return !planner.checkMotion(q, targets.front(), t);
}

// Plans from the measured state at time t (obstacles where they are at t) and, on success,
// follows the plan's intermediate goals. When no route keeps the planning clearance (a start or
// goal closer than it to something, as where the field held the arm, or a narrow passage), it
// plans again at clearance 0.
void Episode::State::plan(double t, bool afterStall, const Vector3& handPosition) {
  PlanRecord record;
  record.time = t;
  record.goal = activeGoal;
  record.afterStall = afterStall;
  JointSpacePlanner contactCheck = contactChecker();
  const std::vector<VectorX> targets = jointGoals(contactCheck, t);
  PlanResult result;
  if (targets.empty()) {
    result.status = "no IK solution for the goal pose";
  } else {
    PlannerOptions o = plannerSpec.options;
    o.seed = plannerSeed + static_cast<std::uint32_t>(plans.size());
    for (;;) {
      JointSpacePlanner planner(model, *planCollision, o);
      result = planner.plan(q, targets, t);
      record.planningTime += result.totalTime;
      record.clearance = o.clearance;
      if (result.success || o.clearance == 0.0) break;
      o.clearance = 0.0;
    }
  }
  record.success = result.success;
  record.status = result.status;
  planningTime += record.planningTime;
  if (afterStall) ++goalReplans;
  if (!result.success) {
    plans.push_back(std::move(record));
    addGoalEvent(t, EventType::PlanFailed, plans.back().planningTime);
    if (following) {
      sequencer.reportReplanFailure(t);
    } else if (plannerSpec.waypointSpeed > 0.0 && currentGoal().joints.size() > 0) {
      // No route to a joint goal: the carrot slides along the straight joint-space segment
      // instead of the posture being pulled across the whole way at once (that asked 924 N·m
      // of the Panda's joint 2 at t = 0 in table_under_pick/0013); a stall on it plans again.
      sequencer.setGoals(intermediateGoals({q, currentGoal().joints}, plannerSpec.waypointStep), t);
      carrotTime = -1.0;
      lastCarrotQ = q;
      following = true;
      straight = true;
      targetChanged(t, handPosition);
    }
    return;
  }
  record.waypoints = intermediateGoals(result.path, plannerSpec.waypointStep);
  waypointPoses = goalPoses(model, frame, record.waypoints);
  for (const SE3& pose : waypointPoses) record.positions.push_back(pose.p);
  record.firstWaypoint = waypointCount;
  followedFirst = waypointCount;
  waypointCount += static_cast<int>(record.waypoints.size());
  sequencer.setGoals(record.waypoints, t);
  straight = false;
  carrotTime = -1.0;
  lastCarrotQ = q;  // sized here, where planning allocates anyway
  following = true;
  if (afterStall) ++replans;
  plans.push_back(std::move(record));
  addGoalEvent(t, afterStall ? EventType::Replan : EventType::Plan, plans.back().planningTime);
  targetChanged(t, handPosition);
}

// The start of goal `activeGoal` at time t: straight to it, or along a plan (planner.enabled
// always; auto when the straight joint-space route is blocked).
void Episode::State::startGoal(double t, const Vector3& handPosition) {
  goalStarted = true;
  following = false;
  straight = false;
  gaveUp = false;
  goalReplans = 0;
  directStall.restart(t);
  directStalled = false;
  SequencerOptions o;
  o.waypointTolerance = plannerSpec.waypointTolerance;
  o.carrotSpeed = plannerSpec.waypointSpeed;
  const GoalSpec& g = currentGoal();
  o.goalTolerance = g.joints.size() > 0 ? g.jointTolerance : o.goalTolerance;
  o.holdTime = g.dwell;
  o.stallTime = stall.time;
  o.minProgress = plannerSpec.stallProgress;       // stallCommand: on the joint speed [rad/s]
  o.maxReplans = std::numeric_limits<int>::max();  // counted here, per goal
  sequencer = GoalSequencer(o);
  targetChanged(t, handPosition);
  if (plannerSpec.mode == PlannerMode::Always ||
      (plannerSpec.mode == PlannerMode::Auto && straightRouteBlocked(t))) {
    plan(t, false, handPosition);
  }
}

// One servo tick of the goal sequence after the goal test: intermediate goals switched by
// tolerance, stalls detected (planner/ StallWatch: on the joint-space way to an intermediate
// goal, or on the hand's distance to a goal approached directly) and answered by a replan
// while the world allows one.
void Episode::State::sequenceGoals(double t, const SE3& hand) {
  if (!goalStarted) startGoal(t, hand.p);
  const double speed = controller->taskState().pd.norm();
  const bool replanAllowed =
      plannerSpec.mode != PlannerMode::Never && goalReplans < plannerSpec.maxReplans;
  if (following) {
    const int before = sequencer.currentIndex();
    // In joint space: the wrist may still be turning (null space) with the hand at rest.
    const SequencerStatus status = sequencer.update(t, q, v.norm());
    if (sequencer.currentIndex() != before) targetChanged(t, hand.p);
    if (status == SequencerStatus::ReplanNeeded && !gaveUp) {
      ++stalls;
      addGoalEvent(t, EventType::Stall, sequencer.events().back().distance);
      if (replanAllowed) {
        plan(t, true, hand.p);
      } else {
        gaveUp = true;
      }
    }
    return;
  }
  if (insideSince >= 0.0 || directStalled) return;  // holding at the goal, or stalled
  const double distance = (hand.p - currentGoal().position).norm();
  if (directStall.update(t, distance, speed, stall)) {
    directStalled = true;
    ++stalls;
    addGoalEvent(t, EventType::Stall, distance);
    if (replanAllowed) plan(t, true, hand.p);
  }
}

}  // namespace cosmos
