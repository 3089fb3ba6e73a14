// Signed distance and closest points between two placed primitives: the narrow phase shared by
// computeProximity and by one-off queries.
//
// Convex primitive pairs go through GJK on their cores (collision/gjk.hpp: exact, allocation-free,
// shallow penetration included). FCL 0.7.0 with the libccd solver handles the rest and cores in
// contact; pairs with a half-space are computed in closed form from the
// other shape's support point (FCL 0.7 has no half-space distance for most pairs). Known FCL 0.7
// issues handled here and checked in tests/collision:
//  - enable_signed_distance bypasses the exact sphere–sphere/box/capsule/cylinder routines and
//    runs generic GJK, off by 2e-5 m in distance and 1e-3 m in the points for a sphere over a box
//    face; so separated pairs are queried unsigned and only contact is re-queried signed (EPA).
//  - the independent (GST_INDEP) solver's signed distance returns one contact point for both
//    shapes when penetrating, which gives no normal: it is not used.
//  - nearest points in the wrong order for some pairs (FCL issue #504): both orders of every
//    supported pair are tested; a guard swaps the points back when each lies in the other
//    shape's bounding box but not in its own.
//  - with enable_signed_distance off, penetration returns −1 and no points (hence the re-query).
//  - EPA penetration points are accurate to about 1e-4 m; GJK (box–box, box–capsule, cylinders)
//    distances to about 1e-6 m.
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
/// frames in the world). Allocates (builds FCL objects): for one-off queries and tests, not for
/// the servo loop. Two half-spaces are rejected with std::invalid_argument.
ShapeDistance computeShapeDistance(const Shape& a, const SE3& X_WA, const Shape& b,
                                   const SE3& X_WB);

}  // namespace cosmos
