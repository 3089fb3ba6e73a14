// Distance between two convex primitives by GJK (Gilbert, Johnson & Keerthi 1988) on their cores:
// a sphere is a point and a capsule a segment, each swept by its radius (the margin); boxes,
// cylinders, cones and convex meshes (support point: the farthest vertex) are their own cores
// with no margin. The signed distance of the shapes is then the distance of the cores minus the
// margins, exact also in shallow penetration (depth up to the sum of the margins): the Minkowski
// difference of swept shapes is that of their cores swept by the summed radius.
//
// Allocation-free and exact to rounding for polytope cores (point, segment, box, convex mesh: GJK
// ends when the support point repeats); on the curved cylinder and cone it stops when the duality
// gap ‖v‖² − v·w is below 1e-12 ‖v‖², a distance error under 1e-12 of the distance.
#pragma once

#include "collision/distance.hpp"

namespace cosmos::detail {

/// GJK's end test: the duality gap ‖v‖² − v·w below this fraction of ‖v‖² (curved cores).
inline constexpr double kGjkRelativeGap = 1e-12;

/// Whether convexCoreDistance handles the shape: sphere, box, capsule, cylinder, cone or convex
/// mesh.
bool hasConvexCore(const Shape& shape);

/// Signed distance of A and B: cylinderBoxDistance or cylinderSphereDistance
/// (collision/cylinder_distance.hpp) when it applies, else gjkCoreDistance, false as that.
bool convexCoreDistance(const Shape& a, const SE3& X_WA, const Shape& b, const SE3& X_WB,
                        ShapeDistance& out);

/// Signed distance of A and B from the GJK distance of their cores. Spheres and capsules whose
/// cores touch are exact too (depth = the summed radii). Returns false, leaving `out` unspecified,
/// when other cores intersect (penetration deeper than the margins): the caller then needs a
/// penetration-depth method (EPA).
bool gjkCoreDistance(const Shape& a, const SE3& X_WA, const Shape& b, const SE3& X_WB,
                     ShapeDistance& out);

}  // namespace cosmos::detail
