#include "app/run/tracking.hpp"

#include <cmath>

#include "core/kinematics.hpp"
#include "core/task.hpp"
#include "fields/servo_step.hpp"

namespace cosmos {

TrackingResult trackTrajectory(Plant& plant, Controller& controller, const Trajectory& trajectory,
                               const RateOptions& rates) {
  const Model& model = plant.model();
  const double dt = plant.options().dt;
  // The servo step without collision: no geometry, no obstacles, no joint-limit field. The plant
  // saturates (and counts) what the step commands, as nakanishi §6 reports it.
  const CollisionModel noGeometry;
  FieldOptions noFields;
  noFields.jointLimits = false;
  ServoModel servo(controller.model(), noGeometry, noFields, dt, rates);
  servo.limitEffort = false;
  VectorX q(model.nq), v(model.nv);
  plant.measure(q, v);
  controller.reset(q, v);
  ServoData step(servo, controller);
  const bool orientation = controller.config().task == TaskType::Pose;
  TrackingResult r;
  double sumP = 0.0, sumO = 0.0;
  long samples = 0;
  const long steps = std::lround(trajectory.duration() / dt);
  const double t0 = plant.time();
  // Noisy or delayed sensors: the error is the true hand's, from the plant's state.
  const PlantOptions& po = plant.options();
  const bool exactSensors = po.noiseQ == 0.0 && po.noiseV == 0.0 && po.delaySteps == 0;
  Data truth(model);
  const int frame = controller.config().frame;
  TaskState hand;
  for (long k = 0; k < steps; ++k) {
    const double t = plant.time() - t0;
    const TaskReference reference = trajectory.at(t);
    if (step.schedule.servoDue(t)) {
      plant.measure(q, v);
      const ServoStatus status = servoStep(servo, step, q, v, reference, t);
      if (status == ServoStatus::NonFinite) r.diverged = true;
      if (step.controlStatus == ControlStatus::Singular) ++r.singularTicks;
      // The error is sampled at the servo: with exact sensors from the controller's measurement
      // of the hand, else from the true state.
      if (!exactSensors) {
        forwardKinematics(model, truth, plant.q(), plant.v());
        hand = measureTask(model, truth, frame);
      }
      const TaskState& x = exactSensors ? controller.taskState() : hand;
      const double e = (reference.p - x.p).norm();
      sumP += e * e;
      r.maxPosition = std::max(r.maxPosition, e);
      if (orientation) sumO += quaternionError(reference.orientation, x.orientation).squaredNorm();
      ++samples;
    }
    if (plant.step(step.applied) != StepStatus::Ok) {
      r.diverged = true;
      break;
    }
    r.peakTorque = std::max(r.peakTorque, plant.appliedTorque().cwiseAbs().maxCoeff());
  }
  r.saturations = plant.saturations();
  if (samples > 0) {
    r.rmsPosition = std::sqrt(sumP / samples);
    r.rmsOrientation = std::sqrt(sumO / samples);
  }
  return r;
}

}  // namespace cosmos
