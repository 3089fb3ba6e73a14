// Closed forms against a cylinder (collision/cylinder_distance.hpp) against GJK on the same pair
// (collision/gjk.hpp): random poses, both orders, touching, penetrating and parallel cases.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "collision/cylinder_distance.hpp"
#include "collision/fcl_bridge.hpp"
#include "collision/fixtures.hpp"
#include "collision/gjk.hpp"

namespace cosmos {
namespace {

using detail::cylinderBoxDistance;
using detail::cylinderSphereDistance;
using detail::gjkCoreDistance;
using test::at;

Matrix3 randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

/// Whether the closed form is exact: pointOnA − pointOnB = distance · normal to rounding, and the
/// planes through the points normal to `normal` support the shapes (the separating-plane
/// certificate, relative 1e-12 as GJK's end test), which for a positive distance also proves the
/// shapes apart.
void expectExact(const Shape& a, const SE3& X_WA, const Shape& b, const SE3& X_WB,
                 const ShapeDistance& closed) {
  const Vector3& n = closed.normal;
  EXPECT_NEAR(n.norm(), 1.0, 1e-15);
  EXPECT_LT((closed.pointOnA - closed.pointOnB - closed.distance * n).norm(), 1e-15);
  const Vector3 sA = X_WA.actPoint(detail::supportPoint(a, X_WA.R.transpose() * -n));
  const Vector3 sB = X_WB.actPoint(detail::supportPoint(b, X_WB.R.transpose() * n));
  EXPECT_NEAR(n.dot(sA - closed.pointOnA), 0.0, 1e-12 * std::abs(closed.distance) + 1e-15);
  EXPECT_NEAR(n.dot(sB - closed.pointOnB), 0.0, 1e-12 * std::abs(closed.distance) + 1e-15);
}

/// Whether the closed form agrees with GJK's result `gjk`. Both are pairs of points of the shapes,
/// so both distances bound the distance from above: the closed form's is at most GJK's (to
/// rounding) and below it by at most GJK's error (seen up to 2.4e-11 m: GJK also ends when it
/// stops progressing). `uniquePoints`: the witness points agree to 5e-5 m (GJK's accuracy on
/// curved cores, gjk_test).
void expectAgrees(const ShapeDistance& closed, const ShapeDistance& gjk, bool uniquePoints) {
  EXPECT_LE(closed.distance, gjk.distance + 1e-15);
  EXPECT_GE(closed.distance, gjk.distance - 1e-9);
  if (!uniquePoints) return;
  EXPECT_LT((closed.pointOnA - gjk.pointOnA).norm(), 5e-5);
  EXPECT_LT((closed.pointOnB - gjk.pointOnB).norm(), 5e-5);
}

TEST(CylinderBox, RandomPosesAgreeWithGjkInBothOrders) {
  const Shape cylinder = Shape::cylinder(0.08, 0.2), box = Shape::box(0.03, 0.05, 0.04);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int accepted = 0, declined = 0, intersecting = 0;
  for (int k = 0; k < 4000; ++k) {
    const SE3 X_WC{randomRotation(rng), Vector3(u(rng), u(rng), u(rng)) * 0.05};
    const SE3 X_WB{randomRotation(rng), Vector3(u(rng), u(rng), u(rng)) * 0.25};
    ShapeDistance gjk, closed, swapped;
    const bool found = cylinderBoxDistance(cylinder, X_WC, box, X_WB, closed);
    ASSERT_EQ(found, cylinderBoxDistance(box, X_WB, cylinder, X_WC, swapped));
    // GJK's false: cores intersecting (or, rarely, GJK giving up on a separated pair, which
    // computeShapeDistance then hands to FCL); its true: a distance to compare with.
    const bool separated = gjkCoreDistance(cylinder, X_WC, box, X_WB, gjk);
    if (!found) {
      ++(separated ? declined : intersecting);
      continue;
    }
    ++accepted;
    EXPECT_GT(closed.distance, 0.0);
    expectExact(cylinder, X_WC, box, X_WB, closed);
    expectExact(box, X_WB, cylinder, X_WC, swapped);
    EXPECT_EQ(swapped.distance, closed.distance);
    EXPECT_EQ(swapped.pointOnA, closed.pointOnB);
    EXPECT_EQ(swapped.normal, -closed.normal);
    if (separated) expectAgrees(closed, gjk, true);
  }
  // Most separated poses have a closed form (the rim against an edge is GJK's), and many poses
  // intersect, where it declines.
  EXPECT_GT(accepted, 2 * declined);
  EXPECT_GT(intersecting, 100);
}

TEST(CylinderSphere, RandomPosesAgreeWithGjkInBothOrders) {
  const Shape cylinder = Shape::cylinder(0.08, 0.2), sphere = Shape::sphere(0.04);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int separated = 0, shallow = 0, inside = 0;
  for (int k = 0; k < 4000; ++k) {
    const SE3 X_WC{randomRotation(rng), Vector3(u(rng), u(rng), u(rng)) * 0.05};
    const SE3 X_WS{randomRotation(rng), Vector3(u(rng), u(rng), u(rng)) * 0.2};
    ShapeDistance gjk, closed, swapped;
    const bool found = cylinderSphereDistance(cylinder, X_WC, sphere, X_WS, closed);
    ASSERT_EQ(found, cylinderSphereDistance(sphere, X_WS, cylinder, X_WC, swapped));
    const bool cores = gjkCoreDistance(cylinder, X_WC, sphere, X_WS, gjk);
    if (!found) {  // the centre in the cylinder: EPA's case for GJK as well
      EXPECT_FALSE(cores);
      ++inside;
      continue;
    }
    ++(closed.distance > 0.0 ? separated : shallow);
    // The sphere's support point is exact whatever the sign: the certificate holds in shallow
    // penetration too.
    expectExact(cylinder, X_WC, sphere, X_WS, closed);
    expectExact(sphere, X_WS, cylinder, X_WC, swapped);
    EXPECT_EQ(swapped.distance, closed.distance);
    EXPECT_EQ(swapped.pointOnA, closed.pointOnB);
    EXPECT_EQ(swapped.normal, -closed.normal);
    ASSERT_TRUE(cores);
    expectAgrees(closed, gjk, true);
  }
  EXPECT_GT(separated, 1000);
  EXPECT_GT(shallow, 100);
  EXPECT_GT(inside, 100);
}

TEST(CylinderSphere, TableOfSideCapRimTouchingAndInsideCases) {
  // Cylinder radius 0.1, length 0.4 along z at the origin; sphere radius 0.05.
  const Shape cylinder = Shape::cylinder(0.1, 0.4), sphere = Shape::sphere(0.05);
  struct Case {
    const char* name;
    Vector3 centre;
    double distance;  ///< NaN: the centre in the cylinder, GJK's
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Case cases[] = {
      {"over the side", {0.3, 0.0, 0.1}, 0.15},
      {"over the cap", {0.05, -0.05, 0.5}, 0.25},
      {"beyond the rim", {0.4, 0.0, 0.6}, 0.5 - 0.05},  // (0.3, 0.4) from the rim
      {"touching the side", {0.15, 0.0, 0.0}, 0.0},
      {"2 cm into the cap", {0.0, 0.0, 0.23}, -0.02},
      {"centre on the axis, inside", {0.0, 0.0, 0.1}, nan},
      {"centre on the side", {0.0, 0.1, 0.0}, nan},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ShapeDistance closed;
    const bool found = cylinderSphereDistance(cylinder, at(0, 0, 0), sphere,
                                              at(c.centre.x(), c.centre.y(), c.centre.z()), closed);
    if (std::isnan(c.distance)) {
      EXPECT_FALSE(found);
      continue;
    }
    ASSERT_TRUE(found);
    EXPECT_NEAR(closed.distance, c.distance, 1e-15);
    expectExact(cylinder, at(0, 0, 0), sphere, at(c.centre.x(), c.centre.y(), c.centre.z()),
                closed);
  }
}

TEST(CylinderBox, OtherPairsAreNotItsCase) {
  ShapeDistance d;
  EXPECT_FALSE(cylinderSphereDistance(Shape::cylinder(0.1, 0.2), at(0, 0, 0),
                                      Shape::box(0.1, 0.1, 0.1), at(1, 0, 0), d));
  EXPECT_FALSE(cylinderBoxDistance(Shape::cylinder(0.1, 0.2), at(0, 0, 0), Shape::sphere(0.1),
                                   at(1, 0, 0), d));
  EXPECT_FALSE(cylinderBoxDistance(Shape::box(0.1, 0.1, 0.1), at(0, 0, 0),
                                   Shape::box(0.1, 0.1, 0.1), at(1, 0, 0), d));
}

/// Named poses of a cylinder (radius 0.1, length 0.4, axis z at the origin) and a box of
/// half-extents (0.05, 0.1, 0.15), with the distance by hand (≤ 0: contact).
struct NamedCase {
  const char* name;
  SE3 X_WB;
  double distance;
};

TEST(CylinderBox, TableOfParallelTouchingAndPenetratingCases) {
  const Shape cylinder = Shape::cylinder(0.1, 0.4), box = Shape::box(0.05, 0.1, 0.15);
  // Turned about z until the corner (−0.05, −0.1) of its section points at the axis (along −x).
  const Matrix3 turnZ =
      Eigen::AngleAxisd(M_PI - std::atan2(-0.1, -0.05), Vector3::UnitZ()).toRotationMatrix();
  const Matrix3 turnX = Eigen::AngleAxisd(M_PI / 2, Vector3::UnitX()).toRotationMatrix();
  const NamedCase cases[] = {
      // A box face parallel to the side (the side's line over the face): 0.3 − 0.05 − 0.1.
      {"face parallel to the side", at(0.3, 0, 0), 0.15},
      // A face parallel to a cap, the cap over the face: 0.5 − 0.15 − 0.2.
      {"face parallel to the cap", at(0, 0, 0.5), 0.15},
      // An edge parallel to the axis, pointing at it: 0.3 − √(0.05² + 0.1²) − 0.1.
      {"edge parallel to the axis", SE3{turnZ, Vector3(0.3, 0, 0)},
       0.2 - std::sqrt(0.05 * 0.05 + 0.1 * 0.1)},
      // The box lying across the cap, its long side along y: 0.45 − 0.1 − 0.2.
      {"box across the cap", SE3{turnX, Vector3(0, 0, 0.45)}, 0.15},
      // Touching the side, and 1 cm into it.
      {"touching the side", at(0.15, 0, 0), 0.0},
      {"1 cm into the side", at(0.14, 0, 0), -0.01},
  };
  for (const NamedCase& c : cases) {
    SCOPED_TRACE(c.name);
    ShapeDistance closed;
    const bool found = cylinderBoxDistance(cylinder, at(0, 0, 0), box, c.X_WB, closed);
    if (c.distance <= 0.0) {
      EXPECT_FALSE(found);  // contact: GJK/EPA decide
      continue;
    }
    ASSERT_TRUE(found);
    expectExact(cylinder, at(0, 0, 0), box, c.X_WB, closed);
    ShapeDistance gjk;
    ASSERT_TRUE(gjkCoreDistance(cylinder, at(0, 0, 0), box, c.X_WB, gjk));
    expectAgrees(closed, gjk, false);  // parallel faces or an edge: no unique witness points
    EXPECT_NEAR(closed.distance, c.distance, 1e-15);
  }
}

}  // namespace
}  // namespace cosmos
