// Closed forms against a cylinder C (radius r, half-length h, axis z of its frame, where everything
// below is expressed). The point of C nearest to a point p outside C is p with z clamped to
// [−h, h] and its radial part shortened to r when longer (closestPoint): a sphere's distance is
// that of its centre less its radius.
//
// A box B (half-extents e). When they are apart, their closest points pair a feature of B with a
// point of C; three such pairs have closed forms:
//  - a vertex p of B and its closest point on C;
//  - an edge of B and the side of C: the point of the edge closest to the axis segment (Ericson
//    §5.1.9) and its closest point on C, as for a vertex;
//  - a face of B and C's support point s in the face's inward direction: s and the point of B
//    closest to s (s clamped to ±e in the box frame, its projection on the face when over it).
// Each candidate is a point of C and a point of B, so its distance bounds the distance from above.
// The least is kept when it passes GJK's own end test: with v = a − b and w the support point of
// C − B in −v, ‖v‖² − v·w ≤ kGjkRelativeGap ‖v‖² (w·v / ‖v‖ bounds the distance from below). The
// faces and vertices are tried first, the edges only when their best fails the test.
// What no candidate covers (the rim closest to an edge, a quartic) and contact are GJK's.
#include "collision/cylinder_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "collision/fcl_bridge.hpp"
#include "collision/gjk.hpp"

namespace cosmos::detail {

namespace {

struct Candidate {
  double distance2 = std::numeric_limits<double>::infinity();     ///< [m²]
  Vector3 onCylinder = Vector3::Zero(), onBox = Vector3::Zero();  ///< cylinder frame [m]
};

/// Keeps (onCylinder, onBox) when closer than the best so far.
void consider(Candidate& best, const Vector3& onCylinder, const Vector3& onBox) {
  const double distance2 = (onCylinder - onBox).squaredNorm();
  if (distance2 >= best.distance2) return;
  best.distance2 = distance2;
  best.onCylinder = onCylinder;
  best.onBox = onBox;
}

}  // namespace

bool cylinderBoxDistance(const Shape& a, const SE3& X_WA, const Shape& b, const SE3& X_WB,
                         ShapeDistance& out) {
  const bool cylinderFirst = a.type == ShapeType::Cylinder && b.type == ShapeType::Box;
  if (!cylinderFirst && !(a.type == ShapeType::Box && b.type == ShapeType::Cylinder)) return false;
  const Shape& cylinder = cylinderFirst ? a : b;
  const Shape& box = cylinderFirst ? b : a;
  const SE3& X_WC = cylinderFirst ? X_WA : X_WB;
  const SE3& X_WBox = cylinderFirst ? X_WB : X_WA;
  // The box in the cylinder frame: centre o, axes R_CB, half-extents e.
  const Matrix3 R_CB = X_WC.R.transpose() * X_WBox.R;
  const Vector3 o = X_WC.R.transpose() * (X_WBox.p - X_WC.p);
  const double h = 0.5 * cylinder.size.z();
  const Vector3& e = box.size;
  const Matrix3 halfAxes = R_CB * e.asDiagonal();

  auto vertex = [&](int k) -> Vector3 {
    return o + (k & 1 ? 1.0 : -1.0) * halfAxes.col(0) + (k & 2 ? 1.0 : -1.0) * halfAxes.col(1) +
           (k & 4 ? 1.0 : -1.0) * halfAxes.col(2);
  };
  // Whether the best candidate passes GJK's end test.
  Candidate best;
  auto certified = [&]() {
    const Vector3 v = best.onCylinder - best.onBox;
    const Vector3 w =
        supportPoint(cylinder, -v) - o - R_CB * supportPoint(box, R_CB.transpose() * v);
    return best.distance2 - v.dot(w) <= kGjkRelativeGap * best.distance2;
  };

  for (int i = 0; i < 6; ++i) {  // faces: C's support point toward the face, against the box
    const Vector3 inward = (i < 3 ? -1.0 : 1.0) * R_CB.col(i % 3);
    const Vector3 s = supportPoint(cylinder, inward);
    consider(best, s, o + R_CB * (R_CB.transpose() * (s - o)).cwiseMax(-e).cwiseMin(e));
  }
  for (int k = 0; k < 8; ++k) {  // vertices
    const Vector3 p = vertex(k);
    Vector3 onCylinder;
    if (!closestPoint(cylinder, p, onCylinder)) return false;  // p in C: contact
    consider(best, onCylinder, p);
  }
  constexpr double kContact = 1e-24;  // [m²] as GJK: contact (a point of B in C), no direction
  if (!(best.distance2 > kContact)) return false;
  if (!certified()) {
    for (int k = 0; k < 8; ++k) {  // edges: from vertex k along each axis i where its bit is 0
      for (int i = 0; i < 3; ++i) {
        if (k & (1 << i)) continue;
        Vector3 onAxis, onEdge;
        closestSegmentSegment(Vector3(0.0, 0.0, -h), Vector3(0.0, 0.0, h), vertex(k),
                              vertex(k | (1 << i)), onAxis, onEdge);
        Vector3 onCylinder;
        if (!closestPoint(cylinder, onEdge, onCylinder)) return false;  // contact
        consider(best, onCylinder, onEdge);
      }
    }
    if (!(best.distance2 > kContact) || !certified()) return false;
  }

  const double distance = std::sqrt(best.distance2);
  const Vector3 n = X_WC.R * ((best.onCylinder - best.onBox) / distance);  // box → cylinder
  out.distance = distance;
  out.normal = cylinderFirst ? n : Vector3(-n);
  out.pointOnA = X_WC.actPoint(cylinderFirst ? best.onCylinder : best.onBox);
  out.pointOnB = X_WC.actPoint(cylinderFirst ? best.onBox : best.onCylinder);
  return true;
}

bool cylinderSphereDistance(const Shape& a, const SE3& X_WA, const Shape& b, const SE3& X_WB,
                            ShapeDistance& out) {
  const bool cylinderFirst = a.type == ShapeType::Cylinder && b.type == ShapeType::Sphere;
  if (!cylinderFirst && !(a.type == ShapeType::Sphere && b.type == ShapeType::Cylinder))
    return false;
  const Shape& cylinder = cylinderFirst ? a : b;
  const SE3& X_WC = cylinderFirst ? X_WA : X_WB;
  const SE3& X_WS = cylinderFirst ? X_WB : X_WA;
  const double radius = (cylinderFirst ? b : a).size.x();
  const Vector3 centre = X_WC.actInvPoint(X_WS.p);
  Vector3 onCylinder;
  if (!closestPoint(cylinder, centre, onCylinder)) return false;  // the centre in C
  const double coreDistance = (centre - onCylinder).norm();
  constexpr double kInside = 1e-12;  // [m] as GJK's kContact: no direction to report
  if (!(coreDistance > kInside)) return false;
  const Vector3 n = X_WC.R * ((centre - onCylinder) / coreDistance);  // cylinder → sphere
  out.distance = coreDistance - radius;
  out.normal = cylinderFirst ? Vector3(-n) : n;
  const Vector3 pointOnCylinder = X_WC.actPoint(onCylinder);
  const Vector3 pointOnSphere = X_WS.p - radius * n;
  out.pointOnA = cylinderFirst ? pointOnCylinder : pointOnSphere;
  out.pointOnB = cylinderFirst ? pointOnSphere : pointOnCylinder;
  return true;
}

}  // namespace cosmos::detail
