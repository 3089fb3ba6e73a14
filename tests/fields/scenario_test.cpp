// Closed-loop avoidance on the PUMA 560: the Khatib controller's velocity-limited attractor
// (khatib (20-21)) pulls the hand to a goal, the fields add their joint torques through
// computeTorque's extraTorque, and the plant integrates at 1 kHz. Each scenario asserts what a user
// checks: the goal is reached, and the clearance never fell below a stated bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/controller_khatib.hpp"
#include "core/kinematics.hpp"
#include "core/simulator.hpp"
#include "field_test_world.hpp"

namespace cosmos {
namespace {

using test::FieldStep;
using test::FieldWorld;
using test::translation;

struct ScenarioResult {
  double minClearance = std::numeric_limits<double>::infinity();  ///< over obstacle pairs [m]
  double finalError = 0.0;  ///< ‖x_goal − x‖ at the end [m]
  double reachTime = -1.0;  ///< first time within 1 cm of the goal [s], −1 if never
  double peakFieldTorque = 0.0;
  bool finite = true;
};

ControllerConfig pumaConfig(const Model& model) {
  ControllerConfig c;
  c.frame = model.frameIndex("flange");
  c.task = TaskType::Position;
  return c;
}

/// Hand position at q.
Vector3 handAt(const Model& model, const VectorX& q) {
  Data d(model);
  forwardKinematics(model, d, q);
  return framePlacement(model, d, model.frameIndex("flange")).p;
}

/// Runs `duration` seconds from rest at q0 towards `goal`, or until the first contact when
/// `stopAtContact`. `controllerModel` may differ from the plant's (the world's) model.
/// `pairRange`: every obstacle pair's barrier compressed to this range (FieldData::pairRange).
ScenarioResult runScenario(const FieldWorld& w, const Model& controllerModel,
                           const KhatibOptions& attractor, const FieldOptions& fields,
                           const VectorX& q0, const Vector3& goal, double duration,
                           bool stopAtContact = false,
                           double pairRange = std::numeric_limits<double>::infinity()) {
  PlantOptions plantOptions;
  plantOptions.dt = 1e-3;
  Plant plant(w.model, plantOptions);
  plant.reset(q0, VectorX::Zero(w.model.nv));
  KhatibController controller(controllerModel, pumaConfig(controllerModel), attractor);
  FieldStep step(w);
  std::fill(step.fields.pairRange.begin(), step.fields.pairRange.end(), pairRange);
  VectorX q(w.model.nq), v(w.model.nv), tau = VectorX::Zero(w.model.nv);
  plant.measure(q, v);
  controller.reset(q, v);
  TaskReference reference;
  reference.p = goal;
  ScenarioResult r;
  const long steps = std::lround(duration / plantOptions.dt);
  for (long k = 0; k < steps; ++k) {
    const double t = plant.time();
    plant.measure(q, v);
    controller.updateCoefficients(q, v);
    if (step.run(fields, q, v, t, &controller.data().Minv) == FieldResult::NonFinite)
      r.finite = false;
    r.minClearance = std::min(r.minClearance, step.fields.status.minDistance);
    if (stopAtContact && r.minClearance < 0.0) break;
    r.peakFieldTorque = std::max(r.peakFieldTorque, step.fields.tau.cwiseAbs().maxCoeff());
    if (controller.computeTorque(q, v, reference, step.fields.tau, tau) == ControlStatus::NonFinite)
      r.finite = false;
    if (plant.step(tau) != StepStatus::Ok) {
      r.finite = false;
      break;
    }
    const double error = (controller.taskState().p - goal).norm();
    if (r.reachTime < 0.0 && error < 0.01) r.reachTime = t;
  }
  r.finalError = (handAt(w.model, plant.q()) - goal).norm();
  return r;
}

KhatibOptions attractor() {
  KhatibOptions o;
  o.attractor = true;
  o.vMax = 0.3;
  return o;
}

/// Distance from point c to the segment [a, b].
double segmentDistance(const Vector3& a, const Vector3& b, const Vector3& c) {
  const Vector3 d = b - a;
  const double s = std::clamp((c - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + s * d - c).norm();
}

/// The same options with every obstacle barrier switched off (η = 0): the run without avoidance.
FieldOptions withoutObstacleFields(FieldOptions o) {
  o.obstacle = Barrier(0.0, o.obstacle.rho0(), o.obstacle.forceMax());
  return o;
}

// Clearance bound of every scenario: the distance where the default barrier reaches its cap. Above
// it the field is the plain FIRAS barrier; the arm never needed the cap.
const double kClearance = FieldOptions{}.obstacle.rhoMin();  // ≈ 2.6 cm

TEST(Scenario, ReachesAcrossASphereOnTheStraightLine) {
  FieldWorld w(test::pumaSelfExclusions());
  const VectorX q0 = test::pumaReady();
  const Vector3 start = handAt(w.model, q0);
  const Vector3 goal = start + Vector3(-0.3, 0.4, 0.0);
  // A ball whose centre is 2 cm below the middle of the straight line.
  const Vector3 centre = 0.5 * (start + goal) + Vector3(0, 0, -0.02);
  w.world.addObstacle("ball", Shape::sphere(0.06), translation(centre));
  ASSERT_LT(segmentDistance(start, goal, centre), 0.06);  // the straight line goes through it
  const ScenarioResult r = runScenario(w, w.model, attractor(), FieldOptions{}, q0, goal, 4.0);
  EXPECT_TRUE(r.finite);
  EXPECT_GT(r.minClearance, kClearance);  // measured 5.2 cm
  EXPECT_GT(r.reachTime, 0.0);            // within 1 cm of the goal after 2.7 s
  EXPECT_LT(r.finalError, 1e-3);
  EXPECT_LT(r.peakFieldTorque, 100.0);  // measured 67 N·m on joint 1
  // Without the field the hand goes through the ball.
  const ScenarioResult blind =
      runScenario(w, w.model, attractor(), withoutObstacleFields({}), q0, goal, 4.0, true);
  EXPECT_LT(blind.minClearance, 0.0);
}

TEST(Scenario, ReachesAcrossASphereWithTheDecoupledMapping) {
  // The same reach with Γ = J_pᵀ Λ_p F*, Λ_p from the controller's M⁻¹ (Controller::data()):
  // the barrier is an acceleration, f = 4 m/s² at 5 cm, capped at 40 m/s².
  FieldWorld w(test::pumaSelfExclusions());
  const VectorX q0 = test::pumaReady();
  const Vector3 start = handAt(w.model, q0);
  const Vector3 goal = start + Vector3(-0.3, 0.4, 0.0);
  w.world.addObstacle("ball", Shape::sphere(0.06),
                      translation(0.5 * (start + goal) + Vector3(0, 0, -0.02)));
  FieldOptions fields;
  fields.mapping = FieldMapping::Decoupled;
  fields.obstacle = Barrier(1e-3, 0.1, 40.0);
  const ScenarioResult r = runScenario(w, w.model, attractor(), fields, q0, goal, 4.0);
  EXPECT_TRUE(r.finite);
  EXPECT_GT(r.minClearance, fields.obstacle.rhoMin());  // measured 4.7 cm, ρ_min = 2.6 cm
  EXPECT_GT(r.reachTime, 0.0);                          // 2.8 s
  EXPECT_LT(r.finalError, 1e-3);
}

TEST(Scenario, AvoidsASphereCrossingThePathAt20CmPerSecond) {
  FieldWorld w(test::pumaSelfExclusions());
  const VectorX q0 = test::pumaReady();
  const Vector3 start = handAt(w.model, q0);
  const Vector3 goal = start + Vector3(-0.3, 0.4, 0.0);
  ObstacleMotion falling;
  falling.type = MotionType::ConstantVelocity;
  falling.velocity = Vector3(0.0, 0.0, -0.2);
  w.world.addObstacle("falling_ball", Shape::sphere(0.05),
                      translation(0.5 * (start + goal) + Vector3(0.0, 0.0, 0.2)), falling);
  FieldOptions fields;
  fields.damping = true;
  const ScenarioResult r = runScenario(w, w.model, attractor(), fields, q0, goal, 4.0);
  EXPECT_TRUE(r.finite);
  EXPECT_GT(r.minClearance, kClearance);  // measured 5.7 cm
  EXPECT_GT(r.reachTime, 0.0);            // delayed by the ball: 2.9 s instead of 1.8 s
  EXPECT_LT(r.finalError, 1e-3);
  const ScenarioResult blind =
      runScenario(w, w.model, attractor(), withoutObstacleFields(fields), q0, goal, 4.0, true);
  EXPECT_LT(blind.minClearance, 0.0);
}

TEST(Scenario, KeepsItsClearanceWhenPressedOntoATable) {
  FieldWorld w(test::pumaSelfExclusions());
  const VectorX q0 = test::pumaReady();
  const Vector3 start = handAt(w.model, q0);
  const double top = start.z() - 0.3;
  // A table top in front of the robot, clear of its base: 0.8 × 1.0 × 0.1 m, from x = 0.45 m.
  w.world.addObstacle("table", Shape::box(0.4, 0.5, 0.05), translation(0.85, 0.0, top - 0.05));
  // Weak gravity compensation (the controller believes g is 30 % of the plant's) and a goal 2 cm
  // below the table top: both press the hand onto the table.
  Model weak = w.model;
  weak.gravity *= 0.3;
  const Vector3 goal(start.x() + 0.05, start.y(), top - 0.02);
  const ScenarioResult r = runScenario(w, weak, attractor(), FieldOptions{}, q0, goal, 3.0);
  EXPECT_TRUE(r.finite);
  EXPECT_GT(r.minClearance, kClearance);  // measured 3.7 cm at the landing, 5.0 cm at rest
  EXPECT_LT(r.minClearance, 0.06);        // it was pressed: the field held it
  const ScenarioResult blind =
      runScenario(w, weak, attractor(), withoutObstacleFields({}), q0, goal, 3.0, true);
  EXPECT_LT(blind.minClearance, 0.0);
}

TEST(Scenario, ABarrierCompressedToAMillimetreStillStopsTheHand) {
  // A goal behind a ball on the straight line, every barrier compressed to 1 mm (the smallest
  // goal-consistent range, which a route through clutter gives pairs a few millimetres off): the
  // hand arrives at V_max = 0.3 m/s and the barrier has a millimetre to stop it. Taken at its
  // braking look-ahead it acts early enough: no contact (without it, 3.5 mm deep).
  FieldWorld w(test::pumaSelfExclusions());
  const VectorX q0 = test::pumaReady();
  const Vector3 start = handAt(w.model, q0);
  const Vector3 goal = start + Vector3(0.0, 0.4, 0.0);
  w.world.addObstacle("ball", Shape::sphere(0.05), translation(start + Vector3(0.0, 0.2, 0.0)));
  const ScenarioResult r =
      runScenario(w, w.model, attractor(), FieldOptions{}, q0, goal, 3.0, false, 1e-3);
  EXPECT_TRUE(r.finite);
  EXPECT_GT(r.minClearance, 0.0);
  EXPECT_LT(r.minClearance, 1e-3);  // the compressed barrier is what held it
}

}  // namespace
}  // namespace cosmos
