// The servo step (fields/servo_step.hpp) on the PUMA 560: the same torque, bit for bit, as its
// stages wired by hand (each on a workspace of its own, the fields with their own M⁻¹ at q), at
// the coefficient rate and between coefficient ticks; its one robot Data at the measured state;
// one status per stage; no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "core/controller_khatib.hpp"
#include "field_test_world.hpp"
#include "fields/servo_step.hpp"

namespace cosmos {
namespace {

using test::FieldStep;
using test::FieldWorld;
using test::pumaReady;
using test::translation;

ControllerConfig pumaConfig(const Model& model, TaskType task = TaskType::Position) {
  ControllerConfig c;
  c.frame = model.frameIndex("flange");
  c.task = task;
  return c;
}

KhatibOptions attractor() {
  KhatibOptions o;
  o.attractor = true;
  return o;
}

/// The PUMA (the wrist primitives, which overlap by design, excluded) with a ball of 5 cm radius
/// `gap` below its forearm's sphere (5.5 cm) at pumaReady().
FieldWorld forearmBall(double gap = 0.04) {
  FieldWorld w(test::pumaSelfExclusions());
  const SE3 forearm = w.geometryPose("link3_collision_3", pumaReady());
  w.world.addObstacle("ball", Shape::sphere(0.05),
                      translation(forearm.p - Vector3::UnitZ() * (0.055 + 0.05 + gap)));
  return w;
}

/// A state near pumaReady() moving at a few tenths of rad/s: tick k of a smooth motion.
void stateAt(int k, VectorX& q, VectorX& v) {
  q = pumaReady();
  v.resize(6);
  for (int i = 0; i < 6; ++i) {
    q[i] += 0.02 * std::sin(0.1 * k + i);
    v[i] = 0.3 * std::cos(0.1 * k + i);
  }
}

TaskReference goalReference() {
  TaskReference r;
  r.p = Vector3(0.3, 0.4, 0.5);
  return r;
}

TEST(ServoStep, SameTorqueAsItsStagesWiredByHand) {
  const FieldWorld w = forearmBall();
  for (const FieldMapping mapping : {FieldMapping::Jacobian, FieldMapping::Decoupled}) {
    FieldOptions options;
    options.mapping = mapping;
    options.damping = true;
    // Coefficients at 250 Hz, the servo every 1 ms plant step: three ticks in four between them.
    const RateOptions rates{0.0, 250.0};
    const ServoModel model(w.model, w.world, options, 1e-3, rates);
    KhatibController law(w.model, pumaConfig(w.model), attractor());
    KhatibController reference(w.model, pumaConfig(w.model), attractor());
    VectorX q, v;
    stateAt(0, q, v);
    law.reset(q, v);
    reference.reset(q, v);
    ServoData data(model, law);
    FieldStep stages(w);
    RateSchedule schedule(1e-3, rates);
    VectorX tau(6);
    for (int k = 0; k < 12; ++k) {
      const double t = 1e-3 * k;
      stateAt(k, q, v);
      ASSERT_TRUE(data.schedule.servoDue(t));
      servoStep(model, data, q, v, goalReference(), t);
      const bool coefficients = schedule.coefficientsDue(t);
      EXPECT_EQ(data.coefficientTick, coefficients) << k;
      if (coefficients) reference.updateCoefficients(q, v);
      stages.run(options, q, v, t);
      reference.computeTorque(q, v, goalReference(), stages.fields.tau, tau);
      ASSERT_GT(data.fields.status.activePairs, 0);
      EXPECT_EQ(data.fields.status.activePairs, stages.fields.status.activePairs);
      // The same arithmetic on the same inputs: equal to the last bit.
      EXPECT_EQ(data.fields.tau, stages.fields.tau) << "tick " << k;
      EXPECT_EQ(data.tau, tau) << "tick " << k;
    }
  }
}

TEST(ServoStep, ItsRobotDataIsAtTheMeasuredState) {
  const FieldWorld w = forearmBall();
  const FieldOptions options;
  const ServoModel model(w.model, w.world, options, 1e-3, RateOptions{0.0, 250.0});
  KhatibController law(w.model, pumaConfig(w.model), attractor());
  VectorX q, v;
  stateAt(0, q, v);
  law.reset(q, v);
  ServoData data(model, law);
  Data expected(w.model);
  for (int k = 0; k < 4; ++k) {  // one coefficient tick, then three between
    stateAt(k, q, v);
    servoStep(model, data, q, v, goalReference(), 1e-3 * k);
    computeJointJacobians(w.model, expected, q);
    EXPECT_EQ(data.robot().J, expected.J) << k;
    EXPECT_EQ(data.robot().oMi.back().p, expected.oMi.back().p) << k;
  }
}

/// The PUMA whose joint torques saturate at 1 mN·m.
Model weakPuma() {
  Model m = FieldWorld().model;
  m.effortLimit.setConstant(1e-3);
  return m;
}

struct StatusCase {
  std::string name;
  double gap;     ///< ball to forearm [m]; < 0: overlapping
  double q5;      ///< wrist angle [rad]
  TaskType task;  ///< the law's task
  bool weak;      ///< effort limits of 1 mN·m
  bool nan;       ///< a NaN in the measured velocity
  ServoStatus expected;
};

class ServoStatusCases : public ::testing::TestWithParam<StatusCase> {};

TEST_P(ServoStatusCases, OneStatusPerStage) {
  const StatusCase& c = GetParam();
  FieldWorld w = forearmBall(c.gap);
  if (c.weak) w = FieldWorld(weakPuma(), std::move(w.world));
  const FieldOptions options;
  const ServoModel model(w.model, w.world, options, 1e-3);
  KhatibController law(w.model, pumaConfig(w.model, c.task), attractor());
  VectorX q = pumaReady(), v = VectorX::Zero(6);
  q[4] = c.q5;
  law.reset(q, v);
  ServoData data(model, law);
  if (c.nan) v[2] = std::numeric_limits<double>::quiet_NaN();
  const ServoStatus status = servoStep(model, data, q, v, goalReference(), 0.0);
  EXPECT_EQ(status, c.expected) << servoStatusName(status);
  EXPECT_TRUE(data.tau.allFinite());
  EXPECT_TRUE(data.applied.allFinite());
  for (int k = 0; k < 6; ++k) EXPECT_LE(std::abs(data.applied[k]), w.model.effortLimit[k]);
}

INSTANTIATE_TEST_SUITE_P(Stages, ServoStatusCases,
                         ::testing::Values(StatusCase{"ok", 0.04, 0.7, TaskType::Position, false,
                                                      false, ServoStatus::Ok},
                                           StatusCase{"wrist_singular", 0.04, 0.0, TaskType::Pose,
                                                      false, false, ServoStatus::Singular},
                                           StatusCase{"saturated", 0.04, 0.7, TaskType::Position,
                                                      true, false, ServoStatus::Saturated},
                                           StatusCase{"penetration", -0.01, 0.7, TaskType::Position,
                                                      false, false, ServoStatus::Penetration},
                                           StatusCase{"non_finite", 0.04, 0.7, TaskType::Position,
                                                      false, true, ServoStatus::NonFinite}),
                         [](const auto& info) { return info.param.name; });

TEST(ServoStep, AllocatesNothing) {
  const FieldWorld w = forearmBall();
  for (const FieldMapping mapping : {FieldMapping::Jacobian, FieldMapping::Decoupled}) {
    FieldOptions options;
    options.mapping = mapping;
    options.damping = true;
    ServoModel model(w.model, w.world, options, 1e-3, RateOptions{0.0, 250.0});
    model.proximityWithCoefficients = mapping == FieldMapping::Decoupled;
    KhatibController law(w.model, pumaConfig(w.model, TaskType::Pose), attractor());
    VectorX q, v;
    stateAt(0, q, v);
    law.reset(q, v);
    ServoData data(model, law);
    const TaskReference reference = goalReference();
    std::vector<VectorX> qs(8), vs(8);
    for (int k = 0; k < 8; ++k) stateAt(k, qs[k], vs[k]);
    EXPECT_EQ(test::allocationsDuring([&] {
                for (int k = 0; k < 8; ++k)
                  servoStep(model, data, qs[k], vs[k], reference, 1e-3 * k);
              }),
              0);
    EXPECT_GT(data.fields.status.activePairs, 0);
  }
}

}  // namespace
}  // namespace cosmos
