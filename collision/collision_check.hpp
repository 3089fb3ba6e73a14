// A boolean collision check with early exit, for sampling-based planning: is any link closer than a
// margin to an obstacle or to another link? It answers the question computeProximity answers for
// every pair, but stops at the first pair closer than the margin and skips most pairs with exact
// bounding-volume tests before the narrow phase:
//
//   link bounding sphere vs obstacle box (or vs the other link's sphere)
//     →  part bounding sphere vs obstacle box (or sphere)
//     →  narrow phase (FCL collide at margin 0, the signed distance of distance.hpp otherwise)
//
// A part is one geometry, or the capsule that a URDF cylinder and its two end-cap spheres of the
// same radius make together (the bundled robots write capsules that way): one FCL capsule instead
// of three primitives, the same solid.
//
// A bounding sphere (centre c, radius r) and an obstacle's oriented bounding box (half-extents h,
// pose X) are separated by more than m when ‖max(|Xᵀc| − h, 0)‖ > r + m (the distance from a point
// to a box). The pair that collided last is tested first: consecutive queries of a planner (states
// along one motion) tend to collide on the same pair.
#pragma once

#include <memory>
#include <vector>

#include "collision/collision_model.hpp"

namespace cosmos {

/// Workspace of inCollision, sized from a CollisionModel (made after its last addObstacle): one per
/// thread.
struct CollisionCheckData {
  explicit CollisionCheckData(const CollisionModel& model);
  ~CollisionCheckData();
  CollisionCheckData(CollisionCheckData&&) noexcept;
  CollisionCheckData& operator=(CollisionCheckData&&) noexcept;
  CollisionCheckData(const CollisionCheckData&) = delete;
  CollisionCheckData& operator=(const CollisionCheckData&) = delete;

  std::vector<SE3> oMo;  ///< X_world,shape of each obstacle at the last call
  /// The pair found closer than the margin at the last call (valid when it returned true). A
  /// merged capsule is named by its cylinder: the contact may be on one of its end spheres.
  CollisionPair hit;
  int narrowPhaseCount = 0;  ///< pairs that reached the narrow phase at the last call

  struct Impl;  ///< bounding volumes, FCL objects and requests (private)
  std::unique_ptr<Impl> impl;
};

/// Radius [m] of the smallest sphere about the shape frame's origin that contains the shape
/// (infinite for a half-space).
double shapeBoundingRadius(const Shape& shape);

/// True when some robot geometry is closer than `margin` [m] to an obstacle placed at `time` [s]
/// (obstaclePoseAt), the invariant pairs left out (CollisionModel::invariantPair), or to a
/// geometry of a self pair. margin = 0 asks for contact (touching
/// counts); margin > 0 for a clearance, margin < 0 tolerates that much penetration. Reads
/// robotData.oMi (run forwardKinematics first). `data` must come from `model`. Allocates nothing.
bool inCollision(const CollisionModel& model, CollisionCheckData& data, const Data& robotData,
                 double margin, double time = 0.0);

}  // namespace cosmos
