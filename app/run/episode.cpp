// The loop of an episode (episode.hpp): one plant step at a time, a servo tick when it is due (the
// goal driver, the servo step, the evaluation, the recorder), the plant step, the sensors and the
// saturation events after it; the public Episode around the private State, and runEpisode.

#include "app/run/episode.hpp"

#include "app/run/episode_state.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "core/kinematics.hpp"
#include "fields/servo_step.hpp"

namespace cosmos {

// One servo tick: the goal driver sets the reference (and, on a new target, the posture and the
// field ranges), the servo step computes the torque (fields/servo_step.hpp), the evaluation
// reads the proximities of the true state.
void Episode::State::servoTick(double t) {
  plant.measure(q, v);
  const SE3 hand = framePlacement(model, truthData, frame);
  const bool goalMode = !trajectory.has_value();
  if (goalMode) {
    updateGoals(t, hand);
    if (activeGoal < static_cast<int>(goals.size())) {
      sequenceGoals(t, hand);
      goalReference(t);
    } else {
      holdLastGoal(t);
    }
  } else {
    reference = trajectory->at(t);
  }
  if (forceGoals) updateForce(t, goalMode);
  const ServoStatus status = servoStep(servoModel, servo, q, v, reference, t);
  ++servoStatusTicks[static_cast<std::size_t>(status)];
  if (multiPoint != nullptr) trackHeldTasks();
  if (status == ServoStatus::NonFinite) ++nonFiniteTicks;

  // Evaluation on the true state, with the proximity set: contacts, clearance, self distance.
  // Without sensor noise the step's proximities are the true state's (the plant's kinematics
  // are the controller model's, core/model_error.hpp).
  if (servo.proximityTick) {
    CollisionData& obstacles = separateTruth ? truthCdata : servo.collision;
    CollisionData& self = separateTruth ? truthSelfData : selfData;
    if (separateTruth) computeProximity(cmodel, obstacles, truthData, range, t);
    if (separateSelf) computeProximity(selfModel, self, truthData, selfRange, t);
    evaluateProximities(t, obstacles, separateSelf ? &self : nullptr);
  }

  if (!goalMode) {
    const double error = (reference.p - hand.p).norm();
    maxTrackingError = std::max(maxTrackingError, error);
    sumSquaredError += error * error;
    ++trackingSamples;
  }
  if (record && (recording.period <= 0.0 || t >= nextRecord - 1e-9)) {
    recordSample(t, hand);
    nextRecord += recording.period;
  }
  if (goalMode && stopAtGoal && activeGoal >= static_cast<int>(goals.size())) finished = true;
}

bool Episode::State::step() {
  if (finished) return false;
  if (steps >= totalSteps) {
    finished = true;
    return false;
  }
  const double t = plant.time();
  const bool servoDue = servo.schedule.servoDue(t);
  const bool contactTick = !contacts.empty() || !sensors.empty();
  // The true state's kinematics, once for the contacts and the servo tick's evaluation.
  if (servoDue || contactTick) forwardKinematics(model, truthData, plant.q());
  if (contactTick) updateContacts(t);
  if (servoDue) {
    servoTick(t);
    if (finished) return false;
  }
  if (plant.step(servo.tau) != StepStatus::Ok) {
    diverged = true;
    Event e;
    e.time = t;
    e.type = EventType::NonFinite;
    addEvent(e);
    finished = true;
    return false;
  }
  ++steps;
  if (stepOutputsPending) recordStepOutputs();
  const std::span<const ContactPoint> touching(contacts.data(),
                                               static_cast<std::size_t>(contactCount));
  for (std::size_t k = 0; k < sensors.size(); ++k) sensors[k].update(touching, sensorOrigins[k]);
  if (plant.constraintViolation().size() > 0) {
    maxViolation = std::max(maxViolation, plant.constraintViolation().cwiseAbs().maxCoeff());
  }
  const VectorX& a = plant.appliedTorque();
  for (int k = 0; k < model.nv; ++k) {
    const double m = std::abs(a[k]);
    if (m > peakTorque) {
      peakTorque = m;
      peakJoint = k;
    }
  }
  if (model.hasFloatingBase()) trackBase(a);
  for (int k = 0; k < model.nv; ++k) {
    // The servo step's saturation (ServoData::applied), held until the next servo tick.
    const bool saturated = servo.applied[k] != servo.tau[k];
    if (saturated && !saturatedLast[static_cast<std::size_t>(k)]) {
      Event e;
      e.time = t;
      e.type = EventType::Saturation;
      e.joint = k;
      e.value = servo.tau[k];
      addEvent(e);
    }
    saturatedLast[static_cast<std::size_t>(k)] = saturated ? 1 : 0;
  }
  return true;
}

Episode::Episode(WorldSpec world, const EpisodeOptions& options)
    : world_(std::move(world)), s_(std::make_unique<State>(world_, options)) {
  s_->goalTimes.reserve(world_.goals.size());
}

Episode::~Episode() = default;

bool Episode::step() { return s_->step(); }

double Episode::time() const { return s_->plant.time(); }

const Model& Episode::model() const { return s_->model; }

const CollisionModel& Episode::collisionModel() const { return s_->cmodel; }

EpisodeResult Episode::run() {
  const auto start = std::chrono::steady_clock::now();
  while (s_->step()) {
  }
  s_->wallTime += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result();
}

EpisodeResult runEpisode(const WorldSpec& world, std::uint64_t seed,
                         const EpisodeOptions& options) {
  Episode episode(instantiateWorld(world, seed), options);
  return episode.run();
}

}  // namespace cosmos
