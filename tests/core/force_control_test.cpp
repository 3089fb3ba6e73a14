// The khatib law's force rows closed around a force/torque sensor (khatib (17-19), Fig. 2) on a
// plant with compliant contact (core/contact.hpp): the Panda's hand pressing on a floor holds the
// commanded force, and the force gain K_f divides a model error's force error by 1 + K_f.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "allocation_counter.hpp"
#include "core/controller_khatib.hpp"
#include "core/kinematics.hpp"
#include "core/simulator.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

struct Press {
  Vector3 sensed = Vector3::Zero();  ///< F_s at the end [N]
  double drift = 0.0;                ///< |Δx, Δy| of the hand over the run [m]
  long allocations = 0;              ///< heap allocations of the last servo-and-plant tick
};

// The Panda, hand down, on a floor just under its flange (contact point: the flange origin),
// pushing with F_d = −10 N along z for 3 s under a position task with z force-controlled. The
// plant carries `payload` [kg] at the hand that the controller's model does not know.
Press press(double gain, double payload) {
  const Model control = test::loadRobot("panda.urdf");
  Model truth = control;
  const int frame = control.frameIndex("panda_link8");
  const int body = control.frames[frame].body;
  truth.appendInertia(body, Inertia::fromMassComInertia(payload, control.frames[frame].placement.p,
                                                        Matrix3::Zero()));
  VectorX q0(7);
  q0 << 0.0, -0.3, 0.0, -2.2, 0.0, 1.9, 0.785;
  Data data(truth);
  forwardKinematics(truth, data, q0);
  const Vector3 hand = framePlacement(truth, data, frame).p;

  std::vector<ContactPoint> contact(1);
  contact[0].body = body;
  contact[0].point = control.frames[frame].placement.p;
  contact[0].surfacePoint = hand;  // touching at the start
  contact[0].normal = Vector3::UnitZ();
  contact[0].material.friction = 0.5;
  Plant plant(truth, PlantOptions{});
  plant.setContacts(contact);
  plant.reset(q0, VectorX::Zero(7));
  ForceTorqueSensor sensor(truth, frame, 0.0, 0.0, 1e-3, 1);

  ControllerConfig config;
  config.frame = frame;
  config.task = TaskType::Position;
  KhatibOptions options;
  options.nullSpaceGravity = true;  // the posture holds against gravity: no self-motion sag
  KhatibController controller(control, config, options);
  controller.reset(q0, VectorX::Zero(7));
  TaskVector selection(3), target(3), sensed(3);
  selection << 1, 1, 0;
  target << 0, 0, -10;
  controller.setForceTask(selection, Matrix3::Identity(), gain, 200.0);
  TaskReference reference;
  reference.p = hand;
  VectorX tau(7);
  Press result;
  auto tick = [&] {
    controller.updateCoefficients(plant.q(), plant.v());
    sensed = sensor.wrench().head<3>();
    controller.setForce(target, sensed);
    controller.computeTorque(plant.q(), plant.v(), reference, {}, tau);
    forwardKinematics(truth, data, plant.q());
    const Vector3 origin = framePlacement(truth, data, frame).p;
    EXPECT_EQ(plant.step(tau), StepStatus::Ok);
    sensor.update(contact, origin);
  };
  for (int k = 0; k < 2999; ++k) tick();
  result.allocations = test::allocationsDuring(tick);
  result.sensed = sensor.wrench().head<3>();
  forwardKinematics(truth, data, plant.q());
  result.drift = (framePlacement(truth, data, frame).p - hand).head<2>().norm();
  return result;
}

TEST(KhatibForce, PressHoldsTheCommandedForceAndTheGainDividesAModelError) {
  // Exact model: F_s = F_d (tolerance: the slow settling of the posture in the null space under
  // the contact's friction, measured 0.015 N after 3 s).
  const Press exact = press(1.0, 0.0);
  EXPECT_NEAR(exact.sensed.z(), -10.0, 0.05);
  EXPECT_LT(exact.drift, 1e-3);  // the motion rows hold x, y against friction [m]
  EXPECT_EQ(exact.allocations, 0);
  // 0.5 kg unknown to the controller: open loop it adds about its weight, 4.9 N, to the pressing
  // force (the motion rows' decoupling term Λ Ω Λ⁻¹ (F_a − F_s) sees the unmodelled force too
  // and takes a part of it; 15 % allowance); K_f = 4 leaves a fifth of the open-loop error (10 %
  // allowance).
  const Press open = press(0.0, 0.5);
  const Press closed = press(4.0, 0.5);
  const double openError = open.sensed.z() + 10.0, closedError = closed.sensed.z() + 10.0;
  EXPECT_NEAR(openError, -0.5 * 9.81, 0.15 * 4.9);
  EXPECT_NEAR(closedError, openError / 5.0, 0.1 * std::abs(openError) / 5.0);
}

}  // namespace
}  // namespace cosmos
