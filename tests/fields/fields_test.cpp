// The fields on the PUMA 560: each force is minus the gradient of its potential at the link point,
// the joint torques minus the gradient of the total energy in q (finite differences through
// kinematics and computeProximity), for obstacles (spheres, a box, a wall), self pairs and joint
// limits; the cap at contact and in penetration; direction-aware damping with fixed and moving
// obstacles; the decoupled mapping; per-obstacle barriers; the status; non-finite input; and no
// allocation per tick.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "core/error.hpp"
#include "core/minverse.hpp"
#include "core/rnea.hpp"
#include "field_test_world.hpp"
#include "fields/barrier_yield.hpp"

namespace cosmos {
namespace {

using test::FieldStep;
using test::FieldWorld;
using test::translation;

/// Distance from a point to an obstacle placed at X (closed forms, independent of collision/;
/// boxes from outside only).
double pointDistance(const Shape& shape, const SE3& X, const Vector3& x) {
  const Vector3 local = X.actInvPoint(x);
  switch (shape.type) {
    case ShapeType::Sphere:
      return local.norm() - shape.size.x();
    case ShapeType::Box:
      return (local - local.cwiseMax(-shape.size).cwiseMin(shape.size)).norm();
    case ShapeType::HalfSpace:
      return local.z();
    default:
      break;
  }
  throw std::invalid_argument("pointDistance: shape not supported by the test");
}

/// A unit vector perpendicular to the z axis of X (a cylinder's axis) and to `avoid`, pointing
/// towards `towards` where it can.
Vector3 across(const SE3& X, const Vector3& towards) {
  const Vector3 axis = X.R.col(2);
  return (towards - towards.dot(axis) * axis).normalized();
}

/// A sphere of radius r whose surface is `gap` from a sphere geometry or from a cylinder
/// geometry's side, in direction u (perpendicular to the axis for a cylinder).
SE3 besides(const LinkGeometry& g, const SE3& X, const Vector3& u, double r, double gap) {
  return translation(X.p + (g.shape.size.x() + r + gap) * u);
}

const LinkGeometry& geometry(const FieldWorld& w, const std::string& name) {
  for (const LinkGeometry& g : w.world.geometries)
    if (g.name == name) return g;
  throw std::invalid_argument("no geometry " + name);
}

/// The PUMA at pumaReady() with three spheres (at the wrist, beside the forearm, under the elbow
/// inside ρ_min so that its barrier is capped) and a wall (half-space) in front of the hand.
FieldWorld obstacleWorld() {
  FieldWorld w;
  const VectorX q = test::pumaReady();
  const SE3 wrist = w.geometryPose("link4_collision_1", q);
  w.world.addObstacle(
      "wrist_ball", Shape::sphere(0.05),
      besides(geometry(w, "link4_collision_1"), wrist, Vector3::UnitZ(), 0.05, 0.04));
  const SE3 forearm = w.geometryPose("link3_collision_1", q);
  w.world.addObstacle("forearm_ball", Shape::sphere(0.04),
                      besides(geometry(w, "link3_collision_1"), forearm,
                              across(forearm, -Vector3::UnitZ()), 0.04, 0.035));
  const SE3 elbow = w.geometryPose("link2_collision_3", q);
  w.world.addObstacle("elbow_ball", Shape::sphere(0.03),
                      besides(geometry(w, "link2_collision_3"), elbow,
                              Vector3(0.3, 0.0, -1.0).normalized(), 0.03, 0.02));
  // Half-space x ≥ 0.93: its frame's z axis is −x (the solid is z ≤ 0).
  w.world.addObstacle(
      "wall", Shape::halfSpace(),
      {Eigen::AngleAxisd(-M_PI / 2, Vector3::UnitY()).toRotationMatrix(), Vector3(0.93, 0.0, 0.0)});
  return w;
}

FieldOptions obstaclesOnly() {
  FieldOptions o;
  o.jointLimits = false;
  return o;
}

TEST(ObstacleField, ForceIsMinusThePotentialGradientAtTheLinkPoint) {
  const FieldWorld w = obstacleWorld();
  FieldStep step(w);
  const FieldOptions options = obstaclesOnly();
  const VectorX q = test::pumaReady();
  step.run(options, q, VectorX::Zero(6));
  const FieldStatus& s = step.fields.status;
  ASSERT_GE(s.activePairs, 4);
  int saturated = 0;
  bool seen[4] = {false, false, false, false};
  for (int k = 0; k < s.activePairs; ++k) {
    const PairField& pair = step.fields.forces[k];
    const Obstacle& o = w.world.obstacles[pair.obstacle];
    const SE3& X = step.cdata.oMo[pair.obstacle];
    seen[pair.obstacle] = true;
    // The pair's distance is the point's: the link point is the closest point.
    EXPECT_NEAR(pointDistance(o.shape, X, pair.point), pair.distance, 1e-9) << o.name;
    auto U = [&](const Vector3& x) {
      return options.obstacle.evaluate(pointDistance(o.shape, X, x)).potential;
    };
    Vector3 minusGradient;
    const double h = 1e-7;  // [m]
    for (int i = 0; i < 3; ++i) {
      const Vector3 e = h * Vector3::Unit(i);
      minusGradient[i] = -(U(pair.point + e) - U(pair.point - e)) / (2.0 * h);
    }
    // Round-off of U (< 5 J) over 2h: ~1e-8 N; forces are 1..200 N.
    EXPECT_LT((pair.force - minusGradient).norm(), 1e-5 * std::max(1.0, pair.force.norm()))
        << o.name << " force " << pair.force.transpose() << " −∇U " << minusGradient.transpose();
    EXPECT_GT(pair.force.dot(pair.normal), 0.0) << "pushes the link away";
    saturated += pair.saturated ? 1 : 0;
  }
  for (bool b : seen) EXPECT_TRUE(b);
  EXPECT_GE(saturated, 1) << "the elbow ball is inside ρ_min";
}

TEST(ObstacleField, JointTorquesAreMinusTheEnergyGradient) {
  const FieldWorld w = obstacleWorld();
  FieldStep step(w);
  const VectorX q = test::pumaReady();
  for (FieldOptions options : {obstaclesOnly(), FieldOptions{}}) {
    step.run(options, q, VectorX::Zero(6));
    const VectorX tau = step.fields.tau;
    ASSERT_GT(tau.norm(), 1.0);
    // Every pair is sphere–primitive or a half-space: distances in closed form, exact to
    // round-off; h = 1e-6 rad keeps the truncation error (h² U''' ~ 1e-9) below it.
    const VectorX fd = test::minusEnergyGradient(step, options, q, 1e-6);
    EXPECT_LT((tau - fd).norm(), 1e-5 * tau.norm())
        << "tau " << tau.transpose() << "\n−∂U/∂q " << fd.transpose();
  }
}

TEST(ObstacleField, BoxObstacleTorquesAreMinusTheEnergyGradient) {
  // A box near the PUMA's hand, with link geometry made of spheres so that every pair has its
  // distance in closed form (box–cylinder pairs would go through GJK, good to 1e-6 m only).
  const Model model = loadUrdf(test::kPumaUrdf);
  CollisionModel world;
  world.geometries.push_back(
      {"forearm", "link3", 3, translation(0.02, 0.2, 0.15), Shape::sphere(0.06)});
  world.geometries.push_back(
      {"hand", "link6", 6, translation(0.0, 0.0, 0.05), Shape::sphere(0.04)});
  FieldWorld w(model, world);
  const VectorX q = test::pumaReady();
  const SE3 hand = w.geometryPose("hand", q);
  const SE3 forearm = w.geometryPose("forearm", q);
  // Box edges along the world axes, its top face 3 cm under the hand, its side 5 cm from the
  // forearm sphere.
  w.world.addObstacle("block", Shape::box(0.05, 0.05, 0.05),
                      translation(hand.p - Vector3(0.0, 0.0, 0.04 + 0.03 + 0.05)));
  w.world.addObstacle("slab", Shape::box(0.2, 0.02, 0.2),
                      translation(forearm.p + Vector3(0.0, 0.06 + 0.05 + 0.02, 0.0)));
  FieldStep step(w);
  const FieldOptions options = obstaclesOnly();
  step.run(options, q, VectorX::Zero(6));
  ASSERT_GE(step.fields.status.activePairs, 2);
  EXPECT_NEAR(step.fields.status.minDistance, 0.03, 1e-9);
  const VectorX tau = step.fields.tau;
  const VectorX fd = test::minusEnergyGradient(step, options, q, 1e-6);
  EXPECT_LT((tau - fd).norm(), 1e-5 * tau.norm())
      << "tau " << tau.transpose() << "\n−∂U/∂q " << fd.transpose();
}

/// Distance of the wrist sphere (link4_collision_1) to the obstacle at the last run.
double wristDistance(const FieldStep& step) {
  for (int k = 0; k < step.cdata.count; ++k) {
    const Proximity& p = step.cdata.proximities[k];
    if (step.w.world.geometries[p.geometry].name == "link4_collision_1") return p.distance;
  }
  return std::numeric_limits<double>::infinity();
}

TEST(ObstacleField, MovingObstacleFieldIsTheFixedFieldAtItsPresentPosition) {
  // An obstacle moving away at 0.2 m/s gives at time t the field of a fixed obstacle placed
  // where it is at t; the torques are −∂U/∂q at that t. (Approaching, the barrier is taken at
  // its braking look-ahead: BrakingLookahead below.)
  FieldWorld moving, fixed;
  const VectorX q = test::pumaReady();
  const SE3 wrist = moving.geometryPose("link4_collision_1", q);
  const SE3 X0 =
      besides(geometry(moving, "link4_collision_1"), wrist, Vector3::UnitZ(), 0.05, -0.01);
  ObstacleMotion motion;
  motion.type = MotionType::ConstantVelocity;
  motion.velocity = Vector3(0.0, 0.0, 0.2);
  moving.world.addObstacle("rising", Shape::sphere(0.05), X0, motion);
  const double t = 0.25;  // 5 cm up: gap 4 cm
  fixed.world.addObstacle("there", Shape::sphere(0.05), translation(X0.p + t * motion.velocity));
  FieldStep a(moving), b(fixed);
  const FieldOptions options = obstaclesOnly();
  a.run(options, q, VectorX::Zero(6), t);
  b.run(options, q, VectorX::Zero(6));
  ASSERT_GT(a.fields.status.activePairs, 0);
  EXPECT_NEAR(wristDistance(a), 0.04, 1e-9);
  EXPECT_LT((a.fields.tau - b.fields.tau).norm(), 1e-9 * b.fields.tau.norm());
  const VectorX fd = test::minusEnergyGradient(a, options, q, 1e-6, t);
  EXPECT_LT((a.fields.tau - fd).norm(), 1e-5 * a.fields.tau.norm());
  // At t = 0.5 the sphere is 9 cm away: a weaker field.
  a.run(options, q, VectorX::Zero(6), 0.5);
  EXPECT_NEAR(wristDistance(a), 0.09, 1e-9);
  EXPECT_LT(a.fields.tau.norm(), 0.1 * b.fields.tau.norm());
}

/// Two spheres on the PUMA (on the upper arm and on the hand) `gap` apart at pumaReady(), as one
/// self pair, and a third sphere on link 1 paired with the hand.
FieldWorld selfWorld(double gap) {
  const Model model = loadUrdf(test::kPumaUrdf);
  const VectorX q = test::pumaReady();
  Data d(model);
  computeJointJacobians(model, d, q);
  CollisionModel world;
  const Vector3 hand = d.oMi[6].actPoint(Vector3(0.0, 0.0, 0.05));
  world.geometries.push_back(
      {"hand", "link6", 6, translation(0.0, 0.0, 0.05), Shape::sphere(0.04)});
  // The arm sphere sits beside the hand, 0.05 + 0.04 + gap from its centre, fixed on link 2.
  const Vector3 armCentre = hand + (0.09 + gap) * Vector3(-0.6, 0.0, -0.8);
  world.geometries.push_back(
      {"arm", "link2", 2, translation(d.oMi[2].actInvPoint(armCentre)), Shape::sphere(0.05)});
  const Vector3 postCentre = hand + (0.04 + 0.07 + gap) * Vector3(0.0, -1.0, 0.0);
  world.geometries.push_back(
      {"post", "link1", 1, translation(d.oMi[1].actInvPoint(postCentre)), Shape::sphere(0.07)});
  world.selfPairs = {{0, 1, true}, {0, 2, true}};
  return FieldWorld(model, world);
}

TEST(SelfCollisionField, EqualAndOppositeForcesAndTorquesAreMinusTheEnergyGradient) {
  const FieldWorld w = selfWorld(0.03);
  FieldStep step(w);
  FieldOptions options;
  options.jointLimits = false;
  options.selfCollision = true;
  const VectorX q = test::pumaReady();
  step.run(options, q, VectorX::Zero(6));
  const FieldStatus& s = step.fields.status;
  ASSERT_EQ(s.activePairs, 2);
  EXPECT_NEAR(s.minSelfDistance, 0.03, 1e-9);
  EXPECT_EQ(s.minDistance, std::numeric_limits<double>::infinity());
  // Γ = J_aᵀ F − J_bᵀ F, from the recorded pairs.
  VectorX expected = VectorX::Zero(6);
  Matrix6X Ja(6, 6), Jb(6, 6);
  for (int k = 0; k < s.activePairs; ++k) {
    const PairField& p = step.fields.forces[k];
    const Proximity& prox = step.cdata.proximities[p.proximity];
    ASSERT_EQ(p.obstacle, -1);
    bodyPointJacobian(w.model, step.data, p.body, prox.pointOnLink, Ja);
    bodyPointJacobian(w.model, step.data, p.otherBody, prox.pointOnOther, Jb);
    expected += Ja.topRows<3>().transpose() * p.force - Jb.topRows<3>().transpose() * p.force;
    EXPECT_NEAR(p.force.norm(), options.self.evaluate(p.distance).force, 1e-9);
  }
  EXPECT_LT((step.fields.tau - expected).norm(), 1e-12 * expected.norm());
  const VectorX fd = test::minusEnergyGradient(step, options, q, 1e-6);
  EXPECT_LT((step.fields.tau - fd).norm(), 1e-5 * fd.norm())
      << "tau " << step.fields.tau.transpose() << "\n−∂U/∂q " << fd.transpose();
  // Off: the pairs are still measured but exert nothing.
  options.selfCollision = false;
  step.run(options, q, VectorX::Zero(6));
  EXPECT_EQ(step.fields.status.activePairs, 0);
  EXPECT_NEAR(step.fields.status.minSelfDistance, 0.03, 1e-9);
  EXPECT_EQ(step.fields.tau.norm(), 0.0);
}

TEST(JointLimitField, TorquesAreMinusTheEnergyGradientAndCappedBeyondTheLimit) {
  FieldWorld w;  // no obstacles
  FieldStep step(w);
  FieldOptions options;
  const Model& m = w.model;
  VectorX q = test::pumaReady();
  q[1] = m.lowerPosition[1] + 0.04;  // inside ρ0 = 0.1 rad of the lower limit
  q[4] = m.upperPosition[4] - 0.06;  // inside ρ0 of the upper limit
  q[2] = m.upperPosition[2] + 0.01;  // beyond the upper limit: capped
  step.run(options, q, VectorX::Zero(6));
  const VectorX tau = step.fields.tau;
  const Barrier& b = options.jointRevolute;
  EXPECT_NEAR(tau[1], b.evaluate(0.04).force, 1e-12);  // pushes q up
  EXPECT_NEAR(tau[1], 1.25e-3 * (25.0 - 10.0) / 0.0016, 1e-9);
  EXPECT_NEAR(tau[4], -b.evaluate(0.06).force, 1e-12);  // pushes q down
  EXPECT_EQ(tau[2], -b.forceMax());
  EXPECT_EQ(tau[0], 0.0);
  EXPECT_EQ(tau[3], 0.0);
  EXPECT_EQ(tau[5], 0.0);
  EXPECT_EQ(step.fields.status.activeJointLimits, 3);
  const VectorX fd = test::minusEnergyGradient(step, options, q, 1e-7);
  EXPECT_LT((tau - fd).norm(), 1e-6 * tau.norm()) << tau.transpose() << "\n" << fd.transpose();
  // A joint range narrower than 2ρ0 gets both barriers; their sum is still −∂U/∂q.
  options.jointLimits = false;
  step.run(options, q, VectorX::Zero(6));
  EXPECT_EQ(step.fields.tau.norm(), 0.0);
  EXPECT_EQ(step.fields.status.jointLimitEnergy, 0.0);
}

/// The PUMA with a sphere on the hand (link 6, 5 cm out along its axis: moved sideways by the light
/// wrist) and one on the forearm (moved by the heavy arm), each with a ball `gap` beside it.
FieldWorld handAndForearmWorld(double gap) {
  const Model model = loadUrdf(test::kPumaUrdf);
  CollisionModel world;
  world.geometries.push_back(
      {"hand", "link6", 6, translation(0.0, 0.0, 0.05), Shape::sphere(0.04)});
  world.geometries.push_back(
      {"forearm", "link3", 3, translation(0.02, 0.2, 0.15), Shape::sphere(0.06)});
  FieldWorld w(model, world);
  const VectorX q = test::pumaReady();
  const SE3 hand = w.geometryPose("hand", q), forearm = w.geometryPose("forearm", q);
  w.world.addObstacle(
      "by_hand", Shape::sphere(0.04),
      besides(w.world.geometries[0], hand, across(hand, Vector3::UnitZ()), 0.04, gap));
  w.world.addObstacle("by_forearm", Shape::sphere(0.04),
                      besides(w.world.geometries[1], forearm, -Vector3::UnitZ(), 0.04, gap));
  return w;
}

TEST(StiffnessBound, EachPairsSlopeIsAtMostKappaMEffOverTSquared) {
  // At 225 Hz (T = 4.4 ms), 3 cm from a ball: the hand point's effective mass along n is a few
  // hundred grams (the wrist), so its barrier becomes the spring of slope κ m_eff / T² below ρ_k;
  // the forearm point's is kilograms and its barrier stays the barrier.
  const FieldWorld w = handAndForearmWorld(0.03);
  FieldStep step(w);
  FieldOptions options = obstaclesOnly();
  options.servoPeriod = 1.0 / 225.0;
  const VectorX q = test::pumaReady();
  Data d(w.model);
  const MatrixX Minv = computeMinverse(w.model, d, q);
  step.run(options, q, VectorX::Zero(6), 0.0, &Minv);
  ASSERT_EQ(step.fields.status.activePairs, 2);
  EXPECT_EQ(step.fields.status.limitedPairs, 1);
  Matrix6X J(6, 6);
  for (int k = 0; k < 2; ++k) {
    const PairField& p = step.fields.forces[k];
    bodyPointJacobian(w.model, step.data, p.body, p.point, J);
    const VectorX Jn = J.topRows<3>().transpose() * p.normal;
    const double mass = 1.0 / Jn.dot(Minv * Jn);
    const double T = options.servoPeriod;
    const BarrierValue expected =
        options.obstacle.evaluate(p.distance, options.stiffnessBound * mass / (T * T));
    EXPECT_NEAR(p.barrierForce, expected.force, 1e-9 * expected.force);
    EXPECT_EQ(p.limited, expected.limited);
    const bool hand = w.world.geometries[p.geometry].name == "hand";
    EXPECT_EQ(p.limited, hand) << "m_eff " << mass << " kg";
    if (hand) {
      EXPECT_LT(p.barrierForce, options.obstacle.evaluate(p.distance).force);
    }
  }
  // Computing M⁻¹ itself gives the same; without a period (or κ = 0), the barriers themselves.
  const VectorX tau = step.fields.tau;
  step.run(options, q, VectorX::Zero(6));
  EXPECT_LT((step.fields.tau - tau).norm(), 1e-12 * tau.norm());
  for (const double period : {0.0, 1.0 / 225.0}) {
    options.servoPeriod = period;
    options.stiffnessBound = period > 0.0 ? 0.0 : 1.0;
    step.run(options, q, VectorX::Zero(6));
    EXPECT_EQ(step.fields.status.limitedPairs, 0);
    for (int k = 0; k < 2; ++k) {
      const PairField& p = step.fields.forces[k];
      EXPECT_EQ(p.barrierForce, options.obstacle.evaluate(p.distance).force);
    }
  }
}

TEST(StiffnessBound, JointLimitSlopeIsAtMostKappaOverTSquaredInverseInertia) {
  // The wrist (joint 5) 0.06 rad from its upper limit at 225 Hz: its barrier's slope is bounded
  // by κ / (T² (M⁻¹)_55); the shoulder (joint 2) 0.04 rad from its lower limit is heavy enough
  // for the barrier itself.
  FieldWorld w;
  FieldStep step(w);
  FieldOptions options;
  options.servoPeriod = 1.0 / 225.0;
  VectorX q = test::pumaReady();
  q[1] = w.model.lowerPosition[1] + 0.04;
  q[4] = w.model.upperPosition[4] - 0.06;
  Data d(w.model);
  const MatrixX Minv = computeMinverse(w.model, d, q);
  step.run(options, q, VectorX::Zero(6), 0.0, &Minv);
  const Barrier& b = options.jointRevolute;
  const double T = options.servoPeriod;
  const double wristBound = options.stiffnessBound / (T * T * Minv(4, 4));
  ASSERT_TRUE(b.evaluate(0.06, wristBound).limited) << wristBound << " N·m/rad";
  EXPECT_NEAR(step.fields.tau[4], -b.evaluate(0.06, wristBound).force, 1e-12);
  EXPECT_GT(step.fields.tau[4], -0.8 * b.evaluate(0.06).force);
  EXPECT_NEAR(step.fields.tau[1], b.evaluate(0.04).force, 1e-12);
  EXPECT_FALSE(b.evaluate(0.04, options.stiffnessBound / (T * T * Minv(1, 1))).limited);
}

TEST(ObstacleField, BoundedAtContactAndInPenetration) {
  // A sphere pushed into the wrist sphere from 5 cm away to 3 cm deep: the torque stays finite
  // and within Σ ‖J_pᵀ‖ F_max. (Deeper, towards concentric spheres, FCL's EPA takes seconds per
  // query and hangs at the centre: a collision/ matter, not exercised here.)
  const VectorX q = test::pumaReady();
  const FieldOptions options = obstaclesOnly();
  FieldWorld probe;
  const SE3 wrist = probe.geometryPose("link4_collision_1", q);
  const double radiusSum = 0.045 + 0.05;
  for (double gap = 0.05; gap >= -0.03; gap -= 0.001) {
    FieldWorld w;
    w.world.addObstacle("ball", Shape::sphere(0.05),
                        translation(wrist.p + (radiusSum + gap) * Vector3::UnitZ()));
    FieldStep step(w);
    const FieldResult r = step.run(options, q, VectorX::Zero(6));
    ASSERT_TRUE(step.fields.tau.allFinite()) << gap;
    double bound = 0.0;
    Matrix6X J(6, 6);
    for (int k = 0; k < step.fields.status.activePairs; ++k) {
      const PairField& p = step.fields.forces[k];
      EXPECT_LE(p.force.norm(), options.obstacle.forceMax() * (1.0 + 1e-12));
      bodyPointJacobian(w.model, step.data, p.body, p.point, J);
      bound += J.topRows<3>().norm() * options.obstacle.forceMax();
    }
    EXPECT_LE(step.fields.tau.norm(), bound * (1.0 + 1e-12)) << gap;
    if (gap < -1e-6) {
      EXPECT_EQ(r, FieldResult::Penetration) << gap;
      EXPECT_GE(step.fields.status.penetratingPairs, 1);
      EXPECT_LT(step.fields.status.minDistance, 0.0);
    }
    if (gap < options.obstacle.rhoMin()) {
      // Other wrist geometry may already penetrate the ball.
      EXPECT_TRUE(r == FieldResult::Saturated || r == FieldResult::Penetration) << gap;
      EXPECT_GE(step.fields.status.saturatedPairs, 1) << gap;
    }
  }
}

TEST(ObstacleField, PenetrationWithoutABarrierIsNoPenetration) {
  // A force goal switches the hand's barrier against the surface it presses on off (range 0,
  // app/run/episode.cpp): that pair 1 cm deep is then intended contact, not a field penetration
  // (every servo tick of worlds/puma_press.yaml counted as one).
  const VectorX q = test::pumaReady();
  FieldWorld probe;
  const SE3 wrist = probe.geometryPose("link4_collision_1", q);
  FieldWorld w;
  w.world.addObstacle("ball", Shape::sphere(0.05),
                      translation(wrist.p + (0.045 + 0.05 - 0.01) * Vector3::UnitZ()));
  FieldStep step(w);
  ASSERT_EQ(step.run(obstaclesOnly(), q, VectorX::Zero(6)), FieldResult::Penetration);
  std::fill(step.fields.pairRange.begin(), step.fields.pairRange.end(), 0.0);
  EXPECT_NE(step.run(obstaclesOnly(), q, VectorX::Zero(6)), FieldResult::Penetration);
  EXPECT_EQ(step.fields.status.penetratingPairs, 0);
  EXPECT_LT(step.fields.status.minDistance, 0.0);  // still seen
}

/// The PUMA with only its wrist sphere (link4_collision_1) as geometry and a ball 4 cm above it:
/// exactly one pair.
FieldWorld wristBallWorld(const ObstacleMotion& motion = {}) {
  FieldWorld w;
  std::erase_if(w.world.geometries,
                [](const LinkGeometry& g) { return g.name != "link4_collision_1"; });
  w.world.selfPairs.clear();
  const VectorX q = test::pumaReady();
  const SE3 wrist = w.geometryPose("link4_collision_1", q);
  w.world.addObstacle(
      "ball", Shape::sphere(0.05),
      besides(geometry(w, "link4_collision_1"), wrist, Vector3::UnitZ(), 0.05, 0.04), motion);
  return w;
}

/// Joint velocity moving the wrist-ball pair's link point with velocity `pointVelocity`
/// (least squares through the point Jacobian).
VectorX jointVelocityFor(FieldStep& step, const FieldOptions& options, const VectorX& q,
                         const Vector3& pointVelocity) {
  step.run(options, q, VectorX::Zero(6));
  const PairField& p = step.fields.forces[0];
  Matrix6X J(6, 6);
  bodyPointJacobian(step.w.model, step.data, p.body, p.point, J);
  const Eigen::Matrix<double, 3, 6> Jp = J.topRows<3>();
  return Jp.completeOrthogonalDecomposition().solve(pointVelocity);
}

TEST(Damping, ZeroWhenSeparatingOrSlidingAndOpposesApproach) {
  const FieldWorld w = wristBallWorld();
  FieldStep step(w);
  FieldOptions plain = obstaclesOnly();
  FieldOptions damped = plain;
  damped.damping = true;
  damped.dampingGain = 80.0;
  const VectorX q = test::pumaReady();
  step.run(plain, q, VectorX::Zero(6));
  ASSERT_EQ(step.fields.status.activePairs, 1);
  const Vector3 n = step.fields.forces[0].normal;
  const VectorX tauStatic = step.fields.tau;
  const Vector3 tangent = n.unitOrthogonal();
  // Separating (ρ̇ = +0.2 m/s) and sliding (ρ̇ = 0): exactly the undamped field.
  for (const Vector3& vp : {Vector3(0.2 * n), Vector3(0.2 * tangent)}) {
    const VectorX v = jointVelocityFor(step, plain, q, vp);
    step.run(damped, q, v);
    EXPECT_EQ(step.fields.forces[0].dampingForce, 0.0);
    EXPECT_LT((step.fields.tau - tauStatic).norm(), 1e-12 * tauStatic.norm());
  }
  // Approaching at 0.2 m/s: F_d = k_d a² 0.2 along +n with a = 1 − ρ/ρ0 = 0.6, and its power on
  // the joint velocity is negative (it brakes the approach).
  // The damping is what the damped field adds to the undamped one at the same approach (whose
  // barrier is taken at its braking look-ahead).
  const VectorX v = jointVelocityFor(step, plain, q, -0.2 * n);
  step.run(plain, q, v);
  const VectorX tauApproach = step.fields.tau;
  step.run(damped, q, v);
  const PairField& p = step.fields.forces[0];
  EXPECT_NEAR(p.dampingForce, 80.0 * 0.36 * 0.2, 1e-9);
  EXPECT_NEAR(p.force.dot(n), p.barrierForce + p.dampingForce, 1e-9);
  const VectorX tauDamping = step.fields.tau - tauApproach;
  EXPECT_NEAR(tauDamping.dot(v), -p.dampingForce * 0.2, 1e-9);
}

TEST(Damping, MovingObstacleIsDampedOnlyWhileItApproaches) {
  const VectorX q = test::pumaReady();
  FieldOptions damped = obstaclesOnly();
  damped.damping = true;
  for (double speed : {0.2, -0.2}) {  // along −z: towards the wrist below it; then away
    ObstacleMotion motion;
    motion.type = MotionType::ConstantVelocity;
    motion.velocity = Vector3(0.0, 0.0, -speed);
    const FieldWorld w = wristBallWorld(motion);
    FieldStep step(w);
    step.run(damped, q, VectorX::Zero(6), 0.0);  // the arm at rest
    ASSERT_EQ(step.fields.status.activePairs, 1);
    const PairField& p = step.fields.forces[0];
    const double rhoDot = -p.normal.dot(step.cdata.proximities[0].otherVelocity);
    if (speed > 0) {
      EXPECT_NEAR(rhoDot, -0.2, 1e-9);
      EXPECT_NEAR(p.dampingForce, damped.dampingGain * 0.36 * 0.2, 1e-9);
    } else {
      EXPECT_NEAR(rhoDot, 0.2, 1e-9);
      EXPECT_EQ(p.dampingForce, 0.0);
    }
  }
}

TEST(Damping, CappedAtTheBarrierForceMax) {
  const FieldWorld w = wristBallWorld();
  FieldStep step(w);
  FieldOptions damped = obstaclesOnly();
  damped.damping = true;
  damped.dampingGain = 1e6;
  const VectorX q = test::pumaReady();
  step.run(damped, q, VectorX::Zero(6));
  const Vector3 n = step.fields.forces[0].normal;
  const VectorX v = jointVelocityFor(step, damped, q, -5.0 * n);
  step.run(damped, q, v);
  EXPECT_EQ(step.fields.forces[0].dampingForce, damped.obstacle.forceMax());
}

TEST(BrakingLookahead, AnApproachingPointMeetsItsBarrierAtRhoMinusItsBrakingDistance) {
  // The wrist ball 4 cm from the ball obstacle approaching at u = 0.2 m/s: the barrier is taken
  // at ρ − s, s = m_eff u² / (2 (1 − σ) F_max), m_eff = 1 / (J_nᵀ M⁻¹ J_n); at rest and moving
  // away, at ρ.
  const FieldWorld w = wristBallWorld();
  FieldStep step(w);
  const FieldOptions options = obstaclesOnly();
  const VectorX q = test::pumaReady();
  step.run(options, q, VectorX::Zero(6));
  ASSERT_EQ(step.fields.status.activePairs, 1);
  const PairField atRest = step.fields.forces[0];
  const Vector3 n = atRest.normal;
  EXPECT_EQ(atRest.barrierForce, options.obstacle.evaluate(atRest.distance).force);
  Data d(w.model);
  const VectorX Jn = step.fields.normalJacobians.col(0);
  const double mEff = 1.0 / Jn.dot(computeMinverse(w.model, d, q) * Jn);
  for (const double u : {0.2, -0.2}) {
    const VectorX v = jointVelocityFor(step, options, q, -u * n);
    step.run(options, q, v);
    const double s = std::max(0.0, u) * u * mEff /
                     (2.0 * (1.0 - options.yieldShare) * options.obstacle.forceMax());
    EXPECT_NEAR(step.fields.forces[0].barrierForce,
                options.obstacle.evaluate(atRest.distance - s).force, 1e-9)
        << u;
  }
  EXPECT_GT(step.fields.forces[0].barrierForce, 0.0);
}

TEST(BarrierYield, TheLawPushesAPointIntoItsBarrierWithAtMostSigmaFMax) {
  // The wrist ball's pair active; a law torque g + J_n f (a force f along n at the point on top
  // of gravity compensation) pushes the point toward the ball with −f: limited to σ F_max
  // = 100 N, a smaller push and a pull left as they are.
  const FieldWorld w = wristBallWorld();
  FieldStep step(w);
  const FieldOptions options = obstaclesOnly();
  const VectorX q = test::pumaReady();
  step.run(options, q, VectorX::Zero(6));
  ASSERT_EQ(step.fields.status.activePairs, 1);
  Data d(w.model);
  const VectorX g = computeGeneralizedGravity(w.model, d, q);
  const MatrixX Minv = computeMinverse(w.model, d, q);
  const VectorX Jn = step.fields.normalJacobians.col(0);
  auto push = [&](const VectorX& tau) {  // −m_eff J_nᵀ M⁻¹ (Γ − g)
    return -Jn.dot(Minv * (tau - g)) / Jn.dot(Minv * Jn);
  };
  const double limit = options.yieldShare * options.obstacle.forceMax();
  VectorX tau = g - 300.0 * Jn;
  EXPECT_NEAR(push(tau), 300.0, 1e-9);
  EXPECT_EQ(yieldToBarriers(options, step.fields, g, tau), 1);
  EXPECT_NEAR(push(tau), limit, 1e-9);
  EXPECT_NEAR((tau - (g - limit * Jn)).norm(), 0.0, 1e-9);
  for (const double f : {-50.0, 300.0}) {
    VectorX same = g + f * Jn;
    EXPECT_EQ(yieldToBarriers(options, step.fields, g, same), 0);
    EXPECT_EQ(same, g + f * Jn);
  }
  // Off (σ = 0): nothing changes.
  FieldOptions off = options;
  off.yieldShare = 0.0;
  tau = g - 300.0 * Jn;
  EXPECT_EQ(yieldToBarriers(off, step.fields, g, tau), 0);
  EXPECT_THROW(
      [&] {
        off.yieldShare = 1.0;
        checkFieldOptions(off, w.world);
      }(),
      LoadError);
}

TEST(DecoupledMapping, LinkPointAccelerationIsTheCommand) {
  // One pair on the forearm (a point moved by joints 1-3: J_p has rank 3): J_p M⁻¹ Γ = F*.
  FieldWorld w;
  const VectorX q = test::pumaReady();
  const SE3 forearm = w.geometryPose("link3_collision_1", q);
  w.world.addObstacle("ball", Shape::sphere(0.04),
                      besides(geometry(w, "link3_collision_1"), forearm,
                              across(forearm, -Vector3::UnitZ()), 0.04, 0.05));
  FieldStep step(w);
  FieldOptions options = obstaclesOnly();
  options.mapping = FieldMapping::Decoupled;
  options.obstacle = Barrier(0.01, 0.1, 100.0);  // F* [m/s²]
  step.run(options, q, VectorX::Zero(6));
  ASSERT_EQ(step.fields.status.activePairs, 1);
  const PairField& p = step.fields.forces[0];
  Data d(w.model);
  const MatrixX Minv = computeMinverse(w.model, d, q);
  Matrix6X J(6, 6);
  bodyPointJacobian(w.model, step.data, p.body, p.point, J);
  const Vector3 acceleration = J.topRows<3>() * Minv * step.fields.tau;
  const Vector3 command = p.barrierForce * p.normal;
  EXPECT_LT((acceleration - command).norm(), 1e-9 * command.norm())
      << acceleration.transpose() << " vs " << command.transpose();
  // Λ_p F* is what the point receives: J_pᵀ of it is the torque.
  EXPECT_LT((J.topRows<3>().transpose() * p.force - step.fields.tau).norm(),
            1e-12 * p.force.norm());
  // Passing the controller's M⁻¹ gives the same torque.
  const VectorX tau = step.fields.tau;
  step.run(options, q, VectorX::Zero(6), 0.0, &Minv);
  EXPECT_LT((step.fields.tau - tau).norm(), 1e-12 * tau.norm());
}

TEST(DecoupledMapping, PointsWithFewerThanThreeDofsGetFiniteCappedForces) {
  // Upper-arm and link-1 points move with 2 and 1 joints: Λ_p is singular in the other
  // directions, which are dropped; |Λ_p F*| stays within decoupledForceMax.
  FieldWorld w;
  const VectorX q = test::pumaReady();
  const SE3 upper = w.geometryPose("link2_collision_1", q);
  w.world.addObstacle("under_arm", Shape::sphere(0.04),
                      besides(geometry(w, "link2_collision_1"), upper,
                              across(upper, -Vector3::UnitZ()), 0.04, 0.03));
  const SE3 column = w.geometryPose("link1_collision_0", q);
  w.world.addObstacle(
      "by_column", Shape::sphere(0.04),
      besides(geometry(w, "link1_collision_0"), column, -Vector3::UnitX(), 0.04, 0.01));
  FieldStep step(w);
  FieldOptions options = obstaclesOnly();
  options.mapping = FieldMapping::Decoupled;
  options.obstacle = Barrier(0.01, 0.1, 100.0);
  options.decoupledForceMax = 300.0;
  step.run(options, q, VectorX::Zero(6));
  ASSERT_GE(step.fields.status.activePairs, 2);
  EXPECT_TRUE(step.fields.tau.allFinite());
  for (int k = 0; k < step.fields.status.activePairs; ++k) {
    EXPECT_LE(step.fields.forces[k].force.norm(), 300.0 * (1.0 + 1e-12));
    EXPECT_TRUE(step.fields.forces[k].force.allFinite());
  }
}

TEST(ObstacleOverrides, ReplaceTheBarrierOfTheirObstacleOnly) {
  FieldWorld w;
  std::erase_if(w.world.geometries, [](const LinkGeometry& g) {
    return g.name != "link4_collision_1" && g.name != "link3_collision_1";
  });
  w.world.selfPairs.clear();
  const VectorX q = test::pumaReady();
  const SE3 wrist = w.geometryPose("link4_collision_1", q);
  const SE3 forearm = w.geometryPose("link3_collision_1", q);
  w.world.addObstacle(
      "wrist_ball", Shape::sphere(0.05),
      besides(geometry(w, "link4_collision_1"), wrist, Vector3::UnitZ(), 0.05, 0.05));
  w.world.addObstacle("far_ball", Shape::sphere(0.04),
                      besides(geometry(w, "link3_collision_1"), forearm,
                              across(forearm, -Vector3::UnitZ()), 0.04, 0.2));
  FieldStep step(w);
  FieldOptions options = obstaclesOnly();
  // Each active pair's force is its obstacle's barrier at the pair's distance.
  auto check = [&](const Barrier& wrist, const Barrier& far) {
    step.run(options, q, VectorX::Zero(6));
    int farPairs = 0;
    for (int k = 0; k < step.fields.status.activePairs; ++k) {
      const PairField& p = step.fields.forces[k];
      const Barrier& b = p.obstacle == 0 ? wrist : far;
      EXPECT_NEAR(p.force.norm(), b.evaluate(p.distance).force, 1e-12) << p.obstacle;
      farPairs += p.obstacle == 1 ? 1 : 0;
    }
    return farPairs;
  };
  EXPECT_EQ(check(options.obstacle, options.obstacle), 0);  // the far ball is beyond ρ0 = 0.1
  // Twice η on the wrist ball, ρ0 = 0.3 m on the far one: the query range follows.
  const Barrier strong(0.01, 0.1, 200.0), wide(0.005, 0.3, 200.0);
  options.obstacleOverrides = {{0, strong}, {1, wide}};
  checkFieldOptions(options, w.world);
  EXPECT_EQ(proximityRange(options), 0.3);
  EXPECT_GE(check(strong, wide), 1);
  // η = 0 switches one obstacle off.
  options.obstacleOverrides = {{0, Barrier(0.0, 0.1, 200.0)}};
  step.run(options, q, VectorX::Zero(6));
  EXPECT_EQ(step.fields.status.activePairs, 0);
  EXPECT_EQ(step.fields.tau.norm(), 0.0);
}

TEST(ObstacleOverrides, BadOverridesAreLoadErrors) {
  FieldWorld w;
  w.world.addObstacle("ball", Shape::sphere(0.05), translation(1, 0, 0));
  auto message = [&](const FieldOptions& o) {
    try {
      checkFieldOptions(o, w.world);
    } catch (const LoadError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  FieldOptions o;
  EXPECT_EQ(message(o), "no error");
  o.obstacleOverrides = {{3, Barrier(0.01, 0.1, 10.0)}};
  EXPECT_EQ(message(o), "field override 0: no obstacle with index 3 (the world has 1)");
  o.obstacleOverrides = {{0, Barrier(0.01, 0.1, 10.0)}, {0, Barrier(0.02, 0.1, 10.0)}};
  EXPECT_EQ(message(o),
            "field override 1: obstacle 'ball' already has an override (hint: give each obstacle "
            "one barrier)");
  o.obstacleOverrides.clear();
  o.dampingGain = -1.0;
  EXPECT_EQ(message(o), "field options: dampingGain must be finite and ≥ 0");
}

TEST(FieldStatus, DistancesPerBodyEnergyAndActivePairs) {
  const FieldWorld w = obstacleWorld();
  FieldStep step(w);
  FieldOptions options;
  const VectorX q = test::pumaReady();
  const FieldResult r = step.run(options, q, VectorX::Zero(6));
  EXPECT_EQ(r, FieldResult::Saturated);  // the elbow ball
  const FieldStatus& s = step.fields.status;
  ASSERT_EQ(static_cast<int>(s.bodyDistance.size()), w.model.nbodies);
  // Brute force over the proximities.
  std::vector<double> bodyMin(w.model.nbodies, std::numeric_limits<double>::infinity());
  double overall = std::numeric_limits<double>::infinity();
  for (int k = 0; k < step.cdata.count; ++k) {
    const Proximity& p = step.cdata.proximities[k];
    bodyMin[p.body] = std::min(bodyMin[p.body], p.distance);
    if (p.obstacle >= 0) overall = std::min(overall, p.distance);
    if (p.obstacle < 0) {
      const int other = w.world.geometries[p.otherGeometry].body;
      bodyMin[other] = std::min(bodyMin[other], p.distance);
    }
  }
  for (int b = 0; b < w.model.nbodies; ++b) EXPECT_EQ(s.bodyDistance[b], bodyMin[b]) << b;
  EXPECT_EQ(s.minDistance, overall);
  EXPECT_LE(s.minDistance, 0.02 + 1e-9);  // the elbow ball is 2 cm from the elbow sphere
  double energy = 0.0;
  int active = 0;
  for (int k = 0; k < step.cdata.count; ++k) {
    const Proximity& p = step.cdata.proximities[k];
    if (p.obstacle < 0) continue;
    const BarrierValue b = options.obstacle.evaluate(p.distance);
    energy += b.potential;
    active += b.active ? 1 : 0;
  }
  EXPECT_EQ(s.activePairs, active);
  EXPECT_NEAR(s.obstacleEnergy, energy, 1e-12 * energy);
  EXPECT_EQ(s.energy, s.obstacleEnergy + s.selfEnergy + s.jointLimitEnergy);
  EXPECT_EQ(s.penetratingPairs, 0);
  EXPECT_GE(s.saturatedPairs, 1);
}

TEST(FieldRobustness, NonFiniteProximitiesAndStatesGiveFiniteTorques) {
  const FieldWorld w = obstacleWorld();
  FieldStep step(w);
  const FieldOptions options;
  const VectorX q = test::pumaReady();
  const VectorX v = VectorX::Zero(6);
  step.run(options, q, v);
  ASSERT_GE(step.cdata.count, 2);
  const int count = step.fields.status.activePairs;
  // A corrupt distance, then a zero normal: the pair is skipped, the others act.
  step.cdata.proximities[0].distance = std::nan("");
  EXPECT_EQ(computeFields(w.model, step.data, w.world, step.cdata, options, step.fields, q, v),
            FieldResult::NonFinite);
  EXPECT_TRUE(step.fields.tau.allFinite());
  EXPECT_EQ(step.fields.status.nonFiniteProximities, 1);
  EXPECT_LT(step.fields.status.activePairs, count);
  step.cdata.proximities[0].distance = 0.01;
  step.cdata.proximities[0].normal.setZero();
  EXPECT_EQ(computeFields(w.model, step.data, w.world, step.cdata, options, step.fields, q, v),
            FieldResult::NonFinite);
  EXPECT_TRUE(step.fields.tau.allFinite());
  // A non-finite state: zero torque.
  VectorX bad = q;
  bad[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(computeFields(w.model, step.data, w.world, step.cdata, options, step.fields, bad, v),
            FieldResult::NonFinite);
  EXPECT_EQ(step.fields.tau.norm(), 0.0);
}

TEST(GoalRanges, NoPairActsAtTheGoalConfiguration) {
  // pumaReady() as the goal: every sphere and the wall are within ρ0 there, the elbow ball inside
  // ρ_min. With each pair's range at half its distance at the goal, nothing acts at the goal.
  const FieldWorld w = obstacleWorld();
  FieldStep step(w);
  const FieldOptions options = obstaclesOnly();
  const VectorX goal = test::pumaReady();
  step.run(options, goal, VectorX::Zero(6));
  ASSERT_GE(step.fields.status.activePairs, 4);
  addGoalRanges(w.world, step.cdata, options, 0.5, step.fields);
  step.run(options, goal, VectorX::Zero(6));
  EXPECT_EQ(step.fields.status.activePairs, 0);
  EXPECT_EQ(step.fields.tau.norm(), 0.0);
  // Each pair within ρ0 at the goal has half its goal distance (at least 1 mm) as its range.
  for (int k = 0; k < step.cdata.count; ++k) {
    const Proximity& p = step.cdata.proximities[k];
    if (p.obstacle < 0) continue;
    EXPECT_NEAR(step.fields.pairRange[p.geometry * w.world.obstacles.size() + p.obstacle],
                std::max(0.5 * p.distance, 1e-3), 1e-15);
  }
  clearGoalRanges(step.fields);
  step.run(options, goal, VectorX::Zero(6));
  EXPECT_GE(step.fields.status.activePairs, 4);
}

TEST(GoalRanges, CompressedBarriersAreForcesOfTheirPotential) {
  // Ranges at 1.5 × each pair's distance (pairs closer than ρ0 / 1.5): those pairs act with
  // their barrier compressed, f_r(ρ) = f(ρ ρ0 / r) ≤ F_max, the others as before, and the torques
  // are still −∂U/∂q of the potentials.
  const FieldWorld w = obstacleWorld();
  FieldStep step(w);
  const FieldOptions options = obstaclesOnly();
  const VectorX q = test::pumaReady();
  step.run(options, q, VectorX::Zero(6));
  const VectorX uncompressed = step.fields.tau;
  addGoalRanges(w.world, step.cdata, options, 1.5, step.fields);
  step.run(options, q, VectorX::Zero(6));
  ASSERT_GE(step.fields.status.activePairs, 3);
  int compressed = 0;
  for (int k = 0; k < step.fields.status.activePairs; ++k) {
    const PairField& pair = step.fields.forces[k];
    const double r =
        step.fields.pairRange[pair.geometry * w.world.obstacles.size() + pair.obstacle];
    const double rho0 = options.obstacle.rho0();
    // Pairs with 1.5 ρ ≥ ρ0 keep ρ0 (r = +∞).
    const double compression = std::isfinite(r) ? rho0 / r : 1.0;
    ASSERT_GE(compression, 1.0);
    compressed += compression > 1.0 ? 1 : 0;
    const BarrierValue b = options.obstacle.evaluate(pair.distance * compression);
    EXPECT_NEAR(pair.barrierForce, b.force, 1e-12 * b.force);
    EXPECT_NEAR(pair.potential, b.potential / compression, 1e-12 * b.potential);
    EXPECT_LE(pair.barrierForce, options.obstacle.forceMax());
  }
  EXPECT_GE(compressed, 3);
  const VectorX tau = step.fields.tau;
  EXPECT_GT((tau - uncompressed).norm(), 1.0);
  const VectorX fd = test::minusEnergyGradient(step, options, q, 1e-6);
  EXPECT_LT((tau - fd).norm(), 1e-5 * tau.norm())
      << "tau " << tau.transpose() << "\n−∂U/∂q " << fd.transpose();
}

TEST(GoalRanges, JointLimitsOfAGoalNearOrOnTheLimit) {
  // Joint 2 of the goal 0.04 rad above its lower limit: its lower barrier gets the range 0.02 rad;
  // joint 3 of the goal on its upper limit: no upper barrier at all, not even past the limit.
  const FieldWorld w;
  FieldData fd(w.model, w.world);
  const FieldOptions options;
  VectorX goal = test::pumaReady();
  goal[1] = w.model.lowerPosition[1] + 0.04;
  goal[2] = w.model.upperPosition[2];
  addGoalJointRanges(w.model, goal, options, 0.5, fd);
  EXPECT_NEAR(fd.lowerRange[1], 0.02, 1e-12);
  EXPECT_EQ(fd.upperRange[2], 0.0);
  EXPECT_TRUE(std::isinf(fd.lowerRange[0]));
  auto torqueAt = [&](const VectorX& q) {
    VectorX tau = VectorX::Zero(6);
    int active = 0;
    addJointLimitField(w.model, options, q, tau, active, fd.lowerRange, fd.upperRange);
    return tau;
  };
  VectorX q = goal;
  EXPECT_EQ(torqueAt(q).norm(), 0.0);      // nothing acts at the goal
  q[1] = w.model.lowerPosition[1] + 0.01;  // inside the compressed range: f(0.01 · 0.1 / 0.02)
  EXPECT_NEAR(torqueAt(q)[1], options.jointRevolute.evaluate(0.05).force, 1e-9);
  q = goal;
  q[2] = w.model.upperPosition[2] + 0.01;  // past the limit the goal sits on
  EXPECT_EQ(torqueAt(q)[2], 0.0);
  clearGoalRanges(fd);
  EXPECT_LT(torqueAt(q)[2], -1.0);  // the barrier itself pushes back
}

TEST(FieldAllocation, ComputeFieldsAllocatesNothing) {
  // Every option on, M⁻¹ computed by computeFields itself. computeProximity is not
  // counted: FCL allocates inside its distance queries.
  const FieldWorld w = obstacleWorld();
  FieldStep step(w);
  FieldOptions options;
  options.damping = true;
  options.selfCollision = true;
  options.obstacleOverrides = {{1, Barrier(0.01, 0.12, 150.0)}};
  options.servoPeriod = 0.01;  // fields at 100 Hz: the stiffness bound acts on some pairs
  const VectorX q = test::pumaReady();
  const VectorX v = VectorX::Constant(6, 0.3);
  for (FieldMapping mapping : {FieldMapping::Jacobian, FieldMapping::Decoupled}) {
    options.mapping = mapping;
    step.run(options, q, v);
    ASSERT_GT(step.fields.status.activePairs, 3);
    EXPECT_GT(step.fields.status.limitedPairs, 0);
    EXPECT_EQ(test::allocationsDuring([&] {
                computeFields(w.model, step.data, w.world, step.cdata, options, step.fields, q, v);
              }),
              0);
  }
}

}  // namespace
}  // namespace cosmos
