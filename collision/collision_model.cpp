// Building the collision world from a URDF and the per-tick proximity query (broad phase: AABBs
// inflated by ρ0; narrow phase: collision/distance.cpp).
#include "collision/collision_model.hpp"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <set>
#include <sstream>

#include "collision/fcl_bridge.hpp"
#include "collision/occupancy_map.hpp"
#include "core/error.hpp"

namespace cosmos {

int CollisionModel::addObstacle(std::string name, const Shape& shape, const SE3& pose,
                                const ObstacleMotion& motion) {
  const std::string element = "obstacle '" + name + "'";
  checkShape(shape, element);
  checkPose(pose, element);
  checkMotion(motion, element);
  obstacles.push_back({std::move(name), shape, pose, motion});
  return static_cast<int>(obstacles.size()) - 1;
}

std::vector<CollisionPair> CollisionModel::allPairs() const {
  std::vector<CollisionPair> pairs;
  pairs.reserve(geometries.size() * obstacles.size() + selfPairs.size());
  for (int g = 0; g < static_cast<int>(geometries.size()); ++g)
    for (int o = 0; o < static_cast<int>(obstacles.size()); ++o) pairs.push_back({g, o, false});
  pairs.insert(pairs.end(), selfPairs.begin(), selfPairs.end());
  return pairs;
}

namespace {

SE3 toSE3(const urdf::Pose& pose) {
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return {q.normalized().toRotationMatrix(),
          Vector3(pose.position.x, pose.position.y, pose.position.z)};
}

Shape toShape(const urdf::Geometry& geometry, const std::string& element, const std::string& file) {
  switch (geometry.type) {
    case urdf::Geometry::SPHERE:
      return Shape::sphere(static_cast<const urdf::Sphere&>(geometry).radius);
    case urdf::Geometry::BOX: {
      const urdf::Vector3& dim = static_cast<const urdf::Box&>(geometry).dim;
      return Shape::box(0.5 * dim.x, 0.5 * dim.y, 0.5 * dim.z);
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(geometry);
      return Shape::cylinder(c.radius, c.length);
    }
    case urdf::Geometry::MESH:
      throw LoadError(file, 0, element, "meshes not supported yet",
                      "approximate the mesh by boxes, spheres and cylinders for now");
  }
  throw LoadError(file, 0, element, "unknown collision geometry type");
}

bool adjacent(const Model& model, int a, int b) {
  return model.parent[a] == b || model.parent[b] == a;
}

}  // namespace

CollisionModel loadCollisionModel(const Model& model, const std::string& urdfPath,
                                  const CollisionOptions& options) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(urdfPath);
  if (!urdf)
    throw LoadError(urdfPath, 0, "robot", "cannot parse the URDF file",
                    "load it with loadUrdf first to see the problem");
  CollisionModel collision;
  for (const auto& [linkName, link] : urdf->links_) {
    if (!link || link->collision_array.empty()) continue;
    const int frame = model.frameIndex(linkName);
    if (frame < 0)
      throw LoadError(urdfPath, 0, "link '" + linkName + "'", "the robot model has no frame for it",
                      "load the model and the collision model from the same URDF");
    const Frame& f = model.frames[frame];
    int k = 0;
    for (const auto& c : link->collision_array) {
      std::string name = c->name.empty() ? linkName + "_collision_" + std::to_string(k) : c->name;
      ++k;
      const std::string element = "link '" + linkName + "' collision '" + name + "'";
      if (!c->geometry) throw LoadError(urdfPath, 0, element, "collision without geometry");
      const Shape shape = toShape(*c->geometry, element, urdfPath);
      checkShape(shape, element, urdfPath);
      const SE3 placement = f.placement * toSE3(c->origin);
      checkPose(placement, element, urdfPath);
      collision.geometries.push_back({std::move(name), linkName, f.body, placement, shape});
    }
  }

  std::set<std::pair<std::string, std::string>> disabled;
  for (const auto& [a, b] : options.disabledLinkPairs) {
    for (const std::string& link : {a, b})
      if (model.frameIndex(link) < 0)
        throw LoadError(urdfPath, 0, "disabled pair '" + a + "'-'" + b + "'",
                        "no link named '" + link + "'");
    disabled.insert({a, b});
    disabled.insert({b, a});
  }
  const int n = static_cast<int>(collision.geometries.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const LinkGeometry& gi = collision.geometries[i];
      const LinkGeometry& gj = collision.geometries[j];
      if (gi.body == gj.body || adjacent(model, gi.body, gj.body)) continue;
      if (disabled.count({gi.link, gj.link}) != 0) continue;
      collision.selfPairs.push_back({i, j, true});
    }
  }
  return collision;
}

struct CollisionData::Impl {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> geometryObjects;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> obstacleObjects;
  detail::DistanceRequests requests;
  fcl::DistanceResultd result;
  ShapeDistance distance;
  OccupancyQuery occupancy;
};

CollisionData::CollisionData(const CollisionModel& model)
    : pairs(model.allPairs()),
      oMg(model.geometries.size()),
      oMo(model.obstacles.size()),
      proximities(pairs.size()),
      impl(std::make_unique<Impl>()) {
  for (const LinkGeometry& g : model.geometries)
    impl->geometryObjects.push_back(std::make_unique<fcl::CollisionObjectd>(
        detail::makeFclGeometry(g.shape), detail::toFcl(g.placement)));
  for (const Obstacle& o : model.obstacles) {
    oMo[impl->obstacleObjects.size()] = o.pose;
    auto object = std::make_unique<fcl::CollisionObjectd>(detail::makeFclGeometry(o.shape),
                                                          detail::toFcl(o.pose));
    object->computeAABB();
    impl->obstacleObjects.push_back(std::move(object));
  }
}

CollisionData::~CollisionData() = default;
CollisionData::CollisionData(CollisionData&&) noexcept = default;
CollisionData& CollisionData::operator=(CollisionData&&) noexcept = default;

namespace {

/// Whether two boxes overlap once one is inflated by ρ0 on every side.
bool overlapInflated(const fcl::AABBd& a, const fcl::AABBd& b, double rho0) {
  return (a.min_.array() - rho0 <= b.max_.array()).all() &&
         (b.min_.array() - rho0 <= a.max_.array()).all();
}

}  // namespace

void computeProximity(const CollisionModel& model, CollisionData& data, const Data& robotData,
                      double rho0, double time) {
  CollisionData::Impl& impl = *data.impl;
  for (std::size_t o = 0; o < model.obstacles.size(); ++o) {
    const Obstacle& obstacle = model.obstacles[o];
    if (!obstacle.motion.moving()) continue;
    data.oMo[o] = obstaclePoseAt(obstacle.pose, obstacle.motion, time);
    fcl::CollisionObjectd& object = *impl.obstacleObjects[o];
    object.setTransform(data.oMo[o].R, data.oMo[o].p);
    object.computeAABB();
  }
  const int ngeom = static_cast<int>(model.geometries.size());
  for (int g = 0; g < ngeom; ++g) {
    const LinkGeometry& geometry = model.geometries[g];
    data.oMg[g] = robotData.oMi[geometry.body] * geometry.placement;
    fcl::CollisionObjectd& object = *impl.geometryObjects[g];
    object.setTransform(data.oMg[g].R, data.oMg[g].p);
    object.computeAABB();
  }

  data.count = 0;
  data.narrowPhaseCount = 0;
  for (const CollisionPair& pair : data.pairs) {
    const LinkGeometry& geometry = model.geometries[pair.geometry];
    const fcl::CollisionObjectd& objA = *impl.geometryObjects[pair.geometry];
    const fcl::CollisionObjectd& objB =
        pair.self ? *impl.geometryObjects[pair.other] : *impl.obstacleObjects[pair.other];
    if (!overlapInflated(objA.getAABB(), objB.getAABB(), rho0)) continue;
    ++data.narrowPhaseCount;
    const Shape& shapeB =
        pair.self ? model.geometries[pair.other].shape : model.obstacles[pair.other].shape;
    const SE3& X_WB = pair.self ? data.oMg[pair.other] : data.oMo[pair.other];
    if (shapeB.type == ShapeType::OccupancyMap) {
      if (!occupancyDistance(*shapeB.map, X_WB, geometry.shape, data.oMg[pair.geometry], rho0,
                             impl.occupancy, impl.distance))
        continue;
    } else {
      detail::shapeDistance(geometry.shape, data.oMg[pair.geometry], objA, shapeB, X_WB, objB,
                            impl.requests, impl.result, impl.distance);
    }
    if (impl.distance.distance >= rho0) continue;
    Proximity& p = data.proximities[data.count++];
    p.geometry = pair.geometry;
    p.body = geometry.body;
    p.obstacle = pair.self ? -1 : pair.other;
    p.otherGeometry = pair.self ? pair.other : -1;
    p.pointOnLink = impl.distance.pointOnA;
    p.pointOnOther = impl.distance.pointOnB;
    p.distance = impl.distance.distance;
    p.normal = impl.distance.normal;
    p.otherVelocity =
        pair.self ? Vector3::Zero() : obstacleVelocityAt(model.obstacles[pair.other].motion, time);
  }
}

}  // namespace cosmos
