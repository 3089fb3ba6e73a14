// The library example of the top-level README, compiled and run: the PUMA 560 reaches across a
// ball on the straight line to its goal, one servo step (fields/servo_step.hpp: coefficients,
// proximity, FIRAS field, Khatib attractor, saturation) per 1 ms plant step.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "core/controller_khatib.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"
#include "fields/servo_step.hpp"

namespace cosmos {
namespace {

TEST(LibraryExample, ReachesAcrossABallWithTheServoStep) {
  // --- README "The library" begins ---
  const std::string urdf = std::string(COSMOS_ROBOTS_DIR) + "/puma560.urdf";
  const Model robot = loadUrdf(urdf);
  CollisionOptions exclusions;  // the wrist primitives overlap by design
  exclusions.disabledLinkPairs = {{"link3", "link5"}, {"link3", "link6"}, {"link4", "link6"}};
  CollisionModel world = loadCollisionModel(robot, urdf, exclusions);
  VectorX q(6), v = VectorX::Zero(6);
  q << 0.2, 0.6, -2.2, 0.3, 0.7, 0.1;
  Data kinematics(robot);
  forwardKinematics(robot, kinematics, q);
  const Vector3 start = framePlacement(robot, kinematics, robot.frameIndex("flange")).p;
  TaskReference goal;
  goal.p = start + Vector3(-0.3, 0.4, 0.0);  // a ball 2 cm below the middle of the way:
  world.addObstacle("ball", Shape::sphere(0.06),
                    SE3{Matrix3::Identity(), 0.5 * (start + goal.p) - Vector3(0, 0, 0.02)});

  const FieldOptions fields;                           // FIRAS ρ0 = 0.1 m, joint limits
  const ServoModel model(robot, world, fields, 1e-3);  // dt = 1 ms, everything every tick
  ControllerConfig config;
  config.frame = robot.frameIndex("flange");
  config.task = TaskType::Position;
  KhatibOptions attractor;
  attractor.attractor = true;  // straight to the goal at V_max = 0.3 m/s (khatib (20-21))
  KhatibController law(robot, config, attractor);
  law.reset(q, v);
  ServoData data(model, law);  // the last allocation before the loop
  Plant plant(robot, PlantOptions{});
  plant.reset(q, v);

  double clearance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4000; ++k) {  // 4 s
    plant.measure(q, v);
    const ServoStatus status = servoStep(model, data, q, v, goal, plant.time());
    if (status == ServoStatus::NonFinite || status == ServoStatus::Penetration) break;
    clearance = std::min(clearance, data.fields.status.minDistance);  // [m]
    plant.step(data.tau);
  }
  // --- README "The library" ends ---
  EXPECT_GT(clearance, fields.obstacle.rhoMin());  // ≈ 2.6 cm: the barrier never reached its cap
  EXPECT_LT((law.taskState().p - goal.p).norm(), 1e-3);
  EXPECT_NEAR(plant.time(), 4.0, 1e-6);  // no tick stopped the loop
}

}  // namespace
}  // namespace cosmos
