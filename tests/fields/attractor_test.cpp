// The goal attractor the fields combine with: the Khatib controller's velocity-limited mode
// (khatib (20-21)) on the PUMA 560, position and orientation. With W_max the hand turns at no more
// than W_max while it travels at no more than V_max, and reaches the goal pose.
#include <gtest/gtest.h>

#include <limits>

#include "core/aba.hpp"
#include "core/controller_khatib.hpp"
#include "core/kinematics.hpp"
#include "field_test_world.hpp"

namespace cosmos {
namespace {

struct PoseRun {
  double maxSpeed = 0.0;          ///< [m/s]
  double maxAngularSpeed = 0.0;   ///< [rad/s]
  double positionError = 0.0;     ///< at the end [m]
  double orientationError = 0.0;  ///< ‖e_o‖ at the end
};

PoseRun reachPose(double wMax) {
  const Model model = loadUrdf(test::kPumaUrdf);
  ControllerConfig config;
  config.frame = model.frameIndex("flange");
  config.task = TaskType::Pose;
  KhatibOptions options;
  options.attractor = true;
  options.vMax = 0.3;
  options.wMax = wMax;
  KhatibController c(model, config, options);
  VectorX q = test::pumaReady(), v = VectorX::Zero(6), tau(6);
  Data d(model), plant(model);
  forwardKinematics(model, d, q);
  const SE3 start = framePlacement(model, d, config.frame);
  TaskReference goal;
  goal.p = start.p + Vector3(-0.1, 0.15, 0.05);
  // 60° about an axis mostly along the tool's z (joint 6), away from the wrist singularity.
  const Vector3 axis = start.R * Vector3(0.3, 0.0, 0.9).normalized();
  goal.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 3, axis) * start.R);
  c.reset(q, v);
  PoseRun r;
  const double dt = 1e-3;
  for (int k = 0; k < 5000; ++k) {
    c.updateCoefficients(q, v);
    c.computeTorque(q, v, goal, VectorX(), tau);
    r.maxSpeed = std::max(r.maxSpeed, c.taskState().pd.norm());
    r.maxAngularSpeed = std::max(r.maxAngularSpeed, c.taskState().w.norm());
    v += dt * aba(model, plant, q, v, tau);
    integrate(model, q, dt * v, q);
  }
  r.positionError = (goal.p - c.taskState().p).norm();
  r.orientationError = quaternionError(goal.orientation, c.taskState().orientation).norm();
  return r;
}

TEST(Attractor, PoseGoalWithLimitedLinearAndAngularSpeed) {
  const PoseRun limited = reachPose(0.5);
  EXPECT_LT(limited.maxSpeed, 1.02 * 0.3);         // 2 % for the transient, as in khatib_test
  EXPECT_LT(limited.maxAngularSpeed, 1.02 * 0.5);  // the same for W_max
  EXPECT_GT(limited.maxAngularSpeed, 0.95 * 0.5);  // it did cruise at W_max
  EXPECT_LT(limited.positionError, 1e-4);
  EXPECT_LT(limited.orientationError, 1e-4);
  // Without the angular limit the gains alone turn the hand much faster.
  const PoseRun free = reachPose(std::numeric_limits<double>::infinity());
  EXPECT_GT(free.maxAngularSpeed, 1.5 * 0.5);
  EXPECT_LT(free.orientationError, 1e-4);
}

}  // namespace
}  // namespace cosmos
