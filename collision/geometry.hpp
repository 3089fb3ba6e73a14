// Shape descriptions of the collision world, independent of FCL: the primitives a link geometry
// or an obstacle can have, each in its own shape frame, with their validation at load time.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "core/spatial.hpp"

namespace cosmos {

struct OccupancyMap;  // collision/occupancy_map.hpp

enum class ShapeType {
  Sphere,     ///< size = (radius, 0, 0) [m], centred on the shape frame origin
  Box,        ///< size = (half-extent x, y, z) [m], centred on the origin, edges along the axes
  Cylinder,   ///< size = (radius, 0, length) [m], axis z, centred on the origin (as URDF)
  Capsule,    ///< size = (radius, 0, length of the axis segment) [m], axis z, centred
  Cone,       ///< size = (base radius, 0, height) [m], axis z, centred, apex at +height/2
  HalfSpace,  ///< the solid z ≤ 0 of the shape frame; size unused (zero)
  /// the occupied voxels of `map` (collision/occupancy_map.hpp) in its map frame; size unused
  OccupancyMap,
};

/// One primitive in its shape frame. Build with the factories, which do not validate; checkShape
/// validates (loading does it for every shape it accepts).
struct Shape {
  ShapeType type = ShapeType::Sphere;
  Vector3 size = Vector3::Zero();  ///< per type, see ShapeType [m]
  /// ShapeType::OccupancyMap only: the map (loadOccupancyMap), shared between obstacles
  std::shared_ptr<const OccupancyMap> map = nullptr;

  static Shape sphere(double radius) { return {ShapeType::Sphere, {radius, 0.0, 0.0}}; }
  static Shape box(double halfX, double halfY, double halfZ) {
    return {ShapeType::Box, {halfX, halfY, halfZ}};
  }
  static Shape cylinder(double radius, double length) {
    return {ShapeType::Cylinder, {radius, 0.0, length}};
  }
  static Shape capsule(double radius, double length) {
    return {ShapeType::Capsule, {radius, 0.0, length}};
  }
  static Shape cone(double radius, double height) {
    return {ShapeType::Cone, {radius, 0.0, height}};
  }
  static Shape halfSpace() { return {ShapeType::HalfSpace, Vector3::Zero()}; }
  static Shape occupancyMap(std::shared_ptr<const OccupancyMap> map) {
    return {ShapeType::OccupancyMap, Vector3::Zero(), std::move(map)};
  }
};

/// "sphere", "box", "cylinder", "capsule", "cone", "half-space" or "occupancy map".
const char* shapeTypeName(ShapeType type);

/// Throws LoadError naming `element` (and `file`, when given) when a size the type uses is zero,
/// negative or not finite.
void checkShape(const Shape& shape, const std::string& element, const std::string& file = {});

/// Throws LoadError naming `element` when a pose has a non-finite entry or a rotation that is not
/// orthonormal with determinant +1 (tolerance 1e-6).
void checkPose(const SE3& pose, const std::string& element, const std::string& file = {});

}  // namespace cosmos
