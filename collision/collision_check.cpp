// Early-exit collision check: bounding spheres of links and parts against obstacle boxes and each
// other, then the narrow phase of distance.cpp (through fcl_bridge.hpp) on the pairs that remain.
//
// Parts: every link geometry is a part (loadCollisionModel has already fused URDF capsules). A
// pair of parts is checked for self-collision when the CollisionModel lists it as a self pair, a
// part against an obstacle unless the pair is invariant (CollisionModel::invariantPair).
#include "collision/collision_check.hpp"

#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "collision/fcl_bridge.hpp"
#include "collision/mesh.hpp"

namespace cosmos {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Half-extents of the box centred on the shape frame's origin that holds a mesh's vertices.
Vector3 meshHalfExtents(const TriangleMesh& mesh) {
  Vector3 h = Vector3::Zero();
  for (const Vector3& v : mesh.vertices) h = h.cwiseMax(v.cwiseAbs());
  return h;
}

}  // namespace

// Every shape but the half-space is centred on its frame's origin (ShapeType).
double shapeBoundingRadius(const Shape& shape) {
  const Vector3& s = shape.size;
  switch (shape.type) {
    case ShapeType::Sphere:
      return s.x();
    case ShapeType::Box:
      return s.norm();
    case ShapeType::Cylinder:
    case ShapeType::Cone:
      return std::hypot(s.x(), 0.5 * s.z());
    case ShapeType::Capsule:
      return s.x() + 0.5 * s.z();
    case ShapeType::Mesh:
    case ShapeType::ConvexMesh:
      return meshHalfExtents(*shape.triangleMesh).norm();
    case ShapeType::HalfSpace:
    case ShapeType::OccupancyMap:
      break;
  }
  return kInfinity;
}

namespace {

/// Half-extents of a box in the shape frame that contains the shape; infinite for a half-space.
Vector3 boundingHalfExtents(const Shape& shape) {
  const Vector3& s = shape.size;
  switch (shape.type) {
    case ShapeType::Sphere:
      return Vector3::Constant(s.x());
    case ShapeType::Box:
      return s;
    case ShapeType::Cylinder:
    case ShapeType::Cone:
      return {s.x(), s.x(), 0.5 * s.z()};
    case ShapeType::Capsule:
      return {s.x(), s.x(), 0.5 * s.z() + s.x()};
    case ShapeType::Mesh:
    case ShapeType::ConvexMesh:
      return meshHalfExtents(*shape.triangleMesh);
    case ShapeType::HalfSpace:
    case ShapeType::OccupancyMap:
      break;
  }
  return Vector3::Constant(kInfinity);
}

}  // namespace

struct CollisionCheckData::Impl {
  /// One FCL object: a link geometry.
  struct Part {
    int geometry = 0;  ///< the geometry reported in `hit`
    int body = 0;
    SE3 placement;  ///< X_body,shape
    Shape shape;
    double radius = 0.0;  ///< bounding sphere about placement.p
  };
  /// The parts of one link, with a bounding sphere.
  struct Group {
    int body = 0;
    std::vector<int> parts;
    Vector3 centre = Vector3::Zero();  ///< body frame
    double radius = 0.0;
  };
  struct GroupPair {
    int a = 0, b = 0;        ///< groups
    int begin = 0, end = 0;  ///< range of partPairs
  };
  std::vector<Part> parts;
  std::vector<Group> groups;  ///< distal bodies first: they collide most often
  std::vector<GroupPair> groupPairs;
  std::vector<std::pair<int, int>> partPairs;  ///< self pairs of parts, by group pair
  std::vector<int> partOfGeometry;

  // Per call.
  std::vector<Vector3> partCentre;   ///< world
  std::vector<Vector3> groupCentre;  ///< world
  std::vector<SE3> partPose;         ///< world, valid when placedAt == call
  std::vector<long> placedAt;
  long call = 0;
  bool hasHit = false;  ///< a pair collided at some earlier call: lastHit
  std::pair<int, int> lastHit{0, 0};
  bool lastHitSelf = false;

  std::vector<Vector3> obstacleHalfExtents;
  std::vector<bool> obstacleHalfSpace;
  std::vector<char> invariant;  ///< CollisionModel::invariantPair per (part, obstacle), part-major
  std::vector<Vector3> obstacleLower, obstacleUpper;  ///< world AABB of the box at the last call
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> partObjects;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> obstacleObjects;
  detail::DistanceRequests requests;
  fcl::DistanceResultd distanceResult;
  fcl::CollisionRequestd collisionRequest{1, false};
  fcl::CollisionResultd collisionResult;
  ShapeDistance distance;
};

namespace {

/// The world AABB of obstacle o's box at pose X: centre X.p, half-widths |R| h (half-space:
/// everything).
void updateObstacleBox(CollisionCheckData::Impl& I, int o, const SE3& X) {
  if (I.obstacleHalfSpace[o]) {
    I.obstacleLower[o].setConstant(-kInfinity);
    I.obstacleUpper[o].setConstant(kInfinity);
    return;
  }
  const Vector3 w = X.R.cwiseAbs() * I.obstacleHalfExtents[o];
  I.obstacleLower[o] = X.p - w;
  I.obstacleUpper[o] = X.p + w;
}

}  // namespace

CollisionCheckData::CollisionCheckData(const CollisionModel& model)
    : oMo(model.obstacles.size()), impl(std::make_unique<Impl>()) {
  Impl& I = *impl;
  const int ngeom = static_cast<int>(model.geometries.size());
  I.partOfGeometry.assign(ngeom, -1);
  for (int g = 0; g < ngeom; ++g) {
    const LinkGeometry& geometry = model.geometries[g];
    I.partOfGeometry[g] = static_cast<int>(I.parts.size());
    I.parts.push_back({g, geometry.body, geometry.placement, geometry.shape,
                       shapeBoundingRadius(geometry.shape)});
  }

  // Groups: the parts of each link, distal bodies first.
  std::map<std::string, int> groupOfLink;
  std::vector<int> groupOfPart(I.parts.size());
  std::vector<int> order(I.parts.size());
  for (std::size_t p = 0; p < order.size(); ++p) order[p] = static_cast<int>(p);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return I.parts[a].body > I.parts[b].body; });
  for (int p : order) {
    const std::string& link = model.geometries[I.parts[p].geometry].link;
    auto [it, inserted] = groupOfLink.emplace(link, static_cast<int>(I.groups.size()));
    if (inserted) I.groups.push_back({I.parts[p].body, {}, Vector3::Zero(), 0.0});
    I.groups[it->second].parts.push_back(p);
    groupOfPart[p] = it->second;
  }
  // A group's sphere: centred on the mean of its part centres, radius reaching every part's.
  for (Impl::Group& group : I.groups) {
    for (int p : group.parts) group.centre += I.parts[p].placement.p;
    group.centre /= static_cast<double>(group.parts.size());
    for (int p : group.parts)
      group.radius = std::max(group.radius,
                              (I.parts[p].placement.p - group.centre).norm() + I.parts[p].radius);
  }

  // Self pairs of parts, ordered by group pair.
  std::vector<std::pair<int, int>> pairs;
  for (const CollisionPair& s : model.selfPairs) {
    int a = I.partOfGeometry[s.geometry], b = I.partOfGeometry[s.other];
    if (groupOfPart[a] > groupOfPart[b] || (groupOfPart[a] == groupOfPart[b] && a > b))
      std::swap(a, b);
    pairs.emplace_back(a, b);
  }
  auto key = [&](const std::pair<int, int>& p) {
    return std::tuple(groupOfPart[p.first], groupOfPart[p.second], p.first, p.second);
  };
  std::sort(pairs.begin(), pairs.end(),
            [&](const auto& x, const auto& y) { return key(x) < key(y); });
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  I.partPairs = pairs;
  for (int k = 0; k < static_cast<int>(pairs.size()); ++k) {
    const int a = groupOfPart[pairs[k].first], b = groupOfPart[pairs[k].second];
    if (I.groupPairs.empty() || I.groupPairs.back().a != a || I.groupPairs.back().b != b)
      I.groupPairs.push_back({a, b, k, k});
    I.groupPairs.back().end = k + 1;
  }

  I.partCentre.resize(I.parts.size());
  I.partPose.resize(I.parts.size());
  I.placedAt.assign(I.parts.size(), -1);
  I.groupCentre.resize(I.groups.size());
  for (const Impl::Part& part : I.parts)
    I.partObjects.push_back(std::make_unique<fcl::CollisionObjectd>(
        detail::makeFclGeometry(part.shape), detail::toFcl(part.placement)));
  for (const Obstacle& o : model.obstacles) {
    I.obstacleHalfExtents.push_back(boundingHalfExtents(o.shape));
    I.obstacleHalfSpace.push_back(o.shape.type == ShapeType::HalfSpace);
    oMo[I.obstacleObjects.size()] = o.pose;
    I.obstacleLower.emplace_back();
    I.obstacleUpper.emplace_back();
    auto object = std::make_unique<fcl::CollisionObjectd>(detail::makeFclGeometry(o.shape),
                                                          detail::toFcl(o.pose));
    object->computeAABB();
    I.obstacleObjects.push_back(std::move(object));
  }
  for (std::size_t o = 0; o < model.obstacles.size(); ++o)
    updateObstacleBox(I, static_cast<int>(o), oMo[o]);
  for (const Impl::Part& part : I.parts)
    for (int o = 0; o < static_cast<int>(model.obstacles.size()); ++o)
      I.invariant.push_back(model.invariantPair(part.geometry, o));
}

CollisionCheckData::~CollisionCheckData() = default;
CollisionCheckData::CollisionCheckData(CollisionCheckData&&) noexcept = default;
CollisionCheckData& CollisionCheckData::operator=(CollisionCheckData&&) noexcept = default;

namespace {

using Impl = CollisionCheckData::Impl;

/// Whether a sphere (world centre c, radius r) may come closer than `margin` to obstacle o: the
/// distance from c to the obstacle's box, ‖max(|Xᵀc| − h, 0)‖, is at most r + margin.
/// The world AABB test comes first: it is cheaper and rejects most pairs.
inline bool sphereNearObstacle(const CollisionCheckData& data, int o, const Vector3& c, double r,
                               double margin) {
  const Impl& I = *data.impl;
  const double reach = r + margin;
  if ((c.array() + reach < I.obstacleLower[o].array()).any() ||
      (c.array() - reach > I.obstacleUpper[o].array()).any())
    return false;
  const Vector3 local = data.oMo[o].actInvPoint(c);
  if (I.obstacleHalfSpace[o]) return local.z() <= r + margin;
  const Vector3 outside = (local.cwiseAbs() - I.obstacleHalfExtents[o]).cwiseMax(0.0);
  return outside.squaredNorm() <= reach * reach;
}

inline bool spheresNear(const Vector3& a, double ra, const Vector3& b, double rb, double margin) {
  const double reach = ra + rb + margin;
  return (a - b).squaredNorm() <= reach * reach;
}

/// Places part p's FCL object at its pose of this call (once per call).
void placePart(Impl& I, const Data& robotData, int p) {
  if (I.placedAt[p] == I.call) return;
  I.placedAt[p] = I.call;
  const Impl::Part& part = I.parts[p];
  I.partPose[p] = robotData.oMi[part.body] * part.placement;
  fcl::CollisionObjectd& object = *I.partObjects[p];
  object.setTransform(I.partPose[p].R, I.partPose[p].p);
  object.computeAABB();
}

/// Narrow phase of part p against obstacle o (self = false) or part o (self = true): closer
/// than margin? Places the parts first.
bool closerThan(const CollisionModel& model, CollisionCheckData& data, const Data& robotData, int p,
                int o, bool self, double margin) {
  Impl& I = *data.impl;
  placePart(I, robotData, p);
  if (self) placePart(I, robotData, o);
  ++data.narrowPhaseCount;
  const fcl::CollisionObjectd& objA = *I.partObjects[p];
  const fcl::CollisionObjectd& objB = self ? *I.partObjects[o] : *I.obstacleObjects[o];
  bool hit = false;
  if (margin == 0.0) {
    I.collisionResult.clear();
    fcl::collide(&objA, &objB, I.collisionRequest, I.collisionResult);
    hit = I.collisionResult.isCollision();
  } else {
    const Shape& shapeB = self ? I.parts[o].shape : model.obstacles[o].shape;
    const SE3& X_WB = self ? I.partPose[o] : data.oMo[o];
    detail::shapeDistance(I.parts[p].shape, I.partPose[p], objA, shapeB, X_WB, objB, I.requests,
                          I.distanceResult, I.collisionResult, I.distance);
    hit = I.distance.distance < margin;
  }
  if (!hit) return false;
  I.hasHit = true;
  I.lastHit = {p, o};
  I.lastHitSelf = self;
  data.hit = {I.parts[p].geometry, self ? I.parts[o].geometry : o, self};
  return true;
}

}  // namespace

bool inCollision(const CollisionModel& model, CollisionCheckData& data, const Data& robotData,
                 double margin, double time) {
  Impl& I = *data.impl;
  ++I.call;
  data.narrowPhaseCount = 0;
  for (std::size_t o = 0; o < model.obstacles.size(); ++o) {
    const Obstacle& obstacle = model.obstacles[o];
    if (!obstacle.motion.moving()) continue;
    data.oMo[o] = obstaclePoseAt(obstacle.pose, obstacle.motion, time);
    fcl::CollisionObjectd& object = *I.obstacleObjects[o];
    object.setTransform(data.oMo[o].R, data.oMo[o].p);
    object.computeAABB();
    updateObstacleBox(I, static_cast<int>(o), data.oMo[o]);
  }
  for (std::size_t k = 0; k < I.groups.size(); ++k) {
    const Impl::Group& group = I.groups[k];
    const SE3& X = robotData.oMi[group.body];
    I.groupCentre[k] = X.actPoint(group.centre);
    for (int p : group.parts) I.partCentre[p] = X.actPoint(I.parts[p].placement.p);
  }

  // The pair that collided at an earlier call first.
  if (I.hasHit) {
    const auto [p, o] = I.lastHit;
    const bool near = I.lastHitSelf
                          ? spheresNear(I.partCentre[p], I.parts[p].radius, I.partCentre[o],
                                        I.parts[o].radius, margin)
                          : sphereNearObstacle(data, o, I.partCentre[p], I.parts[p].radius, margin);
    if (near && closerThan(model, data, robotData, p, o, I.lastHitSelf, margin)) return true;
  }

  const int nobs = static_cast<int>(model.obstacles.size());
  for (std::size_t k = 0; k < I.groups.size(); ++k) {
    const Impl::Group& group = I.groups[k];
    for (int o = 0; o < nobs; ++o) {
      if (!sphereNearObstacle(data, o, I.groupCentre[k], group.radius, margin)) continue;
      for (int p : group.parts) {
        if (I.invariant[p * nobs + o] ||
            !sphereNearObstacle(data, o, I.partCentre[p], I.parts[p].radius, margin))
          continue;
        if (closerThan(model, data, robotData, p, o, false, margin)) return true;
      }
    }
  }

  for (const Impl::GroupPair& gp : I.groupPairs) {
    if (!spheresNear(I.groupCentre[gp.a], I.groups[gp.a].radius, I.groupCentre[gp.b],
                     I.groups[gp.b].radius, margin))
      continue;
    for (int k = gp.begin; k < gp.end; ++k) {
      const auto [p, q] = I.partPairs[k];
      if (!spheresNear(I.partCentre[p], I.parts[p].radius, I.partCentre[q], I.parts[q].radius,
                       margin))
        continue;
      if (closerThan(model, data, robotData, p, q, true, margin)) return true;
    }
  }
  return false;
}

}  // namespace cosmos
