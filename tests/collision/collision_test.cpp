// cosmos_collision: closed-form distances, closest points and normals for primitive pairs (both
// argument orders, FCL issue #504), penetration, the ρ0 cut, the Panda's collision geometry and
// self pairs, and load errors with their messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "collision/collision_model.hpp"
#include "collision/fixtures.hpp"
#include "core/error.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"

namespace cosmos {
namespace {

using test::at;
using test::messageOf;
using test::rotated;

const std::string kPanda = std::string(COSMOS_ROBOTS_DIR) + "/panda.urdf";

// Tolerances: FCL's GJK (libccd) stops at distance_tolerance 1e-6; its witness points on curved
// shapes and the EPA points of penetrating pairs are good to about 1e-4 m (measured ≤ 7e-5).
constexpr double kDistanceTol = 1e-5;     // [m]
constexpr double kPenetrationTol = 1e-4;  // [m], EPA
constexpr double kPointTol = 2e-4;        // [m]
constexpr double kNormalTol = 2e-3;       // unit vector, from points good to 2e-4 over ≥ 0.05 m
// Penetrating: the normal is (pA − pB)/d from EPA points good to 1e-4 m over a 0.05 m depth.
constexpr double kPenetrationNormalTol = 1e-2;

struct DistanceCase {
  const char* name;
  Shape a;
  SE3 X_WA;
  Shape b;
  SE3 X_WB;
  double distance;
  Vector3 pointOnA, pointOnB, normal;
  double pointTol = kPointTol;  // [m]
};

std::vector<DistanceCase> distanceCases() {
  const Vector3 u = Vector3(1, 1, 1).normalized();
  const Vector3 c = Vector3(0, 0.6, 0.8);
  const Vector3 axis30(0.5, 0.0, std::sqrt(3.0) / 2.0);
  const Vector3 lowEnd = Vector3(0, 0, 1) - 0.2 * axis30;
  const double capsuleLow = lowEnd.z() - 0.05;
  return {
      {"sphere_sphere",
       Shape::sphere(0.1),
       at(0, 0, 0),
       Shape::sphere(0.2),
       at(1, 0, 0),
       0.7,
       {0.1, 0, 0},
       {0.8, 0, 0},
       {-1, 0, 0}},
      {"sphere_sphere_diagonal",
       Shape::sphere(0.1),
       at(0, 0, 0),
       Shape::sphere(0.1),
       at(0.3, 0.4, 0),
       0.3,
       {0.06, 0.08, 0},
       {0.24, 0.32, 0},
       {-0.6, -0.8, 0}},
      {"sphere_box_face",
       Shape::sphere(0.1),
       at(0, 0, 0.5),
       Shape::box(0.2, 0.3, 0.1),
       at(0, 0, 0),
       0.3,
       {0, 0, 0.4},
       {0, 0, 0.1},
       {0, 0, 1}},
      {"sphere_box_corner",
       Shape::sphere(0.1),
       at(1, 1, 1),
       Shape::box(0.5, 0.5, 0.5),
       at(0, 0, 0),
       std::sqrt(0.75) - 0.1,
       Vector3(1, 1, 1) - 0.1 * u,
       {0.5, 0.5, 0.5},
       u},
      {"box_sphere_face",
       Shape::box(0.2, 0.3, 0.1),
       at(0, 0, 0),
       Shape::sphere(0.1),
       at(0, 0, 0.5),
       0.3,
       {0, 0, 0.1},
       {0, 0, 0.4},
       {0, 0, -1}},
      {"box_box_axis_aligned",
       Shape::box(0.1, 0.1, 0.1),
       at(0, 0, 0),
       Shape::box(0.2, 0.2, 0.2),
       at(1, 0.3, 0.3),
       0.7,
       {0.1, 0.1, 0.1},
       {0.8, 0.1, 0.1},
       {-1, 0, 0}},
      {"box_box_corner_gap",
       Shape::box(0.1, 0.1, 0.1),
       at(0, 0, 0),
       Shape::box(0.2, 0.2, 0.2),
       at(1, 0.3, 0.35),
       std::sqrt(0.49 + 0.0025),
       {0.1, 0.1, 0.1},
       {0.8, 0.1, 0.15},
       -Vector3(0.7, 0, 0.05).normalized()},
      {"capsule_sphere_side",
       Shape::capsule(0.05, 0.4),
       at(0, 0, 0),
       Shape::sphere(0.1),
       at(0.5, 0, 0.1),
       0.35,
       {0.05, 0, 0.1},
       {0.4, 0, 0.1},
       {-1, 0, 0}},
      {"capsule_sphere_end", Shape::capsule(0.05, 0.4), at(0, 0, 0), Shape::sphere(0.1),
       at(0, 0.3, 0.6), 0.35, Vector3(0, 0, 0.2) + 0.05 * c, Vector3(0, 0.3, 0.6) - 0.1 * c, -c},
      {"sphere_capsule_side",
       Shape::sphere(0.1),
       at(0.5, 0, 0.1),
       Shape::capsule(0.05, 0.4),
       at(0, 0, 0),
       0.35,
       {0.4, 0, 0.1},
       {0.05, 0, 0.1},
       {1, 0, 0}},
      {"sphere_halfspace",
       Shape::sphere(0.1),
       at(0.2, 0.3, 0.5),
       Shape::halfSpace(),
       at(0, 0, 0),
       0.4,
       {0.2, 0.3, 0.4},
       {0.2, 0.3, 0},
       {0, 0, 1}},
      {"halfspace_sphere",
       Shape::halfSpace(),
       at(0, 0, 0),
       Shape::sphere(0.1),
       at(0.2, 0.3, 0.5),
       0.4,
       {0.2, 0.3, 0},
       {0.2, 0.3, 0.4},
       {0, 0, -1}},
      {"sphere_halfspace_tilted",
       Shape::sphere(0.1),
       at(0.3, 0, 0.2),
       Shape::halfSpace(),
       rotated(Vector3::UnitX(), -M_PI / 2, {0, -1, 0}),
       0.9,
       {0.3, -0.1, 0.2},
       {0.3, -1, 0.2},
       {0, 1, 0}},
      {"capsule_halfspace_tilted",
       Shape::capsule(0.05, 0.4),
       rotated(Vector3::UnitY(), M_PI / 6, {0, 0, 1}),
       Shape::halfSpace(),
       at(0, 0, 0),
       capsuleLow,
       {lowEnd.x(), 0, capsuleLow},
       {lowEnd.x(), 0, 0},
       {0, 0, 1}},
      {"cylinder_sphere_side",
       Shape::cylinder(0.1, 0.4),
       at(0, 0, 0),
       Shape::sphere(0.1),
       at(0.5, 0, 0.1),
       0.3,
       {0.1, 0, 0.1},
       {0.4, 0, 0.1},
       {-1, 0, 0}},
      {"cone_sphere_apex",
       Shape::cone(0.1, 0.2),
       at(0, 0, 0),
       Shape::sphere(0.05),
       at(0, 0, 0.5),
       0.35,
       {0, 0, 0.1},
       {0, 0, 0.45},
       {0, 0, -1},
       // Generic GJK from a vertex to a sphere: the distance is good to 1e-6 m but the sphere's
       // point slides by up to 3e-4 m (measured 2.5e-4).
       5e-4},
      {"cone_halfspace_apex_down",
       Shape::cone(0.1, 0.2),
       rotated(Vector3::UnitX(), M_PI, {0.2, 0, 1}),
       Shape::halfSpace(),
       at(0, 0, 0),
       0.9,
       {0.2, 0, 0.9},
       {0.2, 0, 0},
       {0, 0, 1}},
      // Penetration: negative distance, A's point deepest in B, normal still pushes A out.
      {"sphere_sphere_penetrating",
       Shape::sphere(0.1),
       at(0, 0, 0),
       Shape::sphere(0.1),
       at(0.15, 0, 0),
       -0.05,
       {0.1, 0, 0},
       {0.05, 0, 0},
       {-1, 0, 0}},
      {"sphere_box_penetrating",
       Shape::sphere(0.1),
       at(0, 0, 0.15),
       Shape::box(0.1, 0.1, 0.1),
       at(0, 0, 0),
       -0.05,
       {0, 0, 0.05},
       {0, 0, 0.1},
       {0, 0, 1}},
      {"sphere_halfspace_penetrating",
       Shape::sphere(0.1),
       at(0, 0, 0.05),
       Shape::halfSpace(),
       at(0, 0, 0),
       -0.05,
       {0, 0, -0.05},
       {0, 0, 0},
       {0, 0, 1}},
  };
}

class ClosedForm : public testing::TestWithParam<DistanceCase> {};

TEST_P(ClosedForm, DistancePointsAndNormal) {
  const DistanceCase& c = GetParam();
  const ShapeDistance r = computeShapeDistance(c.a, c.X_WA, c.b, c.X_WB);
  EXPECT_NEAR(r.distance, c.distance, c.distance < 0 ? kPenetrationTol : kDistanceTol);
  EXPECT_LT((r.pointOnA - c.pointOnA).norm(), c.pointTol) << r.pointOnA.transpose();
  EXPECT_LT((r.pointOnB - c.pointOnB).norm(), c.pointTol) << r.pointOnB.transpose();
  EXPECT_LT((r.normal - c.normal.normalized()).norm(),
            c.distance < 0 ? kPenetrationNormalTol : kNormalTol)
      << r.normal.transpose();
  EXPECT_NEAR(r.normal.norm(), 1.0, 1e-12);
}

// FCL issue #504: nearest points reported in the wrong order. Swapping the arguments must swap
// the points and reverse the normal.
TEST_P(ClosedForm, SwappedArgumentsSwapPoints) {
  const DistanceCase& c = GetParam();
  const ShapeDistance r = computeShapeDistance(c.b, c.X_WB, c.a, c.X_WA);
  EXPECT_NEAR(r.distance, c.distance, c.distance < 0 ? kPenetrationTol : kDistanceTol);
  EXPECT_LT((r.pointOnA - c.pointOnB).norm(), c.pointTol) << r.pointOnA.transpose();
  EXPECT_LT((r.pointOnB - c.pointOnA).norm(), c.pointTol) << r.pointOnB.transpose();
  EXPECT_LT((r.normal + c.normal.normalized()).norm(),
            c.distance < 0 ? kPenetrationNormalTol : kNormalTol)
      << r.normal.transpose();
}

INSTANTIATE_TEST_SUITE_P(Primitives, ClosedForm, testing::ValuesIn(distanceCases()),
                         [](const testing::TestParamInfo<DistanceCase>& info) {
                           return std::string(info.param.name);
                         });

TEST(ShapeDistance, TwoHalfSpacesAreRejected) {
  EXPECT_THROW(computeShapeDistance(Shape::halfSpace(), SE3{}, Shape::halfSpace(), at(0, 0, 1)),
               std::invalid_argument);
}

// ---- Panda ----------------------------------------------------------------------------------

VectorX pandaPose(const Model& model) {
  VectorX q(model.nq);
  q << 0.3, -0.4, 0.2, -2.0, 0.1, 1.6, 0.7;
  return q;
}

TEST(PandaCollision, GeometryIsOnTheLinksBodies) {
  const Model model = loadUrdf(kPanda);
  CollisionOptions unfused;
  unfused.fuseCapsules = false;
  const CollisionModel collision = loadCollisionModel(model, kPanda, unfused);
  ASSERT_EQ(collision.geometries.size(), 30u);  // 3 per link, 6 on links 5 and 7
  std::vector<int> perBody(model.nbodies, 0);
  for (const LinkGeometry& g : collision.geometries) {
    const int k = g.link.back() - '0';  // panda_linkK: link K is body K (link0 is the root)
    EXPECT_EQ(g.body, k) << g.name;
    ++perBody[g.body];
  }
  EXPECT_EQ(perBody, (std::vector<int>{3, 3, 3, 3, 3, 6, 3, 6}));

  // Link 7's capsule: cylinder r 0.04, length 0.14 centred at z = 0.01, spheres at z = −0.06, 0.08.
  for (const LinkGeometry& g : collision.geometries) {
    if (g.name == "panda_link7_collision_0") {
      EXPECT_EQ(g.shape.type, ShapeType::Cylinder);
      EXPECT_DOUBLE_EQ(g.shape.size.x(), 0.04);
      EXPECT_DOUBLE_EQ(g.shape.size.z(), 0.14);
      EXPECT_LT((g.placement.p - Vector3(0, 0, 0.01)).norm(), 1e-12);
    }
    if (g.name == "panda_link7_collision_2") {
      EXPECT_EQ(g.shape.type, ShapeType::Sphere);
      EXPECT_LT((g.placement.p - Vector3(0, 0, 0.08)).norm(), 1e-12);
    }
  }
}

// Every cylinder of the Panda's URDF has spheres of its radius on both end faces: each becomes
// one capsule, and its distance to anything is the least of the three parts' distances.
TEST(PandaCollision, CylinderWithEndSpheresIsFusedIntoACapsule) {
  const Model model = loadUrdf(kPanda);
  CollisionOptions unfusedOptions;
  unfusedOptions.fuseCapsules = false;
  const CollisionModel fused = loadCollisionModel(model, kPanda);
  const CollisionModel unfused = loadCollisionModel(model, kPanda, unfusedOptions);
  ASSERT_EQ(fused.geometries.size(), 10u);
  Data data(model);
  forwardKinematics(model, data, pandaPose(model));
  const Shape ball = Shape::sphere(0.03);
  for (const LinkGeometry& capsule : fused.geometries) {
    EXPECT_EQ(capsule.shape.type, ShapeType::Capsule) << capsule.name;
    const SE3 X_WC = data.oMi[capsule.body] * capsule.placement;
    for (const Vector3& p :
         {Vector3(0.5, 0.1, 0.4), Vector3(0.0, 0.4, 0.9), Vector3(-0.3, 0, 0.2)}) {
      const SE3 X_WO{Matrix3::Identity(), p};
      double parts = 1e9;
      for (const LinkGeometry& g : unfused.geometries)
        if (g.link == capsule.link &&
            (g.name == capsule.name ||
             (g.placement.p - capsule.placement.p).norm() <= 0.5 * capsule.shape.size.z() + 1e-9))
          parts = std::min(
              parts,
              computeShapeDistance(g.shape, data.oMi[g.body] * g.placement, ball, X_WO).distance);
      EXPECT_NEAR(computeShapeDistance(capsule.shape, X_WC, ball, X_WO).distance, parts, 1e-9)
          << capsule.name;
    }
  }
}

TEST(PandaCollision, SelfPairsExcludeSameAndAdjacentBodies) {
  const Model model = loadUrdf(kPanda);
  const CollisionModel collision = loadCollisionModel(model, kPanda);
  const auto& g = collision.geometries;
  int expected = 0;
  for (size_t i = 0; i < g.size(); ++i)
    for (size_t j = i + 1; j < g.size(); ++j)
      if (std::abs(g[i].body - g[j].body) > 1) ++expected;  // serial chain: parent = body − 1
  EXPECT_EQ(static_cast<int>(collision.selfPairs.size()), expected);
  for (const CollisionPair& p : collision.selfPairs) {
    const int a = g[p.geometry].body, b = g[p.other].body;
    EXPECT_NE(a, b);
    EXPECT_NE(model.parent[a], b);
    EXPECT_NE(model.parent[b], a);
    EXPECT_TRUE(p.self);
  }

  CollisionOptions options;
  options.disabledLinkPairs = {{"panda_link3", "panda_link1"}};
  const CollisionModel fewer = loadCollisionModel(model, kPanda, options);
  EXPECT_EQ(fewer.selfPairs.size(), collision.selfPairs.size() - 1u);  // one capsule each
  for (const CollisionPair& p : fewer.selfPairs) {
    const std::string& a = fewer.geometries[p.geometry].link;
    const std::string& b = fewer.geometries[p.other].link;
    EXPECT_FALSE((a == "panda_link1" && b == "panda_link3") ||
                 (a == "panda_link3" && b == "panda_link1"));
  }
}

TEST(PandaCollision, SphereNearHandMatchesCapsuleClosedForm) {
  const Model model = loadUrdf(kPanda);
  CollisionModel collision = loadCollisionModel(model, kPanda);
  Data data(model);
  forwardKinematics(model, data, pandaPose(model));

  // Sphere centre in link 7's frame, beside the capsule's segment z ∈ [−0.06, 0.08] (radius
  // 0.04) on the side away from the finger mount.
  const Vector3 c7(-0.1, -0.08, 0.0);
  const double radius = 0.05;
  const double expected = std::hypot(c7.x(), c7.y()) - 0.04 - radius;  // ≈ 0.038 m
  const int ball = collision.addObstacle("ball", Shape::sphere(radius),
                                         SE3{Matrix3::Identity(), data.oMi[7].actPoint(c7)});
  CollisionData cdata(collision);
  computeProximity(collision, cdata, data, 0.1);

  double best = 1e9;
  const Proximity* closest = nullptr;
  for (int k = 0; k < cdata.count; ++k) {
    const Proximity& p = cdata.proximities[k];
    EXPECT_LT(p.distance, 0.1);
    if (p.obstacle != ball || p.body != 7) continue;
    const std::string& name = collision.geometries[p.geometry].name;
    if (name != "panda_link7_collision_0" && name != "panda_link7_collision_1" &&
        name != "panda_link7_collision_2")
      continue;
    if (p.distance < best) {
      best = p.distance;
      closest = &p;
    }
  }
  ASSERT_NE(closest, nullptr);
  EXPECT_NEAR(best, expected, kDistanceTol);
  const Vector3 centre = collision.obstacles[ball].pose.p;
  EXPECT_NEAR((closest->pointOnOther - centre).norm(), radius, kPointTol);
  const Vector3 onAxis = data.oMi[7].actPoint(Vector3(0, 0, 0));  // segment point nearest c7
  EXPECT_NEAR((closest->pointOnLink - onAxis).norm(), 0.04, kPointTol);
  EXPECT_LT((closest->normal - (closest->pointOnLink - closest->pointOnOther) / best).norm(), 1e-9);
  EXPECT_LT((closest->normal + (centre - onAxis).normalized()).norm(), kNormalTol);

  // With ρ0 below that distance the capsule is not reported.
  computeProximity(collision, cdata, data, 0.02);
  for (int k = 0; k < cdata.count; ++k) {
    EXPECT_LT(cdata.proximities[k].distance, 0.02);
    if (cdata.proximities[k].obstacle == ball) {
      EXPECT_NE(collision.geometries[cdata.proximities[k].geometry].name,
                "panda_link7_collision_0");
    }
  }
}

TEST(PandaCollision, FarObstacleIsCulledBeforeTheNarrowPhase) {
  const Model model = loadUrdf(kPanda);
  CollisionModel collision = loadCollisionModel(model, kPanda);
  Data data(model);
  forwardKinematics(model, data, pandaPose(model));
  CollisionData without(collision);
  computeProximity(collision, without, data, 0.1);

  collision.addObstacle("far", Shape::box(0.5, 0.5, 0.5), at(10, 0, 0));
  CollisionData with(collision);
  // One pair per link geometry but the base's (fixed to the world: an invariant pair).
  const auto base = std::count_if(collision.geometries.begin(), collision.geometries.end(),
                                  [](const LinkGeometry& g) { return g.body == 0; });
  EXPECT_EQ(with.pairs.size(), without.pairs.size() + collision.geometries.size() - base);
  computeProximity(collision, with, data, 0.1);
  EXPECT_EQ(with.narrowPhaseCount, without.narrowPhaseCount);
  EXPECT_EQ(with.count, without.count);
}

TEST(PandaCollision, ProximitiesMatchOneOffQueries) {
  const Model model = loadUrdf(kPanda);
  CollisionModel collision = loadCollisionModel(model, kPanda);
  collision.addObstacle("table", Shape::halfSpace(), at(0, 0, -0.1));
  collision.addObstacle("box", Shape::box(0.1, 0.2, 0.3), at(0.5, 0.3, 0.4));
  Data data(model);
  forwardKinematics(model, data, pandaPose(model));
  CollisionData cdata(collision);
  const double rho0 = 100.0;  // [m] everything is within it
  computeProximity(collision, cdata, data, rho0);
  ASSERT_EQ(cdata.count, static_cast<int>(cdata.pairs.size()));
  for (int k = 0; k < cdata.count; ++k) {
    const Proximity& p = cdata.proximities[k];
    const LinkGeometry& g = collision.geometries[p.geometry];
    const SE3 X_WA = data.oMi[g.body] * g.placement;
    ShapeDistance r;
    if (p.obstacle >= 0) {
      EXPECT_EQ(p.otherGeometry, -1);
      const Obstacle& o = collision.obstacles[p.obstacle];
      r = computeShapeDistance(g.shape, X_WA, o.shape, o.pose);
    } else {
      const LinkGeometry& h = collision.geometries[p.otherGeometry];
      r = computeShapeDistance(g.shape, X_WA, h.shape, data.oMi[h.body] * h.placement);
    }
    EXPECT_DOUBLE_EQ(p.distance, r.distance) << g.name;
    EXPECT_EQ(p.body, g.body);
    EXPECT_NEAR(p.normal.norm(), 1.0, 1e-9);
  }
}

// ---- Unbounded obstacles (half-spaces) beside many others -----------------------------------

// A floor through link 1 of the Panda: link 2 (joint 2's axis is horizontal) is within ρ0 of it.
// The base and link 1 (turning about the floor's normal) are invariant pairs, never queried.
constexpr double kFloorHeight = 0.1;  // [m]

/// Checks data.proximities against every pair of the model queried one by one
/// (computeShapeDistance): the pairs closer than ρ0, in pair order, with the same distances.
/// Returns how many of them are with obstacle `obstacle`.
int expectProximitiesMatchBruteForce(const CollisionModel& model, const CollisionData& data,
                                     const Data& robotData, double rho0, int obstacle) {
  int k = 0, withObstacle = 0;
  for (const CollisionPair& pair : model.allPairs()) {
    const LinkGeometry& g = model.geometries[pair.geometry];
    const Shape& other =
        pair.self ? model.geometries[pair.other].shape : model.obstacles[pair.other].shape;
    const SE3 X_WO = pair.self ? robotData.oMi[model.geometries[pair.other].body] *
                                     model.geometries[pair.other].placement
                               : model.obstacles[pair.other].pose;
    const double d =
        computeShapeDistance(g.shape, robotData.oMi[g.body] * g.placement, other, X_WO).distance;
    if (d >= rho0) continue;
    if (k >= data.count) {
      ADD_FAILURE() << "missing " << g.name << " with " << (pair.self ? "geometry " : "obstacle ")
                    << pair.other;
      return withObstacle;
    }
    const Proximity& p = data.proximities[k++];
    EXPECT_EQ(p.geometry, pair.geometry);
    EXPECT_EQ(pair.self ? p.otherGeometry : p.obstacle, pair.other) << g.name;
    EXPECT_DOUBLE_EQ(p.distance, d) << g.name << " with " << pair.other;
    if (!pair.self && pair.other == obstacle) ++withObstacle;
  }
  EXPECT_EQ(k, data.count);
  return withObstacle;
}

// A half-space's box is infinite: FCL's dynamic AABB tree, built from it and 15 or more boxes in
// a row (insertion makes a chain, which setup() rebalances top-down and then bottom-up), found no
// finite merged size in HierarchyTree::bottomup and dereferenced a null node. Half-spaces now
// stay out of the tree and are tested every query: with a tilted wall among boxes and spheres in
// a row beside the Panda and a floor after them, the pairs are those a one-by-one query gives.
TEST(UnboundedObstacles, HalfSpacesBesideManyObstaclesMatchBruteForce) {
  const Model model = loadUrdf(kPanda);
  const double rho0 = 0.3;  // [m]
  for (const int n : {15, 16, 40}) {
    CollisionModel world = loadCollisionModel(model, kPanda);
    std::mt19937 random(7);
    std::uniform_real_distribution<double> size(0.02, 0.1);  // [m]
    int wall = -1;
    for (int k = 0; k < n; ++k) {
      if (k == n / 2)
        wall = world.addObstacle("wall", Shape::halfSpace(),
                                 rotated({1, 1, 0}, 2.0, {0.0, -0.7, 0.0}));  // normal tilted
      world.addObstacle(std::to_string(k),
                        k % 2 == 0 ? Shape::box(size(random), size(random), size(random))
                                   : Shape::sphere(size(random)),
                        at(0.4, -0.8 + 0.1 * k, 0.5));
    }
    const int floor = world.addObstacle("floor", Shape::halfSpace(), at(0, 0, kFloorHeight));
    CollisionData cdata(world);
    Data data(model);
    for (int trial = 0; trial < 4; ++trial) {
      VectorX q = pandaPose(model);
      q[1] += 0.3 * trial;  // the arm leans towards the floor
      forwardKinematics(model, data, q);
      computeProximity(world, cdata, data, rho0);
      EXPECT_GT(expectProximitiesMatchBruteForce(world, cdata, data, rho0, floor), 0) << n;
      EXPECT_GT(expectProximitiesMatchBruteForce(world, cdata, data, rho0, wall), 0) << n;
    }
  }
}

// The floor alone: the tree holds nothing; far below the arm, its pairs never reach the narrow
// phase (the link boxes inflated by ρ0 do not reach its plane).
TEST(UnboundedObstacles, FloorAloneIsFoundNearAndCulledFar) {
  const Model model = loadUrdf(kPanda);
  Data data(model);
  forwardKinematics(model, data, pandaPose(model));
  const double rho0 = 0.3;  // [m]
  const CollisionModel selfOnly = loadCollisionModel(model, kPanda);
  CollisionData selfData(selfOnly);
  computeProximity(selfOnly, selfData, data, rho0);

  CollisionModel near = selfOnly;
  const int floor = near.addObstacle("floor", Shape::halfSpace(), at(0, 0, kFloorHeight));
  CollisionData nearData(near);
  computeProximity(near, nearData, data, rho0);
  EXPECT_GT(expectProximitiesMatchBruteForce(near, nearData, data, rho0, floor), 0);

  CollisionModel far = selfOnly;
  far.addObstacle("floor", Shape::halfSpace(), at(0, 0, -5.0));
  CollisionData farData(far);
  computeProximity(far, farData, data, rho0);
  EXPECT_EQ(farData.narrowPhaseCount, selfData.narrowPhaseCount);
  EXPECT_EQ(farData.count, selfData.count);
}

// ---- The bounding-capsule pre-test -----------------------------------------------------------

// A long capsule tilted 45° has a broad-phase box (FCL: the cube around its bounding sphere) that
// holds points 0.4 m from it: a ball there passes the box test, and the pre-test (distance of the
// bounding capsules' segments less their radii ≥ ρ0) keeps it out of the narrow phase; 5 cm from
// the capsule it is queried and found.
TEST(BoundingCapsules, FarPairInsideTheBoxIsNotQueried) {
  const Model model = loadUrdf(kPanda);
  Data data(model);
  forwardKinematics(model, data, pandaPose(model));
  const SE3 X_WC = rotated(Vector3::UnitX(), M_PI / 4, Vector3(0.3, 0.2, 0.6));
  CollisionModel world;
  world.geometries.push_back(
      {"rod", "panda_link3", 3, data.oMi[3].inverse() * X_WC, Shape::capsule(0.01, 1.0)});
  const double rho0 = 0.1;  // [m]
  for (const double gap : {0.4, 0.05}) {
    CollisionModel w = world;
    w.addObstacle("ball", Shape::sphere(0.01), at(0.3 + gap + 0.02, 0.2, 0.6));
    CollisionData cdata(w);
    computeProximity(w, cdata, data, rho0);
    EXPECT_EQ(cdata.narrowPhaseCount, gap < rho0 ? 1 : 0) << gap;
    ASSERT_EQ(cdata.count, gap < rho0 ? 1 : 0) << gap;
    if (gap < rho0) {
      EXPECT_NEAR(cdata.proximities[0].distance, gap, 1e-12);
    }
  }
}

// Obstacles of every shape around the Panda in random postures: the proximities are, bit for bit
// and in pair order, those of every pair queried one by one (the pre-test rejects only pairs the
// narrow phase finds at ρ0 or beyond).
TEST(BoundingCapsules, ProximitiesEqualOneByOneQueriesBitForBit) {
  const Model model = loadUrdf(kPanda);
  CollisionModel world = loadCollisionModel(model, kPanda);
  const auto sphere = std::make_shared<const TriangleMesh>(test::icosphere(0.05, 1));
  const Shape shapes[] = {Shape::sphere(0.04),       Shape::box(0.02, 0.05, 0.08),
                          Shape::capsule(0.03, 0.2), Shape::cylinder(0.04, 0.15),
                          Shape::cone(0.05, 0.1),    Shape::convexMesh(sphere),
                          Shape::mesh(sphere)};
  std::mt19937 random(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 35; ++k)
    world.addObstacle(std::to_string(k), shapes[k % 7],
                      rotated(Vector3(u(random), u(random), u(random)), M_PI * u(random),
                              Vector3(0.6 * u(random), 0.6 * u(random), 0.5 + 0.4 * u(random))));
  CollisionData cdata(world);
  Data data(model);
  const double rho0 = 0.15;  // [m]
  int found = 0;
  for (int posture = 0; posture < 20; ++posture) {
    VectorX q = pandaPose(model);
    for (int j = 0; j < model.nq; ++j) q[j] += 0.5 * u(random);
    forwardKinematics(model, data, q);
    computeProximity(world, cdata, data, rho0);
    int k = 0;
    for (const CollisionPair& pair : cdata.pairs) {
      const LinkGeometry& g = world.geometries[pair.geometry];
      const Shape& other =
          pair.self ? world.geometries[pair.other].shape : world.obstacles[pair.other].shape;
      const SE3 X_WO = pair.self ? cdata.oMg[pair.other] : world.obstacles[pair.other].pose;
      const ShapeDistance d = computeShapeDistance(g.shape, cdata.oMg[pair.geometry], other, X_WO);
      if (d.distance >= rho0) continue;
      ASSERT_LT(k, cdata.count) << posture;
      const Proximity& p = cdata.proximities[k++];
      ASSERT_EQ(p.geometry, pair.geometry) << posture;
      ASSERT_EQ(pair.self ? p.otherGeometry : p.obstacle, pair.other) << posture;
      EXPECT_EQ(p.distance, d.distance) << g.name << " with " << pair.other;
      EXPECT_EQ(p.pointOnLink, d.pointOnA) << g.name << " with " << pair.other;
      EXPECT_EQ(p.pointOnOther, d.pointOnB) << g.name << " with " << pair.other;
      EXPECT_EQ(p.normal, d.normal) << g.name << " with " << pair.other;
    }
    EXPECT_EQ(k, cdata.count) << posture;
    found += cdata.count;
  }
  EXPECT_GT(found, 100);
}

// ---- Errors ---------------------------------------------------------------------------------

TEST(CollisionErrors, DegenerateShapesNameTheObstacle) {
  CollisionModel collision;
  EXPECT_EQ(messageOf([&] { collision.addObstacle("ball", Shape::sphere(-1.0), SE3{}); }),
            "obstacle 'ball': sphere radius is -1 (must be positive and finite) (hint: give "
            "every size in metres, greater than zero)");
  EXPECT_EQ(messageOf([&] { collision.addObstacle("crate", Shape::box(0.1, 0.0, 0.1), SE3{}); }),
            "obstacle 'crate': box half-extent y is 0 (must be positive and finite) (hint: give "
            "every size in metres, greater than zero)");
  EXPECT_EQ(
      messageOf([&] { collision.addObstacle("pipe", Shape::cylinder(0.1, std::nan("")), SE3{}); }),
      "obstacle 'pipe': cylinder length is nan (must be positive and finite) (hint: give "
      "every size in metres, greater than zero)");
  EXPECT_EQ(messageOf([&] {
              collision.addObstacle("ghost", Shape::sphere(0.1), at(0, std::nan(""), 0));
            }),
            "obstacle 'ghost': pose has a non-finite entry (hint: check the position and "
            "orientation for NaN or infinity)");
  EXPECT_TRUE(collision.obstacles.empty());
  EXPECT_EQ(collision.addObstacle("floor", Shape::halfSpace(), SE3{}), 0);
}

std::string writeUrdf(const std::string& name, const std::string& geometry) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << "<robot name=\"r\"><link name=\"base\"/>"
                         "<joint name=\"j\" type=\"revolute\"><parent link=\"base\"/>"
                         "<child link=\"arm\"/><axis xyz=\"0 0 1\"/>"
                         "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>"
                         "<link name=\"arm\"><inertial><mass value=\"1\"/>"
                         "<inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" "
                         "iyz=\"0\"/></inertial><collision name=\"c\"><geometry>"
                      << geometry << "</geometry></collision></link></robot>";
  return path;
}

TEST(CollisionErrors, UrdfShapesAndMeshes) {
  const std::string bad = writeUrdf("cosmos_zero_sphere.urdf", "<sphere radius=\"0\"/>");
  const Model model = loadUrdf(bad);
  EXPECT_EQ(messageOf([&] { loadCollisionModel(model, bad); }),
            bad +
                ": link 'arm' collision 'c': sphere radius is 0 (must be positive and finite) "
                "(hint: give every size in metres, greater than zero)");

  const std::string mesh = writeUrdf("cosmos_mesh.urdf", "<mesh filename=\"cosmos_arm.stl\"/>");
  std::ofstream(testing::TempDir() + "cosmos_arm.stl") << "solid arm\nendsolid arm\n";
  const Model meshModel = loadUrdf(mesh);
  EXPECT_EQ(messageOf([&] { loadCollisionModel(meshModel, mesh); }),
            testing::TempDir() +
                "cosmos_arm.stl: link 'arm' collision 'c': mesh file has no triangles (hint: "
                "export the faces, not only points or lines)");

  const std::string good = writeUrdf("cosmos_box.urdf", "<box size=\"0.2 0.4 0.6\"/>");
  const CollisionModel ok = loadCollisionModel(loadUrdf(good), good);
  ASSERT_EQ(ok.geometries.size(), 1u);
  EXPECT_EQ(ok.geometries[0].body, 1);
  EXPECT_LT((ok.geometries[0].shape.size - Vector3(0.1, 0.2, 0.3)).norm(), 1e-15);
  EXPECT_TRUE(ok.selfPairs.empty());

  CollisionOptions options;
  options.disabledLinkPairs = {{"arm", "hand"}};
  EXPECT_EQ(messageOf([&] { loadCollisionModel(loadUrdf(good), good, options); }),
            good + ": disabled pair 'arm'-'hand': no link named 'hand'");
}

// A constant velocity with an angular velocity (a tumble): R(t) = exp([ω] t) R0 about the
// obstacle's origin, and each proximity reports the obstacle's velocity at its own closest point,
// v + ω × r — checked against finite differences of the pose.
TEST(ObstacleMotion, TumblingObstacleTurnsAndReportsItsPointVelocity) {
  ObstacleMotion motion;
  motion.type = MotionType::ConstantVelocity;
  motion.velocity = Vector3(0.01, -0.02, 0.005);
  motion.angularVelocity = Vector3(0.3, -0.2, 0.5);
  const SE3 X0{Matrix3(Eigen::AngleAxisd(0.4, Vector3::UnitY())), Vector3(0.3, -0.1, 0.6)};
  const double t = 0.7;
  const SE3 X = obstaclePoseAt(X0, motion, t);
  const Matrix3 turn(
      Eigen::AngleAxisd(motion.angularVelocity.norm() * t, motion.angularVelocity.normalized()));
  EXPECT_LT((X.R - turn * X0.R).norm(), 1e-15);
  EXPECT_LT((X.p - (X0.p + motion.velocity * t)).norm(), 1e-15);
  EXPECT_EQ(obstacleAngularVelocityAt(motion, t), motion.angularVelocity);

  const Model model = loadUrdf(kPanda);
  CollisionModel collision = loadCollisionModel(model, kPanda);
  Data data(model);
  forwardKinematics(model, data, pandaPose(model));
  // A box beside link 7 at time t, so that its closest points are off its origin.
  const SE3 Xt = obstaclePoseAt(X0, motion, t);
  const SE3 X0box{X0.R, data.oMi[7].actPoint(Vector3(-0.15, -0.1, 0.0)) - (Xt.p - X0.p)};
  const int box = collision.addObstacle("box", Shape::box(0.1, 0.06, 0.04), X0box, motion);
  CollisionData cdata(collision);
  computeProximity(collision, cdata, data, 0.2, t);
  int checked = 0;
  const double h = 1e-6;  // [s], central differences: O(h²) of a 1 m/s² motion
  for (int k = 0; k < cdata.count; ++k) {
    const Proximity& p = cdata.proximities[k];
    if (p.obstacle != box) continue;
    // The material point at pointOnOther at t, carried by the pose to t ± h.
    const SE3 Xb = obstaclePoseAt(X0box, motion, t);
    const Vector3 local = Xb.actInvPoint(p.pointOnOther);
    const Vector3 ahead = obstaclePoseAt(X0box, motion, t + h).actPoint(local);
    const Vector3 behind = obstaclePoseAt(X0box, motion, t - h).actPoint(local);
    EXPECT_LT((p.otherVelocity - (ahead - behind) / (2.0 * h)).norm(), 1e-8);
    EXPECT_GT((p.otherVelocity - motion.velocity).norm(), 1e-3);  // ω × r is there
    ++checked;
  }
  EXPECT_GT(checked, 0);
  ObstacleMotion bad = motion;
  bad.angularVelocity.x() = std::nan("");
  EXPECT_THROW(checkMotion(bad, "obstacles.box.motion"), LoadError);
}

}  // namespace
}  // namespace cosmos
