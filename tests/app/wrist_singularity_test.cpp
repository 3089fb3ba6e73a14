// The PUMA 560 with its rotors, at the COSMOS 1987 rates, driven along a 6-D pose path through the
// wrist singularity q5 = 0 (khatib §5): the direction the wrist loses fades out of Λ and returns,
// and the arm passes without saturating, with a bounded Λ and the position on its path.
#include <gtest/gtest.h>

#include <cmath>

#include "core/controller_khatib.hpp"
#include "core/jacobian.hpp"
#include "core/joint_drives.hpp"
#include "core/kinematics.hpp"
#include "core/simulator.hpp"
#include "core/task.hpp"
#include "core/trajectory.hpp"
#include "core/urdf.hpp"

namespace cosmos {
namespace {

double rotationalLambdaNorm(const OperationalSpace& os) {
  return MatrixX(os.Lambda.bottomRightCorner(3, 3)).norm();
}

TEST(WristSingularity, PumaWithRotorsPassesThroughQ5ZeroAtTheCosmosRates) {
  Model model = loadUrdf(std::string(COSMOS_ROBOTS_DIR) + "/puma560.urdf");
  model.armature = jointDrivesPreset("puma560")->armature;
  const int flange = model.frameIndex("flange");
  // A minimum-jerk joint path over T = 2 s from q5 = +0.15 to −0.15 rad (the other wrist joints
  // turn too); its pose, velocity and acceleration are the 6-D reference.
  const VectorX qa = (VectorX(6) << -0.7, 0.5, -2.5, 0.3, 0.15, -0.2).finished();
  const VectorX qb = (VectorX(6) << -0.5, 0.6, -2.4, 0.5, -0.15, 0.1).finished();
  const double T = 2.0;
  Data path(model);
  auto reference = [&](double t, VectorX& q) {
    // The minimum-jerk profile x(t) ∈ [0, 1] and its derivatives (core/trajectory.hpp).
    const TaskReference s = minimumJerk(Vector3::Zero(), Vector3::UnitX(), T, t);
    q = qa + s.p.x() * (qb - qa);
    const VectorX qd = s.pd.x() * (qb - qa), qdd = s.pdd.x() * (qb - qa);
    forwardKinematics(model, path, q, qd, qdd);
    const TaskState x = measureTask(model, path, flange);
    const Motion a = frameClassicalAcceleration(model, path, flange);
    TaskReference r;
    r.p = x.p;
    r.orientation = x.orientation;
    r.pd = x.pd;
    r.w = x.w;
    r.pdd = a.head<3>();
    r.wd = a.tail<3>();
    return r;
  };

  // ‖Λ_rot‖ at q5 = 20 mrad on the path, the bound's reference.
  OperationalSpace probe(model, flange, TaskType::Pose);
  VectorX q20 = qa + (0.15 - 0.02) / 0.3 * (qb - qa);
  computeDynamicCoefficients(model, path, q20, VectorX::Zero(6));
  computeOperationalSpace(model, path, probe);
  const double lambdaAt20mrad = rotationalLambdaNorm(probe);

  ControllerConfig config;
  config.frame = flange;
  config.task = TaskType::Pose;
  const RateOptions rates = RateOptions::cosmos1987();
  config.servoPeriod = 1.0 / rates.servoRate;
  config.velocityProducts = rates.holdsCoefficients();
  KhatibController controller(model, config);
  PlantOptions options;
  Plant plant(model, options);
  VectorX q0;
  reference(0.0, q0);
  plant.reset(q0, VectorX::Zero(6));

  RateSchedule schedule(options.dt, rates);
  VectorX q(6), v(6), tau = VectorX::Zero(6), qPath;
  const VectorX none;
  controller.reset(q0, VectorX::Zero(6));
  double worstPosition = 0.0, worstLambda = 0.0, minQ5 = 1.0;
  long singularTicks = 0;
  for (long k = 0; k < std::lround(T / options.dt); ++k) {
    const double t = plant.time();
    const TaskReference r = reference(t, qPath);
    if (schedule.servoDue(t)) {
      plant.measure(q, v);
      if (schedule.coefficientsDue(t)) {
        controller.updateCoefficients(q, v);
        worstLambda = std::max(worstLambda, rotationalLambdaNorm(controller.operationalSpace()));
      }
      const ControlStatus status = controller.computeTorque(q, v, r, none, tau);
      ASSERT_NE(status, ControlStatus::NonFinite) << "t = " << t;
      singularTicks += status == ControlStatus::Singular ? 1 : 0;
      worstPosition = std::max(worstPosition, (r.p - controller.taskState().p).norm());
      minQ5 = std::min(minQ5, std::abs(q[4]));
    }
    ASSERT_EQ(plant.step(tau), StepStatus::Ok) << "t = " << t;
  }
  EXPECT_EQ(plant.saturations(), 0);
  EXPECT_LT(minQ5, 2e-3) << "the arm went through the singularity";
  EXPECT_GT(singularTicks, 0) << "and the singular band acted";
  EXPECT_LE(worstLambda, 5.0 * lambdaAt20mrad);
  // The lost direction is rotational: the position keeps its path.
  EXPECT_LT(worstPosition, 2e-3);
}

}  // namespace
}  // namespace cosmos
