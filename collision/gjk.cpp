// GJK distance of convex cores (Gilbert, Johnson & Keerthi 1988), with the closest point of each
// simplex found by the Voronoi-region tests of Ericson, Real-Time Collision Detection §5.1.2
// (segment), §5.1.5 (triangle) and §5.1.6 (tetrahedron).
//
// Notation: A − B is the Minkowski difference of the cores, w = a − b a support point of it with
// a on A and b on B (world), v the point of the current simplex closest to the origin; at the
// end v = p_A − p_B and ‖v‖ is the distance of the cores.
#include "collision/gjk.hpp"

#include "collision/cylinder_distance.hpp"
#include "collision/mesh.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <limits>

namespace cosmos::detail {

namespace {

double sign(double x) { return x < 0.0 ? -1.0 : 1.0; }

double margin(const Shape& s) {
  return s.type == ShapeType::Sphere || s.type == ShapeType::Capsule ? s.size.x() : 0.0;
}

/// Support point of a shape's core in direction u, both in the shape frame.
Vector3 coreSupport(const Shape& shape, const Vector3& u) {
  const Vector3& s = shape.size;
  const double halfLength = 0.5 * s.z();
  switch (shape.type) {
    case ShapeType::Sphere:
      return Vector3::Zero();
    case ShapeType::Capsule:
      return {0.0, 0.0, sign(u.z()) * halfLength};
    case ShapeType::Box:
      return {sign(u.x()) * s.x(), sign(u.y()) * s.y(), sign(u.z()) * s.z()};
    case ShapeType::Cylinder:
    case ShapeType::Cone: {
      const double radialNorm = std::sqrt(u.x() * u.x() + u.y() * u.y());
      const Vector3 rim =
          (radialNorm > 0.0 ? Vector3(s.x() * u.x() / radialNorm, s.x() * u.y() / radialNorm, 0.0)
                            : Vector3::Zero());
      if (shape.type == ShapeType::Cylinder)
        return rim + Vector3(0.0, 0.0, sign(u.z()) * halfLength);
      const Vector3 apex(0.0, 0.0, halfLength);
      const Vector3 base = rim - Vector3(0.0, 0.0, halfLength);
      return u.dot(apex) >= u.dot(base) ? apex : base;
    }
    case ShapeType::ConvexMesh: {  // the vertex farthest along u
      const std::vector<Vector3>& vertices = shape.triangleMesh->vertices;
      const Vector3* best = &vertices.front();
      for (const Vector3& x : vertices)
        if (u.dot(x) > u.dot(*best)) best = &x;
      return *best;
    }
    default:
      return Vector3::Zero();  // not a convex core: excluded by hasConvexCore
  }
}

struct Vertex {
  Vector3 w, a, b;  ///< w = a − b
};

/// The support points of one query: the simplex refers to them by slot, so that trying, reducing
/// and keeping a simplex copies a few indices instead of the vertices.
using VertexPool = std::array<Vertex, 4>;

struct Simplex {
  const VertexPool* pool = nullptr;
  std::array<int, 4> slot{};       ///< pool slots of the vertices
  std::array<double, 4> lambda{};  ///< barycentric coordinates of v
  int size = 0;
  const Vertex& vertex(int i) const { return (*pool)[slot[i]]; }
};

Vertex support(const Shape& a, const SE3& X_WA, const Shape& b, const SE3& X_WB, const Vector3& d) {
  Vertex s;
  s.a = X_WA.actPoint(coreSupport(a, X_WA.R.transpose() * d));
  s.b = X_WB.actPoint(coreSupport(b, X_WB.R.transpose() * (-d)));
  s.w = s.a - s.b;
  return s;
}

/// Reduces the simplex to `indices` with the given barycentric coordinates.
void keep(Simplex& s, std::initializer_list<int> indices, std::initializer_list<double> lambda) {
  std::array<int, 4> kept{};
  int k = 0;
  auto l = lambda.begin();
  for (const int i : indices) {
    kept[k] = s.slot[i];
    s.lambda[k] = *l++;
    ++k;
  }
  s.slot = kept;
  s.size = k;
}

/// Closest point of segment (i, j) to the origin (Ericson §5.1.2), as the reduced simplex.
Vector3 closestOnSegment(Simplex& s, int i, int j) {
  const Vector3 A = s.vertex(i).w;
  const Vector3 ab = s.vertex(j).w - A;
  const double ab2 = ab.squaredNorm();
  const double t = ab2 > 0.0 ? -A.dot(ab) / ab2 : 0.0;
  if (t <= 0.0) {
    keep(s, {i}, {1.0});
    return A;
  }
  if (t >= 1.0) {
    keep(s, {j}, {1.0});
    return s.vertex(0).w;
  }
  keep(s, {i, j}, {1.0 - t, t});
  return A + t * ab;
}

/// Closest point of triangle (i, j, k) to the origin (Ericson §5.1.5, with p = 0).
Vector3 closestOnTriangle(Simplex& s, int i, int j, int k) {
  const Vector3 A = s.vertex(i).w, B = s.vertex(j).w, C = s.vertex(k).w;
  const Vector3 ab = B - A, ac = C - A;
  const double d1 = -ab.dot(A), d2 = -ac.dot(A);
  if (d1 <= 0.0 && d2 <= 0.0) {
    keep(s, {i}, {1.0});
    return A;
  }
  const double d3 = -ab.dot(B), d4 = -ac.dot(B);
  if (d3 >= 0.0 && d4 <= d3) {
    keep(s, {j}, {1.0});
    return B;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double t = d1 / (d1 - d3);
    keep(s, {i, j}, {1.0 - t, t});
    return A + t * ab;
  }
  const double d5 = -ab.dot(C), d6 = -ac.dot(C);
  if (d6 >= 0.0 && d5 <= d6) {
    keep(s, {k}, {1.0});
    return C;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double t = d2 / (d2 - d6);
    keep(s, {i, k}, {1.0 - t, t});
    return A + t * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    keep(s, {j, k}, {1.0 - t, t});
    return B + t * (C - B);
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {  // degenerate (collinear) triangle: the best of its edges
    Simplex e1 = s, e2 = s;
    const Vector3 p1 = closestOnSegment(e1, i, j), p2 = closestOnSegment(e2, j, k);
    const Vector3 p3 = closestOnSegment(s, i, k);
    if (p1.squaredNorm() < p3.squaredNorm() && p1.squaredNorm() <= p2.squaredNorm()) {
      s = e1;
      return p1;
    }
    if (p2.squaredNorm() < p3.squaredNorm()) {
      s = e2;
      return p2;
    }
    return p3;
  }
  const double v = vb / sum, w = vc / sum;
  keep(s, {i, j, k}, {1.0 - v - w, v, w});
  return A + v * ab + w * ac;
}

/// Whether the origin and the fourth vertex d lie strictly on opposite sides of plane (a, b, c);
/// a degenerate tetrahedron (d on the plane) counts as opposite so that the face is tested.
bool originOutsideFace(const Vector3& a, const Vector3& b, const Vector3& c, const Vector3& d) {
  const Vector3 n = (b - a).cross(c - a);
  const double signOrigin = -a.dot(n), signD = (d - a).dot(n);
  return signD == 0.0 || signOrigin * signD < 0.0;
}

/// Closest point of the tetrahedron to the origin (Ericson §5.1.6); false when it contains the
/// origin (the cores intersect).
bool closestOnTetrahedron(Simplex& s, Vector3& v) {
  const Vector3 A = s.vertex(0).w, B = s.vertex(1).w, C = s.vertex(2).w, D = s.vertex(3).w;
  const std::array<std::array<int, 4>, 4> faces{
      {{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}, {1, 3, 2, 0}}};
  const std::array<Vector3, 4> w{A, B, C, D};
  double best = std::numeric_limits<double>::infinity();
  Simplex bestSimplex;
  bool outside = false;
  for (const auto& f : faces) {
    if (!originOutsideFace(w[f[0]], w[f[1]], w[f[2]], w[f[3]])) continue;
    outside = true;
    Simplex face = s;
    const Vector3 p = closestOnTriangle(face, f[0], f[1], f[2]);
    if (p.squaredNorm() < best) {
      best = p.squaredNorm();
      bestSimplex = face;
      v = p;
    }
  }
  if (!outside) return false;
  s = bestSimplex;
  return true;
}

bool sweptPointOrSegment(const Shape& s) {
  return s.type == ShapeType::Sphere || s.type == ShapeType::Capsule;
}

/// Cores that are points or segments touching at c: their Minkowski difference is flat (a point,
/// segment or parallelogram) and contains the origin, so the swept shapes' penetration depth is
/// exactly ra + rb, along the normal of that flat set, oriented from B's centre towards A's.
void flatCoresInContact(const Shape& a, const SE3& X_WA, const Shape& b, const SE3& X_WB,
                        const Vector3& c, ShapeDistance& out) {
  const Vector3 centres = X_WA.p - X_WB.p;
  const bool segmentA = a.type == ShapeType::Capsule, segmentB = b.type == ShapeType::Capsule;
  const Vector3 axisA = X_WA.R.col(2), axisB = X_WB.R.col(2);
  Vector3 n = Vector3::Zero();
  if (segmentA && segmentB) n = axisA.cross(axisB);
  if (n.squaredNorm() < 1e-24 && (segmentA || segmentB)) {
    const Vector3& axis = segmentA ? axisA : axisB;
    n = centres - centres.dot(axis) * axis;  // perpendicular to the (common) axis
    if (n.squaredNorm() < 1e-24) n = axis.unitOrthogonal();
  }
  if (!segmentA && !segmentB) n = centres;
  if (n.squaredNorm() < 1e-24) n = Vector3::UnitZ();
  n.normalize();
  if (n.dot(centres) < 0.0) n = -n;
  const double ra = margin(a), rb = margin(b);
  out.distance = -(ra + rb);
  out.normal = n;
  out.pointOnA = c - ra * n;
  out.pointOnB = c + rb * n;
}

}  // namespace

bool hasConvexCore(const Shape& shape) {
  switch (shape.type) {
    case ShapeType::Sphere:
    case ShapeType::Box:
    case ShapeType::Capsule:
    case ShapeType::Cylinder:
    case ShapeType::Cone:
    case ShapeType::ConvexMesh:
      return true;
    default:
      return false;
  }
}

bool convexCoreDistance(const Shape& a, const SE3& X_WA, const Shape& b, const SE3& X_WB,
                        ShapeDistance& out) {
  return cylinderBoxDistance(a, X_WA, b, X_WB, out) ||
         cylinderSphereDistance(a, X_WA, b, X_WB, out) || gjkCoreDistance(a, X_WA, b, X_WB, out);
}

bool gjkCoreDistance(const Shape& a, const SE3& X_WA, const Shape& b, const SE3& X_WB,
                     ShapeDistance& out) {
  constexpr int kMaxIterations = 128;
  constexpr double kContact = 1e-24;  // [m²] cores touching: no direction to report
  VertexPool pool;
  Simplex s;
  s.pool = &pool;
  Vector3 d = X_WA.p - X_WB.p;
  if (d.squaredNorm() == 0.0) d = Vector3::UnitX();
  pool[0] = support(a, X_WA, b, X_WB, -d);
  s.lambda[0] = 1.0;
  s.size = 1;
  Vector3 v = pool[0].w;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const double vv = v.squaredNorm();
    if (vv <= kContact) break;
    const Vertex w = support(a, X_WA, b, X_WB, -v);
    if (vv - v.dot(w.w) <= kGjkRelativeGap * vv) break;
    bool repeated = false;
    for (int i = 0; i < s.size; ++i) repeated = repeated || s.vertex(i).w == w.w;
    if (repeated) break;
    unsigned used = 0;  // s holds at most 3 vertices here: a slot is free
    for (int i = 0; i < s.size; ++i) used |= 1u << s.slot[i];
    const int free = std::countr_one(used);
    pool[free] = w;
    Simplex next = s;
    next.slot[next.size++] = free;
    Vector3 vNext;
    switch (next.size) {
      case 2:
        vNext = closestOnSegment(next, 0, 1);
        break;
      case 3:
        vNext = closestOnTriangle(next, 0, 1, 2);
        break;
      default:
        if (!closestOnTetrahedron(next, vNext)) return false;
    }
    if (vNext.squaredNorm() >= vv) break;  // no progress: rounding, v is as good as it gets
    s = next;
    v = vNext;
  }
  Vector3 pA = Vector3::Zero(), pB = Vector3::Zero();
  for (int i = 0; i < s.size; ++i) {
    pA += s.lambda[i] * s.vertex(i).a;
    pB += s.lambda[i] * s.vertex(i).b;
  }
  const double coreDistance = v.norm();
  if (coreDistance * coreDistance <= kContact) {
    if (!sweptPointOrSegment(a) || !sweptPointOrSegment(b)) return false;  // EPA's case
    flatCoresInContact(a, X_WA, b, X_WB, 0.5 * (pA + pB), out);
    return true;
  }
  const Vector3 n = v / coreDistance;
  const double ra = margin(a), rb = margin(b);
  out.distance = coreDistance - ra - rb;
  out.normal = n;
  out.pointOnA = pA - ra * n;
  out.pointOnB = pB + rb * n;
  return true;
}

}  // namespace cosmos::detail
