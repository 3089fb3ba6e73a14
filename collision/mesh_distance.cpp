// General-mesh narrow phase that FCL 0.7 does not give (see distance.hpp): the closest surface
// point to a sphere's centre over FCL's bounding-volume hierarchy, and the penetration estimate
// from the triangles in contact.
//
// Inside or outside, for a sphere cutting the surface: the sign of (c − p) · N at the surface
// point p closest to the centre c, with N the angle-weighted pseudo-normal of the feature p lies
// on (Bærentzen & Aanæs, "Signed distance computation using the angle weighted pseudonormal",
// IEEE TVCG 11(3), 2005): Σ α_t n_t over the triangles t containing p, α_t the angle of t at p
// (2π inside a face, π on an edge, the corner angle at a vertex). It is exact for a closed,
// consistently oriented mesh, where a single face normal is not at an edge or a vertex.
//
// Closest point of a triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 2005,
// §5.1.5): with ab = b − a, ac = c − a and the dot products d1…d6 of ab, ac with p − a, p − b,
// p − c, the Voronoi region of p is a vertex (d1, d2 ≤ 0 → a; d3 ≥ 0, d4 ≤ d3 → b; d6 ≥ 0,
// d5 ≤ d6 → c), an edge (vc = d1 d4 − d3 d2 ≤ 0 → ab; vb = d5 d2 − d1 d6 ≤ 0 → ac;
// va = d3 d6 − d5 d4 ≤ 0 → bc) or the face, where p projects to a + v ab + w ac with
// v = vb / (va + vb + vc), w = vc / (va + vb + vc). A zero-area triangle is its three edges.
#include <algorithm>
#include <cmath>
#include <limits>

#include "collision/fcl_bridge.hpp"

namespace cosmos::detail {

namespace {

Vector3 closestPointOnSegment(const Vector3& p, const Vector3& a, const Vector3& b) {
  const Vector3 ab = b - a;
  const double length2 = ab.squaredNorm();
  if (length2 == 0.0) return a;
  return a + std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) * ab;
}

Vector3 closestPointOnTriangle(const Vector3& p, const Vector3& a, const Vector3& b,
                               const Vector3& c) {
  const Vector3 ab = b - a, ac = c - a;
  // sin of the angle at a below 1e-12: no face region to speak of.
  if (ab.cross(ac).squaredNorm() <= 1e-24 * ab.squaredNorm() * ac.squaredNorm()) {
    const Vector3 candidates[3] = {closestPointOnSegment(p, a, b), closestPointOnSegment(p, b, c),
                                   closestPointOnSegment(p, c, a)};
    const Vector3* best = &candidates[0];
    for (const Vector3& q : candidates)
      if ((q - p).squaredNorm() < (*best - p).squaredNorm()) best = &q;
    return *best;
  }
  const Vector3 ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vector3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + d1 / (d1 - d3) * ab;
  const Vector3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denominator = 1.0 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

/// Squared distance from p to an oriented box (centre To, axes the columns of `axis`,
/// half-extents `extent`), zero inside.
double boxDistance2(const fcl::OBBd& box, const Vector3& p) {
  const Vector3 local = box.axis.transpose() * (p - box.To);
  return (local.cwiseAbs() - box.extent).cwiseMax(0.0).squaredNorm();
}

Vector3 closestOnTriangle(const MeshBvh& bvh, int k, const Vector3& p) {
  const fcl::Triangle& t = bvh.tri_indices[k];
  return closestPointOnTriangle(p, bvh.vertices[t[0]], bvh.vertices[t[1]], bvh.vertices[t[2]]);
}

/// Closest point of the mesh surface to p, all in the mesh frame.
struct PointQuery {
  Vector3 p;
  double best2 = std::numeric_limits<double>::infinity();
  Vector3 closest = Vector3::Zero();
  int triangle = -1;
};

void closestOnHierarchy(const MeshBvh& bvh, int node, PointQuery& q) {
  const fcl::BVNode<fcl::OBBRSSd>& n = bvh.getBV(node);
  if (n.isLeaf()) {
    const Vector3 c = closestOnTriangle(bvh, n.primitiveId(), q.p);
    const double d2 = (c - q.p).squaredNorm();
    if (d2 < q.best2) {
      q.best2 = d2;
      q.closest = c;
      q.triangle = n.primitiveId();
    }
    return;
  }
  int near = n.leftChild(), far = n.rightChild();
  double nearBound = boxDistance2(bvh.getBV(near).bv.obb, q.p);
  double farBound = boxDistance2(bvh.getBV(far).bv.obb, q.p);
  if (farBound < nearBound) {
    std::swap(near, far);
    std::swap(nearBound, farBound);
  }
  if (nearBound < q.best2) closestOnHierarchy(bvh, near, q);
  if (farBound < q.best2) closestOnHierarchy(bvh, far, q);
}

constexpr double kFeatureTolerance = 1e-9;  // [m] a triangle within this of p contains p

/// Angle-weighted pseudo-normal at the closest point of q (mesh frame, unnormalised): the
/// triangles whose closest point to q.p is q.closest, each weighted by its angle there. Up to
/// 64 triangles (a vertex of higher valence is sampled).
struct PseudoNormal {
  const Vector3& p;        // the query point
  const Vector3& closest;  // its closest surface point
  double limit2;           // (|p − closest| + tolerance)²
  Vector3 sum = Vector3::Zero();
  int count = 0;
};

double angleAt(const Vector3& corner, const Vector3& a, const Vector3& b) {
  return std::acos(std::clamp((a - corner).normalized().dot((b - corner).normalized()), -1.0, 1.0));
}

void addPseudoNormal(const MeshBvh& bvh, int node, PseudoNormal& pn) {
  constexpr int kMaxTriangles = 64;
  if (pn.count == kMaxTriangles || boxDistance2(bvh.getBV(node).bv.obb, pn.p) > pn.limit2) return;
  const fcl::BVNode<fcl::OBBRSSd>& n = bvh.getBV(node);
  if (!n.isLeaf()) {
    addPseudoNormal(bvh, n.leftChild(), pn);
    addPseudoNormal(bvh, n.rightChild(), pn);
    return;
  }
  if ((closestOnTriangle(bvh, n.primitiveId(), pn.p) - pn.closest).norm() > kFeatureTolerance)
    return;
  const fcl::Triangle& t = bvh.tri_indices[n.primitiveId()];
  const Vector3 v[3] = {bvh.vertices[t[0]], bvh.vertices[t[1]], bvh.vertices[t[2]]};
  const Vector3 area = (v[1] - v[0]).cross(v[2] - v[0]);
  if (area.norm() == 0.0) return;
  double angle = 2.0 * M_PI;  // inside the face
  for (int k = 0; k < 3; ++k) {
    if ((pn.closest - v[k]).norm() <= kFeatureTolerance) {
      angle = angleAt(v[k], v[(k + 1) % 3], v[(k + 2) % 3]);
      break;
    }
    if ((closestPointOnSegment(pn.closest, v[k], v[(k + 1) % 3]) - pn.closest).norm() <=
        kFeatureTolerance)
      angle = M_PI;
  }
  pn.sum += angle * area.normalized();
  ++pn.count;
}

/// Outward unit normal of triangle k of the mesh in the world, zero for a zero-area triangle.
Vector3 triangleNormal(const TriangleMesh& mesh, int k, const SE3& X_WM) {
  const auto& t = mesh.triangles[k];
  const Vector3& a = mesh.vertices[t[0]];
  const Vector3 area = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
  const double norm = area.norm();
  return norm > 0.0 ? Vector3(X_WM.R * (area / norm)) : Vector3(Vector3::Zero());
}

/// Triangle k of mesh M (pose X_WM) pushing shape X (pose X_WX) out along its normal n: the
/// depth δ = n · v − n · s with s X's support point in −n. Keeps the triangle of smallest δ
/// in `best` and writes the points with A = M when `meshIsA`, A = X otherwise.
void tryTriangle(const Shape& m, const SE3& X_WM, int k, const Shape& x, const SE3& X_WX,
                 bool meshIsA, double& best, ShapeDistance& out) {
  const Vector3 n = triangleNormal(*m.triangleMesh, k, X_WM);
  if (n.isZero()) return;
  const Vector3 v = X_WM.actPoint(m.triangleMesh->vertices[m.triangleMesh->triangles[k][0]]);
  const Vector3 s = X_WX.actPoint(supportPoint(x, X_WX.R.transpose() * (-n)));
  const double depth = n.dot(v - s);
  if (depth >= best) return;
  best = depth;
  out.distance = -depth;
  if (meshIsA) {  // A = M: M moves along −n, away from X
    out.normal = -n;
    out.pointOnB = s;
    out.pointOnA = s + depth * n;
  } else {  // A = X: X moves along n
    out.normal = n;
    out.pointOnA = s;
    out.pointOnB = s + depth * n;
  }
}

}  // namespace

void meshSphereDistance(const Shape& mesh, const SE3& X_WM, const fcl::CollisionObjectd& objM,
                        double radius, const Vector3& c_W, ShapeDistance& out) {
  const auto& bvh = static_cast<const MeshBvh&>(*objM.collisionGeometry());
  PointQuery q;
  q.p = X_WM.actInvPoint(c_W);
  closestOnHierarchy(bvh, 0, q);
  const double d = std::sqrt(q.best2);
  const Vector3 closest_W = X_WM.actPoint(q.closest);
  // n: the direction the sphere leaves the surface along. Separated: from p towards c. Cutting
  // the surface with c outside: the same, distance d − r; with c inside: from c through p,
  // distance −(d + r). A centre on the surface leaves along the triangle's normal.
  constexpr double kMinDistance = 1e-12;  // [m] below this c − p gives no direction
  Vector3 n = d > kMinDistance ? Vector3((c_W - closest_W) / d)
                               : triangleNormal(*mesh.triangleMesh, q.triangle, X_WM);
  if (n.isZero()) n = Vector3::UnitZ();  // a centre on a zero-area triangle
  out.distance = d - radius;
  if (d < radius && d > kMinDistance) {
    PseudoNormal pn{q.p, q.closest, std::pow(d + kFeatureTolerance, 2)};
    addPseudoNormal(bvh, 0, pn);
    if ((q.p - q.closest).dot(pn.sum) < 0.0) {
      n = -n;
      out.distance = -(d + radius);
    }
  }
  out.pointOnA = closest_W;
  out.pointOnB = c_W - radius * n;
  out.normal = -n;
}

void meshPenetration(const Shape& mesh, const SE3& X_WM, const fcl::CollisionObjectd& objM,
                     const Shape& other, const SE3& X_WX, const fcl::CollisionObjectd& objX,
                     const fcl::CollisionRequestd& request, fcl::CollisionResultd& contacts,
                     ShapeDistance& out) {
  contacts.clear();
  fcl::collide(&objM, &objX, request, contacts);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < contacts.numContacts(); ++k) {
    const fcl::Contactd& contact = contacts.getContact(k);
    tryTriangle(mesh, X_WM, contact.b1, other, X_WX, true, best, out);
    if (other.type == ShapeType::Mesh)
      tryTriangle(other, X_WX, contact.b2, mesh, X_WM, false, best, out);
  }
  if (best < std::numeric_limits<double>::infinity()) return;
  // Touching without a triangle in contact: distance 0 at the middle of the boxes' overlap.
  const fcl::AABBd& boxM = objM.getAABB();
  const fcl::AABBd& boxX = objX.getAABB();
  out.distance = 0.0;
  out.pointOnA = 0.5 * (boxM.min_.cwiseMax(boxX.min_) + boxM.max_.cwiseMin(boxX.max_));
  out.pointOnB = out.pointOnA;
  const Vector3 centres = X_WM.p - X_WX.p;
  out.normal = centres.norm() > 0.0 ? Vector3(centres.normalized()) : Vector3(Vector3::UnitZ());
}

}  // namespace cosmos::detail
