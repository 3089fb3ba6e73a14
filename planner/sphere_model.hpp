// The planner's compiled collision model: every link geometry covered by spheres, the obstacles
// as closed-form point distances, and a three-valued check (free / collision / unknown) that the
// planner answers alone when it can and hands to the exact check (collision/collision_check.hpp)
// when it cannot.
//
// Cover. A link geometry G becomes spheres (c_i, R_i, r_i) in its body's frame with
//   G ⊂ ∪_i B(c_i, R_i)            (outer balls: never undershooting)
//   B(c_i, r_i) ⊂ G                (inner balls, r_i ≤ R_i, possibly 0)
//   every point of B(c_i, R_i) within `overshoot` ≤ maxOvershoot of G.
// A sphere is itself. A capsule (radius r, axis length L) gets n + 1 centres evenly on its axis,
// n = ⌈L / s⌉ with s = 2 √((r + δ)² − r²): a point of the capsule lies within r of its axis point,
// which lies within L/(2n) of a centre, so R = √(r² + (L/2n)²) ≤ r + δ covers it and r = r is
// inside. Every other shape (box, cylinder, cone, meshes) is split as an octree from its bounding
// box: a cell of centre c and half-diagonal ρ, with φ(c) the signed distance of c to G (negative
// inside; unsigned for a general mesh, a surface), holds no point of G when φ(c) > ρ; otherwise
// B(c, ρ) covers the cell, and since B(c, −φ) ⊂ G (or c within φ of G) its overshoot is at most
// ρ + φ(c): accepted when that is ≤ δ, split in halves along its long sides otherwise.
//
// Check at margin m ≥ 0 (unsigned point distances d_O(c) to an obstacle O, 0 inside):
//   collision when some inner ball is closer than m:      d_O(c_i) < r_i + m   (or, for a self
//   pair, |c_i − c_j| < r_i + r_j + m): then G itself is;
//   free when every outer ball is at least m away:         d_O(c_i) ≥ R_i + m   (self pairs
//   |c_i − c_j| ≥ R_i + R_j + m) over every pair the exact check queries: then G is;
//   unknown otherwise (the exact check decides).
// So the verdicts are the exact model's own, not an approximation: "free" and "collision" are
// certificates, and only the band of width ≤ δ around the surfaces goes to the exact check. The
// spheres of one URDF link form a group with a bounding ball, tested first against each obstacle's
// world axis-aligned box (and, for self pairs, against the other group's ball, then geometry
// ball against geometry ball); a group's centres are placed only when a test needs them, and
// the first certified collision ends the check.
//
// Obstacles: box, sphere, cylinder, capsule and half-space by their closed-form point distance;
// cones, meshes and occupancy maps only through their bounding ball (far ⇒ free, else unknown:
// the exact check, which for maps is the voxel query of collision/occupancy_map.hpp). Pairs are
// the exact check's: each geometry with each obstacle but CollisionModel::invariantPair, and
// CollisionModel::selfPairs (the adjacency rule and the disabled link pairs). A link geometry
// that is a half-space or an occupancy map, and a negative margin (penetration depth is not a
// property of the balls), leave every check unknown.
//
// Vectorisation: the sphere centres are kept as separate x, y, z arrays (structure of arrays);
// placing them and the distances to one obstacle are `#pragma omp simd` loops (-fopenmp-simd,
// no OpenMP runtime). The default build assumes baseline x86-64 (SSE2, two doubles a lane) or
// aarch64 (NEON); a compiler without OpenMP SIMD runs the same loops scalar.
#pragma once

#include <vector>

#include "collision/collision_model.hpp"
#include "core/data.hpp"
#include "core/model.hpp"

namespace cosmos {

/// Default bound on how far the cover reaches beyond the true surface [m].
inline constexpr double kDefaultSphereOvershoot = 0.01;

/// Spheres of one shape in its shape frame (see the file comment).
struct CoverSphere {
  Vector3 centre = Vector3::Zero();  ///< [m]
  double outer = 0.0;                ///< R: the ball covering its part of the shape [m]
  /// r: a ball inside the shape about the same centre [m]; −∞ when the centre is outside it
  double inner = 0.0;
  double overshoot = 0.0;  ///< bound on the distance of B(c, R) from the shape [m]
};

/// The cover of `shape` with overshoot ≤ maxOvershoot [m] (> 0), empty for a half-space or an
/// occupancy map (no finite cover).
std::vector<CoverSphere> coverShape(const Shape& shape, double maxOvershoot);

/// The compiled model, const after makeSphereModel. Spheres are grouped by link geometry
/// (geometry g owns [geometryBegin[g], geometryEnd[g])), geometries by URDF link (group k owns
/// groupGeometry[groupBegin[k] … groupBegin[k + 1]) and the spheres [groupSphereBegin[k],
/// groupSphereBegin[k + 1])); centres in the body frame.
struct SphereModel {
  bool usable = false;     ///< every link geometry has a cover: checks can be decided
  double overshoot = 0.0;  ///< largest overshoot bound over all spheres [m]
  std::vector<int> geometryBegin, geometryEnd;  ///< per geometry
  std::vector<double> x, y, z, outer, inner;    ///< per sphere, body frame [m]
  std::vector<double> boundX, boundY, boundZ;   ///< per geometry: centre of its bounding ball
  std::vector<double> boundRadius;              ///< containing every outer ball of it [m]
  std::vector<int> groupBody, groupBegin, groupGeometry, groupSphereBegin;  ///< the links
  std::vector<double> groupX, groupY, groupZ;    ///< per group: centre of its bounding ball
  std::vector<double> groupRadius;               ///< containing its geometries' balls [m]
  std::vector<std::vector<char>> obstacleGroup;  ///< [obstacle][group]: pairs not invariant
  /// Self pairs (CollisionModel::selfPairs) sorted by their groups: group pair p is
  /// (selfGroups[p].first, .second) with geometry pairs [selfBegin[p], selfBegin[p + 1]).
  std::vector<std::pair<int, int>> selfPairs, selfGroups;
  std::vector<int> selfBegin;
  /// Per obstacle: the shape whose point distance is used (a sphere of the bounding radius for
  /// cones, meshes and maps), its size, whether that distance is exact (else never a certified
  /// collision), and the half-extents of a box about its origin that contains it (shape frame).
  std::vector<ShapeType> obstacleType;
  std::vector<Vector3> obstacleSize, obstacleHalfExtents;
  std::vector<char> obstacleExact;
  int sphereCount() const { return static_cast<int>(x.size()); }
  int groupCount() const { return static_cast<int>(groupBody.size()); }
};

/// Covers every link geometry of `collision` (obstacles included, as they are when it is called)
/// with overshoot ≤ maxOvershoot [m]. Allocates; at load.
SphereModel makeSphereModel(const CollisionModel& collision,
                            double maxOvershoot = kDefaultSphereOvershoot);

enum class SphereVerdict { Free, Collision, Unknown };

/// Workspace of checkSpheres: world centres, obstacle poses and boxes at the last time. One per
/// thread, made from the model and collision world it checks.
struct SphereCheckData {
  SphereCheckData(const SphereModel& model, const CollisionModel& collision);
  std::vector<double> x, y, z;                 ///< world sphere centres [m]
  std::vector<double> boundX, boundY, boundZ;  ///< world geometry-ball centres [m]
  std::vector<double> groupX, groupY, groupZ;  ///< world group-ball centres [m]
  std::vector<char> placed;                    ///< per group: its centres placed at this check
  std::vector<double> groupGap;  ///< per group: squared distance to an obstacle's box − reach² [m²]
  std::vector<SE3> oMo;          ///< X_world,obstacle at `time`
  std::vector<Vector3> boxCentre, boxHalf;  ///< world axis-aligned box of each obstacle [m]
  double time = 0.0;
  int lastObstacle = -1, lastGroup = -1;  ///< the obstacle pair of the last certified collision
  int lastSelf = -1;                      ///< the self group pair of the last one
};

/// Places the obstacles at `time` [s] (obstaclePoseAt). Allocates nothing.
void placeSphereObstacles(const SphereModel& model, const CollisionModel& collision,
                          SphereCheckData& data, double time);

/// The verdict at margin `margin` [m] to the obstacles and `selfMargin` [m] between the links of
/// a self pair, for the configuration of robotData.oMi (run forwardKinematics first) with the
/// obstacles of the last placeSphereObstacles. Allocates nothing.
SphereVerdict checkSpheres(const SphereModel& model, SphereCheckData& data, const Data& robotData,
                           double margin, double selfMargin);

/// The verdict at one margin [m] for every pair.
inline SphereVerdict checkSpheres(const SphereModel& model, SphereCheckData& data,
                                  const Data& robotData, double margin) {
  return checkSpheres(model, data, robotData, margin, margin);
}

}  // namespace cosmos
