// Triangle meshes in cosmos_collision: validation and its messages, the convex hull, distances of
// general and convex meshes against primitives and meshes (closed forms, the equivalent
// primitive, brute-force sampling of the mesh surface; both argument orders), penetration,
// half-spaces, loading STL / OBJ / COLLADA with assimp and its errors, URDF <mesh> elements, the
// bundled meshes, and computeProximity with meshes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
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
using test::icosphere;
using test::messageOf;
using test::rotated;
using test::tempPath;

const std::string kMeshesDir = std::string(COSMOS_ROBOTS_DIR) + "/../meshes/";

// FCL's GJK (libccd) stops at distance_tolerance 1e-6; its witness points on curved shapes and
// the EPA points are good to about 1e-4 m (as in collision_test.cpp).
constexpr double kDistanceTol = 1e-5;     // [m]
constexpr double kPenetrationTol = 1e-4;  // [m], EPA
constexpr double kPointTol = 2e-4;        // [m]
constexpr double kNormalTol = 2e-3;       // unit vector, from points good to 2e-4 over ≥ 0.05 m
constexpr double kExact = 1e-12;          // [m] closed forms computed here in double precision

std::shared_ptr<const TriangleMesh> share(TriangleMesh mesh) {
  return std::make_shared<const TriangleMesh>(std::move(mesh));
}

// Corner k of a box has signs (x: bit 0, y: bit 1, z: bit 2); the faces are quads
// counter-clockwise seen from outside.
constexpr int kBoxQuads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                 {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};

/// A box as 12 outward triangles.
TriangleMesh boxMesh(double hx, double hy, double hz) {
  TriangleMesh m;
  m.name = "box";
  for (int k = 0; k < 8; ++k)
    m.vertices.emplace_back(k & 1 ? hx : -hx, k & 2 ? hy : -hy, k & 4 ? hz : -hz);
  for (const auto& q : kBoxQuads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

/// The corner tetrahedron 0, s x̂, s ŷ, s ẑ.
TriangleMesh tetrahedron(double s) {
  TriangleMesh m;
  m.name = "tetrahedron";
  m.vertices = {{0, 0, 0}, {s, 0, 0}, {0, s, 0}, {0, 0, s}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

double volume(const TriangleMesh& m) {  // divergence theorem, positive for outward triangles
  double sixV = 0.0;
  for (const auto& t : m.triangles)
    sixV += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  return sixV / 6.0;
}

/// Points on the mesh surface at pose X_WM: a barycentric grid of n steps on each triangle, so
/// every surface point is within `spacing` of one of them.
struct SurfaceSamples {
  std::vector<Vector3> points;
  double spacing = 0.0;
};

SurfaceSamples sampleSurface(const TriangleMesh& m, const SE3& X_WM, int n) {
  SurfaceSamples s;
  for (const auto& t : m.triangles) {
    const Vector3 a = X_WM.actPoint(m.vertices[t[0]]);
    const Vector3 b = X_WM.actPoint(m.vertices[t[1]]);
    const Vector3 c = X_WM.actPoint(m.vertices[t[2]]);
    s.spacing = std::max({s.spacing, (b - a).norm() / n, (c - b).norm() / n, (a - c).norm() / n});
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j)
        s.points.push_back(a + (static_cast<double>(i) / n) * (b - a) +
                           (static_cast<double>(j) / n) * (c - a));
  }
  return s;
}

double segmentDistance(const Vector3& p, const Vector3& a, const Vector3& b) {
  const double u = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (p - (a + u * (b - a))).norm();
}

double boxDistance(const Vector3& p_W, const Vector3& half, const SE3& X_WB) {
  return (X_WB.actInvPoint(p_W).cwiseAbs() - half).cwiseMax(0.0).norm();
}

SE3 randomPose(std::mt19937& rng, double reach) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  return {q.normalized().toRotationMatrix(), reach * Vector3(u(rng), u(rng), u(rng))};
}

void expectSame(const ShapeDistance& r, const ShapeDistance& expected, double distanceTol,
                double pointTol, double normalTol, const std::string& what) {
  EXPECT_NEAR(r.distance, expected.distance, distanceTol) << what;
  EXPECT_LT((r.pointOnA - expected.pointOnA).norm(), pointTol)
      << what << ": " << r.pointOnA.transpose() << " vs " << expected.pointOnA.transpose();
  EXPECT_LT((r.pointOnB - expected.pointOnB).norm(), pointTol)
      << what << ": " << r.pointOnB.transpose() << " vs " << expected.pointOnB.transpose();
  EXPECT_LT((r.normal - expected.normal).norm(), normalTol)
      << what << ": " << r.normal.transpose() << " vs " << expected.normal.transpose();
  EXPECT_NEAR(r.normal.norm(), 1.0, 1e-12) << what;
}

/// r(A, B) and r(B, A) describe the same closest points.
void expectSwapped(const ShapeDistance& ab, const ShapeDistance& ba, double distanceTol,
                   double pointTol, double normalTol, const std::string& what) {
  EXPECT_NEAR(ab.distance, ba.distance, distanceTol) << what;
  EXPECT_LT((ab.pointOnA - ba.pointOnB).norm(), pointTol) << what;
  EXPECT_LT((ab.pointOnB - ba.pointOnA).norm(), pointTol) << what;
  EXPECT_LT((ab.normal + ba.normal).norm(), normalTol) << what;
}

// ---- Validation -----------------------------------------------------------------------------

TEST(MeshValidation, MessagesNameTheElementAndTheProblem) {
  CollisionModel world;
  const auto add = [&](const Shape& shape) {
    return messageOf([&] { world.addObstacle("bin", shape, SE3{}); });
  };
  EXPECT_EQ(add(Shape::mesh(nullptr)),
            "obstacle 'bin': mesh without a mesh (hint: build it with Shape::mesh(loadMesh(...)) "
            "or Shape::convexMesh(convexHull(...)))");
  TriangleMesh empty;
  empty.name = "empty";
  EXPECT_EQ(add(Shape::mesh(share(empty))), "obstacle 'bin': mesh 'empty' has no triangles");
  TriangleMesh nan = tetrahedron(0.1);
  nan.vertices[2].y() = std::nan("");
  EXPECT_EQ(add(Shape::mesh(share(nan))),
            "obstacle 'bin': mesh 'tetrahedron' vertex 2 is not finite (0 nan 0)");
  TriangleMesh index = tetrahedron(0.1);
  index.triangles[3][1] = 4;
  EXPECT_EQ(add(Shape::mesh(share(index))),
            "obstacle 'bin': mesh 'tetrahedron' triangle 3 has vertex index 4 but the mesh has 4 "
            "vertices");
  TriangleMesh line;
  line.name = "line";
  line.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  line.triangles = {{0, 1, 2}, {0, 0, 1}};
  EXPECT_EQ(add(Shape::mesh(share(line))),
            "obstacle 'bin': mesh 'line' has only zero-area triangles (hint: check the mesh scale "
            "and that the file holds surfaces)");

  TriangleMesh open = boxMesh(0.1, 0.1, 0.1);
  open.triangles.pop_back();
  EXPECT_EQ(add(Shape::mesh(share(open))), "no LoadError");  // a general mesh may be open
  EXPECT_EQ(add(Shape::convexMesh(share(open))),
            "obstacle 'bin': convex mesh 'box' is not closed at edge (4, 6): it needs exactly one "
            "triangle on each side, in opposite directions (hint: build convex meshes with "
            "convexHull)");
  TriangleMesh dented = boxMesh(0.1, 0.1, 0.1);
  dented.vertices[7] = Vector3(0.05, 0.05, 0.05);  // the +x+y+z corner pushed in
  EXPECT_EQ(add(Shape::convexMesh(share(dented))),
            "obstacle 'bin': convex mesh 'box' is not convex: vertex 5 is 0.0632456 m in front of "
            "triangle 2 (hint: build convex meshes with convexHull)");
  TriangleMesh inside = boxMesh(0.1, 0.1, 0.1);
  for (auto& t : inside.triangles) std::swap(t[1], t[2]);
  EXPECT_EQ(add(Shape::convexMesh(share(inside))),
            "obstacle 'bin': convex mesh 'box' is not convex: vertex 1 is 0.2 m in front of "
            "triangle 0 (hint: build convex meshes with convexHull)");
  TriangleMesh flat;
  flat.name = "flat";
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  flat.triangles = {{0, 1, 2}, {0, 2, 1}};
  EXPECT_EQ(add(Shape::convexMesh(share(flat))),
            "obstacle 'bin': convex mesh 'flat' has no volume (hint: a flat mesh can only be a "
            "general mesh (Shape::mesh))");
  EXPECT_EQ(messageOf([&] { convexHull(flat, "obstacle 'plate'", "plate.stl"); }),
            "plate.stl: obstacle 'plate': mesh 'flat' is flat: its convex hull has no volume "
            "(hint: a flat mesh can only be a general mesh (Shape::mesh))");

  EXPECT_EQ(world.obstacles.size(), 1u);  // only the open general mesh
  EXPECT_EQ(add(Shape::mesh(share(boxMesh(0.1, 0.2, 0.3)))), "no LoadError");
  EXPECT_EQ(add(Shape::convexMesh(share(boxMesh(0.1, 0.2, 0.3)))), "no LoadError");
  EXPECT_STREQ(shapeTypeName(ShapeType::Mesh), "mesh");
  EXPECT_STREQ(shapeTypeName(ShapeType::ConvexMesh), "convex mesh");
}

// ---- Convex hull ----------------------------------------------------------------------------

/// The hull is a valid convex mesh, holds every input point, and its vertices are input points.
void expectHullOf(const TriangleMesh& input, const TriangleMesh& hull) {
  EXPECT_NO_THROW(checkConvexMesh(hull, "hull"));
  // Euler: V − E + F = 2 for a closed triangulated sphere, E = 3F/2.
  EXPECT_EQ(static_cast<int>(hull.vertices.size()) - static_cast<int>(hull.triangles.size()) / 2,
            2);
  for (const Vector3& v : hull.vertices) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const Vector3& p : input.vertices) nearest = std::min(nearest, (p - v).norm());
    EXPECT_EQ(nearest, 0.0);
  }
  for (const auto& t : hull.triangles) {
    const Vector3& a = hull.vertices[t[0]];
    const Vector3 n = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a).normalized();
    for (const Vector3& p : input.vertices) EXPECT_LE(n.dot(p - a), 1e-12);
  }
}

TEST(ConvexHull, CubeIcosphereAndRandomClouds) {
  const TriangleMesh cube = boxMesh(0.1, 0.2, 0.3);
  TriangleMesh cubeWithInside = cube;  // interior and face points are not hull vertices
  cubeWithInside.vertices.insert(cubeWithInside.vertices.end(),
                                 {{0, 0, 0}, {0.05, -0.1, 0.2}, {0.1, 0.0, 0.0}, {0, 0, 0.3}});
  const auto hull = convexHull(cubeWithInside, "cube");
  EXPECT_EQ(hull->vertices.size(), 8u);
  EXPECT_EQ(hull->triangles.size(), 12u);
  EXPECT_NEAR(volume(*hull), 0.2 * 0.4 * 0.6, 1e-15);
  expectHullOf(cubeWithInside, *hull);

  const TriangleMesh sphere = icosphere(0.1, 2);  // 162 vertices, all on the hull
  const auto sphereHull = convexHull(sphere, "sphere");
  EXPECT_EQ(sphereHull->vertices.size(), 162u);
  EXPECT_EQ(sphereHull->triangles.size(), 320u);
  EXPECT_NEAR(volume(*sphereHull), volume(sphere), 1e-15);
  expectHullOf(sphere, *sphereHull);

  std::mt19937 rng(7);
  std::normal_distribution<double> gauss(0.0, 0.1);
  for (int trial = 0; trial < 20; ++trial) {
    TriangleMesh cloud;
    cloud.name = "cloud";
    for (int i = 0; i < 300; ++i) cloud.vertices.emplace_back(gauss(rng), gauss(rng), gauss(rng));
    cloud.triangles = {{0, 1, 2}};
    expectHullOf(cloud, *convexHull(cloud, "cloud"));
  }
}

// ---- Distances against closed forms and equivalent primitives --------------------------------

struct PrimitiveCase {
  const char* name;
  Shape other;
  SE3 X_WO;
};

/// Shapes around the cube of half-extent 0.1 at pose X_WC: face, edge and corner regions,
/// separated and (for the face) penetrating.
std::vector<PrimitiveCase> aroundTheCube(const SE3& X_WC) {
  const SE3 tilt = rotated(Vector3(1, 2, 0), 0.4, Vector3::Zero());
  const auto place = [&](const SE3& local) { return X_WC * local; };
  return {
      {"sphere_face", Shape::sphere(0.05), place(at(0.03, -0.02, 0.3))},
      {"sphere_edge", Shape::sphere(0.05), place(at(0.25, 0.02, 0.2))},
      {"sphere_corner", Shape::sphere(0.05), place(at(0.2, 0.25, -0.3))},
      {"sphere_penetrating_face", Shape::sphere(0.05), place(at(0.03, 0.02, 0.13))},
      {"capsule_tilted", Shape::capsule(0.03, 0.2), place(rotated({1, 0, 0}, 0.3, {0.02, 0, 0.3}))},
      {"capsule_penetrating_face", Shape::capsule(0.05, 0.1), place(at(0.03, 0.02, 0.18))},
      {"capsule_axis_through_face", Shape::capsule(0.03, 0.1), place(at(0.03, 0.02, 0.1))},
      {"box_tilted", Shape::box(0.05, 0.06, 0.07), place(at(0.05, 0.3, 0.1) * tilt)},
      {"box_penetrating_face", Shape::box(0.05, 0.05, 0.05), place(at(0.02, 0.01, 0.13))},
      {"cylinder_tilted", Shape::cylinder(0.04, 0.2), place(at(-0.3, 0.05, 0.1) * tilt)},
      {"cylinder_penetrating_face", Shape::cylinder(0.05, 0.1), place(at(0.03, 0.02, 0.1))},
      {"cone_tilted", Shape::cone(0.05, 0.1), place(at(0.1, -0.3, -0.05) * tilt)},
  };
}

// A cube as a general mesh and as a convex mesh against primitives equals the box primitive
// against them: the box pairs are checked against closed forms in collision_test.cpp. Face
// penetration of a general mesh is the face-normal estimate, exact here.
TEST(MeshDistance, CubeMeshEqualsBox) {
  const Shape box = Shape::box(0.1, 0.1, 0.1);
  const Shape mesh = Shape::mesh(share(boxMesh(0.1, 0.1, 0.1)));
  const Shape convex = Shape::convexMesh(share(boxMesh(0.1, 0.1, 0.1)));
  for (const SE3& X_WC : {SE3{}, rotated(Vector3(1, 2, 3), 0.7, {1, 2, 3})}) {
    for (const PrimitiveCase& c : aroundTheCube(X_WC)) {
      const ShapeDistance expected = computeShapeDistance(box, X_WC, c.other, c.X_WO);
      const bool penetrating = expected.distance < 0.0;
      // Parallel faces in contact have no unique closest points: only the distance and normal.
      const bool uniquePoints =
          c.other.type != ShapeType::Box && c.other.type != ShapeType::Cylinder;
      for (const Shape* shape : {&mesh, &convex}) {
        const std::string what = std::string(c.name) + " " + shapeTypeName(shape->type);
        const ShapeDistance r = computeShapeDistance(*shape, X_WC, c.other, c.X_WO);
        // GJK on a convex mesh against a sphere: the sphere's point slides by up to 3e-4 m
        // (measured 2.6e-4), as for the cone in collision_test.cpp.
        const double pointTol = !uniquePoints ? 1.0 : shape == &convex ? 5e-4 : kPointTol;
        expectSame(r, expected, penetrating ? kPenetrationTol : kDistanceTol, pointTol,
                   penetrating ? 1e-2 : kNormalTol, what);
        EXPECT_LT((r.pointOnA - r.pointOnB - r.distance * r.normal).norm(), 1e-9) << what;
        const ShapeDistance swapped = computeShapeDistance(c.other, c.X_WO, *shape, X_WC);
        expectSwapped(r, swapped, penetrating ? kPenetrationTol : kDistanceTol, pointTol,
                      penetrating ? 1e-2 : kNormalTol, what + " swapped");
      }
    }
  }
}

TEST(MeshDistance, SphereAgainstAGeneralMeshInClosedForm) {
  // The surface point nearest the centre is exact (no GJK).
  const Shape mesh = Shape::mesh(share(boxMesh(0.1, 0.2, 0.3)));
  const SE3 X_WM = rotated(Vector3(0, 0, 1), 0.5, {0.1, 0.2, 0.3});
  const Vector3 x = X_WM.R.col(0);
  const auto ball = [](const Vector3& c) { return SE3{Matrix3::Identity(), c}; };
  const Vector3 centre = X_WM.actPoint(Vector3(0.4, 0.05, -0.1));
  const ShapeDistance r = computeShapeDistance(mesh, X_WM, Shape::sphere(0.1), ball(centre));
  EXPECT_NEAR(r.distance, 0.2, kExact);
  EXPECT_LT((r.pointOnA - X_WM.actPoint(Vector3(0.1, 0.05, -0.1))).norm(), kExact);
  EXPECT_LT((r.pointOnB - (centre - 0.1 * x)).norm(), kExact);
  EXPECT_LT((r.normal + x).norm(), kExact);

  // Cutting the +x face from outside: d − r along the face normal.
  const Vector3 outside = X_WM.actPoint(Vector3(0.13, 0.0, 0.0));
  const ShapeDistance o = computeShapeDistance(Shape::sphere(0.05), ball(outside), mesh, X_WM);
  EXPECT_NEAR(o.distance, 0.03 - 0.05, kExact);
  EXPECT_LT((o.normal - x).norm(), kExact);
  // The centre inside, 0.02 behind the +x face: it leaves through that face, −(d + r).
  const Vector3 inside = X_WM.actPoint(Vector3(0.08, 0.0, 0.0));
  const ShapeDistance p = computeShapeDistance(Shape::sphere(0.05), ball(inside), mesh, X_WM);
  EXPECT_NEAR(p.distance, -(0.02 + 0.05), kExact);
  EXPECT_LT((p.pointOnA - X_WM.actPoint(Vector3(0.03, 0, 0))).norm(), kExact);
  EXPECT_LT((p.pointOnB - X_WM.actPoint(Vector3(0.1, 0, 0))).norm(), kExact);
  EXPECT_LT((p.normal - x).norm(), kExact);
  // The centre on the surface: the triangle's outward normal.
  const Vector3 onFace = X_WM.actPoint(Vector3(0.1, 0.05, 0.05));
  const ShapeDistance touching =
      computeShapeDistance(mesh, X_WM, Shape::sphere(0.05), ball(onFace));
  EXPECT_NEAR(touching.distance, -0.05, kExact);
  EXPECT_LT((touching.normal + x).norm(), kExact);

  // Outside near a sharp edge of the tetrahedron (faces x = 0 and x + y + z = s, normals 125°
  // apart), in a direction behind the x = 0 face's plane: only the pseudo-normal of the edge
  // tells it is outside.
  const double s = 0.25;
  const Vector3 n1(-1, 0, 0), n2 = Vector3(1, 1, 1).normalized();
  const Vector3 v = (0.2 * n1 + 0.8 * n2).normalized();
  ASSERT_LT(v.dot(n1), 0.0);
  const Vector3 edgeMiddle(0, s / 2, s / 2);
  const Shape tet = Shape::mesh(share(tetrahedron(s)));
  for (const SE3& X_WT : {SE3{}, rotated(Vector3(3, 1, 2), 1.1, {0.3, 0.1, -0.2})}) {
    const Vector3 c = X_WT.actPoint(edgeMiddle + 0.03 * v);
    const ShapeDistance e = computeShapeDistance(Shape::sphere(0.05), ball(c), tet, X_WT);
    EXPECT_NEAR(e.distance, 0.03 - 0.05, kExact);
    EXPECT_LT((e.normal - X_WT.R * v).norm(), 1e-9);
    EXPECT_LT((e.pointOnB - X_WT.actPoint(edgeMiddle)).norm(), kExact);
  }
}

TEST(MeshDistance, HalfSpaceUsesTheDeepestVertex) {
  const SE3 X_WM = rotated(Vector3(1, 1, 0), 0.6, {0.2, -0.1, 0.5});
  const TriangleMesh cube = boxMesh(0.1, 0.2, 0.3);
  double lowest = std::numeric_limits<double>::infinity();
  Vector3 deepest = Vector3::Zero();
  for (const Vector3& v : cube.vertices)
    if (X_WM.actPoint(v).z() < lowest) lowest = X_WM.actPoint(v).z(), deepest = X_WM.actPoint(v);
  for (const Shape& shape : {Shape::mesh(share(cube)), Shape::convexMesh(share(cube))}) {
    const ShapeDistance r = computeShapeDistance(shape, X_WM, Shape::halfSpace(), SE3{});
    EXPECT_NEAR(r.distance, lowest, kExact);
    EXPECT_LT((r.pointOnA - deepest).norm(), kExact);
    EXPECT_LT((r.pointOnB - Vector3(deepest.x(), deepest.y(), 0.0)).norm(), kExact);
    EXPECT_LT((r.normal - Vector3::UnitZ()).norm(), kExact);
    const ShapeDistance s = computeShapeDistance(Shape::halfSpace(), SE3{}, shape, X_WM);
    expectSwapped(r, s, kExact, kExact, kExact, shapeTypeName(shape.type));
    // Below the plane: negative.
    const ShapeDistance sunk = computeShapeDistance(shape, X_WM, Shape::halfSpace(), at(0, 0, 1));
    EXPECT_NEAR(sunk.distance, lowest - 1.0, kExact);
  }
}

TEST(MeshDistance, MeshMeshEqualsBoxBox) {
  // Two cube meshes (general and convex) at general poses against the box–box GJK result.
  const SE3 X_W1 = rotated(Vector3(1, 2, 3), 0.7, {0, 0, 0});
  const Shape box1 = Shape::box(0.1, 0.1, 0.1), box2 = Shape::box(0.05, 0.1, 0.15);
  const Shape mesh1 = Shape::mesh(share(boxMesh(0.1, 0.1, 0.1)));
  const Shape mesh2 = Shape::mesh(share(boxMesh(0.05, 0.1, 0.15)));
  const Shape convex2 = Shape::convexMesh(share(boxMesh(0.05, 0.1, 0.15)));
  std::mt19937 rng(11);
  int separated = 0;
  for (int trial = 0; trial < 30; ++trial) {
    SE3 X_W2 = randomPose(rng, 0.5);
    if (X_W2.p.norm() < 0.35) continue;  // separated pairs only (penetration below)
    ++separated;
    const ShapeDistance expected = computeShapeDistance(box1, X_W1, box2, X_W2);
    for (const Shape* other : {&mesh2, &convex2}) {
      const ShapeDistance r = computeShapeDistance(mesh1, X_W1, *other, X_W2);
      expectSame(r, expected, kDistanceTol, kPointTol, kNormalTol,
                 std::string("mesh vs ") + shapeTypeName(other->type));
      const ShapeDistance s = computeShapeDistance(*other, X_W2, mesh1, X_W1);
      expectSwapped(r, s, kDistanceTol, kPointTol, kNormalTol, "swapped");
    }
  }
  EXPECT_GT(separated, 10);
}

TEST(MeshDistance, FacePenetrationOfTwoMeshes) {
  // A 0.1-cube mesh over the top face of a 0.2-cube mesh, 0.05 deep: the face estimate is the
  // exact depth, the normal the face's, whichever mesh is A.
  const Shape big = Shape::mesh(share(boxMesh(0.1, 0.1, 0.1)));
  const Shape small = Shape::mesh(share(boxMesh(0.05, 0.05, 0.05)));
  const SE3 X_WB = rotated(Vector3(1, 2, 3), 0.7, {1, 2, 3});
  const SE3 X_WS = X_WB * at(0.02, 0.01, 0.1);
  const Vector3 z = X_WB.R.col(2);
  const ShapeDistance r = computeShapeDistance(small, X_WS, big, X_WB);
  EXPECT_NEAR(r.distance, -0.05, kExact);
  EXPECT_LT((r.normal - z).norm(), kExact);
  EXPECT_NEAR(z.dot(r.pointOnA - X_WB.p), 0.05, kExact);  // the small cube's deepest point
  EXPECT_NEAR(z.dot(r.pointOnB - X_WB.p), 0.1, kExact);   // on the big cube's top face
  const ShapeDistance s = computeShapeDistance(big, X_WB, small, X_WS);
  expectSwapped(r, s, kExact, kExact, kExact, "swapped");
  // Against the convex cube (FCL sees a mesh and a convex shape): the same estimate.
  const ShapeDistance c =
      computeShapeDistance(Shape::convexMesh(share(boxMesh(0.05, 0.05, 0.05))), X_WS, big, X_WB);
  EXPECT_NEAR(c.distance, -0.05, kExact);
  EXPECT_LT((c.normal - z).norm(), kExact);
}

// Resting on the top face within GJK's tolerance (1e-6 m), where FCL's distance reports contact
// and its collision test finds no triangle: distance 0 to within that tolerance, the face's
// normal, the points on the face.
TEST(MeshDistance, TouchingWithinTheGjkTolerance) {
  const Shape mesh = Shape::mesh(share(boxMesh(0.1, 0.1, 0.1)));
  const SE3 X_WM = rotated(Vector3(1, 2, 3), 0.7, {1, 2, 3});
  const Vector3 z = X_WM.R.col(2);
  for (const double gap : {-1e-8, 0.0, 1e-8, 1e-7, 5e-7}) {
    const std::vector<PrimitiveCase> resting = {
        {"capsule", Shape::capsule(0.05, 0.1), X_WM * at(0.03, 0.02, 0.2 + gap)},
        {"cylinder", Shape::cylinder(0.03, 0.1), X_WM * at(0.03, 0.02, 0.15 + gap)},
        {"box", Shape::box(0.02, 0.03, 0.04), X_WM * at(0.03, 0.02, 0.14 + gap)},
        {"mesh", Shape::mesh(share(boxMesh(0.02, 0.03, 0.04))), X_WM * at(0.03, 0.02, 0.14 + gap)},
    };
    for (const PrimitiveCase& c : resting) {
      const std::string what = std::string(c.name) + " gap " + std::to_string(gap);
      const ShapeDistance r = computeShapeDistance(mesh, X_WM, c.other, c.X_WO);
      EXPECT_NEAR(r.distance, gap, 1e-6) << what;
      EXPECT_LT((r.normal + z).norm(), 1e-6) << what;
      for (const Vector3& p : {r.pointOnA, r.pointOnB}) {
        const Vector3 local = X_WM.actInvPoint(p);
        EXPECT_NEAR(local.z(), 0.1, 1e-6) << what;
        EXPECT_LE((local.head<2>() - Vector3(0.03, 0.02, 0).head<2>()).norm(), 0.05) << what;
      }
      if (c.other.type == ShapeType::Capsule) {
        EXPECT_LT((X_WM.actInvPoint(r.pointOnA) - Vector3(0.03, 0.02, 0.1)).norm(), 1e-5) << what;
      }
      const ShapeDistance s = computeShapeDistance(c.other, c.X_WO, mesh, X_WM);
      EXPECT_NEAR(s.distance, r.distance, 1e-6) << what;
      EXPECT_LT((s.normal - z).norm(), 1e-6) << what;
    }
  }
}

// Zero-area triangles (allowed in a general mesh) are left out of the hierarchy, and a sliver
// on a face (sin of its angles below 1e-12: its edges stand in for it) changes nothing: the
// same distances in and out of contact.
TEST(MeshDistance, ZeroAreaTrianglesAndSliversChangeNothing) {
  TriangleMesh slivers = boxMesh(0.1, 0.1, 0.1);
  slivers.vertices.emplace_back(0.0, 0.0, 0.1);       // on the top face, between corners 4 and 7
  slivers.vertices.emplace_back(-7e-14, 7e-14, 0.1);  // 1e-13 off that diagonal, on the face
  slivers.triangles.insert(slivers.triangles.end(), {{4, 7, 8}, {4, 4, 5}, {8, 8, 8}, {4, 7, 9}});
  const Shape clean = Shape::mesh(share(boxMesh(0.1, 0.1, 0.1)));
  const Shape withSlivers = Shape::mesh(share(slivers));
  for (const PrimitiveCase& c : aroundTheCube(SE3{})) {
    const ShapeDistance a = computeShapeDistance(clean, SE3{}, c.other, c.X_WO);
    const ShapeDistance b = computeShapeDistance(withSlivers, SE3{}, c.other, c.X_WO);
    expectSame(b, a, 1e-12, 1e-12, 1e-12, c.name);
  }
}

// ---- Brute force on sampled surfaces ---------------------------------------------------------

// A general mesh against a sphere, a capsule and a box at random poses: the reported distance
// lies between the sampled minimum and that minus the sampling spacing, the point on the mesh is
// within the spacing of a sample, and the points satisfy pA − pB = d n.
TEST(MeshDistance, BruteForceOverTheSurface) {
  const TriangleMesh ico = icosphere(0.15, 1);
  const TriangleMesh tet = tetrahedron(0.25);
  std::mt19937 rng(3);
  int checked = 0;
  for (const TriangleMesh* m : {&ico, &tet}) {
    const Shape mesh = Shape::mesh(share(*m));
    for (int trial = 0; trial < 40; ++trial) {
      const SE3 X_WM = randomPose(rng, 0.1);
      const SE3 X_WO = randomPose(rng, 0.4);
      const SurfaceSamples s = sampleSurface(*m, X_WM, 24);
      const Vector3 capA = X_WO.actPoint(Vector3(0, 0, -0.1)), capB = X_WO.actPoint({0, 0, 0.1});
      const Vector3 half(0.05, 0.08, 0.03);
      struct Other {
        Shape shape;
        std::function<double(const Vector3&)> distance;  // from a point outside it
      };
      const std::vector<Other> others = {
          {Shape::sphere(0.05), [&](const Vector3& p) { return (p - X_WO.p).norm() - 0.05; }},
          {Shape::capsule(0.03, 0.2),
           [&](const Vector3& p) { return segmentDistance(p, capA, capB) - 0.03; }},
          {Shape::box(half.x(), half.y(), half.z()),
           [&](const Vector3& p) { return boxDistance(p, half, X_WO); }},
      };
      for (const Other& o : others) {
        double sampled = std::numeric_limits<double>::infinity();
        for (const Vector3& p : s.points) sampled = std::min(sampled, o.distance(p));
        if (sampled < s.spacing) continue;  // brute force only for clearly separated pairs
        ++checked;
        const std::string what = m->name + " vs " + shapeTypeName(o.shape.type);
        const double gjkTol = o.shape.type == ShapeType::Sphere ? kExact : kDistanceTol;
        const ShapeDistance r = computeShapeDistance(mesh, X_WM, o.shape, X_WO);
        EXPECT_LE(r.distance, sampled + gjkTol) << what;
        EXPECT_GE(r.distance, sampled - s.spacing) << what;
        double nearest = std::numeric_limits<double>::infinity();
        for (const Vector3& p : s.points) nearest = std::min(nearest, (p - r.pointOnA).norm());
        EXPECT_LE(nearest, s.spacing) << what;
        EXPECT_NEAR(o.distance(r.pointOnB), 0.0, kPointTol) << what;  // on the other surface
        EXPECT_LT((r.pointOnA - r.pointOnB - r.distance * r.normal).norm(), 1e-9) << what;
        const ShapeDistance w = computeShapeDistance(o.shape, X_WO, mesh, X_WM);
        expectSwapped(r, w, gjkTol, kPointTol, kNormalTol, what + " swapped");
      }
    }
  }
  EXPECT_GT(checked, 100);
}

// The sphere query walks FCL's hierarchy: on a finer mesh it must still find the nearest of all
// triangles, for centres outside, inside and far away, and tell inside from outside when the
// sphere cuts the surface (the icosphere is convex: inside = behind every face plane).
TEST(MeshDistance, SphereQueryAgainstBruteForce) {
  const TriangleMesh m = icosphere(0.2, 3);  // 1280 triangles
  const Shape mesh = Shape::mesh(share(m));
  std::mt19937 rng(5);
  int cutting = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const SE3 X_WM = randomPose(rng, 0.2);
    const Vector3 c = X_WM.p + randomPose(rng, 0.3).p;
    const double radius = 0.05;
    const ShapeDistance r =
        computeShapeDistance(Shape::sphere(radius), {Matrix3::Identity(), c}, mesh, X_WM);
    const SurfaceSamples s = sampleSurface(m, X_WM, 4);
    double sampled = std::numeric_limits<double>::infinity();
    for (const Vector3& q : s.points) sampled = std::min(sampled, (q - c).norm());
    bool inside = true;
    for (const auto& t : m.triangles) {
      const Vector3 a = X_WM.actPoint(m.vertices[t[0]]);
      const Vector3 n =
          X_WM.R * (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
      if (n.dot(c - a) > 0.0) inside = false;
    }
    // The surface distance d of the centre is in [sampled − spacing, sampled].
    const double d = inside && sampled < radius ? -(r.distance + radius) : r.distance + radius;
    EXPECT_LE(d, sampled + kExact);
    EXPECT_GE(d, sampled - s.spacing);
    if (sampled < radius - s.spacing) ++cutting;
    EXPECT_NEAR((r.pointOnB - c).norm(), d, kExact);  // the point on the surface at d
    EXPECT_LT((r.pointOnA - r.pointOnB - r.distance * r.normal).norm(), 1e-9);
  }
  EXPECT_GT(cutting, 20);
}

// ---- Loading --------------------------------------------------------------------------------

/// A cube of half-extent h written as ASCII STL, OBJ (quads, two objects when `twice`), COLLADA
/// (in centimetres, z up, placed by a node translation).
std::string writeStlCube(const std::string& name, double h) {
  const TriangleMesh m = boxMesh(h, h, h);
  std::ofstream out(tempPath(name));
  out << "solid cube\n";
  for (const auto& t : m.triangles) {
    out << "facet normal 0 0 0\n outer loop\n";
    for (const int v : t)
      out << "  vertex " << m.vertices[v].x() << " " << m.vertices[v].y() << " "
          << m.vertices[v].z() << "\n";
    out << " endloop\nendfacet\n";
  }
  out << "endsolid cube\n";
  return tempPath(name);
}

std::string writeObjCubes(const std::string& name, double h, const std::vector<Vector3>& centres) {
  const TriangleMesh m = boxMesh(h, h, h);
  std::ofstream out(tempPath(name));
  int first = 1;
  for (std::size_t k = 0; k < centres.size(); ++k) {
    out << "o cube" << k << "\n";
    for (const Vector3& v : m.vertices) {
      const Vector3 p = v + centres[k];
      out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
    }
    for (const auto& q : kBoxQuads)
      out << "f " << first + q[0] << " " << first + q[1] << " " << first + q[2] << " "
          << first + q[3] << "\n";
    first += 8;
  }
  return tempPath(name);
}

std::string writeDaeCube(const std::string& name, double hCentimetres, const Vector3& translate) {
  const TriangleMesh m = boxMesh(hCentimetres, hCentimetres, hCentimetres);
  std::ofstream out(tempPath(name));
  out << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="cube"><mesh>
    <source id="p"><float_array id="pa" count="24">)";
  for (const Vector3& v : m.vertices) out << v.x() << " " << v.y() << " " << v.z() << " ";
  out << R"(</float_array><technique_common><accessor source="#pa" count="8" stride="3">
      <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
    </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="12"><input semantic="VERTEX" source="#v" offset="0"/><p>)";
  for (const auto& t : m.triangles) out << t[0] << " " << t[1] << " " << t[2] << " ";
  out << R"(</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><translate>)"
      << translate.x() << " " << translate.y() << " " << translate.z() << R"(</translate>
    <instance_geometry url="#cube"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
  return tempPath(name);
}

struct Bounds {
  Vector3 lo, hi;
};
Bounds boundsOf(const TriangleMesh& m) {
  Bounds b{m.vertices.front(), m.vertices.front()};
  for (const Vector3& v : m.vertices) b.lo = b.lo.cwiseMin(v), b.hi = b.hi.cwiseMax(v);
  return b;
}

TEST(MeshLoading, StlObjAndColladaRoundTrip) {
  const double h = 0.1;
  const auto stl = loadMesh(writeStlCube("cosmos_cube.stl", h), Vector3::Ones(), "stl");
  EXPECT_EQ(stl->name, tempPath("cosmos_cube.stl"));
  EXPECT_EQ(stl->vertices.size(), 8u);  // identical STL corners joined
  EXPECT_EQ(stl->triangles.size(), 12u);
  EXPECT_NEAR(volume(*stl), 8 * h * h * h, 1e-9);  // orientation kept
  EXPECT_NO_THROW(checkConvexMesh(*stl, "stl"));   // closed once the corners are joined

  // OBJ quads are triangulated; the two objects are merged.
  const auto obj = loadMesh(writeObjCubes("cosmos_cubes.obj", h, {{0, 0, 0}, {1, 0, 0}}),
                            Vector3::Ones(), "obj");
  EXPECT_EQ(obj->triangles.size(), 24u);
  EXPECT_NEAR(volume(*obj), 16 * h * h * h, 1e-8);  // assimp stores floats (7 digits)
  const Bounds ob = boundsOf(*obj);
  EXPECT_LT((ob.lo - Vector3(-h, -h, -h)).norm(), 1e-7);
  EXPECT_LT((ob.hi - Vector3(1 + h, h, h)).norm(), 1e-7);

  // COLLADA: centimetres to metres by <unit>, the node's translation applied, z kept up.
  const auto dae =
      loadMesh(writeDaeCube("cosmos_cube.dae", 10.0, {0, 0, 50}), Vector3::Ones(), "dae");
  EXPECT_EQ(dae->triangles.size(), 12u);
  const Bounds db = boundsOf(*dae);
  EXPECT_LT((db.lo - Vector3(-0.1, -0.1, 0.4)).norm(), 1e-6);
  EXPECT_LT((db.hi - Vector3(0.1, 0.1, 0.6)).norm(), 1e-6);
  EXPECT_NEAR(volume(*dae), 0.008, 1e-8);

  // The loaded cube against a sphere is the box against it.
  const ShapeDistance fromFile =
      computeShapeDistance(Shape::mesh(stl), SE3{}, Shape::sphere(0.05), at(0.2, 0.3, 0.1));
  const ShapeDistance fromBox =
      computeShapeDistance(Shape::box(h, h, h), SE3{}, Shape::sphere(0.05), at(0.2, 0.3, 0.1));
  EXPECT_NEAR(fromFile.distance, fromBox.distance, 1e-7);  // STL stores floats

  // Scale per axis; a mirroring scale keeps the triangles outward.
  const auto scaled = loadMesh(tempPath("cosmos_cube.stl"), Vector3(2, -1, 0.5), "scaled");
  const Bounds sb = boundsOf(*scaled);
  EXPECT_LT((sb.hi - Vector3(0.2, 0.1, 0.05)).norm(), 1e-7);
  EXPECT_NEAR(volume(*scaled), 8 * h * h * h, 1e-9);
  EXPECT_NO_THROW(checkConvexMesh(*scaled, "scaled"));
}

TEST(MeshLoading, ColladaListsAndCountsBeyondTheFileAreErrorsBeforeAssimp) {
  // One index of a <p> list turned into "2zgl7" made assimp 5.2 push indices without end (2.4 GB
  // for worlds/meshes/bin.dae, found by fuzz_mesh); declared counts beyond the file's size made it
  // reserve them. Each variant of the cube is a LoadError at its line, before assimp reads it.
  const std::string cube = writeDaeCube("cosmos_cube_variant.dae", 10.0, {0, 0, 0});
  std::string text;
  {
    std::ifstream in(cube);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::string path = tempPath("cosmos_cube_mangled.dae");
  const auto variant = [&](const std::string& from, const std::string& to) {
    std::string changed = text;
    changed.replace(changed.find(from), from.size(), to);
    std::ofstream(path) << changed;
    return messageOf([&] { loadMesh(path, Vector3::Ones(), "obstacle 'bin'"); });
  };
  const std::string hint = " (hint: export the mesh again: assimp 5.2 would read it without bound)";
  EXPECT_EQ(variant("<p>0 ", "<p>2zgl7 "),
            path +
                ":9: obstacle 'bin': COLLADA <p> holds 'z', not an integer (index lists are "
                "whitespace-separated integers)" +
                hint);
  const std::string size = std::to_string(text.size() + 8);  // "12" → "4000000000"
  EXPECT_EQ(variant("<triangles count=\"12\"", "<triangles count=\"4000000000\""),
            path +
                ":9: obstacle 'bin': COLLADA <triangles> declares count=4000000000, more than "
                "the file's " +
                size + " bytes hold" + hint);
  const std::string size2 = std::to_string(text.size() + 2);  // offset "0" → "200"
  EXPECT_EQ(variant("offset=\"0\"", "offset=\"200\""),
            path +
                ":9: obstacle 'bin': COLLADA <triangles> declares 12 primitives of inputs at "
                "offsets up to 200: more indices than the file's " +
                size2 + " bytes hold" + hint);
  EXPECT_NO_THROW(loadMesh(cube, Vector3::Ones(), "obstacle 'bin'"));
}

TEST(MeshLoading, ErrorsNameTheFileAndTheElement) {
  const std::string missing = tempPath("cosmos_no_such_mesh.stl");
  EXPECT_EQ(messageOf([&] { loadMesh(missing, Vector3::Ones(), "obstacle 'bin'"); }),
            missing +
                ": obstacle 'bin': mesh file not found (hint: check the path; URDF mesh paths are "
                "relative to the URDF file's folder)");
  const std::string empty = tempPath("cosmos_empty.stl");
  std::ofstream(empty).close();
  EXPECT_EQ(messageOf([&] { loadMesh(empty, Vector3::Ones(), "obstacle 'bin'"); }),
            empty + ": obstacle 'bin': mesh file is empty (hint: export the mesh again)");
  const std::string cube = writeStlCube("cosmos_cube_for_scale.stl", 0.1);
  EXPECT_EQ(messageOf([&] { loadMesh(cube, Vector3(1, 0, 1), "obstacle 'bin'"); }),
            cube +
                ": obstacle 'bin': mesh scale (1 0 1) has a zero or non-finite factor (hint: give "
                "three non-zero scale factors; a negative one mirrors the mesh)");
  EXPECT_EQ(messageOf([&] { loadMesh(cube, Vector3(1, 1, INFINITY), "obstacle 'bin'"); }),
            cube +
                ": obstacle 'bin': mesh scale (1 1 inf) has a zero or non-finite factor (hint: "
                "give three non-zero scale factors; a negative one mirrors the mesh)");
  const std::string points = tempPath("cosmos_points.obj");
  std::ofstream(points) << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_EQ(messageOf([&] { loadMesh(points, Vector3::Ones(), "obstacle 'bin'"); }),
            points +
                ": obstacle 'bin': mesh file has no triangles (hint: export the faces, not only "
                "points or lines)");
  const std::string garbage = tempPath("cosmos_garbage.stl");
  std::ofstream(garbage) << "this is not a mesh\n";
  const std::string message =
      messageOf([&] { loadMesh(garbage, Vector3::Ones(), "obstacle 'bin'"); });
  const std::string prefix = garbage + ": obstacle 'bin': assimp cannot read the mesh: ";
  EXPECT_EQ(message.substr(0, prefix.size()), prefix) << message;
  EXPECT_NE(message.find("(hint: export it as STL, OBJ or COLLADA (.dae))"), std::string::npos);
}

// ---- URDF -----------------------------------------------------------------------------------

std::string writeUrdf(const std::string& name, const std::string& geometry) {
  const std::string path = tempPath(name);
  std::ofstream(path) << "<robot name=\"r\"><link name=\"base\"/>"
                         "<joint name=\"j\" type=\"revolute\"><parent link=\"base\"/>"
                         "<child link=\"arm\"/><axis xyz=\"0 0 1\"/>"
                         "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>"
                         "<link name=\"arm\"><inertial><mass value=\"1\"/>"
                         "<inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" "
                         "iyz=\"0\"/></inertial><collision name=\"c\">"
                         "<origin xyz=\"0.5 0 0\"/><geometry>"
                      << geometry << "</geometry></collision></link></robot>";
  return path;
}

TEST(MeshUrdf, CollisionMeshesLoadScaledAsGeneralOrConvex) {
  writeStlCube("cosmos_link.stl", 0.1);
  const std::string urdf =
      writeUrdf("cosmos_mesh_link.urdf", "<mesh filename=\"cosmos_link.stl\" scale=\"1 2 0.5\"/>");
  const Model model = loadUrdf(urdf);
  CollisionModel general = loadCollisionModel(model, urdf);
  ASSERT_EQ(general.geometries.size(), 1u);
  const Shape& shape = general.geometries[0].shape;
  EXPECT_EQ(shape.type, ShapeType::Mesh);
  EXPECT_EQ(shape.triangleMesh->triangles.size(), 12u);
  const Bounds b = boundsOf(*shape.triangleMesh);
  EXPECT_LT((b.hi - Vector3(0.1, 0.2, 0.05)).norm(), 1e-7);

  CollisionOptions options;
  options.convexMeshes = true;
  const CollisionModel convex = loadCollisionModel(model, urdf, options);
  EXPECT_EQ(convex.geometries[0].shape.type, ShapeType::ConvexMesh);
  EXPECT_EQ(convex.geometries[0].shape.triangleMesh->vertices.size(), 8u);

  // The link's mesh near a sphere: the box closed form, through computeProximity.
  general.addObstacle("ball", Shape::sphere(0.05), at(0.5, 0.0, 0.3));
  Data data(model);
  VectorX q = VectorX::Zero(model.nq);
  forwardKinematics(model, data, q);
  CollisionData cdata(general);
  computeProximity(general, cdata, data, 1.0);
  ASSERT_EQ(cdata.count, 1);
  EXPECT_NEAR(cdata.proximities[0].distance, 0.3 - 0.05 - 0.05, 1e-7);
  EXPECT_LT((cdata.proximities[0].normal + Vector3::UnitZ()).norm(), 1e-9);

  const std::string bad =
      writeUrdf("cosmos_bad_scale.urdf", "<mesh filename=\"cosmos_link.stl\" scale=\"1 0 1\"/>");
  const Model badModel = loadUrdf(bad);
  EXPECT_EQ(messageOf([&] { loadCollisionModel(badModel, bad); }),
            tempPath("cosmos_link.stl") +
                ": link 'arm' collision 'c': mesh scale (1 0 1) has a zero or non-finite factor "
                "(hint: give three non-zero scale factors; a negative one mirrors the mesh)");
  std::ofstream(tempPath("cosmos_plate.obj")) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const std::string plate = writeUrdf("cosmos_plate.urdf", "<mesh filename=\"cosmos_plate.obj\"/>");
  const Model plateModel = loadUrdf(plate);
  EXPECT_EQ(loadCollisionModel(plateModel, plate).geometries[0].shape.type, ShapeType::Mesh);
  EXPECT_EQ(messageOf([&] { loadCollisionModel(plateModel, plate, options); }),
            tempPath("cosmos_plate.obj") + ": link 'arm' collision 'c': mesh '" +
                tempPath("cosmos_plate.obj") +
                "' is flat: its convex hull has no volume (hint: a flat mesh can only be a "
                "general mesh (Shape::mesh))");
}

// ---- Bundled meshes -------------------------------------------------------------------------

TEST(BundledMeshes, TableShelfAndBinHaveTheirDocumentedSize) {
  struct Expected {
    const char* file;
    std::size_t triangles;
    Vector3 lo, hi;
  };
  for (const Expected& e : {
           Expected{"table.stl", 60, {-0.6, -0.4, 0.0}, {0.6, 0.4, 0.76}},
           Expected{"shelf.obj", 84, {-0.4, -0.175, 0.0}, {0.4, 0.175, 1.6}},
           Expected{"bin.dae", 60, {-0.2, -0.15, 0.0}, {0.2, 0.15, 0.2}},
       }) {
    const auto mesh = loadMesh(kMeshesDir + e.file, Vector3::Ones(), e.file);
    EXPECT_EQ(mesh->triangles.size(), e.triangles) << e.file;
    const Bounds b = boundsOf(*mesh);
    EXPECT_LT((b.lo - e.lo).norm(), 1e-6) << e.file;
    EXPECT_LT((b.hi - e.hi).norm(), 1e-6) << e.file;
    EXPECT_GT(volume(*mesh), 0.0) << e.file;  // outward boxes
    EXPECT_NO_THROW(checkShape(Shape::mesh(mesh), e.file));
    EXPECT_NO_THROW(checkShape(Shape::convexMesh(convexHull(*mesh, e.file)), e.file));
  }
  // A sphere resting inside the bin, 0.05 above its bottom and 0.1 from the left wall.
  const auto bin = loadMesh(kMeshesDir + "bin.dae", Vector3::Ones(), "bin");
  const ShapeDistance r =
      computeShapeDistance(Shape::sphere(0.04), at(-0.09, 0.0, 0.1), Shape::mesh(bin), SE3{});
  EXPECT_NEAR(r.distance, 0.1 - 0.01 - 0.04, 1e-7);  // the bottom's top face at z = 0.01
  EXPECT_LT((r.normal - Vector3::UnitZ()).norm(), 1e-6);
}

// ---- computeProximity -----------------------------------------------------------------------

TEST(MeshProximity, MatchesOneOffQueriesInAndOutOfContact) {
  const std::string panda = std::string(COSMOS_ROBOTS_DIR) + "/panda.urdf";
  const Model model = loadUrdf(panda);
  CollisionModel world = loadCollisionModel(model, panda);
  Data data(model);
  VectorX q(model.nq);
  q << 0.3, -0.4, 0.2, -2.0, 0.1, 1.6, 0.7;
  forwardKinematics(model, data, q);
  const Vector3 hand = data.oMi[7].p;
  world.addObstacle("bin", Shape::mesh(loadMesh(kMeshesDir + "bin.dae", Vector3::Ones(), "bin")),
                    at(hand.x(), hand.y(), hand.z() - 0.15));
  world.addObstacle("ball", Shape::mesh(share(icosphere(0.05, 1))),
                    at(hand.x(), hand.y() + 0.05, hand.z()));
  world.addObstacle("hull", Shape::convexMesh(share(boxMesh(0.05, 0.05, 0.05))),
                    rotated({1, 1, 1}, 0.3, hand + Vector3(0.0, -0.08, 0.0)));
  world.addObstacle("floor", Shape::halfSpace(), at(0, 0, -0.1));
  CollisionData cdata(world);
  computeProximity(world, cdata, data, 100.0);
  ASSERT_EQ(cdata.count, static_cast<int>(cdata.pairs.size()));
  int penetrating = 0;
  for (int k = 0; k < cdata.count; ++k) {
    const Proximity& p = cdata.proximities[k];
    if (p.obstacle < 0) continue;
    const LinkGeometry& g = world.geometries[p.geometry];
    const Obstacle& o = world.obstacles[p.obstacle];
    const ShapeDistance r =
        computeShapeDistance(g.shape, data.oMi[g.body] * g.placement, o.shape, o.pose);
    EXPECT_DOUBLE_EQ(p.distance, r.distance) << g.name << " " << o.name;
    EXPECT_LT((p.normal - r.normal).norm(), 1e-12) << g.name << " " << o.name;
    EXPECT_TRUE(p.pointOnLink.allFinite() && p.pointOnOther.allFinite());
    if (p.distance < 0.0) ++penetrating;
  }
  EXPECT_GT(penetrating, 0);  // the obstacles around the hand touch it
}

}  // namespace
}  // namespace cosmos
