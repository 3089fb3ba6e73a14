// Shape names and validation: a degenerate primitive or a NaN pose is a load error naming the
// element, never a wrong distance later.
#include "collision/geometry.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace cosmos {

const char* shapeTypeName(ShapeType type) {
  switch (type) {
    case ShapeType::Sphere:
      return "sphere";
    case ShapeType::Box:
      return "box";
    case ShapeType::Cylinder:
      return "cylinder";
    case ShapeType::Capsule:
      return "capsule";
    case ShapeType::Cone:
      return "cone";
    case ShapeType::HalfSpace:
      return "half-space";
    case ShapeType::Mesh:
      return "mesh";
    case ShapeType::ConvexMesh:
      return "convex mesh";
    case ShapeType::OccupancyMap:
      return "occupancy map";
  }
  return "unknown";
}

namespace {

void requirePositive(double value, const char* what, const Shape& shape, const std::string& element,
                     const std::string& file) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream reason;
  reason << shapeTypeName(shape.type) << " " << what << " is " << value
         << " (must be positive and finite)";
  throw LoadError(file, 0, element, reason.str(), "give every size in metres, greater than zero");
}

}  // namespace

void checkShape(const Shape& shape, const std::string& element, const std::string& file) {
  switch (shape.type) {
    case ShapeType::Sphere:
      requirePositive(shape.size.x(), "radius", shape, element, file);
      return;
    case ShapeType::Box:
      requirePositive(shape.size.x(), "half-extent x", shape, element, file);
      requirePositive(shape.size.y(), "half-extent y", shape, element, file);
      requirePositive(shape.size.z(), "half-extent z", shape, element, file);
      return;
    case ShapeType::Cylinder:
    case ShapeType::Capsule:
      requirePositive(shape.size.x(), "radius", shape, element, file);
      requirePositive(shape.size.z(), "length", shape, element, file);
      return;
    case ShapeType::Cone:
      requirePositive(shape.size.x(), "radius", shape, element, file);
      requirePositive(shape.size.z(), "height", shape, element, file);
      return;
    case ShapeType::HalfSpace:
      return;
    case ShapeType::Mesh:
    case ShapeType::ConvexMesh:
      if (!shape.triangleMesh)
        throw LoadError(
            file, 0, element, std::string(shapeTypeName(shape.type)) + " without a mesh",
            "build it with Shape::mesh(loadMesh(...)) or Shape::convexMesh(convexHull(...))");
      if (shape.type == ShapeType::Mesh)
        checkMesh(*shape.triangleMesh, element, file);
      else
        checkConvexMesh(*shape.triangleMesh, element, file);
      return;
    case ShapeType::OccupancyMap:
      if (!shape.map)
        throw LoadError(file, 0, element, "occupancy map shape without a map",
                        "make it with Shape::occupancyMap(loadOccupancyMap(path))");
      return;
  }
  throw LoadError(file, 0, element, "unknown shape type", {});
}

void checkPose(const SE3& pose, const std::string& element, const std::string& file) {
  if (!pose.R.allFinite() || !pose.p.allFinite())
    throw LoadError(file, 0, element, "pose has a non-finite entry",
                    "check the position and orientation for NaN or infinity");
  const double orthoError = (pose.R.transpose() * pose.R - Matrix3::Identity()).norm();
  if (orthoError > 1e-6 || pose.R.determinant() < 0.0)
    throw LoadError(file, 0, element, "pose rotation is not a proper rotation matrix",
                    "normalise the quaternion or the rotation matrix");
}

}  // namespace cosmos
