// Early-exit collision check: bounding spheres of bodies and geometries against obstacle boxes,
// then the narrow phase of distance.cpp (through fcl_bridge.hpp) on the pairs that remain.
#include "collision/collision_check.hpp"

#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "collision/fcl_bridge.hpp"

namespace cosmos {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Radius of the smallest sphere about the shape frame's origin that contains the shape (every
/// shape but the half-space is centred on its origin; see ShapeType).
double boundingRadius(const Shape& shape) {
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
    case ShapeType::HalfSpace:
      break;
  }
  return kInfinity;
}

/// Half-extents of the shape's box in its own frame (the box bounds the shape); infinite for a
/// half-space.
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
    case ShapeType::HalfSpace:
      break;
  }
  return Vector3::Constant(kInfinity);
}

}  // namespace

struct CollisionCheckData::Impl {
  struct Body {
    int body = 0;
    std::vector<int> geometries;
    Vector3 centre = Vector3::Zero();  ///< bounding-sphere centre in the body frame
    double radius = 0.0;
  };
  struct BodyPair {
    int a = 0, b = 0;        ///< indices into bodies
    int begin = 0, end = 0;  ///< range of selfPairs
  };
  std::vector<Body> bodies;
  std::vector<BodyPair> bodyPairs;
  std::vector<CollisionPair> selfPairs;  ///< sorted by body pair
  std::vector<double> geometryRadius;
  std::vector<Vector3> geometryCentre;  ///< world bounding-sphere centre at the last call
  std::vector<Vector3> bodyCentre;      ///< world, per entry of bodies
  std::vector<Vector3> obstacleHalfExtents;
  std::vector<bool> obstacleHalfSpace;
  std::vector<long> placedAt;  ///< call number at which each geometry's FCL object was placed
  long call = 0;
  bool hasHit = false;  ///< whether CollisionCheckData::hit holds a pair from an earlier call

  std::vector<std::unique_ptr<fcl::CollisionObjectd>> geometryObjects;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> obstacleObjects;
  detail::DistanceRequests requests;
  fcl::DistanceResultd distanceResult;
  fcl::CollisionRequestd collisionRequest{1, false};
  fcl::CollisionResultd collisionResult;
  ShapeDistance distance;
};

CollisionCheckData::CollisionCheckData(const CollisionModel& model)
    : oMg(model.geometries.size()), oMo(model.obstacles.size()), impl(std::make_unique<Impl>()) {
  Impl& I = *impl;
  const int ngeom = static_cast<int>(model.geometries.size());
  I.geometryRadius.resize(ngeom);
  I.geometryCentre.resize(ngeom);
  I.placedAt.assign(ngeom, -1);
  std::vector<int> entryOfBody;
  for (int g = 0; g < ngeom; ++g) {
    const LinkGeometry& geometry = model.geometries[g];
    I.geometryRadius[g] = boundingRadius(geometry.shape);
    if (geometry.body >= static_cast<int>(entryOfBody.size()))
      entryOfBody.resize(geometry.body + 1, -1);
    if (entryOfBody[geometry.body] < 0) {
      entryOfBody[geometry.body] = static_cast<int>(I.bodies.size());
      I.bodies.push_back({geometry.body, {}, Vector3::Zero(), 0.0});
    }
    I.bodies[entryOfBody[geometry.body]].geometries.push_back(g);
    I.geometryObjects.push_back(std::make_unique<fcl::CollisionObjectd>(
        detail::makeFclGeometry(geometry.shape), detail::toFcl(geometry.placement)));
  }
  // A body's sphere: centred on the mean of its geometry centres, radius reaching every
  // geometry's sphere.
  for (Impl::Body& body : I.bodies) {
    for (int g : body.geometries) body.centre += model.geometries[g].placement.p;
    body.centre /= static_cast<double>(body.geometries.size());
    for (int g : body.geometries)
      body.radius = std::max(body.radius, (model.geometries[g].placement.p - body.centre).norm() +
                                              I.geometryRadius[g]);
  }
  I.bodyCentre.resize(I.bodies.size());

  I.selfPairs = model.selfPairs;
  auto bodyPairKey = [&](const CollisionPair& p) {
    return std::pair(entryOfBody[model.geometries[p.geometry].body],
                     entryOfBody[model.geometries[p.other].body]);
  };
  std::stable_sort(I.selfPairs.begin(), I.selfPairs.end(),
                   [&](const CollisionPair& x, const CollisionPair& y) {
                     return bodyPairKey(x) < bodyPairKey(y);
                   });
  for (int k = 0; k < static_cast<int>(I.selfPairs.size()); ++k) {
    const auto [a, b] = bodyPairKey(I.selfPairs[k]);
    if (I.bodyPairs.empty() || I.bodyPairs.back().a != a || I.bodyPairs.back().b != b)
      I.bodyPairs.push_back({a, b, k, k});
    I.bodyPairs.back().end = k + 1;
  }

  for (const Obstacle& o : model.obstacles) {
    I.obstacleHalfExtents.push_back(boundingHalfExtents(o.shape));
    I.obstacleHalfSpace.push_back(o.shape.type == ShapeType::HalfSpace);
    oMo[I.obstacleObjects.size()] = o.pose;
    auto object = std::make_unique<fcl::CollisionObjectd>(detail::makeFclGeometry(o.shape),
                                                          detail::toFcl(o.pose));
    object->computeAABB();
    I.obstacleObjects.push_back(std::move(object));
  }
}

CollisionCheckData::~CollisionCheckData() = default;
CollisionCheckData::CollisionCheckData(CollisionCheckData&&) noexcept = default;
CollisionCheckData& CollisionCheckData::operator=(CollisionCheckData&&) noexcept = default;

namespace {

/// Whether a sphere (world centre c, radius r) may come closer than `margin` to obstacle o.
bool sphereNearObstacle(const CollisionCheckData& data, int o, const Vector3& c, double r,
                        double margin) {
  const CollisionCheckData::Impl& I = *data.impl;
  const SE3& X = data.oMo[o];
  const Vector3 local = X.actInvPoint(c);
  if (I.obstacleHalfSpace[o]) return local.z() <= r + margin;
  const Vector3 outside = (local.cwiseAbs() - I.obstacleHalfExtents[o]).cwiseMax(0.0);
  const double reach = r + margin;
  return outside.squaredNorm() <= reach * reach;
}

/// Places geometry g's FCL object at its pose of this call (once per call).
void placeGeometry(const CollisionModel& model, CollisionCheckData& data, const Data& robotData,
                   int g) {
  CollisionCheckData::Impl& I = *data.impl;
  if (I.placedAt[g] == I.call) return;
  I.placedAt[g] = I.call;
  const LinkGeometry& geometry = model.geometries[g];
  data.oMg[g] = robotData.oMi[geometry.body] * geometry.placement;
  fcl::CollisionObjectd& object = *I.geometryObjects[g];
  object.setTransform(data.oMg[g].R, data.oMg[g].p);
  object.computeAABB();
}

/// Narrow phase of one pair whose FCL objects are placed: closer than margin?
bool pairCloserThan(const CollisionModel& model, CollisionCheckData& data,
                    const CollisionPair& pair, double margin) {
  CollisionCheckData::Impl& I = *data.impl;
  ++data.narrowPhaseCount;
  const fcl::CollisionObjectd& objA = *I.geometryObjects[pair.geometry];
  const fcl::CollisionObjectd& objB =
      pair.self ? *I.geometryObjects[pair.other] : *I.obstacleObjects[pair.other];
  if (margin == 0.0) {
    I.collisionResult.clear();
    fcl::collide(&objA, &objB, I.collisionRequest, I.collisionResult);
    return I.collisionResult.isCollision();
  }
  const Shape& shapeB =
      pair.self ? model.geometries[pair.other].shape : model.obstacles[pair.other].shape;
  const SE3& X_WB = pair.self ? data.oMg[pair.other] : data.oMo[pair.other];
  detail::shapeDistance(model.geometries[pair.geometry].shape, data.oMg[pair.geometry], objA,
                        shapeB, X_WB, objB, I.requests, I.distanceResult, I.distance);
  return I.distance.distance < margin;
}

bool hit(CollisionCheckData& data, const CollisionPair& pair) {
  data.hit = pair;
  data.impl->hasHit = true;
  return true;
}

/// Whether the bounding spheres of a pair's two shapes come closer than margin.
bool boundsNear(const CollisionCheckData& data, const CollisionPair& pair, double margin) {
  const CollisionCheckData::Impl& I = *data.impl;
  if (!pair.self)
    return sphereNearObstacle(data, pair.other, I.geometryCentre[pair.geometry],
                              I.geometryRadius[pair.geometry], margin);
  const double r = I.geometryRadius[pair.geometry] + I.geometryRadius[pair.other] + margin;
  return (I.geometryCentre[pair.geometry] - I.geometryCentre[pair.other]).squaredNorm() <= r * r;
}

}  // namespace

bool inCollision(const CollisionModel& model, CollisionCheckData& data, const Data& robotData,
                 double margin, double time) {
  CollisionCheckData::Impl& I = *data.impl;
  ++I.call;
  data.narrowPhaseCount = 0;
  for (std::size_t o = 0; o < model.obstacles.size(); ++o) {
    const Obstacle& obstacle = model.obstacles[o];
    if (!obstacle.motion.moving()) continue;
    data.oMo[o] = obstaclePoseAt(obstacle.pose, obstacle.motion, time);
    fcl::CollisionObjectd& object = *I.obstacleObjects[o];
    object.setTransform(data.oMo[o].R, data.oMo[o].p);
    object.computeAABB();
  }
  for (std::size_t b = 0; b < I.bodies.size(); ++b) {
    const CollisionCheckData::Impl::Body& body = I.bodies[b];
    const SE3& X = robotData.oMi[body.body];
    I.bodyCentre[b] = X.actPoint(body.centre);
    for (int g : body.geometries) I.geometryCentre[g] = X.actPoint(model.geometries[g].placement.p);
  }

  // The pair that collided at an earlier call first.
  if (I.hasHit && boundsNear(data, data.hit, margin)) {
    placeGeometry(model, data, robotData, data.hit.geometry);
    if (data.hit.self) placeGeometry(model, data, robotData, data.hit.other);
    if (pairCloserThan(model, data, data.hit, margin)) return true;
  }

  const int nobs = static_cast<int>(model.obstacles.size());

  for (std::size_t b = 0; b < I.bodies.size(); ++b) {
    const CollisionCheckData::Impl::Body& body = I.bodies[b];
    for (int o = 0; o < nobs; ++o) {
      if (!sphereNearObstacle(data, o, I.bodyCentre[b], body.radius, margin)) continue;
      for (int g : body.geometries) {
        if (!sphereNearObstacle(data, o, I.geometryCentre[g], I.geometryRadius[g], margin))
          continue;
        placeGeometry(model, data, robotData, g);
        const CollisionPair pair{g, o, false};
        if (pairCloserThan(model, data, pair, margin)) return hit(data, pair);
      }
    }
  }

  for (const CollisionCheckData::Impl::BodyPair& bp : I.bodyPairs) {
    const double reach = I.bodies[bp.a].radius + I.bodies[bp.b].radius + margin;
    if ((I.bodyCentre[bp.a] - I.bodyCentre[bp.b]).squaredNorm() > reach * reach) continue;
    for (int k = bp.begin; k < bp.end; ++k) {
      const CollisionPair& pair = I.selfPairs[k];
      if (!boundsNear(data, pair, margin)) continue;
      placeGeometry(model, data, robotData, pair.geometry);
      placeGeometry(model, data, robotData, pair.other);
      if (pairCloserThan(model, data, pair, margin)) return hit(data, pair);
    }
  }
  return false;
}

}  // namespace cosmos
