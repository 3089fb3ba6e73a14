// Convex hull of a mesh's vertices by quickhull (Barber, Dobkin & Huhdanpaa, "The Quickhull
// Algorithm for Convex Hulls", ACM TOMS 22(4), 1996), in three dimensions:
//
//  1. a first tetrahedron from extreme points; every other point goes to the outside set of a
//     face it lies in front of (height above the face plane > ε);
//  2. while a face has an outside set: take its farthest point p (the apex), find the faces
//     visible from p by a walk over neighbours from that face, whose boundary is the horizon;
//     replace the visible faces by the cone of triangles (horizon edge, p); hand the outside
//     points of the removed faces to the new faces they lie in front of (others are inside).
//
// Faces are triangles, counter-clockwise seen from outside; the horizon edges keep the direction
// they had in their visible face, so the new triangles (a, b, p) are outward too. ε = 1e-10 of
// the bounding-box diagonal: points closer to a face plane count as on it (coplanar faces are
// not merged, which convex queries do not need).
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>

#include "collision/mesh.hpp"
#include "core/error.hpp"

namespace cosmos {

namespace {

struct HullFace {
  std::array<int, 3> v;
  Vector3 normal;            // unit, outward
  double offset = 0.0;       // normal · x on the plane
  std::vector<int> outside;  // points in front of this face, not yet on the hull
  bool alive = true;
  int visited = -1;  // apex iteration that last reached the face
};

class Quickhull {
 public:
  Quickhull(const std::vector<Vector3>& points, double epsilon) : p_(points), eps_(epsilon) {}

  /// Builds the hull; false when the points span no volume.
  bool build() {
    if (!initialTetrahedron()) return false;
    for (int f = 0; f < static_cast<int>(faces_.size()); ++f) {
      if (!faces_[f].alive || faces_[f].outside.empty()) continue;
      addApex(f, f);
    }
    return true;
  }

  /// The hull as a mesh with only its vertices.
  TriangleMesh mesh(const std::string& name) const {
    TriangleMesh out;
    out.name = name;
    std::vector<int> index(p_.size(), -1);
    for (const HullFace& face : faces_) {
      if (!face.alive) continue;
      std::array<int, 3> t{};
      for (int k = 0; k < 3; ++k) {
        int& i = index[face.v[k]];
        if (i < 0) {
          i = static_cast<int>(out.vertices.size());
          out.vertices.push_back(p_[face.v[k]]);
        }
        t[k] = i;
      }
      out.triangles.push_back(t);
    }
    return out;
  }

 private:
  static std::uint64_t key(int a, int b) {
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
  }

  double height(const HullFace& face, int point) const {
    return face.normal.dot(p_[point]) - face.offset;
  }

  int addFace(int a, int b, int c) {
    HullFace face;
    face.v = {a, b, c};
    face.normal = (p_[b] - p_[a]).cross(p_[c] - p_[a]).normalized();
    face.offset = face.normal.dot(p_[a]);
    const int index = static_cast<int>(faces_.size());
    faces_.push_back(std::move(face));
    for (int k = 0; k < 3; ++k)
      edgeFace_[key(faces_[index].v[k], faces_[index].v[(k + 1) % 3])] = index;
    return index;
  }

  /// Gives `point` to the face among [first, faces_.size()) it lies farthest in front of; a
  /// point in front of none is inside the hull and dropped.
  void assign(int point, int first) {
    int best = -1;
    double bestHeight = eps_;
    for (int f = first; f < static_cast<int>(faces_.size()); ++f) {
      const double h = height(faces_[f], point);
      if (faces_[f].alive && h > bestHeight) {
        bestHeight = h;
        best = f;
      }
    }
    if (best >= 0) faces_[best].outside.push_back(point);
  }

  bool initialTetrahedron() {
    const int n = static_cast<int>(p_.size());
    // The two farthest apart of the six axis-extreme points.
    std::array<int, 6> extreme{};
    for (int axis = 0; axis < 3; ++axis) {
      for (int i = 0; i < n; ++i) {
        if (p_[i][axis] < p_[extreme[2 * axis]][axis]) extreme[2 * axis] = i;
        if (p_[i][axis] > p_[extreme[2 * axis + 1]][axis]) extreme[2 * axis + 1] = i;
      }
    }
    int i0 = 0, i1 = 0;
    for (const int a : extreme)
      for (const int b : extreme)
        if ((p_[a] - p_[b]).norm() > (p_[i0] - p_[i1]).norm()) i0 = a, i1 = b;
    if ((p_[i0] - p_[i1]).norm() <= eps_) return false;
    // Farthest from the line i0 i1, then from the plane i0 i1 i2.
    const Vector3 u = (p_[i1] - p_[i0]).normalized();
    int i2 = -1;
    double best = eps_;
    for (int i = 0; i < n; ++i) {
      const double d = u.cross(p_[i] - p_[i0]).norm();
      if (d > best) best = d, i2 = i;
    }
    if (i2 < 0) return false;
    const Vector3 w = (p_[i1] - p_[i0]).cross(p_[i2] - p_[i0]).normalized();
    int i3 = -1;
    best = eps_;
    for (int i = 0; i < n; ++i) {
      const double d = std::abs(w.dot(p_[i] - p_[i0]));
      if (d > best) best = d, i3 = i;
    }
    if (i3 < 0) return false;
    // Orient the faces so that the fourth vertex of the tetrahedron is behind each.
    if (w.dot(p_[i3] - p_[i0]) > 0.0) std::swap(i1, i2);
    addFace(i0, i1, i2);
    addFace(i0, i3, i1);
    addFace(i1, i3, i2);
    addFace(i2, i3, i0);
    for (int i = 0; i < n; ++i)
      if (i != i0 && i != i1 && i != i2 && i != i3) assign(i, 0);
    return true;
  }

  /// Adds the farthest outside point of face `start` to the hull.
  void addApex(int start, int iteration) {
    const std::vector<int>& candidates = faces_[start].outside;
    int apex = candidates.front();
    for (const int q : candidates)
      if (height(faces_[start], q) > height(faces_[start], apex)) apex = q;

    // Visible faces: a walk over neighbours from `start`; the horizon is where it stops.
    std::vector<int> visible{start};
    std::vector<std::array<int, 2>> horizon;
    faces_[start].visited = iteration;
    for (std::size_t k = 0; k < visible.size(); ++k) {
      const std::array<int, 3> v = faces_[visible[k]].v;
      for (int e = 0; e < 3; ++e) {
        const int a = v[e], b = v[(e + 1) % 3];
        const int neighbour = edgeFace_.at(key(b, a));
        if (faces_[neighbour].visited == iteration) continue;
        if (height(faces_[neighbour], apex) > eps_) {
          faces_[neighbour].visited = iteration;
          visible.push_back(neighbour);
        } else {
          horizon.push_back({a, b});
        }
      }
    }
    // Remove the visible faces; their outside points go to the new faces or are inside.
    std::vector<int> orphans;
    for (const int f : visible) {
      HullFace& face = faces_[f];
      face.alive = false;
      for (const int q : face.outside)
        if (q != apex) orphans.push_back(q);
      face.outside.clear();
      for (int e = 0; e < 3; ++e) edgeFace_.erase(key(face.v[e], face.v[(e + 1) % 3]));
    }
    const int first = static_cast<int>(faces_.size());
    for (const auto& [a, b] : horizon) addFace(a, b, apex);
    for (const int q : orphans) assign(q, first);
  }

  const std::vector<Vector3>& p_;
  double eps_;
  std::vector<HullFace> faces_;
  std::unordered_map<std::uint64_t, int> edgeFace_;  // directed edge → the face it bounds
};

}  // namespace

std::shared_ptr<const TriangleMesh> convexHull(const TriangleMesh& mesh, const std::string& element,
                                               const std::string& file) {
  checkMesh(mesh, element, file);
  Quickhull hull(mesh.vertices, 1e-10 * meshSize(mesh));
  if (!hull.build())
    throw LoadError(file, 0, element,
                    "mesh '" + mesh.name + "' is flat: its convex hull has no volume",
                    "a flat mesh can only be a general mesh (Shape::mesh)");
  return std::make_shared<TriangleMesh>(hull.mesh(mesh.name));
}

}  // namespace cosmos
