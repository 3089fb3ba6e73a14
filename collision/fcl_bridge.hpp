// Private to cosmos_collision (never included by a public header): conversions to FCL and the
// narrow-phase query on preplaced FCL objects.
#pragma once

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cone.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <memory>

#include "collision/distance.hpp"

namespace cosmos::detail {

/// The FCL geometry of a shape (half-space: the plane z = 0 with normal +z, solid below; occupancy
/// map: makeMapBoundsGeometry).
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

/// The two requests of shapeDistance, built once.
struct DistanceRequests {
  fcl::DistanceRequestd separated = makeDistanceRequest(false);
  fcl::DistanceRequestd penetrating = makeDistanceRequest(true);
};

/// Narrow phase between A and B whose FCL objects already carry the poses X_WA, X_WB and an
/// up-to-date AABB. `result` is cleared and reused. Writes `out`.
void shapeDistance(const Shape& a, const SE3& X_WA, const fcl::CollisionObjectd& objA,
                   const Shape& b, const SE3& X_WB, const fcl::CollisionObjectd& objB,
                   const DistanceRequests& requests, fcl::DistanceResultd& result,
                   ShapeDistance& out);

}  // namespace cosmos::detail
