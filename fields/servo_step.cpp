// The servo step (servo_step.hpp): coefficients when due, proximity and fields on the controller's
// workspace at the measured state, the law with the field torques, saturation, one status.
#include "fields/servo_step.hpp"

#include <algorithm>
#include <cmath>

#include "fields/barrier_yield.hpp"

namespace cosmos {

const char* servoStatusName(ServoStatus status) {
  switch (status) {
    case ServoStatus::Ok:
      return "ok";
    case ServoStatus::Singular:
      return "singular";
    case ServoStatus::Saturated:
      return "saturated";
    case ServoStatus::Penetration:
      return "penetration";
    case ServoStatus::NonFinite:
      return "non_finite";
  }
  return "?";
}

ServoModel::ServoModel(const Model& robot, const CollisionModel& world, const FieldOptions& options,
                       double step, const RateOptions& rateOptions)
    : model(robot),
      collision(world),
      fields(options),
      dt(step),
      rates(rateOptions),
      range(proximityRange(options)) {}

ServoData::ServoData(const ServoModel& model, Controller& law)
    : controller(law),
      collision(model.collision),
      fields(model.model, model.collision),
      schedule(model.dt, model.rates),
      tau(VectorX::Zero(model.model.nv)),
      applied(VectorX::Zero(model.model.nv)) {}

ServoStatus servoStep(const ServoModel& model, ServoData& data, const VectorX& q, const VectorX& v,
                      const TaskReference& reference, double t) {
  Controller& controller = data.controller;
  // A constraint made or released at t changes the law's coefficients: they are updated now.
  const bool contactChanged = controller.activateConstraints(t);
  data.coefficientTick = data.schedule.coefficientsDue(t) || contactChanged;
  data.proximityTick = !model.proximityWithCoefficients || data.coefficientTick;
  if (data.coefficientTick) controller.updateCoefficients(q, v);
  if (data.proximityTick) {
    const Data& robot = controller.computeKinematics(q, v);  // no-op after the coefficient pass
    computeProximity(model.collision, data.collision, robot, model.range, t);
    // M⁻¹(q) of this tick's coefficient pass; otherwise computeFields computes it at q.
    const MatrixX* Minv = data.coefficientTick ? &robot.Minv : nullptr;
    data.fieldResult = computeFields(model.model, robot, model.collision, data.collision,
                                     model.fields, data.fields, q, v, Minv);
  }
  // The law's torque alone, limited where it would push a link through a barrier
  // (barrier_yield.hpp, with the M⁻¹ the fields used), then the fields' torques. g: the last
  // coefficient pass's.
  data.controlStatus = controller.computeTorque(q, v, reference, data.noTorque, data.tau);
  data.yieldedPairs = yieldToBarriers(model.fields, data.fields, controller.data().g, data.tau);
  controller.addExtraTorque(data.fields.tau, data.tau);  // the multi-point law: through N

  data.saturatedJoints = 0;
  for (int k = 0; k < model.model.nv; ++k) {
    const double limit = model.model.effortLimit[k];
    const bool saturated = model.limitEffort && std::abs(data.tau[k]) > limit;
    data.applied[k] = saturated ? std::clamp(data.tau[k], -limit, limit) : data.tau[k];
    data.saturatedJoints += saturated ? 1 : 0;
  }

  if (data.fieldResult == FieldResult::NonFinite || data.controlStatus == ControlStatus::NonFinite)
    return ServoStatus::NonFinite;
  if (data.fieldResult == FieldResult::Penetration) return ServoStatus::Penetration;
  if (data.saturatedJoints > 0) return ServoStatus::Saturated;
  if (data.controlStatus == ControlStatus::Singular) return ServoStatus::Singular;
  return ServoStatus::Ok;
}

}  // namespace cosmos
