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
/// MeshBvh whose triangle k is the mesh's triangle k; ConvexMesh: fcl::Convexd).
std::shared_ptr<fcl::CollisionGeometryd> makeFclGeometry(const Shape& shape);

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

/// General mesh M (objM holds its MeshBvh) against a sphere of radius r centred at c_W: the
/// closest point of M's surface to the centre by a depth-first walk of the hierarchy (children
/// nearest first, pruned by the distance to their oriented boxes), then the distance to the
/// surface minus r. Writes `out` with A = the mesh, B = the sphere.
void meshSphereDistance(const Shape& mesh, const SE3& X_WM, const fcl::CollisionObjectd& objM,
                        double radius, const Vector3& c_W, ShapeDistance& out);

/// General mesh M against a shape X (anything but a sphere or a half-space) whose surfaces
/// intersect: the penetration estimate of distance.hpp from the triangles fcl::collide reports.
/// Writes `out` with A = the mesh, B = X.
void meshPenetration(const Shape& mesh, const SE3& X_WM, const fcl::CollisionObjectd& objM,
                     const Shape& other, const SE3& X_WX, const fcl::CollisionObjectd& objX,
                     const fcl::CollisionRequestd& request, fcl::CollisionResultd& contacts,
                     ShapeDistance& out);

}  // namespace cosmos::detail
