// General-mesh narrow phase that FCL 0.7 does not give (see distance.hpp): the closest points of
// the surface and a segment (a sphere's centre, a capsule's axis) over FCL's bounding-volume
// hierarchy, and the penetration estimate from the triangles in contact.
//
// The walk is depth first, the nearer child first, pruned by a lower bound on the distance from
// the segment to a node's oriented box: the distance from the box to the segment's bounding box
// in the box's axes (exact for a point). At a leaf, the closest points of segment PQ and
// triangle abc: zero where PQ crosses the triangle, else the nearest of P and Q to the triangle
// and of PQ to its three edges (Ericson, Real-Time Collision Detection, 2005, §5.1.9 for two
// segments, §5.1.5 below for a point and a triangle).
//
// Inside or outside, for a sphere or capsule cutting the surface: the sign of (c − p) · N at the
// surface point p closest to the segment point c, with N the angle-weighted pseudo-normal of the
// feature p lies on (Bærentzen & Aanæs, "Signed distance computation using the angle weighted
// pseudonormal", IEEE TVCG 11(3), 2005): Σ α_t n_t over the triangles t containing p, α_t the angle
// of t at p (2π inside a face, π on an edge, the corner angle at a vertex). It is exact for a
// closed, consistently oriented mesh, where a single face normal is not at an edge or a vertex.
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

void closestSegmentSegment(const Vector3& p1, const Vector3& q1, const Vector3& p2,
                           const Vector3& q2, Vector3& c1, Vector3& c2) {
  const Vector3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a == 0.0 && e == 0.0) {
  } else if (a == 0.0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e == 0.0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denominator = a * e - b * b;
      s = denominator > 0.0 ? std::clamp((b * f - c * e) / denominator, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  c1 = p1 + s * d1;
  c2 = p2 + t * d2;
}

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

/// Closest points of the segment PQ and the hierarchy's triangle k (never of zero area).
struct SegmentQuery {
  Vector3 P, Q;  // mesh frame; P = Q for a point
  double best2 = std::numeric_limits<double>::infinity();
  Vector3 onSegment = Vector3::Zero();
  Vector3 onMesh = Vector3::Zero();
  int triangle = -1;
};

void closestSegmentTriangle(const MeshBvh& bvh, int k, SegmentQuery& q) {
  const fcl::Triangle& t = bvh.tri_indices[k];
  const Vector3 v[3] = {bvh.vertices[t[0]], bvh.vertices[t[1]], bvh.vertices[t[2]]};
  const auto consider = [&](const Vector3& onSegment, const Vector3& onMesh) {
    const double d2 = (onSegment - onMesh).squaredNorm();
    if (d2 < q.best2) {
      q.best2 = d2;
      q.onSegment = onSegment;
      q.onMesh = onMesh;
      q.triangle = k;
    }
  };
  consider(q.P, closestPointOnTriangle(q.P, v[0], v[1], v[2]));
  if (q.P == q.Q) return;
  consider(q.Q, closestPointOnTriangle(q.Q, v[0], v[1], v[2]));
  for (int e = 0; e < 3; ++e) {
    Vector3 onSegment, onEdge;
    closestSegmentSegment(q.P, q.Q, v[e], v[(e + 1) % 3], onSegment, onEdge);
    consider(onSegment, onEdge);
  }
  // PQ crossing the triangle's plane inside the triangle.
  const Vector3 n = (v[1] - v[0]).cross(v[2] - v[0]);
  const double hP = n.dot(q.P - v[0]), hQ = n.dot(q.Q - v[0]);
  if ((hP > 0.0) == (hQ > 0.0) || hP == hQ) return;
  const Vector3 X = q.P + hP / (hP - hQ) * (q.Q - q.P);
  for (int e = 0; e < 3; ++e)
    if ((v[(e + 1) % 3] - v[e]).cross(X - v[e]).dot(n) < 0.0) return;
  consider(X, X);
}

/// Lower bound on the squared distance from the segment to an oriented box (centre To, axes the
/// columns of `axis`, half-extents `extent`): from the box to the segment's bounding box in the
/// box's axes; exact for a point.
double boxLowerBound2(const fcl::OBBd& box, const SegmentQuery& q) {
  const Vector3 p = box.axis.transpose() * (q.P - box.To);
  const Vector3 r = box.axis.transpose() * (q.Q - box.To);
  const Vector3 gap = (p.cwiseMin(r) - box.extent).cwiseMax(-box.extent - p.cwiseMax(r));
  return gap.cwiseMax(0.0).squaredNorm();
}

void closestOnHierarchy(const MeshBvh& bvh, int node, SegmentQuery& q) {
  const fcl::BVNode<fcl::OBBRSSd>& n = bvh.getBV(node);
  if (n.isLeaf()) {
    closestSegmentTriangle(bvh, n.primitiveId(), q);
    return;
  }
  int near = n.leftChild(), far = n.rightChild();
  double nearBound = boxLowerBound2(bvh.getBV(near).bv.obb, q);
  double farBound = boxLowerBound2(bvh.getBV(far).bv.obb, q);
  if (farBound < nearBound) {
    std::swap(near, far);
    std::swap(nearBound, farBound);
  }
  if (nearBound < q.best2) closestOnHierarchy(bvh, near, q);
  if (farBound < q.best2) closestOnHierarchy(bvh, far, q);
}

Vector3 closestOnTriangle(const MeshBvh& bvh, int k, const Vector3& p) {
  const fcl::Triangle& t = bvh.tri_indices[k];
  return closestPointOnTriangle(p, bvh.vertices[t[0]], bvh.vertices[t[1]], bvh.vertices[t[2]]);
}

/// Squared distance from p to an oriented box, zero inside.
double boxDistance2(const fcl::OBBd& box, const Vector3& p) {
  const Vector3 local = box.axis.transpose() * (p - box.To);
  return (local.cwiseAbs() - box.extent).cwiseMax(0.0).squaredNorm();
}

constexpr double kFeatureTolerance = 1e-9;  // [m] a triangle within this of p contains p

/// Angle-weighted pseudo-normal at `closest`, the surface point closest to `p` (mesh frame,
/// unnormalised): the sum over the triangles whose closest point to p is `closest` of their unit
/// normal times their angle there. Up to 64 triangles (a vertex of higher valence is sampled).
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
  const Vector3 normal = (v[1] - v[0]).cross(v[2] - v[0]).normalized();  // never zero area
  double angle = 2.0 * M_PI;                                             // inside the face
  for (int k = 0; k < 3; ++k) {
    if ((pn.closest - v[k]).norm() <= kFeatureTolerance) {
      angle = angleAt(v[k], v[(k + 1) % 3], v[(k + 2) % 3]);
      break;
    }
    if ((closestPointOnSegment(pn.closest, v[k], v[(k + 1) % 3]) - pn.closest).norm() <=
        kFeatureTolerance)
      angle = M_PI;
  }
  pn.sum += angle * normal;
  ++pn.count;
}

const MeshBvh& bvhOf(const fcl::CollisionObjectd& object) {
  return static_cast<const MeshBvh&>(*object.collisionGeometry());
}

/// Outward unit normal of the hierarchy's triangle k (never of zero area) in the world.
Vector3 triangleNormal(const MeshBvh& bvh, int k, const SE3& X_WM) {
  const fcl::Triangle& t = bvh.tri_indices[k];
  const Vector3& a = bvh.vertices[t[0]];
  return X_WM.R * (bvh.vertices[t[1]] - a).cross(bvh.vertices[t[2]] - a).normalized();
}

/// Triangle k of mesh M (hierarchy `bvh`, pose X_WM) pushing shape X (pose X_WX) out along its
/// normal n: the depth δ = n · v − n · s with s X's support point in −n. Keeps the triangle of
/// smallest δ in `best` and writes the points with A = M when `meshIsA`, A = X otherwise.
void tryTriangle(const MeshBvh& bvh, const SE3& X_WM, int k, const Shape& x, const SE3& X_WX,
                 bool meshIsA, double& best, ShapeDistance& out) {
  const Vector3 n = triangleNormal(bvh, k, X_WM);
  const Vector3 v = X_WM.actPoint(bvh.vertices[bvh.tri_indices[k][0]]);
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

/// The face-normal estimate over the triangles FCL's distance found (b1 of mesh M, and b2 when
/// X is a mesh too): the direction for surfaces that touch, where neither the points nor the
/// contacts give one.
ShapeDistance touchingFace(const SE3& X_WM, const fcl::CollisionObjectd& objM, const Shape& x,
                           const SE3& X_WX, const fcl::CollisionObjectd& objX,
                           const fcl::DistanceResultd& result, const Shape& m) {
  ShapeDistance face;
  double best = std::numeric_limits<double>::infinity();
  tryTriangle(bvhOf(objM), X_WM, result.b1, x, X_WX, true, best, face);
  if (x.type == ShapeType::Mesh)
    tryTriangle(bvhOf(objX), X_WX, result.b2, m, X_WM, false, best, face);
  return face;
}

/// General mesh M (objM holds its MeshBvh) against the sphere of radius r swept along the
/// segment P_W Q_W (a sphere: P = Q; a capsule: its axis): the closest points of M's surface and
/// the segment by the walk of the hierarchy, then distance.hpp's rule. Writes `out` with A = the
/// mesh, B = the swept sphere, and returns true; returns false, with the triangle it meets in
/// `crossed`, when a capsule's axis meets the surface (the caller estimates that penetration).
bool meshSweptSphereDistance(const SE3& X_WM, const fcl::CollisionObjectd& objM, const Vector3& P_W,
                             const Vector3& Q_W, double radius, ShapeDistance& out, int& crossed) {
  const MeshBvh& bvh = bvhOf(objM);
  SegmentQuery q;
  q.P = X_WM.actInvPoint(P_W);
  q.Q = P_W == Q_W ? q.P : X_WM.actInvPoint(Q_W);
  closestOnHierarchy(bvh, 0, q);
  const double d = std::sqrt(q.best2);
  const Vector3 onMesh_W = X_WM.actPoint(q.onMesh), onSegment_W = X_WM.actPoint(q.onSegment);
  // n: the direction the swept sphere leaves the surface along, c its segment's closest point.
  // Separated: from p towards c. Cutting the surface with c outside: the same, distance d − r;
  // with c inside: from c through p, distance −(d + r). A sphere's centre on the surface leaves
  // along the triangle's normal.
  constexpr double kMinDistance = 1e-12;  // [m] below this c − p gives no direction
  if (d <= kMinDistance && q.P != q.Q) {
    crossed = q.triangle;
    return false;
  }
  Vector3 n = d > kMinDistance ? Vector3((onSegment_W - onMesh_W) / d)
                               : triangleNormal(bvh, q.triangle, X_WM);
  out.distance = d - radius;
  if (d < radius && d > kMinDistance) {
    PseudoNormal pn{q.onSegment, q.onMesh, std::pow(d + kFeatureTolerance, 2)};
    addPseudoNormal(bvh, 0, pn);
    if ((q.onSegment - q.onMesh).dot(pn.sum) < 0.0) {
      n = -n;
      out.distance = -(d + radius);
    }
  }
  out.pointOnA = onMesh_W;
  out.pointOnB = onSegment_W - radius * n;
  out.normal = -n;
  return true;
}

/// General mesh M against a shape X (anything but a sphere or a half-space) whose surfaces
/// intersect or touch by FCL's distance `touching` (≤ 0, mesh first): the penetration estimate
/// of distance.hpp from the triangles fcl::collide reports. Writes `out` with A = the mesh,
/// B = X.
void meshPenetration(const Shape& m, const SE3& X_WM, const fcl::CollisionObjectd& objM,
                     const Shape& x, const SE3& X_WX, const fcl::CollisionObjectd& objX,
                     const fcl::DistanceResultd& touching, const fcl::CollisionRequestd& request,
                     fcl::CollisionResultd& contacts, ShapeDistance& out) {
  contacts.clear();
  fcl::collide(&objM, &objX, request, contacts);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < contacts.numContacts(); ++k) {
    const fcl::Contactd& contact = contacts.getContact(k);
    tryTriangle(bvhOf(objM), X_WM, contact.b1, x, X_WX, true, best, out);
    if (x.type == ShapeType::Mesh)
      tryTriangle(bvhOf(objX), X_WX, contact.b2, m, X_WM, false, best, out);
  }
  if (best < std::numeric_limits<double>::infinity()) return;
  // No triangle in contact: the surfaces touch, within GJK's tolerance (1e-6 m) where FCL's
  // distance reports contact (−1, no points) and fcl::collide none, or exactly (two meshes:
  // distance 0 with points). Distance 0, the face estimate's normal, FCL's points if it gave
  // them, else the middle of the face estimate's.
  const ShapeDistance face = touchingFace(X_WM, objM, x, X_WX, objX, touching, m);
  out.distance = 0.0;
  out.normal = face.normal;
  if (touching.min_distance == 0.0) {
    out.pointOnA = touching.nearest_points[0];
    out.pointOnB = touching.nearest_points[1];
  } else {
    out.pointOnA = 0.5 * (face.pointOnA + face.pointOnB);
    out.pointOnB = out.pointOnA;
  }
}

}  // namespace

// The mesh goes first to FCL: see distance.hpp on swapped points.
void meshDistance(const Shape& a, const SE3& X_WA, const fcl::CollisionObjectd& objA,
                  const Shape& b, const SE3& X_WB, const fcl::CollisionObjectd& objB,
                  const DistanceRequests& requests, fcl::DistanceResultd& result,
                  fcl::CollisionResultd& contacts, ShapeDistance& out) {
  if (b.type == ShapeType::Sphere || b.type == ShapeType::Capsule) {
    const Vector3 halfAxis = 0.5 * b.size.z() * X_WB.R.col(2);  // zero for a sphere
    int crossed = -1;
    if (meshSweptSphereDistance(X_WA, objA, X_WB.p - halfAxis, X_WB.p + halfAxis, b.size.x(), out,
                                crossed))
      return;
    result.clear();  // as FCL's distance reports a contact: no points, the triangle met
    result.update(-1.0, objA.collisionGeometry().get(), objB.collisionGeometry().get(), crossed,
                  fcl::DistanceResultd::NONE);
    meshPenetration(a, X_WA, objA, b, X_WB, objB, result, requests.triangleContacts, contacts, out);
    return;
  }
  result.clear();
  fcl::distance(&objA, &objB, requests.separated, result);
  if (result.min_distance <= 0.0) {
    meshPenetration(a, X_WA, objA, b, X_WB, objB, result, requests.triangleContacts, contacts, out);
    return;
  }
  out.distance = result.min_distance;
  out.pointOnA = result.nearest_points[0];
  out.pointOnB = result.nearest_points[1];
  // Touching to round-off: the points give no direction (setNormal's 1e-9 m), the faces do.
  constexpr double kMinDistance = 1e-9;  // [m]
  out.normal = result.min_distance > kMinDistance
                   ? Vector3((out.pointOnA - out.pointOnB).normalized())
                   : touchingFace(X_WA, objA, b, X_WB, objB, result, a).normal;
}

}  // namespace cosmos::detail
