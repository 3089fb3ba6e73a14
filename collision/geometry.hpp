// Shape descriptions of the collision world, independent of FCL: the primitives and triangle
// meshes a link geometry or an obstacle can have, each in its own shape frame, with their
// validation at load time.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "collision/mesh.hpp"
#include "core/spatial.hpp"

namespace cosmos {

struct OccupancyMap;  // collision/occupancy_map.hpp

enum class ShapeType {
  Sphere,      ///< size = (radius, 0, 0) [m], centred on the shape frame origin
  Box,         ///< size = (half-extent x, y, z) [m], centred on the origin, edges along the axes
  Cylinder,    ///< size = (radius, 0, length) [m], axis z, centred on the origin (as URDF)
  Capsule,     ///< size = (radius, 0, length of the axis segment) [m], axis z, centred
  Cone,        ///< size = (base radius, 0, height) [m], axis z, centred, apex at +height/2
  HalfSpace,   ///< the solid z ≤ 0 of the shape frame; size unused (zero)
  Mesh,        ///< a triangle mesh (a surface: need not be closed); size unused (zero)
  ConvexMesh,  ///< a closed convex triangle mesh (checkConvexMesh); size unused (zero)
  /// the occupied voxels of `map` (collision/occupancy_map.hpp) in its map frame; size unused
  OccupancyMap,
};

/// One primitive or mesh in its shape frame. Build with the factories, which do not validate;
/// checkShape validates (loading does it for every shape it accepts).
struct Shape {
  ShapeType type = ShapeType::Sphere;
  Vector3 size = Vector3::Zero();  ///< per type, see ShapeType [m]
  /// Vertices in the shape frame [m], for Mesh and ConvexMesh only (null otherwise); shared,
  /// never modified, by every copy of the shape.
  std::shared_ptr<const TriangleMesh> triangleMesh;
  /// ShapeType::OccupancyMap only: the map (loadOccupancyMap), shared between obstacles
  std::shared_ptr<const OccupancyMap> map = nullptr;

  static Shape sphere(double radius) { return {ShapeType::Sphere, {radius, 0.0, 0.0}, {}}; }
  static Shape box(double halfX, double halfY, double halfZ) {
    return {ShapeType::Box, {halfX, halfY, halfZ}, {}};
  }
  static Shape cylinder(double radius, double length) {
    return {ShapeType::Cylinder, {radius, 0.0, length}, {}};
  }
  static Shape capsule(double radius, double length) {
    return {ShapeType::Capsule, {radius, 0.0, length}, {}};
  }
  static Shape cone(double radius, double height) {
    return {ShapeType::Cone, {radius, 0.0, height}, {}};
  }
  static Shape halfSpace() { return {ShapeType::HalfSpace, Vector3::Zero(), {}}; }
  /// A general triangle mesh (FCL bounding-volume hierarchy; see distance.hpp for its signed
  /// distance).
  static Shape mesh(std::shared_ptr<const TriangleMesh> triangles) {
    return {ShapeType::Mesh, Vector3::Zero(), std::move(triangles)};
  }
  /// A convex polyhedron (GJK/EPA like the primitives): a closed convex mesh with outward
  /// triangles, e.g. convexHull(mesh).
  static Shape convexMesh(std::shared_ptr<const TriangleMesh> hull) {
    return {ShapeType::ConvexMesh, Vector3::Zero(), std::move(hull)};
  }
  static Shape occupancyMap(std::shared_ptr<const OccupancyMap> map) {
    return {ShapeType::OccupancyMap, Vector3::Zero(), {}, std::move(map)};
  }
};

/// "sphere", "box", "cylinder", "capsule", "cone", "half-space", "mesh", "convex mesh" or
/// "occupancy map".
const char* shapeTypeName(ShapeType type);

/// Throws LoadError naming `element` (and `file`, when given) when a size the type uses is zero,
/// negative or not finite, when a mesh shape has no mesh, or when its mesh fails checkMesh
/// (Mesh) or checkConvexMesh (ConvexMesh).
void checkShape(const Shape& shape, const std::string& element, const std::string& file = {});

/// Throws LoadError naming `element` when a pose has a non-finite entry or a rotation that is not
/// orthonormal with determinant +1 (tolerance 1e-6).
void checkPose(const SE3& pose, const std::string& element, const std::string& file = {});

}  // namespace cosmos
