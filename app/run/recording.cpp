// The record of an episode (recording.hpp): event names, the bounded event list, and the samples
// of the true state, the reference and the active field pairs at a servo tick.

#include "app/run/episode_state.hpp"

#include <limits>

namespace cosmos {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

const char* eventTypeName(EventType type) {
  switch (type) {
    case EventType::GoalReached:
      return "goal_reached";
    case EventType::Collision:
      return "collision";
    case EventType::Saturation:
      return "saturation";
    case EventType::Stall:
      return "stall";
    case EventType::NonFinite:
      return "non_finite";
    case EventType::Plan:
      return "plan";
    case EventType::Replan:
      return "replan";
    case EventType::PlanFailed:
      return "plan_failed";
  }
  return "?";
}

void Episode::State::addEvent(const Event& e) {
  if (events.size() < events.capacity()) {
    events.push_back(e);
  } else {
    ++eventsDropped;
  }
}

void Episode::State::recordSample(double t, const SE3& hand) {
  Recording& r = recording;
  r.t.push_back(t);
  const VectorX& qt = plant.q();
  const VectorX& vt = plant.v();
  for (int k = 0; k < model.nq; ++k) r.q.push_back(qt[k]);
  for (int k = 0; k < model.nv; ++k) r.v.push_back(vt[k]);
  for (int k = 0; k < model.nv; ++k) r.tau.push_back(servo.applied[k]);
  const Eigen::Quaterniond o(hand.R);
  for (const double x : {hand.p.x(), hand.p.y(), hand.p.z(), o.w(), o.x(), o.y(), o.z()}) {
    r.hand.push_back(x);
  }
  for (int k = 0; k < 3; ++k) r.reference.push_back(reference.p[k]);
  const bool goalActive = !trajectory && activeGoal < static_cast<int>(goals.size());
  r.goal.push_back(goalActive ? activeGoal : -1);
  r.waypoint.push_back(
      goalActive && following && !straight ? followedFirst + sequencer.currentIndex() : -1);
  for (const double d : bodyDistance) r.bodyDistance.push_back(d);
  for (const ForceTorqueSensor& sensor : sensors)
    for (int k = 0; k < 6; ++k) r.wrench.push_back(sensor.wrench()[k]);
  for (int k = 0; k < 3; ++k) r.forceTarget.push_back(forceTarget[k]);
  for (int k = 0; k < fieldData.status.activePairs; ++k) {
    const PairField& f = fieldData.forces[static_cast<std::size_t>(k)];
    RecordedPair p;
    p.body = f.body;
    p.obstacle = f.obstacle;
    p.otherBody = f.otherBody;
    p.distance = f.distance;
    p.pointOnLink = f.point;
    p.pointOnOther =
        servo.collision.proximities[static_cast<std::size_t>(f.proximity)].pointOnOther;
    p.force = f.force;
    r.pairs.push_back(p);
  }
  r.pairBegin.push_back(static_cast<int>(r.pairs.size()));
  if (r.contact) r.contactBegin.push_back(static_cast<int>(r.contacts.size()));
  for (int k = 0; k < r.constraintRows; ++k) r.constraintForce.push_back(kNaN);
  stepOutputsPending = true;
}

// After the plant step that follows a sample: its contacts (those pushing) and λ, both at the
// sample's state (the state the step started from).
void Episode::State::recordStepOutputs() {
  Recording& r = recording;
  stepOutputsPending = false;
  if (r.contact) {
    for (int k = 0; k < contactCount; ++k) {
      const ContactPoint& c = contacts[static_cast<std::size_t>(k)];
      if (!(c.depth > 0.0)) continue;
      const int o = contactData->proximities[static_cast<std::size_t>(k)].obstacle;
      r.contacts.push_back(
          {c.body, contactObstacle[static_cast<std::size_t>(o)], c.position, c.force});
    }
    r.contactBegin.back() = static_cast<int>(r.contacts.size());
  }
  const VectorX& lambda = plant.constraintForces();
  const std::size_t at = r.constraintForce.size() - static_cast<std::size_t>(r.constraintRows);
  for (int k = 0; k < r.constraintRows; ++k) r.constraintForce[at + k] = lambda[k];
}

}  // namespace cosmos
