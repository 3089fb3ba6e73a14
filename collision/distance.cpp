// Narrow phase: FCL signed distance for convex pairs, a closed form for half-spaces, and the
// dispatch of general-mesh pairs to collision/mesh_distance.cpp.
//
// Half-space H = {x : n·(x − o) ≤ 0} against a convex shape or a mesh B: B's point deepest
// towards H is its support point s in the direction −n (for a mesh, a vertex: the minimum of a
// linear function over a polyhedron is at a vertex); the signed distance is d = n·(s − o)
// (negative inside H), the point on H is s − d n, and the normal from H towards B is n.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "collision/fcl_bridge.hpp"
#include "collision/gjk.hpp"

namespace cosmos {
namespace detail {

std::shared_ptr<fcl::CollisionGeometryd> makeFclGeometry(const Shape& shape) {
  const Vector3& s = shape.size;
  switch (shape.type) {
    case ShapeType::Sphere:
      return std::make_shared<fcl::Sphered>(s.x());
    case ShapeType::Box:
      return std::make_shared<fcl::Boxd>(2.0 * s.x(), 2.0 * s.y(), 2.0 * s.z());
    case ShapeType::Cylinder:
      return std::make_shared<fcl::Cylinderd>(s.x(), s.z());
    case ShapeType::Capsule:
      return std::make_shared<fcl::Capsuled>(s.x(), s.z());
    case ShapeType::Cone:
      return std::make_shared<fcl::Coned>(s.x(), s.z());
    case ShapeType::HalfSpace:
      return std::make_shared<fcl::Halfspaced>(Vector3::UnitZ(), 0.0);
    case ShapeType::Mesh: {
      const TriangleMesh& mesh = *shape.triangleMesh;
      const double size = meshSize(mesh);
      std::vector<fcl::Triangle> triangles;
      triangles.reserve(mesh.triangles.size());
      for (const auto& t : mesh.triangles)
        if (!zeroArea(mesh, t, size)) triangles.emplace_back(t[0], t[1], t[2]);
      auto bvh = std::make_shared<MeshBvh>();
      bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(mesh.vertices.size()));
      bvh->addSubModel(mesh.vertices, triangles);
      bvh->endModel();
      return bvh;
    }
    case ShapeType::ConvexMesh: {
      const TriangleMesh& mesh = *shape.triangleMesh;
      auto faces = std::make_shared<std::vector<int>>();
      faces->reserve(4 * mesh.triangles.size());
      for (const auto& t : mesh.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
      return std::make_shared<fcl::Convexd>(
          std::make_shared<const std::vector<Vector3>>(mesh.vertices),
          static_cast<int>(mesh.triangles.size()), faces);
    }
    case ShapeType::OccupancyMap:
      return makeMapBoundsGeometry(*shape.map);
  }
  throw std::invalid_argument("makeFclGeometry: unknown shape type");
}

fcl::DistanceRequestd makeDistanceRequest(bool signedDistance) {
  fcl::DistanceRequestd request(true);
  request.enable_signed_distance = signedDistance;
  request.gjk_solver_type = fcl::GST_LIBCCD;
  return request;
}

fcl::CollisionRequestd makeTriangleContactRequest() {
  constexpr int kMaxContacts = 256;  // triangles tried by meshPenetration
  fcl::CollisionRequestd request(kMaxContacts, false);
  request.gjk_solver_type = fcl::GST_LIBCCD;
  return request;
}

namespace {

double sign(double x) { return x < 0.0 ? -1.0 : 1.0; }

}  // namespace

Vector3 supportPoint(const Shape& shape, const Vector3& u) {
  const Vector3& s = shape.size;
  const double halfLength = 0.5 * s.z();
  Vector3 radial(u.x(), u.y(), 0.0);
  const double radialNorm = radial.norm();
  if (radialNorm > 0.0) radial /= radialNorm;
  switch (shape.type) {
    case ShapeType::Sphere:
      return s.x() * u;
    case ShapeType::Box:
      return {sign(u.x()) * s.x(), sign(u.y()) * s.y(), sign(u.z()) * s.z()};
    case ShapeType::Capsule:
      return Vector3(0.0, 0.0, sign(u.z()) * halfLength) + s.x() * u;
    case ShapeType::Cylinder:
      return s.x() * radial + Vector3(0.0, 0.0, sign(u.z()) * halfLength);
    case ShapeType::Cone: {
      const Vector3 apex(0.0, 0.0, halfLength);
      const Vector3 rim = s.x() * radial - Vector3(0.0, 0.0, halfLength);
      return u.dot(apex) >= u.dot(rim) ? apex : rim;
    }
    case ShapeType::Mesh:
    case ShapeType::ConvexMesh: {
      const std::vector<Vector3>& vertices = shape.triangleMesh->vertices;
      const Vector3* best = &vertices.front();
      for (const Vector3& v : vertices)
        if (u.dot(v) > u.dot(*best)) best = &v;
      return *best;
    }
    case ShapeType::HalfSpace:
    case ShapeType::OccupancyMap:
      break;
  }
  throw std::invalid_argument("supportPoint: a half-space or a map has no support point");
}

BoundingCapsule boundingCapsule(const Shape& shape) {
  const Vector3& s = shape.size;
  const Vector3 halfAxis(0.0, 0.0, 0.5 * s.z());
  switch (shape.type) {
    case ShapeType::Sphere:
      return {Vector3::Zero(), Vector3::Zero(), s.x()};
    case ShapeType::Capsule:
    case ShapeType::Cylinder:
    case ShapeType::Cone:
      return {-halfAxis, halfAxis, s.x()};
    case ShapeType::Box: {
      int longest = 0;
      s.maxCoeff(&longest);
      Vector3 half = Vector3::Zero();
      half[longest] = s[longest];
      Vector3 across = s;
      across[longest] = 0.0;
      return {-half, half, across.norm()};
    }
    case ShapeType::Mesh:
    case ShapeType::ConvexMesh: {
      const std::vector<Vector3>& vertices = shape.triangleMesh->vertices;
      Vector3 lo = vertices.front(), hi = vertices.front();
      for (const Vector3& v : vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      const Vector3 centre = 0.5 * (lo + hi);
      double radius = 0.0;
      for (const Vector3& v : vertices) radius = std::max(radius, (v - centre).norm());
      return {centre, centre, radius};
    }
    case ShapeType::HalfSpace:
    case ShapeType::OccupancyMap:
      break;
  }
  return {};
}

namespace {

/// A = half-space, B = convex shape.
void halfSpaceDistance(const SE3& X_WA, const Shape& b, const SE3& X_WB, Vector3& pointOnA,
                       Vector3& pointOnB, double& distance, Vector3& normalFromAToB) {
  const Vector3 n = X_WA.R.col(2);
  pointOnB = X_WB.actPoint(supportPoint(b, X_WB.R.transpose() * (-n)));
  distance = n.dot(pointOnB - X_WA.p);
  pointOnA = pointOnB - distance * n;
  normalFromAToB = n;
}

bool inBox(const fcl::AABBd& box, const Vector3& p, double tolerance) {
  return (p.array() >= box.min_.array() - tolerance).all() &&
         (p.array() <= box.max_.array() + tolerance).all();
}

/// (pA − pB) / d into out.normal, or, when |d| ≤ 1e-9 m gives no direction, the direction
/// between the shape frame origins.
void setNormal(const SE3& X_WA, const SE3& X_WB, ShapeDistance& out) {
  constexpr double kMinDistance = 1e-9;  // [m] below this the points give no direction
  if (std::abs(out.distance) > kMinDistance) {
    out.normal = (out.pointOnA - out.pointOnB) / out.distance;
    const double norm = out.normal.norm();
    if (norm > 0.0) {
      out.normal /= norm;
      return;
    }
  }
  const Vector3 centres = X_WA.p - X_WB.p;
  out.normal = centres.norm() > 0.0 ? Vector3(centres.normalized()) : Vector3(Vector3::UnitZ());
}

}  // namespace

void shapeDistance(const Shape& a, const SE3& X_WA, const fcl::CollisionObjectd& objA,
                   const Shape& b, const SE3& X_WB, const fcl::CollisionObjectd& objB,
                   const DistanceRequests& requests, fcl::DistanceResultd& result,
                   fcl::CollisionResultd& contacts, ShapeDistance& out) {
  if (a.type == ShapeType::OccupancyMap || b.type == ShapeType::OccupancyMap)
    throw std::invalid_argument("shapeDistance: occupancy maps are queried by occupancyDistance");
  if (a.type == ShapeType::HalfSpace || b.type == ShapeType::HalfSpace) {
    if (a.type == b.type)
      throw std::invalid_argument("shapeDistance: two half-spaces have no closest points");
    if (a.type == ShapeType::HalfSpace) {
      halfSpaceDistance(X_WA, b, X_WB, out.pointOnA, out.pointOnB, out.distance, out.normal);
      out.normal = -out.normal;
    } else {
      halfSpaceDistance(X_WB, a, X_WA, out.pointOnB, out.pointOnA, out.distance, out.normal);
    }
    return;
  }
  if (a.type == ShapeType::Mesh) {
    meshDistance(a, X_WA, objA, b, X_WB, objB, requests, result, contacts, out);
    return;
  }
  if (b.type == ShapeType::Mesh) {
    meshDistance(b, X_WB, objB, a, X_WA, objA, requests, result, contacts, out);
    out.pointOnA.swap(out.pointOnB);
    out.normal = -out.normal;
    return;
  }
  if (hasConvexCore(a) && hasConvexCore(b) && convexCoreDistance(a, X_WA, b, X_WB, out)) return;
  result.clear();
  fcl::distance(&objA, &objB, requests.separated, result);
  if (result.min_distance <= 0.0) {  // contact: FCL reports −1 and no points without signing
    result.clear();
    fcl::distance(&objA, &objB, requests.penetrating, result);
  }
  out.distance = result.min_distance;
  out.pointOnA = result.nearest_points[0];
  out.pointOnB = result.nearest_points[1];
  // Guard against reversed nearest points (FCL issue #504), decidable only when separated.
  constexpr double kBoxTolerance = 1e-6;  // [m], above FCL's distance tolerance
  if (out.distance > 0.0 && !inBox(objA.getAABB(), out.pointOnA, kBoxTolerance) &&
      !inBox(objB.getAABB(), out.pointOnB, kBoxTolerance) &&
      inBox(objB.getAABB(), out.pointOnA, kBoxTolerance) &&
      inBox(objA.getAABB(), out.pointOnB, kBoxTolerance))
    out.pointOnA.swap(out.pointOnB);
  setNormal(X_WA, X_WB, out);
}

}  // namespace detail

ShapeDistance computeShapeDistance(const Shape& a, const SE3& X_WA, const Shape& b,
                                   const SE3& X_WB) {
  fcl::CollisionObjectd objA(detail::makeFclGeometry(a), detail::toFcl(X_WA));
  fcl::CollisionObjectd objB(detail::makeFclGeometry(b), detail::toFcl(X_WB));
  objA.computeAABB();
  objB.computeAABB();
  const detail::DistanceRequests requests;
  fcl::DistanceResultd result;
  fcl::CollisionResultd contacts;
  ShapeDistance out;
  detail::shapeDistance(a, X_WA, objA, b, X_WB, objB, requests, result, contacts, out);
  return out;
}

}  // namespace cosmos
