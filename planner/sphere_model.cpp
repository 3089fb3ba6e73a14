// The sphere cover of the link geometry and its three-valued check (sphere_model.hpp).
#include "planner/sphere_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "collision/collision_check.hpp"
#include "collision/distance.hpp"

namespace cosmos {

namespace {

constexpr double kNoInnerBall = -std::numeric_limits<double>::infinity();
constexpr int kMaxDepth = 16;  // octree levels: cells of 1/65536 of the shape's size at most

// Branch-free by value (std::max and std::min return references, which keep the loops below
// from being vectorised).
inline double larger(double a, double b) { return a > b ? a : b; }
inline double smaller(double a, double b) { return a < b ? a : b; }
inline double magnitude(double a) { return a < 0.0 ? -a : a; }

/// Signed distance from the point p (shape frame) to a primitive of type T and size s: negative
/// inside, exact (Euclidean) for every type here.
template <ShapeType T>
inline double pointDistance(const Vector3& s, double px, double py, double pz) {
  if constexpr (T == ShapeType::Sphere) {
    return std::sqrt(px * px + py * py + pz * pz) - s.x();
  } else if constexpr (T == ShapeType::Box) {
    const double qx = magnitude(px) - s.x(), qy = magnitude(py) - s.y(), qz = magnitude(pz) - s.z();
    const double ox = larger(qx, 0.0), oy = larger(qy, 0.0), oz = larger(qz, 0.0);
    return std::sqrt(ox * ox + oy * oy + oz * oz) + smaller(larger(qx, larger(qy, qz)), 0.0);
  } else if constexpr (T == ShapeType::Cylinder) {
    const double qr = std::sqrt(px * px + py * py) - s.x(), qz = magnitude(pz) - 0.5 * s.z();
    const double or_ = larger(qr, 0.0), oz = larger(qz, 0.0);
    return std::sqrt(or_ * or_ + oz * oz) + smaller(larger(qr, qz), 0.0);
  } else if constexpr (T == ShapeType::Capsule) {
    const double h = 0.5 * s.z(), dz = pz - smaller(larger(pz, -h), h);
    return std::sqrt(px * px + py * py + dz * dz) - s.x();
  } else {
    static_assert(T == ShapeType::HalfSpace);
    return pz;  // the solid z ≤ 0
  }
}

double signedDistance(const Shape& shape, const Vector3& p) {
  switch (shape.type) {
    case ShapeType::Sphere:
      return pointDistance<ShapeType::Sphere>(shape.size, p.x(), p.y(), p.z());
    case ShapeType::Box:
      return pointDistance<ShapeType::Box>(shape.size, p.x(), p.y(), p.z());
    case ShapeType::Cylinder:
      return pointDistance<ShapeType::Cylinder>(shape.size, p.x(), p.y(), p.z());
    case ShapeType::Capsule:
      return pointDistance<ShapeType::Capsule>(shape.size, p.x(), p.y(), p.z());
    default: {
      // Cones and meshes: the narrow phase's signed distance of a 1 µm ball (at load only).
      constexpr double kProbe = 1e-6;  // [m]
      const SE3 at{Matrix3::Identity(), p};
      return computeShapeDistance(Shape::sphere(kProbe), at, shape, SE3{}).distance + kProbe;
    }
  }
}

/// Half-extents of the shape's bounding box about its frame's origin (a mesh's about its box's
/// centre, returned in `centre`).
Vector3 boundingBox(const Shape& shape, Vector3& centre) {
  centre.setZero();
  const Vector3& s = shape.size;
  switch (shape.type) {
    case ShapeType::Box:
      return s;
    case ShapeType::Cylinder:
    case ShapeType::Cone:
      return {s.x(), s.x(), 0.5 * s.z()};
    default: {
      Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
      for (const Vector3& v : shape.triangleMesh->vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      centre = 0.5 * (lo + hi);
      return 0.5 * (hi - lo);
    }
  }
}

/// The octree of the file comment over the cell (c, a): a the half-extents.
void coverCell(const Shape& shape, const Vector3& c, const Vector3& a, double delta, int depth,
               std::vector<CoverSphere>& out) {
  const double rho = a.norm(), phi = signedDistance(shape, c);
  if (phi > rho) return;  // no point of the shape in the cell
  if (rho + phi <= delta || depth == kMaxDepth) {
    // A general mesh is a surface: its sign says nothing about a ball inside it.
    const bool inside = phi <= 0.0 && shape.type != ShapeType::Mesh;
    out.push_back({c, rho, inside ? std::min(-phi, rho) : kNoInnerBall, std::max(0.0, rho + phi)});
    return;
  }
  // Halve the sides longer than half the longest: cells stay close to cubes.
  const double longest = a.maxCoeff();
  Vector3 half = a;
  int split[3], n = 0;
  for (int k = 0; k < 3; ++k)
    if (a[k] >= 0.5 * longest) {
      half[k] = 0.5 * a[k];
      split[n++] = k;
    }
  for (int m = 0; m < (1 << n); ++m) {
    Vector3 child = c;
    for (int j = 0; j < n; ++j) child[split[j]] += ((m >> j) & 1 ? 1.0 : -1.0) * half[split[j]];
    coverCell(shape, child, half, delta, depth + 1, out);
  }
}

inline void localPoint(const SE3& X, double x, double y, double z, double& px, double& py,
                       double& pz) {
  const Matrix3& R = X.R;  // p = Rᵀ (c − t)
  const double dx = x - X.p.x(), dy = y - X.p.y(), dz = z - X.p.z();
  px = R(0, 0) * dx + R(1, 0) * dy + R(2, 0) * dz;
  py = R(0, 1) * dx + R(1, 1) * dy + R(2, 1) * dz;
  pz = R(0, 2) * dx + R(1, 2) * dy + R(2, 2) * dz;
}

/// Places the centres of group k's geometries and spheres in the world: c_W = R_WB c_B + p_WB
/// (forward kinematics of the centres only).
void placeGroup(const SphereModel& m, SphereCheckData& d, const Data& robot, int k) {
  d.placed[k] = 1;
  const SE3& X = robot.oMi[m.groupBody[k]];
  const Matrix3& R = X.R;
  const Vector3& t = X.p;
  const double *bx = m.x.data(), *by = m.y.data(), *bz = m.z.data();
  double *x = d.x.data(), *y = d.y.data(), *z = d.z.data();
#pragma omp simd
  for (int i = m.groupSphereBegin[k]; i < m.groupSphereBegin[k + 1]; ++i) {
    x[i] = R(0, 0) * bx[i] + R(0, 1) * by[i] + R(0, 2) * bz[i] + t.x();
    y[i] = R(1, 0) * bx[i] + R(1, 1) * by[i] + R(1, 2) * bz[i] + t.y();
    z[i] = R(2, 0) * bx[i] + R(2, 1) * by[i] + R(2, 2) * bz[i] + t.z();
  }
  for (int j = m.groupBegin[k]; j < m.groupBegin[k + 1]; ++j) {
    const int g = m.groupGeometry[j];
    const Vector3 b = X.actPoint(Vector3(m.boundX[g], m.boundY[g], m.boundZ[g]));
    d.boundX[g] = b.x();
    d.boundY[g] = b.y();
    d.boundZ[g] = b.z();
  }
}

/// Group k's verdict against obstacle o of type T: 2 a certified collision, 1 some ball in the
/// unknown band, 0 free.
template <ShapeType T>
int checkObstacle(const SphereModel& m, SphereCheckData& d, const Data& robot, int o, int k,
                  double margin) {
  const SE3& X = d.oMo[o];
  const Vector3& s = m.obstacleSize[o];
  double px, py, pz;  // the group's ball against the obstacle itself, then its spheres
  localPoint(X, d.groupX[k], d.groupY[k], d.groupZ[k], px, py, pz);
  if (pointDistance<T>(s, px, py, pz) >= m.groupRadius[k] + margin) return 0;
  if (!d.placed[k]) placeGroup(m, d, robot, k);
  int hit = 0, near = 0;
  const double *x = d.x.data(), *y = d.y.data(), *z = d.z.data();
  const double *outer = m.outer.data(), *inner = m.inner.data();
#pragma omp simd reduction(| : hit, near)
  for (int i = m.groupSphereBegin[k]; i < m.groupSphereBegin[k + 1]; ++i) {
    double qx, qy, qz;
    localPoint(X, x[i], y[i], z[i], qx, qy, qz);
    const double dist = larger(pointDistance<T>(s, qx, qy, qz), 0.0);
    hit |= static_cast<int>(dist < inner[i] + margin);
    near |= static_cast<int>(dist < outer[i] + margin);
  }
  return (hit & m.obstacleExact[o]) ? 2 : near;
}

/// Group k against obstacle o, by the obstacle's type (checkObstacle's verdict).
int obstacleVerdict(const SphereModel& m, SphereCheckData& d, const Data& robot, int o, int k,
                    double margin) {
  switch (m.obstacleType[o]) {
    case ShapeType::Box:
      return checkObstacle<ShapeType::Box>(m, d, robot, o, k, margin);
    case ShapeType::Cylinder:
      return checkObstacle<ShapeType::Cylinder>(m, d, robot, o, k, margin);
    case ShapeType::Capsule:
      return checkObstacle<ShapeType::Capsule>(m, d, robot, o, k, margin);
    case ShapeType::HalfSpace:
      return checkObstacle<ShapeType::HalfSpace>(m, d, robot, o, k, margin);
    default:
      return checkObstacle<ShapeType::Sphere>(m, d, robot, o, k, margin);
  }
}

/// The self pairs of group pair p: balls about centres i, j are |c_i − c_j| − r_i − r_j apart
/// (2 a certified collision, 1 some pair of balls in the unknown band, 0 free).
int selfVerdict(const SphereModel& m, SphereCheckData& d, const Data& robot, int p, double margin) {
  const auto [ka, kb] = m.selfGroups[p];
  const double gx = d.groupX[ka] - d.groupX[kb], gy = d.groupY[ka] - d.groupY[kb],
               gz = d.groupZ[ka] - d.groupZ[kb];
  const double groupReach = m.groupRadius[ka] + m.groupRadius[kb] + margin;
  if (gx * gx + gy * gy + gz * gz >= groupReach * groupReach) return 0;
  if (!d.placed[ka]) placeGroup(m, d, robot, ka);
  if (!d.placed[kb]) placeGroup(m, d, robot, kb);
  int unknown = 0;
  for (int j = m.selfBegin[p]; j < m.selfBegin[p + 1]; ++j) {
    // Not a structured binding: clang 14 cannot capture one in the simd loop's outlined body.
    const int g = m.selfPairs[j].first, h = m.selfPairs[j].second;
    const double bx = d.boundX[g] - d.boundX[h], by = d.boundY[g] - d.boundY[h],
                 bz = d.boundZ[g] - d.boundZ[h];
    const double reach = m.boundRadius[g] + m.boundRadius[h] + margin;
    if (bx * bx + by * by + bz * bz >= reach * reach) continue;
    int hit = 0, near = 0;
    for (int i = m.geometryBegin[g]; i < m.geometryEnd[g]; ++i) {
      const double xi = d.x[i], yi = d.y[i], zi = d.z[i];
      const double Ri = m.outer[i] + margin, ri = m.inner[i] + margin;
      const double *x = d.x.data(), *y = d.y.data(), *z = d.z.data();
      const double *outer = m.outer.data(), *inner = m.inner.data();
#pragma omp simd reduction(| : hit, near)
      for (int l = m.geometryBegin[h]; l < m.geometryEnd[h]; ++l) {
        const double dx = x[l] - xi, dy = y[l] - yi, dz = z[l] - zi;
        const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
        hit |= static_cast<int>(dist < ri + inner[l]);
        near |= static_cast<int>(dist < Ri + outer[l]);
      }
    }
    if (hit) return 2;
    unknown |= near;
  }
  return unknown;
}

/// Half-extents of a box about the shape frame's origin that contains the shape (infinite for a
/// half-space or a map).
Vector3 halfExtents(const Shape& shape) {
  const Vector3& s = shape.size;
  switch (shape.type) {
    case ShapeType::Box:
      return s;
    case ShapeType::Sphere:
      return Vector3::Constant(s.x());
    case ShapeType::Cylinder:
    case ShapeType::Cone:
      return {s.x(), s.x(), 0.5 * s.z()};
    case ShapeType::Capsule:
      return {s.x(), s.x(), 0.5 * s.z() + s.x()};
    default:
      return Vector3::Constant(shapeBoundingRadius(shape));
  }
}

}  // namespace

std::vector<CoverSphere> coverShape(const Shape& shape, double maxOvershoot) {
  std::vector<CoverSphere> out;
  const double delta = maxOvershoot;
  const Vector3& s = shape.size;
  switch (shape.type) {
    case ShapeType::Sphere:
      out.push_back({Vector3::Zero(), s.x(), s.x(), 0.0});
      break;
    case ShapeType::Capsule: {
      const double r = s.x(), L = s.z();
      const double spacing = 2.0 * std::sqrt((r + delta) * (r + delta) - r * r);
      const int n = std::max(1, static_cast<int>(std::ceil(L / spacing)));
      const double R = std::hypot(r, 0.5 * L / n);
      for (int k = 0; k <= n; ++k)
        out.push_back({Vector3(0.0, 0.0, -0.5 * L + L * k / n), R, r, R - r});
      break;
    }
    case ShapeType::HalfSpace:
    case ShapeType::OccupancyMap:
      break;
    default: {
      Vector3 centre;
      const Vector3 a = boundingBox(shape, centre);
      coverCell(shape, centre, a, delta, 0, out);
    }
  }
  return out;
}

SphereModel makeSphereModel(const CollisionModel& collision, double maxOvershoot) {
  SphereModel m;
  m.usable = true;
  const int geometries = static_cast<int>(collision.geometries.size());
  // Groups: the URDF links with geometry (several may share a body: the hand and fingers of a
  // fixed gripper), small enough for their balls to cull; a group's spheres are contiguous.
  std::vector<int> groupOf(geometries);
  std::vector<std::string> groupLink;
  for (int g = 0; g < geometries; ++g) {
    const LinkGeometry& geometry = collision.geometries[g];
    const auto it = std::find(groupLink.begin(), groupLink.end(), geometry.link);
    groupOf[g] = static_cast<int>(it - groupLink.begin());
    if (it == groupLink.end()) {
      groupLink.push_back(geometry.link);
      m.groupBody.push_back(geometry.body);
    }
  }
  m.geometryBegin.resize(geometries);
  m.geometryEnd.resize(geometries);
  m.boundX.resize(geometries);
  m.boundY.resize(geometries);
  m.boundZ.resize(geometries);
  m.boundRadius.resize(geometries);
  for (int k = 0; k < m.groupCount(); ++k) {
    m.groupBegin.push_back(static_cast<int>(m.groupGeometry.size()));
    m.groupSphereBegin.push_back(m.sphereCount());
    for (int g = 0; g < geometries; ++g) {
      if (groupOf[g] != k) continue;
      m.groupGeometry.push_back(g);
      const LinkGeometry& geometry = collision.geometries[g];
      const std::vector<CoverSphere> cover = coverShape(geometry.shape, maxOvershoot);
      if (cover.empty()) m.usable = false;
      m.geometryBegin[g] = m.sphereCount();
      Vector3 mean = Vector3::Zero();
      for (const CoverSphere& c : cover) {
        const Vector3 p = geometry.placement.actPoint(c.centre);
        m.x.push_back(p.x());
        m.y.push_back(p.y());
        m.z.push_back(p.z());
        m.outer.push_back(c.outer);
        m.inner.push_back(c.inner);
        m.overshoot = std::max(m.overshoot, c.overshoot);
        mean += p / static_cast<double>(cover.size());
      }
      m.geometryEnd[g] = m.sphereCount();
      double radius = 0.0;
      for (int i = m.geometryBegin[g]; i < m.geometryEnd[g]; ++i)
        radius = std::max(radius, (Vector3(m.x[i], m.y[i], m.z[i]) - mean).norm() + m.outer[i]);
      m.boundX[g] = mean.x();
      m.boundY[g] = mean.y();
      m.boundZ[g] = mean.z();
      m.boundRadius[g] = radius;
    }
  }
  m.groupBegin.push_back(static_cast<int>(m.groupGeometry.size()));
  m.groupSphereBegin.push_back(m.sphereCount());
  for (int k = 0; k < m.groupCount(); ++k) {
    Vector3 mean = Vector3::Zero();
    for (int j = m.groupBegin[k]; j < m.groupBegin[k + 1]; ++j) {
      const int g = m.groupGeometry[j];
      mean += Vector3(m.boundX[g], m.boundY[g], m.boundZ[g]);
    }
    mean /= static_cast<double>(m.groupBegin[k + 1] - m.groupBegin[k]);
    double radius = 0.0;
    for (int j = m.groupBegin[k]; j < m.groupBegin[k + 1]; ++j) {
      const int g = m.groupGeometry[j];
      radius = std::max(radius, (Vector3(m.boundX[g], m.boundY[g], m.boundZ[g]) - mean).norm() +
                                    m.boundRadius[g]);
    }
    m.groupX.push_back(mean.x());
    m.groupY.push_back(mean.y());
    m.groupZ.push_back(mean.z());
    m.groupRadius.push_back(radius);
  }
  for (int o = 0; o < static_cast<int>(collision.obstacles.size()); ++o) {
    const Shape& shape = collision.obstacles[o].shape;
    // Invariance (CollisionModel::invariantPair) depends on a geometry's body and its joints
    // only: it holds for all of a group's geometries or for none.
    std::vector<char> groups(m.groupCount(), 0);
    for (int g = 0; g < geometries; ++g) groups[groupOf[g]] |= !collision.invariantPair(g, o);
    m.obstacleGroup.push_back(std::move(groups));
    m.obstacleHalfExtents.push_back(halfExtents(shape));
    switch (shape.type) {
      case ShapeType::Sphere:
      case ShapeType::Box:
      case ShapeType::Cylinder:
      case ShapeType::Capsule:
      case ShapeType::HalfSpace:
        m.obstacleType.push_back(shape.type);
        m.obstacleSize.push_back(shape.size);
        m.obstacleExact.push_back(1);
        break;
      default:  // cone, meshes, maps: the bounding ball (infinite for a map: always unknown)
        m.obstacleType.push_back(ShapeType::Sphere);
        m.obstacleSize.push_back({shapeBoundingRadius(shape), 0.0, 0.0});
        m.obstacleExact.push_back(0);
    }
  }
  // Self pairs by group pair (lower group first).
  std::vector<std::pair<std::pair<int, int>, std::pair<int, int>>> self;
  for (const CollisionPair& p : collision.selfPairs) {
    const int a = groupOf[p.geometry], b = groupOf[p.other];
    self.push_back({{std::min(a, b), std::max(a, b)}, {p.geometry, p.other}});
  }
  std::sort(self.begin(), self.end());
  for (std::size_t j = 0; j < self.size(); ++j) {
    if (j == 0 || self[j].first != self[j - 1].first) {
      m.selfGroups.push_back(self[j].first);
      m.selfBegin.push_back(static_cast<int>(j));
    }
    m.selfPairs.push_back(self[j].second);
  }
  m.selfBegin.push_back(static_cast<int>(self.size()));
  return m;
}

SphereCheckData::SphereCheckData(const SphereModel& model, const CollisionModel& collision)
    : x(model.x.size()),
      y(model.x.size()),
      z(model.x.size()),
      boundX(model.boundX.size()),
      boundY(model.boundX.size()),
      boundZ(model.boundX.size()),
      groupX(model.groupCount()),
      groupY(model.groupCount()),
      groupZ(model.groupCount()),
      placed(model.groupCount()),
      groupGap(model.groupCount()),
      oMo(model.obstacleType.size()),
      boxCentre(model.obstacleType.size()),
      boxHalf(model.obstacleType.size()) {
  placeSphereObstacles(model, collision, *this, 0.0);
}

void placeSphereObstacles(const SphereModel& model, const CollisionModel& collision,
                          SphereCheckData& data, double time) {
  for (std::size_t o = 0; o < model.obstacleType.size(); ++o) {
    const Obstacle& obstacle = collision.obstacles[o];
    data.oMo[o] = obstaclePoseAt(obstacle.pose, obstacle.motion, time);
    data.boxCentre[o] = data.oMo[o].p;
    const Vector3& h = model.obstacleHalfExtents[o];
    // |R| h: the world box of the rotated one (infinite stays infinite).
    data.boxHalf[o] = std::isfinite(h.x()) ? Vector3(data.oMo[o].R.cwiseAbs() * h) : h;
  }
  data.time = time;
}

SphereVerdict checkSpheres(const SphereModel& model, SphereCheckData& data, const Data& robotData,
                           double margin, double selfMargin) {
  if (!model.usable || !(margin >= 0.0) || !(selfMargin >= 0.0)) return SphereVerdict::Unknown;
  const int groups = model.groupCount();
  for (int k = 0; k < groups; ++k) {
    const Vector3 c = robotData.oMi[model.groupBody[k]].actPoint(
        Vector3(model.groupX[k], model.groupY[k], model.groupZ[k]));
    data.groupX[k] = c.x();
    data.groupY[k] = c.y();
    data.groupZ[k] = c.z();
    data.placed[k] = 0;
  }
  // The robot's world box: around every group ball, grown by the margin.
  Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int k = 0; k < groups; ++k) {
    const Vector3 c(data.groupX[k], data.groupY[k], data.groupZ[k]);
    lo = lo.cwiseMin(c - Vector3::Constant(model.groupRadius[k] + margin));
    hi = hi.cwiseMax(c + Vector3::Constant(model.groupRadius[k] + margin));
  }
  // The pairs that collided last first: consecutive states of a motion tend to collide there.
  if (data.lastObstacle >= 0 &&
      obstacleVerdict(model, data, robotData, data.lastObstacle, data.lastGroup, margin) == 2)
    return SphereVerdict::Collision;
  if (data.lastSelf >= 0 && selfVerdict(model, data, robotData, data.lastSelf, selfMargin) == 2)
    return SphereVerdict::Collision;
  int unknown = 0;
  const double *gx = data.groupX.data(), *gy = data.groupY.data(), *gz = data.groupZ.data();
  const double* radius = model.groupRadius.data();
  double* gap = data.groupGap.data();
  for (int o = 0; o < static_cast<int>(model.obstacleType.size()); ++o) {
    const double ax = data.boxCentre[o].x(), ay = data.boxCentre[o].y(), az = data.boxCentre[o].z();
    const double hx = data.boxHalf[o].x(), hy = data.boxHalf[o].y(), hz = data.boxHalf[o].z();
    if (ax + hx < lo.x() || ax - hx > hi.x() || ay + hy < lo.y() || ay - hy > hi.y() ||
        az + hz < lo.z() || az - hz > hi.z())
      continue;  // the obstacle's box misses the robot's
    const char* active = model.obstacleGroup[o].data();
    // Each group's ball against the obstacle's world box: apart when the distance from its
    // centre to the box is at least its radius + the margin.
#pragma omp simd
    for (int k = 0; k < groups; ++k) {
      const double dx = larger(magnitude(gx[k] - ax) - hx, 0.0);
      const double dy = larger(magnitude(gy[k] - ay) - hy, 0.0);
      const double dz = larger(magnitude(gz[k] - az) - hz, 0.0);
      const double reach = radius[k] + margin;
      gap[k] = dx * dx + dy * dy + dz * dz - reach * reach;
    }
    for (int k = 0; k < groups; ++k) {
      if (!active[k] || gap[k] >= 0.0) continue;
      const int verdict = obstacleVerdict(model, data, robotData, o, k, margin);
      if (verdict == 2) {
        data.lastObstacle = o;
        data.lastGroup = k;
        return SphereVerdict::Collision;
      }
      unknown |= verdict;
    }
  }
  for (int p = 0; p < static_cast<int>(model.selfGroups.size()); ++p) {
    const int verdict = selfVerdict(model, data, robotData, p, selfMargin);
    if (verdict == 2) {
      data.lastSelf = p;
      return SphereVerdict::Collision;
    }
    unknown |= verdict;
  }
  return unknown ? SphereVerdict::Unknown : SphereVerdict::Free;
}

}  // namespace cosmos
