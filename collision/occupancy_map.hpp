// OctoMap occupancy maps as obstacles: loading .bt/.ot files at an occupancy threshold, the exact
// per-tick distance from a link primitive to the occupied voxels, a Euclidean distance field
// (dynamicEDT3D) as the measured alternative, and writing maps rasterized from primitives.
//
// A map is the union of its occupied leaves, each a solid axis-aligned cube of the map frame M
// (edge = resolution · 2^k for a leaf pruned k levels up). The distance from a convex shape S to
// the map is the minimum over those cubes of the exact signed shape–cube distance (FCL's narrow
// phase, collision/distance.hpp). The query is a best-first branch and bound over the occupied
// part of the octree, flattened at load: a cube C (centre c, half edge h) is skipped when the
// lower bound
//
//   d(S, C) ≥ n·(c − s) − h ‖n‖₁,   s = closest point of S to c,  n = (c − s) / |c − s|
//
// (S lies behind the plane through s with normal n, and the cube reaches at most h ‖n‖₁ towards
// it) is not below the best distance found so far, which starts at ρ0. On a wall face-on the
// bound is the exact distance, so only the voxels that can be nearest reach the narrow phase,
// FCL's own GJK (not libccd's, which is off by millimetres for curved shapes: collision/README.md).
//
// No OctoMap, dynamicEDT3D or FCL type appears here.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "collision/distance.hpp"
#include "collision/geometry.hpp"

namespace cosmos {

/// An occupancy map reduced at load to its occupied leaves. Immutable; share it between
/// obstacles and threads through Shape::occupancyMap.
struct OccupancyMap {
  OccupancyMap();
  ~OccupancyMap();
  OccupancyMap(OccupancyMap&&) noexcept;
  OccupancyMap& operator=(OccupancyMap&&) noexcept;

  std::string file;                     ///< the file it was loaded from
  double resolution = 0.0;              ///< edge of the finest voxel [m]
  double occupancyThreshold = 0.5;      ///< a leaf is occupied when its probability exceeds this
  int occupiedLeaves = 0;               ///< occupied leaves (cubes of resolution · 2^k)
  Vector3 boundsMin = Vector3::Zero();  ///< box around the occupied leaves, map frame [m]
  Vector3 boundsMax = Vector3::Zero();  ///< box around the occupied leaves, map frame [m]

  struct Impl;  ///< the flattened occupied octree and the OcTree (private)
  std::unique_ptr<const Impl> impl;
};

/// Loads an OctoMap OcTree from `path`: ".bt" (binary, occupied/free) or ".ot" (full, with
/// probabilities). A leaf is occupied when its occupancy probability exceeds
/// `occupancyThreshold` (in (0, 1)). The header and every node record are checked before
/// liboctomap reads them, so it never prints or overruns. Throws LoadError naming `path`,
/// `element` (e.g. "obstacle 'room'") and, for the header, the line: for a missing, unreadable or
/// empty file, a file that is not an OcTree of that format, a map of another tree type
/// (ColorOcTree, …), a resolution outside [1e-4, 1e3] m, node records that are truncated, too
/// deep, trailing or not as many as the header's size, or a map with no occupied leaf.
std::shared_ptr<const OccupancyMap> loadOccupancyMap(const std::string& path,
                                                     const std::string& element = "occupancy map",
                                                     double occupancyThreshold = 0.5);

/// One occupied leaf of a map: a solid axis-aligned cube of the map frame.
struct OccupiedLeaf {
  Vector3 center = Vector3::Zero();  ///< map frame [m]
  double edge = 0.0;                 ///< resolution · 2^k for a leaf pruned k levels up [m]
};

/// The occupied leaves of `map` (map.occupiedLeaves of them), in breadth-first octree order: what
/// the distance query sees, e.g. to draw the map (app/output/replay.hpp).
std::vector<OccupiedLeaf> occupiedLeafCubes(const OccupancyMap& map);

/// Workspace of occupancyDistance (FCL objects for the shape and the voxel cubes): one per
/// thread, reused across maps and shapes.
struct OccupancyQuery {
  OccupancyQuery();
  ~OccupancyQuery();
  OccupancyQuery(OccupancyQuery&&) noexcept;
  OccupancyQuery& operator=(OccupancyQuery&&) noexcept;

  int nodesVisited = 0;  ///< octree cubes whose bound was evaluated at the last call
  int exactQueries = 0;  ///< shape–voxel narrow-phase calls at the last call

  struct Impl;
  std::unique_ptr<Impl> impl;
};

/// Signed distance from `shape` (sphere, box, cylinder, capsule or cone) at X_WS to the occupied
/// voxels of `map` placed at X_WM, when it is below ρ0 [m]: writes `out` (A = the shape, B = the
/// nearest voxel cube, world frame, as computeShapeDistance) and returns true; returns false
/// (`out` untouched) when no occupied voxel is closer than ρ0. A shape overlapping voxels gets
/// the most negative signed distance among them (EPA, one call per overlapping voxel). Apart from
/// the map, exact to 1e-5 m (FCL's own GJK; tests/collision/occupancy_map_test.cpp); in contact,
/// EPA's 1e-4 m. Allocates nothing while the shape is apart from the map; in contact, FCL's EPA
/// allocates. A half-space or map `shape` is rejected with std::invalid_argument.
bool occupancyDistance(const OccupancyMap& map, const SE3& X_WM, const Shape& shape,
                       const SE3& X_WS, double rho0, OccupancyQuery& query, ShapeDistance& out);

/// A Euclidean distance field of a map over a box (dynamicEDT3D): for every finest voxel of the
/// box, the nearest occupied voxel within `maxDistance` (make it exceed ρ0 plus the largest sample
/// radius). Memory ≈ 25 bytes per voxel of the box.
struct OccupancyEdt {
  OccupancyEdt();
  ~OccupancyEdt();
  OccupancyEdt(OccupancyEdt&&) noexcept;
  OccupancyEdt& operator=(OccupancyEdt&&) noexcept;

  double resolution = 0.0;   ///< [m], the map's
  double maxDistance = 0.0;  ///< distances are clamped here [m]

  struct Impl;
  std::unique_ptr<Impl> impl;
};

/// Builds the distance field of `map` over the box [boxMin, boxMax] of the map frame [m].
OccupancyEdt makeOccupancyEdt(const OccupancyMap& map, const Vector3& boxMin, const Vector3& boxMax,
                              double maxDistance);

/// Points of a shape for edtDistance, in its shape frame, and the radius the field's distance is
/// reduced by: a sphere is its centre (radius r), a capsule its segment (radius r, points
/// `spacing` apart), a cylinder, cone or box its surface (radius 0, points about `spacing` apart).
struct EdtSamples {
  std::vector<Vector3> points;  ///< shape frame [m]
  double radius = 0.0;          ///< [m]
  double reach = 0.0;           ///< max |point| + radius [m]
};

/// Samples of a sphere, capsule, cylinder, cone or box (others: std::invalid_argument).
EdtSamples makeEdtSamples(const Shape& shape, double spacing);

/// Distance from the shape sampled by `samples`, at X_WS, to the map (placed at X_WM) read from the
/// field: for each sample point, the distance to the voxel cube the field names nearest to the
/// point's voxel, less the radius; the smallest wins, the normal from that cube's closest point.
/// Approximate: the field's nearest voxel is the one nearest the voxel centre, and a surface is
/// only as fine as its samples. Samples outside the field's box are skipped; a shape whose origin
/// is farther from everything than its reach plus ρ0 is culled by one lookup. Returns false when
/// nothing is below ρ0. Allocates nothing.
bool edtDistance(const OccupancyEdt& edt, const SE3& X_WM, const EdtSamples& samples,
                 const SE3& X_WS, double rho0, ShapeDistance& out);

/// One primitive of a described scene, with the occupancy probability its voxels get.
struct MapPrimitive {
  Shape shape;             ///< sphere, box, cylinder, capsule or cone
  SE3 pose;                ///< X_map,shape
  double occupancy = 1.0;  ///< in (0.5, 1]; clamped by OctoMap to its 0.971 maximum
};

/// Rasterizes `scene` at `resolution` [m]: every voxel whose centre lies in a primitive gets that
/// primitive's occupancy (the highest where primitives overlap); other voxels stay unknown. Writes
/// the OcTree atomically (temporary file beside `path`, then rename) as ".bt" (occupied/free, the
/// probabilities lost) or ".ot" (with the probabilities). Returns the number of occupied leaves
/// after pruning. Throws LoadError naming `path` for a bad primitive, resolution (outside [1e-4,
/// 1e3] m) or extension, or a failed write.
int makeOccupancyMap(const std::vector<MapPrimitive>& scene, double resolution,
                     const std::string& path);

}  // namespace cosmos
