// Distances to a cylinder in closed form: a sphere's exactly, a box's where the closest features
// allow it, certified by the test GJK ends on (collision/gjk.hpp). GJK decides the rest.
#pragma once

#include "collision/distance.hpp"

namespace cosmos::detail {

/// Signed distance of a cylinder and a box (either order) from closed-form candidate points,
/// accepted only when they pass GJK's duality-gap test (kGjkRelativeGap): the same tolerance as
/// GJK, with exact witness points. Returns false, leaving `out` unspecified, for other shape pairs,
/// for contact, and when no candidate passes (the rim closest to an edge of the box): the caller
/// then runs GJK.
bool cylinderBoxDistance(const Shape& a, const SE3& X_WA, const Shape& b, const SE3& X_WB,
                         ShapeDistance& out);

/// Signed distance of a cylinder and a sphere (either order): the sphere's centre and its closest
/// point on the cylinder, exact also in shallow penetration (the centre outside the cylinder).
/// Returns false, leaving `out` unspecified, for other shape pairs and when the centre is in the
/// cylinder (within 1e-12 m): the caller then runs GJK (and EPA).
bool cylinderSphereDistance(const Shape& a, const SE3& X_WA, const Shape& b, const SE3& X_WB,
                            ShapeDistance& out);

}  // namespace cosmos::detail
