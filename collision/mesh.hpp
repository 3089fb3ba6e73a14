// Triangle meshes of the collision world: the data a mesh Shape carries, loading it from a file
// (assimp: STL, OBJ, DAE, …), validating it, and its convex hull.
//
// A TriangleMesh is plain data in its shape frame, after scaling, in metres. Triangles are
// counter-clockwise seen from outside for a closed mesh (the STL/OBJ convention); a general mesh
// (ShapeType::Mesh) need not be closed or consistently oriented, a convex one
// (ShapeType::ConvexMesh) must be both, which convexHull guarantees.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/spatial.hpp"

namespace cosmos {

struct TriangleMesh {
  std::string name;                           ///< file path or a name, for messages
  std::vector<Vector3> vertices;              ///< shape frame [m]
  std::vector<std::array<int, 3>> triangles;  ///< indices into vertices
};

/// Length of the bounding-box diagonal of the vertices [m], 0 without vertices: the scale of the
/// mesh tolerances.
double meshSize(const TriangleMesh& mesh);

/// Whether the triangle has zero area at the mesh's scale `size` (meshSize):
/// |(b − a) × (c − a)| ≤ 1e-18 size². Such triangles are allowed in a mesh but never queried.
bool zeroArea(const TriangleMesh& mesh, const std::array<int, 3>& triangle, double size);

/// Reads every mesh of a file with assimp, each placed by its node transforms (for COLLADA the
/// <unit> scale is applied and <up_axis> ignored, as ROS tools read URDF meshes), and scales the
/// vertices by `scale` (per axis; a negative factor mirrors the mesh, and the triangles are
/// re-ordered to keep their orientation). Points, lines and degenerate faces are dropped.
/// Throws LoadError naming `path` and `element` for a zero or non-finite scale factor, a missing,
/// empty or unreadable file, or a file without triangles.
std::shared_ptr<const TriangleMesh> loadMesh(const std::string& path, const Vector3& scale,
                                             const std::string& element);

/// Throws LoadError naming `element` (and `file`) when the mesh has no triangles, a non-finite
/// vertex, a vertex index out of range, or only zero-area triangles.
void checkMesh(const TriangleMesh& mesh, const std::string& element, const std::string& file = {});

/// checkMesh, and throws LoadError unless the mesh is a closed convex polyhedron with outward
/// triangles: every edge shared by exactly two triangles in opposite directions, every vertex
/// behind or on every triangle's plane (tolerance 1e-9 of the mesh size), a positive volume.
void checkConvexMesh(const TriangleMesh& mesh, const std::string& element,
                     const std::string& file = {});

/// The convex hull of the mesh's vertices (quickhull, Barber, Dobkin & Huhdanpaa, ACM TOMS 1996):
/// a closed convex triangle mesh with outward triangles, only hull vertices, named like `mesh`.
/// Vertices within 1e-9 of the mesh size of a hull face are treated as on it. Throws LoadError
/// naming `element` (and `file`) for an invalid mesh (checkMesh) or flat vertices (no volume).
std::shared_ptr<const TriangleMesh> convexHull(const TriangleMesh& mesh, const std::string& element,
                                               const std::string& file = {});

}  // namespace cosmos
