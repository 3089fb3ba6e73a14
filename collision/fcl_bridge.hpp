// Private to cosmos_collision (never included by a public header): conversions to FCL and the
// narrow-phase query on preplaced FCL objects.
#pragma once

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cone.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <memory>

#include "collision/distance.hpp"

namespace cosmos::detail {

/// The bounding-volume hierarchy of a general mesh.
using MeshBvh = fcl::BVHModel<fcl::OBBRSSd>;

/// The FCL geometry of a shape (half-space: the plane z = 0 with normal +z, solid below; Mesh: a
/// MeshBvh of the mesh's vertices and its triangles of non-zero area (zeroArea), in order;
/// ConvexMesh: fcl::Convexd; occupancy map: makeMapBoundsGeometry).
std::shared_ptr<fcl::CollisionGeometryd> makeFclGeometry(const Shape& shape);

/// An occupancy map in the broad phase: a geometry whose local AABB is the map's bounds; its
/// distances go through occupancyDistance (collision/occupancy_map.cpp).
std::shared_ptr<fcl::CollisionGeometryd> makeMapBoundsGeometry(const OccupancyMap& map);

inline fcl::Transform3d toFcl(const SE3& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.R;
  T.translation() = X.p;
  return T;
}

/// Requests for nearest points with the libccd solver, unsigned (exact closed forms for
/// sphere–sphere, sphere–box, sphere–capsule, … when separated) and signed (GJK/EPA, used only
/// when the unsigned query reports contact).
fcl::DistanceRequestd makeDistanceRequest(bool signedDistance);

/// The triangles of a general mesh that intersect the other shape: up to 256 contacts, their
/// triangle indices only (no contact points), libccd solver.
fcl::CollisionRequestd makeTriangleContactRequest();

/// The requests of shapeDistance, built once.
struct DistanceRequests {
  fcl::DistanceRequestd separated = makeDistanceRequest(false);
  fcl::DistanceRequestd penetrating = makeDistanceRequest(true);
  fcl::CollisionRequestd triangleContacts = makeTriangleContactRequest();
};

/// Narrow phase between A and B whose FCL objects already carry the poses X_WA, X_WB and an
/// up-to-date AABB. `result` and `contacts` are cleared and reused (contacts: general meshes in
/// contact only). Writes `out`.
void shapeDistance(const Shape& a, const SE3& X_WA, const fcl::CollisionObjectd& objA,
                   const Shape& b, const SE3& X_WB, const fcl::CollisionObjectd& objB,
                   const DistanceRequests& requests, fcl::DistanceResultd& result,
                   fcl::CollisionResultd& contacts, ShapeDistance& out);

/// Support point of a shape other than a half-space in direction u: the point of the shape
/// farthest along u (for a mesh, its vertex farthest along u), both in the shape frame.
Vector3 supportPoint(const Shape& shape, const Vector3& u);

/// Closest point s of a sphere, box, capsule, cylinder or cone `shape` to p (both in the shape
/// frame, collision/occupancy_map.cpp). Returns false, leaving s, when p is inside or on the shape.
bool closestPoint(const Shape& shape, const Vector3& p, Vector3& s);

/// Closest points of segments p1q1 and p2q2 (Ericson §5.1.9): p1 + s d1 and p2 + t d2 with
/// s, t ∈ [0, 1] minimising the distance; a zero-length segment is its point.
void closestSegmentSegment(const Vector3& p1, const Vector3& q1, const Vector3& p2,
                           const Vector3& q2, Vector3& c1, Vector3& c2);

/// A capsule containing a shape: the segment [a, b] swept by `radius` (shape frame, or world once
/// placed by placedCapsule). None (radius < 0) for a half-space or an occupancy map.
struct BoundingCapsule {
  Vector3 a = Vector3::Zero(), b = Vector3::Zero();
  double radius = -1.0;
};

/// A sphere or capsule is its own; a cylinder or cone its axis and its (base) radius; a box its
/// longest axis and the half-diagonal of the other two; a mesh the centre of its vertices' box
/// and the farthest vertex from it.
BoundingCapsule boundingCapsule(const Shape& shape);

inline BoundingCapsule placedCapsule(const BoundingCapsule& local, const SE3& X) {
  return {X.actPoint(local.a), X.actPoint(local.b), local.radius};
}

/// A = general mesh (objA holds its MeshBvh), B = any shape but a half-space, as shapeDistance
/// (collision/mesh_distance.cpp).
void meshDistance(const Shape& a, const SE3& X_WA, const fcl::CollisionObjectd& objA,
                  const Shape& b, const SE3& X_WB, const fcl::CollisionObjectd& objB,
                  const DistanceRequests& requests, fcl::DistanceResultd& result,
                  fcl::CollisionResultd& contacts, ShapeDistance& out);

}  // namespace cosmos::detail
