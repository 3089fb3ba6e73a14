// inCollision (collision/collision_check.hpp) against the full proximity query: on random states
// of the Panda among boxes, cylinders, a sphere and a half-space, "some pair closer than the
// margin" must be the verdict of computeProximity's signed distances, for contact (margin 0), a
// clearance and a tolerated penetration, with fixed and moving obstacles; the reported pair must be
// one that is that close; the culling allocates nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "allocation_counter.hpp"
#include "collision/collision_check.hpp"
#include "core/kinematics.hpp"
#include "test_world.hpp"

namespace cosmos {
namespace {

SE3 at(double x, double y, double z, double yaw = 0.0) {
  return {Eigen::AngleAxisd(yaw, Vector3::UnitZ()).toRotationMatrix(), Vector3(x, y, z)};
}

/// A shelf-like scene around the Panda, cluttered enough that random states collide often.
CollisionModel clutter() {
  CollisionModel world = test::panda().robot;
  world.addObstacle("table", Shape::box(0.3, 0.5, 0.02), at(0.6, 0.0, 0.3, 0.1));
  world.addObstacle("post", Shape::cylinder(0.04, 0.6), at(0.45, -0.35, 0.6));
  world.addObstacle("can", Shape::cylinder(0.03, 0.12),
                    {Eigen::AngleAxisd(0.7, Vector3::UnitX()).toRotationMatrix(), {0.5, 0.2, 0.4}});
  world.addObstacle("ball", Shape::sphere(0.08), at(0.2, 0.45, 0.7));
  world.addObstacle("shelf", Shape::box(0.15, 0.3, 0.01), at(-0.4, 0.3, 0.5, -0.6));
  world.addObstacle("floor", Shape::halfSpace(), at(0.0, 0.0, -0.1));
  return world;
}

VectorX randomState(const Model& model, std::mt19937& rng) {
  VectorX q(model.nq);
  for (int i = 0; i < model.nq; ++i)
    q[i] =
        std::uniform_real_distribution<double>(model.lowerPosition[i], model.upperPosition[i])(rng);
  return q;
}

/// The smallest signed distance over every pair, from computeProximity with a ρ0 beyond the
/// scene: the reference verdict.
double minimumDistance(const CollisionModel& world, CollisionData& cdata, const Data& data,
                       double time) {
  computeProximity(world, cdata, data, 10.0, time);
  double d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < cdata.count; ++k) d = std::min(d, cdata.proximities[k].distance);
  return d;
}

/// Distance between the links of the pair inCollision reported (a merged capsule is reported by
/// its cylinder, and the contact may be on an end sphere: every geometry of the link counts),
/// recomputed with computeShapeDistance.
double hitDistance(const CollisionModel& world, const CollisionCheckData& check, const Data& data) {
  const CollisionPair& p = check.hit;
  auto place = [&](const LinkGeometry& g) { return data.oMi[g.body] * g.placement; };
  double d = std::numeric_limits<double>::infinity();
  for (const LinkGeometry& g : world.geometries) {
    if (g.link != world.geometries[p.geometry].link) continue;
    if (!p.self) {
      const Obstacle& o = world.obstacles[p.other];
      d = std::min(d,
                   computeShapeDistance(g.shape, place(g), o.shape, check.oMo[p.other]).distance);
      continue;
    }
    for (const LinkGeometry& h : world.geometries)
      if (h.link == world.geometries[p.other].link)
        d = std::min(d, computeShapeDistance(g.shape, place(g), h.shape, place(h)).distance);
  }
  return d;
}

// Near a boundary the two narrow phases (FCL collide vs distance) may disagree by their
// tolerances: GJK/EPA distances are good to 1e-5 m (tests/collision), so states whose minimum
// distance lies within 1e-5 m of the margin are not judged.
constexpr double kBoundaryBand = 1e-5;  // [m]

struct MarginCase {
  const char* name;
  double margin;  // [m]
};

class InCollisionMatchesProximity : public ::testing::TestWithParam<MarginCase> {};

TEST_P(InCollisionMatchesProximity, OnRandomStates) {
  const double margin = GetParam().margin;
  const Model& model = test::panda().model;
  const CollisionModel world = clutter();
  CollisionCheckData check(world);
  CollisionData cdata(world);
  Data data(model);
  std::mt19937 rng(11);
  int colliding = 0, free = 0;
  for (int k = 0; k < 400; ++k) {
    forwardKinematics(model, data, randomState(model, rng));
    const double d = minimumDistance(world, cdata, data, 0.0);
    const bool hit = inCollision(world, check, data, margin);
    if (std::abs(d - margin) < kBoundaryBand) continue;
    ASSERT_EQ(hit, d < margin) << "state " << k << ", minimum distance " << d;
    if (hit) {
      ++colliding;
      EXPECT_LT(hitDistance(world, check, data), margin + kBoundaryBand) << "state " << k;
    } else {
      ++free;
    }
  }
  // Both verdicts occur often enough for the comparison to mean something.
  EXPECT_GT(colliding, 40);
  EXPECT_GT(free, 40);
}

INSTANTIATE_TEST_SUITE_P(Margins, InCollisionMatchesProximity,
                         ::testing::Values(MarginCase{"contact", 0.0},
                                           MarginCase{"clearance_3cm", 0.03},
                                           MarginCase{"penetration_5mm", -0.005}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(InCollision, MovingObstacleIsCheckedWhereItIsAtTheQueryTime) {
  const Model& model = test::panda().model;
  CollisionModel world = test::panda().robot;
  ObstacleMotion motion;
  motion.type = MotionType::ConstantVelocity;
  motion.velocity = Vector3(0.0, 0.0, -0.5);  // [m/s]: from 1 m above the hand down through it
  Data data(model);
  forwardKinematics(model, data, test::ready());
  updateFramePlacements(model, data);
  const Vector3 hand = data.oMf[model.frameIndex("panda_hand")].p;
  world.addObstacle("falling", Shape::sphere(0.05), at(hand.x(), hand.y(), hand.z() + 1.0), motion);
  CollisionCheckData check(world);
  CollisionData cdata(world);
  for (double t : {0.0, 1.0, 1.8, 2.0, 2.2, 4.0}) {
    const double d = minimumDistance(world, cdata, data, t);
    EXPECT_EQ(inCollision(world, check, data, 0.0, t), d < 0.0) << "t = " << t << ", d = " << d;
  }
  EXPECT_FALSE(inCollision(world, check, data, 0.0, 0.0));
  EXPECT_TRUE(inCollision(world, check, data, 0.0, 2.0));  // the ball is at the hand
  EXPECT_FALSE(check.hit.self);
  EXPECT_EQ(world.obstacles[check.hit.other].name, "falling");
}

// FCL's libccd narrow phase allocates its solver objects per pair (fcl/narrowphase/detail/
// convexity_based_algorithm/gjk_libccd-inl.h, createGJKObject); everything before it must not.
TEST(InCollision, AllocatesNothingBeforeTheNarrowPhase) {
  const Model& model = test::panda().model;
  const CollisionModel world = clutter();
  CollisionCheckData check(world);
  Data data(model);
  std::mt19937 rng(3);
  int cullOnly = 0;
  for (int k = 0; k < 200; ++k) {
    forwardKinematics(model, data, randomState(model, rng));
    for (const double margin : {0.0, 0.02}) {
      const long allocations =
          test::allocationsDuring([&] { inCollision(world, check, data, margin); });
      if (check.narrowPhaseCount > 0) continue;
      ++cullOnly;
      EXPECT_EQ(allocations, 0) << "state " << k << ", margin " << margin;
    }
  }
  EXPECT_GT(cullOnly, 10);
}

}  // namespace
}  // namespace cosmos
