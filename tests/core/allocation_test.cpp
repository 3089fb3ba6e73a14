// The servo-rate functions touch no heap: every allocation is counted while a flag is set.
#include <gtest/gtest.h>

#include <cstdlib>
#include <functional>
#include <vector>

#include "allocation_counter.hpp"
#include "core/aba.hpp"
#include "core/controller_factory.hpp"
#include "core/crba.hpp"
#include "core/energy.hpp"
#include "core/jacobian.hpp"
#include "core/kinematics.hpp"
#include "core/minverse.hpp"
#include "core/operational_space.hpp"
#include "core/rnea.hpp"
#include "core/simulator.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {
using test::allocationsDuring;

class NoAllocation : public ::testing::TestWithParam<std::string> {};

TEST_P(NoAllocation, ServoRateFunctions) {
  const Model model = test::loadRobot(GetParam());
  Data data(model);
  const int frame = static_cast<int>(model.frames.size()) - 1;
  OperationalSpace pose(model, frame, TaskType::Pose);
  OperationalSpace position(model, frame, TaskType::Position);
  Matrix6X J(6, model.nv);
  std::mt19937 rng(5);
  const VectorX q = test::randomConfiguration(model, rng);
  const VectorX v = test::randomVector(model.nv, rng);
  const VectorX a = test::randomVector(model.nv, rng);
  VectorX qNext(model.nq);
  // Sanity: the counter sees an allocation.
  volatile int n = 8;
  EXPECT_GE(allocationsDuring([&] { VectorX x = VectorX::Zero(n); }), 1);
  EXPECT_GE(allocationsDuring([&] { std::vector<int> x(n); }), 1);
  const std::vector<std::pair<std::string, std::function<void()>>> calls = {
      {"forwardKinematics(q)", [&] { forwardKinematics(model, data, q); }},
      {"forwardKinematics(q, v)", [&] { forwardKinematics(model, data, q, v); }},
      {"forwardKinematics(q, v, a)", [&] { forwardKinematics(model, data, q, v, a); }},
      {"updateFramePlacements", [&] { updateFramePlacements(model, data); }},
      {"computeJointJacobians", [&] { computeJointJacobians(model, data, q); }},
      {"frameJacobian", [&] { frameJacobian(model, data, frame, J); }},
      {"computeFrameJacobian", [&] { computeFrameJacobian(model, data, q, frame, J); }},
      {"frameVelocity", [&] { frameVelocity(model, data, frame); }},
      {"frameClassicalAcceleration", [&] { frameClassicalAcceleration(model, data, frame); }},
      {"rnea", [&] { rnea(model, data, q, v, a); }},
      {"nonLinearEffects", [&] { nonLinearEffects(model, data, q, v); }},
      {"computeGeneralizedGravity", [&] { computeGeneralizedGravity(model, data, q); }},
      {"crba", [&] { crba(model, data, q); }},
      {"aba", [&] { aba(model, data, q, v, a); }},
      {"computeMinverse", [&] { computeMinverse(model, data, q); }},
      {"energy", [&] { return kineticEnergy(model, data, v) + potentialEnergy(model, data); }},
      {"centerOfMass", [&] { centerOfMass(model, data); }},
      {"integrate", [&] { integrate(model, q, v, qNext); }},
      {"computeDynamicCoefficients", [&] { computeDynamicCoefficients(model, data, q, v); }},
      {"computeOperationalSpace(pose)", [&] { computeOperationalSpace(model, data, pose); }},
      {"computeOperationalSpace(position)",
       [&] { computeOperationalSpace(model, data, position); }},
  };
  for (const auto& [name, call] : calls) {
    call();  // warm-up outside the count
    EXPECT_EQ(allocationsDuring(call), 0) << name;
  }
}

TEST_P(NoAllocation, SingularOperationalSpace) {
  // The eigen-decomposition fallback for singular configurations allocates nothing either.
  const Model model = test::loadRobot(GetParam());
  Data data(model);
  OperationalSpace pose(model, static_cast<int>(model.frames.size()) - 1, TaskType::Pose);
  const VectorX q = model.neutralConfiguration();  // the stretched zero pose is singular
  const VectorX v = VectorX::Zero(model.nv);
  computeDynamicCoefficients(model, data, q, v);
  EXPECT_EQ(allocationsDuring([&] { computeOperationalSpace(model, data, pose); }), 0);
}

TEST_P(NoAllocation, PlantStepAndMeasure) {
  // Friction, an active push, sensor and torque noise, the actuator lag and the measurement delay
  // put every branch of step() and measure() on the path.
  const Model model = test::loadRobot(GetParam());
  PlantOptions options;
  options.viscousFriction = VectorX::Constant(model.nv, 0.1);
  options.noiseQ = 1e-4;
  options.noiseV = 1e-3;
  options.actuatorBandwidth = 50.0;
  options.torqueNoise = 0.5;
  options.delaySteps = 2;
  options.pushes = {Push{model.nbodies - 1, Vector3(0.01, 0.0, 0.0), Vector3(1, 2, 3), 0.0, 1.0}};
  std::mt19937 rng(5);
  const VectorX q = test::randomConfiguration(model, rng);
  const VectorX v = test::randomVector(model.nv, rng);
  const VectorX tau = test::randomVector(model.nv, rng, 10.0);
  VectorX qMeasured(model.nq), vMeasured(model.nv);
  for (Integrator integrator : {Integrator::SemiImplicitEuler, Integrator::RungeKutta4}) {
    options.integrator = integrator;
    Plant plant(model, options);
    plant.reset(q, v);
    EXPECT_EQ(allocationsDuring([&] { plant.step(tau); }), 0);
    EXPECT_EQ(allocationsDuring([&] { plant.measure(qMeasured, vMeasured); }), 0);
  }
}

TEST_P(NoAllocation, ConstrainedPlantStep) {
  // A 3-D point constraint on the last frame and a passive last joint: the constrained dynamics.
  const Model model = test::loadRobot(GetParam());
  PlantOptions options;
  PointConstraint c;
  c.frame = static_cast<int>(model.frames.size()) - 1;
  options.constraints = {c};
  options.passiveJoints = {model.nv - 1};
  std::mt19937 rng(5);
  const VectorX q = test::randomConfiguration(model, rng);
  const VectorX v = test::randomVector(model.nv, rng);
  const VectorX tau = test::randomVector(model.nv, rng, 10.0);
  for (Integrator integrator : {Integrator::SemiImplicitEuler, Integrator::RungeKutta4}) {
    options.integrator = integrator;
    Plant plant(model, options);
    plant.reset(q, v);
    EXPECT_EQ(allocationsDuring([&] { plant.step(tau); }), 0);
  }
}

TEST(NoAllocationControllers, EveryLawServoAndCoefficientUpdate) {
  // Pose and position tasks on the Panda, away from and at a singular posture.
  const Model model = test::loadRobot("panda.urdf");
  std::mt19937 rng(8);
  const VectorX v = test::randomVector(model.nv, rng, 0.5);
  TaskReference ref;
  ref.p = Vector3(0.4, 0.1, 0.5);
  VectorX tau(model.nv);
  const VectorX extra = VectorX::Constant(model.nv, 0.1);
  for (const std::string& name : controllerNames()) {
    for (const auto& [type, products] :
         {std::pair{TaskType::Pose, false}, {TaskType::Position, false}, {TaskType::Pose, true}}) {
      ControllerConfig config;
      config.frame = model.frameIndex("panda_link8");
      config.task = type;
      config.velocityProducts = products;  // khatib (22-24) at the servo
      const auto controller = makeController(name, model, config);
      for (const VectorX& q :
           {test::randomConfiguration(model, rng), VectorX(VectorX::Zero(model.nv))}) {
        controller->reset(q, v);
        controller->computeTorque(q, v, ref, extra, tau);  // warm-up: first-call state
        EXPECT_EQ(allocationsDuring([&] {
                    controller->updateCoefficients(q, v);
                    controller->computeTorque(q, v, ref, extra, tau);
                  }),
                  0)
            << name;
      }
    }
  }
}

TEST(NoAllocationControllers, ConstrainedUnderactuatedLaws) {
  // The Panda's hand held in a plane (z, two tilts), task x, y and yaw, joint 7 passive.
  const Model model = test::loadRobot("panda.urdf");
  std::mt19937 rng(8);
  const VectorX q = test::randomConfiguration(model, rng);
  const VectorX v = test::randomVector(model.nv, rng, 0.5);
  ControllerConfig config;
  config.frame = model.frameIndex("panda_link8");
  PointConstraint c;
  c.frame = config.frame;
  c.axes = {false, false, true, true, true, false};
  config.constrained.constraints = {c};
  config.constrained.passiveJoints = {6};
  config.constrained.taskAxes = {true, true, false, false, false, true};
  TaskReference ref;
  ref.p = Vector3(0.4, 0.1, 0.5);
  VectorX tau(model.nv);
  for (const std::string& name : mistryControllerNames()) {
    const auto controller = makeController(name, model, config);
    controller->reset(q, v);
    controller->computeTorque(q, v, ref, VectorX(), tau);
    EXPECT_EQ(allocationsDuring([&] {
                controller->updateCoefficients(q, v);
                controller->computeTorque(q, v, ref, VectorX(), tau);
              }),
              0)
        << name;
  }
  // Contact made at 1 s and released at 2 s (PointConstraint from/until): the ticks that switch
  // the active set, and those of the free hand with every task row, allocate nothing either.
  config.constrained.constraints[0].from = 1.0;
  config.constrained.constraints[0].until = 2.0;
  config.constrained.taskAxes = {true, true, true, true, true, true};
  for (const std::string& name : mistryControllerNames()) {
    const auto controller = makeController(name, model, config);
    controller->reset(q, v);
    controller->computeTorque(q, v, ref, VectorX(), tau);
    EXPECT_EQ(allocationsDuring([&] {
                for (const double t : {0.5, 1.0, 1.5, 2.0, 2.5}) {
                  controller->activateConstraints(t);
                  controller->updateCoefficients(q, v);
                  controller->computeTorque(q, v, ref, VectorX(), tau);
                }
              }),
              0)
        << name;
  }
}

// The zero counts above mean something only if the counter sees every kind of heap allocation, in
// this build too (glibc's functions replaced; under AddressSanitizer, the sanitizer's hook).
TEST(AllocationCounter, SeesEveryKindOfHeapAllocation) {
  static void* volatile sink = nullptr;  // an allocation nothing keeps may be optimised away
  EXPECT_EQ(allocationsDuring([] {}), 0);
  EXPECT_EQ(allocationsDuring([] { sink = std::malloc(24); }), 1);
  std::free(sink);
  EXPECT_EQ(allocationsDuring([] { sink = std::aligned_alloc(64, 128); }), 1);
  std::free(sink);
  EXPECT_EQ(allocationsDuring([] { sink = new double[3]; }), 1);
  delete[] static_cast<double*>(sink);
  VectorX v;
  const volatile int n = 7;
  EXPECT_EQ(allocationsDuring([&] { v.resize(n); }), 1);
}

INSTANTIATE_TEST_SUITE_P(Robots, NoAllocation,
                         ::testing::Values("puma560.urdf", "panda.urdf", "planar3.urdf",
                                           "space_robot.urdf"),
                         [](const auto& info) {
                           std::string n = info.param;
                           return n.substr(0, n.find('.'));
                         });

}  // namespace
}  // namespace cosmos
