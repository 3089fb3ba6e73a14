// The evaluation of an episode on the plant's true state: contacts, clearance and per-body
// distances of the proximities, the held tasks' deviations, the floating base's wrench and
// momentum drift, and the result with its success criteria (worlds/SCHEMA.md "success").

#include "app/run/episode_state.hpp"

#include <algorithm>
#include <cmath>

#include "app/output/format.hpp"
#include "core/floating_base.hpp"
#include "core/kinematics.hpp"

namespace cosmos {

// Contacts, clearance and per-body distances of the true state's proximities: the obstacle
// (and self) pairs of `c`, the self pairs of `self` when they are kept apart.
void Episode::State::evaluateProximities(double t, const CollisionData& c,
                                         const CollisionData* self) {
  std::fill(bodyDistance.begin(), bodyDistance.end(), kInf);
  const Proximity* firstContact = nullptr;
  for (const CollisionData* set : {&c, self}) {
    if (set == nullptr) continue;
    for (int k = 0; k < set->count; ++k) {
      const Proximity& p = set->proximities[static_cast<std::size_t>(k)];
      bodyDistance[static_cast<std::size_t>(p.body)] =
          std::min(bodyDistance[static_cast<std::size_t>(p.body)], p.distance);
      if (intendedContact(p)) continue;
      if (p.obstacle < 0) {
        const int other = cmodel.geometries[static_cast<std::size_t>(p.otherGeometry)].body;
        bodyDistance[static_cast<std::size_t>(other)] =
            std::min(bodyDistance[static_cast<std::size_t>(other)], p.distance);
        selfDistance = std::min(selfDistance, p.distance);
      } else if (p.distance < clearance.distance) {
        clearance.distance = p.distance;
        clearance.geometry = p.geometry;
        clearance.obstacle = p.obstacle;
        clearance.time = t;
      }
      if (p.distance <= 0.0 && firstContact == nullptr) firstContact = &p;
    }
  }
  if (firstContact != nullptr && !inContact) {
    ++collisions;
    Event e;
    e.time = t;
    e.type = EventType::Collision;
    e.body = firstContact->body;
    e.obstacle = firstContact->obstacle;
    if (firstContact->otherGeometry >= 0) {
      e.otherBody = cmodel.geometries[static_cast<std::size_t>(firstContact->otherGeometry)].body;
    }
    e.value = firstContact->distance;
    addEvent(e);
  }
  inContact = firstContact != nullptr;
}

// The held tasks' deviations on the true state (truthData at plant.q()).
void Episode::State::trackHeldTasks() {
  for (std::size_t k = 0; k < heldTasks.size(); ++k) {
    const TaskReference& held =
        multiPoint->references()[static_cast<std::size_t>(heldTaskIndex[k])];
    const SE3 X = framePlacement(model, truthData, heldTaskFrame[k]);
    HeldTaskError& e = heldTasks[k];
    if (heldTaskType[k] != TaskType::Orientation)
      e.position = std::max(e.position, (X.p - held.p).norm());
    if (heldTaskType[k] != TaskType::Position)
      e.orientation =
          std::max(e.orientation, Eigen::Quaterniond(X.R).angularDistance(held.orientation));
  }
}

// The applied base wrench a[0..5] and the momentum at the state after the step.
void Episode::State::trackBase(const VectorX& a) {
  maxBaseWrench = std::max(maxBaseWrench, a.head<6>().cwiseAbs().maxCoeff());
  forwardKinematics(model, momentumData, plant.q(), plant.v());
  const Force drift = spatialMomentum(model, momentumData) - momentum0;
  linearMomentumDrift = std::max(linearMomentumDrift, drift.head<3>().norm());
  angularMomentumDrift = std::max(angularMomentumDrift, drift.tail<3>().norm());
}

EpisodeResult Episode::result() const {
  const State& s = *s_;
  const WorldSpec& w = world_;
  EpisodeResult r;
  r.world = w.name;
  r.file = w.file;
  r.controller = s.law;
  r.seed = w.simulation.seed;
  r.expectFailure = w.success.expectFailure;
  r.goals = static_cast<int>(w.goals.size());
  r.reached = static_cast<int>(s.goalTimes.size());
  r.goalTimes = s.goalTimes;
  r.timeToGoal = r.goals > 0 && r.reached == r.goals ? s.goalTimes.back() : -1.0;
  r.collisions = s.collisions;
  r.clearanceRange = s.range;
  r.minClearance = s.clearance.distance;
  if (s.clearance.geometry >= 0) {
    r.clearanceLink = s.cmodel.geometries[static_cast<std::size_t>(s.clearance.geometry)].link;
    r.clearanceObstacle = s.cmodel.obstacles[static_cast<std::size_t>(s.clearance.obstacle)].name;
    r.clearanceTime = s.clearance.time;
  }
  r.minSelfDistance = s.selfDistance;
  r.selfRange = s.selfRange;
  r.peakTorque = s.peakTorque;
  r.baseMode = w.robot.baseMode;
  r.maxBaseWrench = s.maxBaseWrench;
  r.linearMomentumDrift = s.linearMomentumDrift;
  r.angularMomentumDrift = s.angularMomentumDrift;
  r.heldTasks = s.heldTasks;
  r.constrained = !w.constraints.empty();
  r.maxConstraintViolation = s.maxViolation;
  r.passive = !w.robot.passive.joints.empty();
  r.maxPassiveTorque = s.plant.maxPassiveCommand();
  if (s.peakJoint >= 0) r.peakTorqueJoint = s.model.jointName[s.model.bodyOfDof[s.peakJoint]];
  r.saturations = s.plant.saturations();
  r.jointStops = s.plant.limitStops();
  r.servoStatusTicks = s.servoStatusTicks;
  r.stalls = s.stalls;
  r.plans = s.plans;
  r.replans = s.replans;
  r.planningTime = s.planningTime;
  r.maxTrackingError = s.maxTrackingError;
  r.rmsTrackingError =
      s.trackingSamples > 0 ? std::sqrt(s.sumSquaredError / s.trackingSamples) : 0.0;
  r.forceGoals = s.forceGoals;
  r.forceRmsError = s.forceSamples > 0 ? std::sqrt(s.forceSquaredError / s.forceSamples) : 0.0;
  r.contactLost = s.contactLost;
  r.diverged = s.diverged || s.nonFiniteTicks > 0;
  r.simTime = s.plant.time();
  r.wallTime = s.wallTime;
  r.realTimeFactor = s.wallTime > 0.0 ? r.simTime / s.wallTime : 0.0;
  r.events = s.events;
  r.eventsDropped = s.eventsDropped;
  r.recording = s.recording;

  // The success criteria of worlds/SCHEMA.md "success".
  const SuccessSpec& c = w.success;
  if (r.diverged) r.failures.push_back("the simulation produced a non-finite value");
  if (c.reachGoals && r.goals > 0) {
    const double within = c.within.value_or(w.simulation.duration);
    if (r.reached < r.goals) {
      r.failures.push_back("goal " + std::to_string(r.reached + 1) + " of " +
                           std::to_string(r.goals) + " not reached");
    } else if (r.timeToGoal > within + 1e-9) {
      r.failures.push_back("last goal reached at " + fixed(r.timeToGoal, 3) + " s, after " +
                           fixed(within, 3) + " s");
    }
  }
  if (c.noCollision && r.collisions > 0) {
    r.failures.push_back(std::to_string(r.collisions) + " collision" +
                         (r.collisions > 1 ? "s" : ""));
  }
  if (c.minClearance && r.minClearance < *c.minClearance) {
    r.failures.push_back("clearance " + fixed(r.minClearance, 4) + " m < " +
                         fixed(*c.minClearance, 4) + " m (" + r.clearanceLink + " to " +
                         r.clearanceObstacle + " at " + fixed(r.clearanceTime, 3) + " s)");
  }
  if (c.noSaturation && r.saturations > 0) {
    r.failures.push_back(std::to_string(r.saturations) + " saturated joint-ticks");
  }
  if (c.maxTrackingError && r.maxTrackingError > *c.maxTrackingError) {
    r.failures.push_back("tracking error " + fixed(r.maxTrackingError, 4) + " m > " +
                         fixed(*c.maxTrackingError, 4) + " m");
  }
  if (c.rmsTrackingError && r.rmsTrackingError > *c.rmsTrackingError) {
    r.failures.push_back("RMS tracking error " + fixed(r.rmsTrackingError, 4) + " m > " +
                         fixed(*c.rmsTrackingError, 4) + " m");
  }
  if (c.maxForceRmsError && r.forceRmsError > *c.maxForceRmsError) {
    r.failures.push_back("force RMS error " + fixed(r.forceRmsError, 3) + " N > " +
                         fixed(*c.maxForceRmsError, 3) + " N");
  }
  r.success = r.failures.empty();
  return r;
}

}  // namespace cosmos
