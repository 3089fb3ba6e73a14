// Signed distance and closest points between two placed shapes: the narrow phase shared by
// computeProximity and by one-off queries.
//
// Convex primitive pairs go through GJK on their cores (collision/gjk.hpp: exact, allocation-free,
// shallow penetration included). FCL 0.7.0 with the libccd solver handles the rest and cores in
// contact; pairs with a half-space are computed in closed form from the other shape's support
// point (FCL 0.7 has no half-space distance for most pairs; for a mesh the support point is its
// deepest vertex). Known FCL 0.7 issues handled here and checked in tests/collision:
//  - enable_signed_distance bypasses the exact sphere–sphere/box/capsule/cylinder routines and
//    runs generic GJK, off by 2e-5 m in distance and 1e-3 m in the points for a sphere over a box
//    face; so separated pairs are queried unsigned and only contact is re-queried signed (EPA).
//  - the independent (GST_INDEP) solver's signed distance returns one contact point for both
//    shapes when penetrating, which gives no normal: it is not used.
//  - nearest points in the wrong order for some pairs (FCL issue #504): both orders of every
//    supported pair are tested; a guard swaps the points back when each lies in the other
//    shape's bounding box but not in its own. For a primitive against a mesh FCL swaps the
//    objects and never swaps the points (and the contact normals) back: a mesh is always passed
//    first and the result swapped here.
//  - with enable_signed_distance off, penetration returns −1 and no points (hence the re-query).
//  - EPA penetration points are accurate to about 1e-4 m; GJK (box–box, box–capsule, cylinders,
//    convex meshes) distances to about 1e-6 m.
//  - mesh–sphere: FCL's sphere–triangle routine returns points in the sphere's and the mesh's
//    own frames and leaves the distance uninitialised when the sphere cuts a triangle; COSMOS
//    walks FCL's hierarchy itself with exact point–triangle distances (Ericson, Real-Time
//    Collision Detection, 2005, §5.1.5) instead, and does the same for a capsule's axis
//    (segment–triangle, §5.1.9), about 15 times faster than FCL's GJK per triangle.
//
// Meshes. A convex mesh (ShapeType::ConvexMesh) is a solid handled like a primitive: GJK, and EPA
// when penetrating. A general mesh (ShapeType::Mesh) is a surface: FCL's hierarchy gives the
// exact distance between surfaces, which cannot tell inside from outside. So:
//  - separated surfaces: the distance between them (positive), also when B lies wholly inside a
//    closed mesh A, which this representation cannot detect (use a convex mesh when it matters);
//  - a sphere (centre c, radius r) or a capsule (c the point of its axis closest to the
//    surface) cutting the surface, p the surface point closest to c at distance 0 < d < r:
//    with c outside (the side the triangles face, by the angle-weighted pseudo-normal at p)
//    distance d − r, normal along c − p; with c inside, distance −(d + r), normal along p − c
//    (out through the nearest surface point). Exact for a convex mesh;
//  - any other shape X, or a capsule whose axis meets the surface, cutting the surface: for
//    each triangle t that fcl::collide reports in contact (up to 256), with outward unit
//    normal n_t (counter-clockwise winding, as STL and OBJ store it) and a vertex v_t, the
//    depth δ_t = n_t · v_t − min_{x∈X} n_t · x moves X along n_t until it is wholly in front
//    of t's plane; the reported distance is −min_t δ_t, the normal that n_t, the point on X
//    its support point s (the point of X deepest behind t) and the point on the mesh
//    s + δ_t n_t. For two meshes the triangles of both are tried. This is a separating-axis
//    estimate over the face normals in contact: exact for a face contact with a convex mesh,
//    an upper bound on the penetration depth in general;
//  - surfaces touching, within GJK's tolerance (1e-6 m: FCL's distance reports contact, its
//    collision test none) or to round-off (|d| ≤ 1e-9 m, where the points give no
//    direction): distance 0 (or FCL's d), the normal of the face estimate above over the
//    triangles FCL's distance found.
#pragma once

#include "collision/geometry.hpp"

namespace cosmos {

/// Closest points of two shapes A and B in the world frame.
struct ShapeDistance {
  double distance = 0.0;               ///< signed [m]: negative is the penetration depth
  Vector3 pointOnA = Vector3::Zero();  ///< world [m]; when penetrating, A's point deepest in B
  Vector3 pointOnB = Vector3::Zero();  ///< world [m]
  Vector3 normal = Vector3::UnitZ();   ///< unit, world: moving A along it increases the distance;
                                       ///< (pointOnA − pointOnB) / distance when |distance| > 0
};

/// Signed distance between shape A at pose X_WA and shape B at pose X_WB (poses of the shape
/// frames in the world). Allocates (builds FCL objects, a mesh's hierarchy included): for
/// one-off queries and tests, not for the servo loop. Two half-spaces are rejected with
/// std::invalid_argument.
ShapeDistance computeShapeDistance(const Shape& a, const SE3& X_WA, const Shape& b,
                                   const SE3& X_WB);

}  // namespace cosmos
