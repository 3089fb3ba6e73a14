// GJK on convex cores (collision/gjk.hpp) through computeShapeDistance: exact closed forms to
// rounding, an optimality certificate for random poses of every primitive pair, shallow
// penetration, and no allocation in the per-tick proximity query on primitives.
#include <gtest/gtest.h>

#include <random>

#include "../allocation_counter.hpp"
#include "collision/collision_model.hpp"
#include "collision/fixtures.hpp"
#include "collision/mesh.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"

namespace cosmos {
namespace {

using test::at;

double sign(double x) { return x < 0.0 ? -1.0 : 1.0; }

/// A rotation drawn from `rng` (not Eigen's UnitRandom, which draws from the global std::rand).
Matrix3 randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

/// Support point of the whole solid (radius included) in world direction u: the test's own,
/// written from the shape definitions in collision/geometry.hpp.
Vector3 solidSupport(const Shape& shape, const SE3& X, const Vector3& uWorld) {
  const Vector3 u = X.R.transpose() * uWorld.normalized();
  const Vector3& s = shape.size;
  const double h = 0.5 * s.z();
  const Vector3 radial = Vector3(u.x(), u.y(), 0.0).normalized();
  Vector3 p;
  switch (shape.type) {
    case ShapeType::Sphere:
      p = s.x() * u;
      break;
    case ShapeType::Capsule:
      p = Vector3(0, 0, sign(u.z()) * h) + s.x() * u;
      break;
    case ShapeType::Box:
      p = Vector3(sign(u.x()) * s.x(), sign(u.y()) * s.y(), sign(u.z()) * s.z());
      break;
    case ShapeType::Cylinder:
      p = s.x() * radial + Vector3(0, 0, sign(u.z()) * h);
      break;
    case ShapeType::Cone: {
      const Vector3 apex(0, 0, h), rim = s.x() * radial - Vector3(0, 0, h);
      p = u.dot(apex) >= u.dot(rim) ? apex : rim;
      break;
    }
    default:
      ADD_FAILURE() << "not a convex primitive";
      p.setZero();
  }
  return X.actPoint(p);
}

// ---- Closed forms, to rounding --------------------------------------------------------------

TEST(Gjk, SphereBoxIsTheClampedPoint) {
  const SE3 X_box{Eigen::AngleAxisd(0.3, Vector3(1, 2, 3).normalized()).toRotationMatrix(),
                  Vector3(0.1, -0.2, 0.3)};
  const Shape box = Shape::box(0.1, 0.2, 0.3);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const Vector3 c = X_box.actPoint(Vector3(u(rng), u(rng), u(rng)) * 0.8);
    const Vector3 local = X_box.actInvPoint(c);
    const Vector3 clamped = local.cwiseMax(-box.size).cwiseMin(box.size);
    if ((local - clamped).norm() < 0.02) continue;  // inside or nearly: not this case
    const double expected = (local - clamped).norm() - 0.01;
    const ShapeDistance d =
        computeShapeDistance(Shape::sphere(0.01), at(c.x(), c.y(), c.z()), box, X_box);
    EXPECT_NEAR(d.distance, expected, 1e-14);
    EXPECT_LT((d.pointOnB - X_box.actPoint(clamped)).norm(), 1e-14);
  }
}

TEST(Gjk, ParallelCapsulesAndFacingBoxes) {
  // Capsules along z, 0.5 apart in x, overlapping in z: distance 0.5 − 0.1 − 0.05.
  const ShapeDistance c = computeShapeDistance(Shape::capsule(0.1, 0.4), at(0, 0, 0),
                                               Shape::capsule(0.05, 0.2), at(0.5, 0, 0.25));
  EXPECT_NEAR(c.distance, 0.35, 1e-15);
  EXPECT_NEAR(c.normal.x(), -1.0, 1e-15);
  // Boxes face to face, rotated about the common axis by different angles.
  const SE3 A{Eigen::AngleAxisd(0.2, Vector3::UnitZ()).toRotationMatrix(), Vector3::Zero()};
  const SE3 B{Eigen::AngleAxisd(-0.7, Vector3::UnitZ()).toRotationMatrix(), Vector3(0, 0, 1)};
  const ShapeDistance b =
      computeShapeDistance(Shape::box(0.1, 0.1, 0.2), A, Shape::box(0.05, 0.05, 0.3), B);
  EXPECT_NEAR(b.distance, 0.5, 1e-15);
  EXPECT_NEAR(b.normal.z(), -1.0, 1e-15);
}

TEST(Gjk, ShallowPenetrationOfSweptShapesIsExact) {
  // A sphere 0.02 into a box face, a capsule 0.03 into another capsule.
  const ShapeDistance s = computeShapeDistance(Shape::sphere(0.05), at(0, 0, 0.23),
                                               Shape::box(0.1, 0.1, 0.2), at(0, 0, 0));
  EXPECT_NEAR(s.distance, -0.02, 1e-15);
  EXPECT_NEAR(s.pointOnA.z(), 0.18, 1e-15);  // A's point deepest in B
  EXPECT_NEAR(s.pointOnB.z(), 0.2, 1e-15);
  EXPECT_NEAR(s.normal.z(), 1.0, 1e-15);
  const SE3 across{Eigen::AngleAxisd(M_PI / 2, Vector3::UnitX()).toRotationMatrix(),
                   Vector3(0, 0, 0.32)};
  const ShapeDistance c = computeShapeDistance(Shape::capsule(0.1, 0.4), at(0, 0, 0),
                                               Shape::capsule(0.05, 0.6), across);
  EXPECT_NEAR(c.distance, -0.03, 1e-15);  // segment ends at z = 0.2, other axis at z = 0.32
}

TEST(Gjk, ConvexMeshOfABoxIsTheBox) {
  TriangleMesh corners;
  for (int k = 0; k < 8; ++k)
    corners.vertices.emplace_back(k & 1 ? 0.1 : -0.1, k & 2 ? 0.2 : -0.2, k & 4 ? 0.3 : -0.3);
  corners.triangles = {{0, 1, 2}, {4, 5, 6}, {0, 4, 1}, {2, 6, 3}};  // any; the hull rebuilds them
  const Shape hull = Shape::convexMesh(convexHull(corners, "box hull"));
  const Shape box = Shape::box(0.1, 0.2, 0.3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    const SE3 X_WA{randomRotation(rng), Vector3::Zero()};
    const SE3 X_WB{randomRotation(rng), Vector3(u(rng), u(rng), u(rng)).normalized() * 0.9};
    const Shape other = k % 2 ? Shape::capsule(0.05, 0.2) : Shape::box(0.05, 0.1, 0.05);
    const ShapeDistance a = computeShapeDistance(hull, X_WA, other, X_WB);
    const ShapeDistance b = computeShapeDistance(box, X_WA, other, X_WB);
    EXPECT_NEAR(a.distance, b.distance, 1e-13);
    EXPECT_LT((a.pointOnA - b.pointOnA).norm(), 1e-9);
  }
}

TEST(Gjk, TouchingPointAndSegmentCoresPenetrateByTheSummedRadii) {
  // Concentric spheres (FCL's EPA does not return here), a sphere centred on a capsule's axis,
  // crossing capsules, parallel overlapping capsules.
  const ShapeDistance s = computeShapeDistance(Shape::sphere(0.1), at(0.3, 0.2, 0.1),
                                               Shape::sphere(0.05), at(0.3, 0.2, 0.1));
  EXPECT_DOUBLE_EQ(s.distance, -0.15);
  EXPECT_NEAR(s.normal.norm(), 1.0, 1e-15);
  const ShapeDistance a = computeShapeDistance(Shape::sphere(0.05), at(0, 0, 0.1),
                                               Shape::capsule(0.1, 0.4), at(0, 0, 0));
  EXPECT_DOUBLE_EQ(a.distance, -0.15);
  EXPECT_NEAR(a.normal.z(), 0.0, 1e-15);  // perpendicular to the axis
  const SE3 across{Eigen::AngleAxisd(M_PI / 2, Vector3::UnitX()).toRotationMatrix(),
                   Vector3(0, 0, 0.05)};
  const ShapeDistance c = computeShapeDistance(Shape::capsule(0.1, 0.4), at(0, 0, 0),
                                               Shape::capsule(0.05, 0.6), across);
  EXPECT_DOUBLE_EQ(c.distance, -0.15);
  EXPECT_NEAR(std::abs(c.normal.x()), 1.0, 1e-15);  // normal of the plane of both axes
  EXPECT_LT((c.pointOnA - c.pointOnB).norm() - 0.15, 1e-15);
  const ShapeDistance p = computeShapeDistance(Shape::capsule(0.1, 0.4), at(0, 0, 0),
                                               Shape::capsule(0.1, 0.4), at(0, 0, 0.2));
  EXPECT_DOUBLE_EQ(p.distance, -0.2);
  EXPECT_NEAR(p.normal.z(), 0.0, 1e-15);
}

// ---- Optimality certificate for random poses --------------------------------------------------

// For convex A and B, points pA ∈ ∂A and pB ∈ ∂B with pA − pB = d n are the closest points iff
// pA is A's support point in direction −n and pB is B's in direction +n (the plane through them
// with normal n separates A from B). This checks distance, points and normal at once, for every
// pair of primitives, without a second distance algorithm.
TEST(Gjk, RandomPairsSatisfyTheSeparatingPlaneCertificate) {
  const std::vector<Shape> shapes{Shape::sphere(0.07), Shape::box(0.05, 0.1, 0.15),
                                  Shape::capsule(0.04, 0.3), Shape::cylinder(0.08, 0.2),
                                  Shape::cone(0.1, 0.25)};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (const Shape& a : shapes) {
    for (const Shape& b : shapes) {
      for (int k = 0; k < 300; ++k) {
        const SE3 X_WA{randomRotation(rng), Vector3(u(rng), u(rng), u(rng)) * 0.3};
        const SE3 X_WB{randomRotation(rng), Vector3(u(rng), u(rng), u(rng)) * 0.3};
        const ShapeDistance d = computeShapeDistance(a, X_WA, b, X_WB);
        if (d.distance <= 1e-3) continue;  // penetration: EPA's business, not this certificate
        ++checked;
        // [m] polytope cores end exactly. With a curved core (cylinder, cone) the duality gap
        // 1e-12 ‖v‖² pins v = p_A − p_B, but the final simplex can be nearly flat, and its
        // barycentric split of v into p_A and p_B is then ill-conditioned: witness points and
        // normal measured up to 1.2e-5 m / rad off the supporting planes.
        const bool curved = a.type == ShapeType::Cylinder || a.type == ShapeType::Cone ||
                            b.type == ShapeType::Cylinder || b.type == ShapeType::Cone;
        const double tol = curved ? 5e-5 : 1e-12;
        EXPECT_NEAR((d.pointOnA - d.pointOnB).norm(), d.distance, tol);
        EXPECT_LT((d.pointOnA - d.pointOnB - d.distance * d.normal).norm(), tol);
        const Vector3 sA = solidSupport(a, X_WA, -d.normal), sB = solidSupport(b, X_WB, d.normal);
        EXPECT_NEAR(d.normal.dot(sA - d.pointOnA), 0.0, tol)
            << shapeTypeName(a.type) << "-" << shapeTypeName(b.type);
        EXPECT_NEAR(d.normal.dot(sB - d.pointOnB), 0.0, tol)
            << shapeTypeName(a.type) << "-" << shapeTypeName(b.type);
      }
    }
  }
  EXPECT_GT(checked, 3000);
}

// The PUMA's wrist links overlap by design around the wrist centre: those pairs are found at the
// neutral configuration and left out, and no remaining pair touches there.
TEST(Gjk, SelfPairsTouchingAtNeutralAreLeftOut) {
  const std::string puma = std::string(COSMOS_ROBOTS_DIR) + "/puma560.urdf";
  const Model model = loadUrdf(puma);
  const CollisionModel world = loadCollisionModel(model, puma);
  CollisionOptions keepAll;
  keepAll.disableTouchingAtNeutral = false;
  const CollisionModel all = loadCollisionModel(model, puma, keepAll);
  ASSERT_FALSE(world.touchingAtNeutral.empty());
  EXPECT_EQ(world.selfPairs.size() + world.touchingAtNeutral.size(), all.selfPairs.size());
  bool wrist = false;
  for (const CollisionPair& p : world.touchingAtNeutral)
    wrist = wrist || (world.geometries[p.geometry].link == "link3" &&
                      world.geometries[p.other].link == "link5");
  EXPECT_TRUE(wrist);
  Data data(model);
  forwardKinematics(model, data, model.neutralConfiguration());
  CollisionData cdata(world);
  computeProximity(world, cdata, data, 1e-9);
  EXPECT_EQ(cdata.count, 0);
}

// ---- The per-tick query allocates nothing on separated primitives ---------------------------

TEST(Gjk, ProximityQueryOnPrimitivesAllocatesNothing) {
  const std::string puma = std::string(COSMOS_ROBOTS_DIR) + "/puma560.urdf";
  const Model model = loadUrdf(puma);
  CollisionModel world = loadCollisionModel(model, puma);
  world.addObstacle("ball", Shape::sphere(0.1), at(0.5, 0.3, 0.9));
  world.addObstacle("crate", Shape::box(0.1, 0.2, 0.1), at(0.3, -0.8, 0.3));
  world.addObstacle("post", Shape::cylinder(0.05, 1.0), at(-0.5, 0.5, 0.5));
  ObstacleMotion motion;
  motion.type = MotionType::ConstantVelocity;
  motion.velocity = Vector3(0, -0.2, 0);
  world.addObstacle("moving", Shape::capsule(0.05, 0.2), at(0.6, 0.6, 0.8), motion);
  world.addObstacle("floor", Shape::halfSpace(), at(0, 0, -0.01));
  CollisionData cdata(world);
  Data data(model);
  VectorX q = VectorX::Zero(model.nq);
  q[1] = -0.3;
  forwardKinematics(model, data, q);
  computeProximity(world, cdata, data, 0.5, 0.0);
  ASSERT_GT(cdata.count, 5);
  for (int k = 0; k < cdata.count; ++k)
    ASSERT_GT(cdata.proximities[k].distance, 0.0)
        << world.geometries[cdata.proximities[k].geometry].name;
  const long allocations =
      test::allocationsDuring([&] { computeProximity(world, cdata, data, 0.5, 0.3); });
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace cosmos
