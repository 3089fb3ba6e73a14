// Building the collision world from a URDF and the per-tick proximity query (broad phase: AABBs
// inflated by ρ0; narrow phase: collision/distance.cpp).
#include "collision/collision_model.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cstdint>
#include <set>
#include <sstream>

#include "collision/fcl_bridge.hpp"
#include "collision/occupancy_map.hpp"
#include "core/error.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"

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

bool CollisionModel::invariantPair(int geometry, int obstacle) const {
  constexpr double kMobility = 1e-12;  // (1 µrad)²: sin² of an axis' angle to ∥ or ⊥ n
  const LinkGeometry& g = geometries[geometry];
  const Obstacle& o = obstacles[obstacle];
  if (o.motion.moving()) return false;
  if (g.body == 0) return true;
  if (o.shape.type != ShapeType::HalfSpace) return false;
  const Vector3 n = o.pose.R.col(2);  // the solid z ≤ 0 of its frame
  return n.dot(g.heightMobility * n) <= kMobility;
}

std::vector<CollisionPair> CollisionModel::allPairs() const {
  std::vector<CollisionPair> pairs;
  pairs.reserve(geometries.size() * obstacles.size() + selfPairs.size());
  for (int g = 0; g < static_cast<int>(geometries.size()); ++g)
    for (int o = 0; o < static_cast<int>(obstacles.size()); ++o)
      if (!invariantPair(g, o)) pairs.push_back({g, o, false});
  pairs.insert(pairs.end(), selfPairs.begin(), selfPairs.end());
  return pairs;
}

namespace {

SE3 toSE3(const urdf::Pose& pose) {
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return {q.normalized().toRotationMatrix(),
          Vector3(pose.position.x, pose.position.y, pose.position.z)};
}

Shape toShape(const urdf::Geometry& geometry, const std::string& element, const std::string& file,
              const CollisionOptions& options) {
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
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(geometry);
      const std::string path = resolveUrdfResource(file, m.filename);
      auto mesh = loadMesh(path, Vector3(m.scale.x, m.scale.y, m.scale.z), element);
      return options.convexMeshes ? Shape::convexMesh(convexHull(*mesh, element, path))
                                  : Shape::mesh(std::move(mesh));
    }
  }
  throw LoadError(file, 0, element, "unknown collision geometry type");
}

/// Whether sphere `s` is centred on the end face of cylinder `c` at z = side·length/2 with the
/// cylinder's radius (to 1e-9 relative).
bool capsuleEnd(const LinkGeometry& c, const LinkGeometry& s, double side) {
  constexpr double kTolerance = 1e-9;
  const double r = c.shape.size.x(), halfLength = 0.5 * c.shape.size.z();
  const Vector3 centre = c.placement.actPoint(Vector3(0.0, 0.0, side * halfLength));
  return s.shape.type == ShapeType::Sphere && std::abs(s.shape.size.x() - r) <= kTolerance * r &&
         (s.placement.p - centre).norm() <= kTolerance * (r + halfLength);
}

/// Replaces, among the geometries [first, end) of one link, every cylinder with spheres of its
/// radius on both end faces by one capsule.
void fuseCapsules(std::vector<LinkGeometry>& geometries, std::size_t first) {
  for (std::size_t c = first; c < geometries.size(); ++c) {
    if (geometries[c].shape.type != ShapeType::Cylinder) continue;
    std::size_t ends[2] = {0, 0};
    bool found[2] = {false, false};
    for (std::size_t s = first; s < geometries.size(); ++s)
      for (int k = 0; k < 2; ++k)
        if (!found[k] && capsuleEnd(geometries[c], geometries[s], k == 0 ? -1.0 : 1.0)) {
          ends[k] = s;
          found[k] = true;
        }
    if (!found[0] || !found[1]) continue;
    geometries[c].shape.type = ShapeType::Capsule;
    const std::size_t hi = std::max(ends[0], ends[1]), lo = std::min(ends[0], ends[1]);
    geometries.erase(geometries.begin() + static_cast<std::ptrdiff_t>(hi));
    geometries.erase(geometries.begin() + static_cast<std::ptrdiff_t>(lo));
    if (lo < c) c -= (hi < c ? 2 : 1);
  }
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
  // heightMobility of each body (LinkGeometry): its parent's plus its own joint's term.
  Data neutral(model);
  forwardKinematics(model, neutral, model.neutralConfiguration());
  std::vector<Matrix3> mobility(model.nbodies, Matrix3::Zero());
  for (int i = 1; i < model.nbodies; ++i) {
    const Vector3 a = neutral.oMi[i].R * model.axis[i];  // world axis
    Matrix3 own = Matrix3::Identity();                   // floating
    if (model.jointType[i] == JointType::Revolute) own -= a * a.transpose();
    if (model.jointType[i] == JointType::Prismatic) own = a * a.transpose();
    mobility[i] = mobility[model.parent[i]] + own;
  }
  CollisionModel collision;
  for (const auto& [linkName, link] : urdf->links_) {
    if (!link || link->collision_array.empty()) continue;
    const int frame = model.frameIndex(linkName);
    if (frame < 0)
      throw LoadError(urdfPath, 0, "link '" + linkName + "'", "the robot model has no frame for it",
                      "load the model and the collision model from the same URDF");
    const Frame& f = model.frames[frame];
    const std::size_t first = collision.geometries.size();
    int k = 0;
    for (const auto& c : link->collision_array) {
      std::string name = c->name.empty() ? linkName + "_collision_" + std::to_string(k) : c->name;
      ++k;
      const std::string element = "link '" + linkName + "' collision '" + name + "'";
      if (!c->geometry) throw LoadError(urdfPath, 0, element, "collision without geometry");
      const Shape shape = toShape(*c->geometry, element, urdfPath, options);
      checkShape(shape, element, urdfPath);
      const SE3 placement = f.placement * toSE3(c->origin);
      checkPose(placement, element, urdfPath);
      collision.geometries.push_back(
          {std::move(name), linkName, f.body, placement, shape, mobility[f.body]});
    }
    if (options.fuseCapsules) fuseCapsules(collision.geometries, first);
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
  if (options.disableTouchingAtNeutral) {
    std::vector<CollisionPair> kept;
    for (const CollisionPair& pair : collision.selfPairs) {
      const LinkGeometry& a = collision.geometries[pair.geometry];
      const LinkGeometry& b = collision.geometries[pair.other];
      const double d = computeShapeDistance(a.shape, neutral.oMi[a.body] * a.placement, b.shape,
                                            neutral.oMi[b.body] * b.placement)
                           .distance;
      (d <= 0.0 ? collision.touchingAtNeutral : kept).push_back(pair);
    }
    collision.selfPairs = std::move(kept);
  }
  return collision;
}

/// The broad phase keeps the fixed bounded obstacles in FCL's dynamic AABB tree and tests the few
/// others (moving ones, half-spaces) one by one. A probe box, resized each query to a link
/// geometry's AABB inflated by ρ0, collects the overlapping tree obstacles into a preallocated
/// list, which is sorted so that the proximities come out in pair order whatever the tree's shape.
/// Pairs whose boxes overlap then meet the bounding-capsule pre-test (beyondRange) before the
/// narrow phase.
struct CollisionData::Impl {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> geometryObjects;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> obstacleObjects;
  fcl::DynamicAABBTreeCollisionManagerd fixedObstacles;
  std::vector<int> listedObstacles;  ///< tested every query: moving, or unbounded (treeCanHold)
  std::shared_ptr<fcl::Boxd> probeBox = std::make_shared<fcl::Boxd>(1.0, 1.0, 1.0);
  fcl::CollisionObjectd probe{probeBox};
  std::vector<int> candidates;  ///< capacity = obstacle count
  std::vector<char> invariant;  ///< CollisionModel::invariantPair, geometry-major
  std::vector<detail::BoundingCapsule> geometryCapsules, obstacleCapsules;  ///< shape frames
  std::vector<detail::BoundingCapsule> placedGeometry, placedObstacles;     ///< world, last call
  detail::DistanceRequests requests;
  fcl::DistanceResultd result;
  fcl::CollisionResultd contacts;  // general meshes in contact
  ShapeDistance distance;
  OccupancyQuery occupancy;
};

namespace {

/// Whether FCL's dynamic AABB tree can hold `box`. Its balancing merges the pair of boxes of least
/// squared diagonal (HierarchyTree::bottomup) and dereferences a null node when no merged size is
/// finite, as with a half-space's box (±DBL_MAX, ±∞ once rotated). Coordinates within ±1e150 m
/// keep every merged squared diagonal finite: 3·(2·10¹⁵⁰)² ≈ 10³⁰¹ < DBL_MAX.
bool treeCanHold(const fcl::AABBd& box) {
  constexpr double kLimit = 1e150;  // [m]
  return (box.min_.array().abs() <= kLimit).all() && (box.max_.array().abs() <= kLimit).all();
}

}  // namespace

CollisionData::CollisionData(const CollisionModel& model)
    : pairs(model.allPairs()),
      oMg(model.geometries.size()),
      oMo(model.obstacles.size()),
      proximities(pairs.size()),
      impl(std::make_unique<Impl>()) {
  for (const LinkGeometry& g : model.geometries) {
    impl->geometryObjects.push_back(std::make_unique<fcl::CollisionObjectd>(
        detail::makeFclGeometry(g.shape), detail::toFcl(g.placement)));
    impl->geometryCapsules.push_back(detail::boundingCapsule(g.shape));
  }
  impl->placedGeometry = impl->geometryCapsules;
  std::vector<fcl::CollisionObjectd*> fixed;  // registered at once: a bulk tree build
  for (std::size_t o = 0; o < model.obstacles.size(); ++o) {
    const Obstacle& obstacle = model.obstacles[o];
    oMo[o] = obstacle.pose;
    impl->obstacleCapsules.push_back(detail::boundingCapsule(obstacle.shape));
    impl->placedObstacles.push_back(detail::placedCapsule(impl->obstacleCapsules[o], oMo[o]));
    auto object = std::make_unique<fcl::CollisionObjectd>(detail::makeFclGeometry(obstacle.shape),
                                                          detail::toFcl(obstacle.pose));
    object->computeAABB();
    object->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(o)));
    if (obstacle.motion.moving() || !treeCanHold(object->getAABB()))
      impl->listedObstacles.push_back(static_cast<int>(o));
    else
      fixed.push_back(object.get());
    impl->obstacleObjects.push_back(std::move(object));
  }
  impl->fixedObstacles.registerObjects(fixed);
  impl->fixedObstacles.setup();
  impl->candidates.reserve(model.obstacles.size());
  for (int g = 0; g < static_cast<int>(model.geometries.size()); ++g)
    for (int o = 0; o < static_cast<int>(model.obstacles.size()); ++o)
      impl->invariant.push_back(model.invariantPair(g, o));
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

/// Whether listed obstacle o may come closer than ρ0 to a link geometry whose world box is `box`.
/// A half-space (z ≤ 0 of its frame X_WO: normal n = R e_z, plane n·x = n·p) when the box
/// inflated by ρ0 reaches the plane: its lowest point along n, n·c − |n|ᵀ(h + ρ0), is at most n·p
/// (c centre, h half-widths). Any other shape when the boxes overlap inflated.
bool listedCandidate(const CollisionModel& model, const CollisionData& data, int o,
                     const fcl::AABBd& box, double rho0) {
  if (model.obstacles[o].shape.type != ShapeType::HalfSpace)
    return overlapInflated(box, data.impl->obstacleObjects[o]->getAABB(), rho0);
  const SE3& X_WO = data.oMo[o];
  const Vector3 n = X_WO.R.col(2);
  const Vector3 h = 0.5 * (box.max_ - box.min_) + Vector3::Constant(rho0);
  return n.dot(box.center() - X_WO.p) - n.cwiseAbs().dot(h) <= 0.0;
}

/// Whether the shapes in the placed bounding capsules A and B are certainly ρ0 or more apart:
/// their distance is at least that of the capsules' segments less both radii. kMargin, far above
/// the rounding of this bound and the narrow phase's tolerance (FCL's GJK: 1e-6 m; our GJK on
/// curved cores: 1e-12 of the distance), makes every pair rejected here one the narrow phase
/// would have found at ρ0 or beyond, so the proximities are unchanged.
bool beyondRange(const detail::BoundingCapsule& A, const detail::BoundingCapsule& B, double rho0) {
  constexpr double kMargin = 1e-5;  // [m]
  if (A.radius < 0.0 || B.radius < 0.0) return false;
  Vector3 onA, onB;
  detail::closestSegmentSegment(A.a, A.b, B.a, B.b, onA, onB);
  const double reach = A.radius + B.radius + rho0 + kMargin;
  return (onA - onB).squaredNorm() >= reach * reach;
}

/// Broad-phase callback: the tree object is a fixed obstacle whose box overlaps the probe.
bool collectCandidate(fcl::CollisionObjectd* obstacle, fcl::CollisionObjectd*, void* candidates) {
  static_cast<std::vector<int>*>(candidates)
      ->push_back(static_cast<int>(reinterpret_cast<std::intptr_t>(obstacle->getUserData())));
  return false;  // keep collecting
}

/// Resizes and places the probe on `box` inflated by ρ0.
void placeProbe(CollisionData::Impl& impl, const fcl::AABBd& box, double rho0) {
  impl.probeBox->side = box.max_ - box.min_ + Vector3::Constant(2.0 * rho0);
  impl.probeBox->computeLocalAABB();
  impl.probe.setTranslation(box.center());
  impl.probe.computeAABB();
}

/// Narrow phase of one pair unless beyondRange; appends a Proximity when closer than ρ0.
void queryPair(const CollisionModel& model, CollisionData& data, const CollisionPair& pair,
               double rho0, double time) {
  CollisionData::Impl& impl = *data.impl;
  if (beyondRange(impl.placedGeometry[pair.geometry],
                  pair.self ? impl.placedGeometry[pair.other] : impl.placedObstacles[pair.other],
                  rho0))
    return;
  const LinkGeometry& geometry = model.geometries[pair.geometry];
  const fcl::CollisionObjectd& objA = *impl.geometryObjects[pair.geometry];
  const fcl::CollisionObjectd& objB =
      pair.self ? *impl.geometryObjects[pair.other] : *impl.obstacleObjects[pair.other];
  ++data.narrowPhaseCount;
  const Shape& shapeB =
      pair.self ? model.geometries[pair.other].shape : model.obstacles[pair.other].shape;
  const SE3& X_WB = pair.self ? data.oMg[pair.other] : data.oMo[pair.other];
  if (shapeB.type == ShapeType::OccupancyMap) {
    if (!occupancyDistance(*shapeB.map, X_WB, geometry.shape, data.oMg[pair.geometry], rho0,
                           impl.occupancy, impl.distance))
      return;
  } else {
    detail::shapeDistance(geometry.shape, data.oMg[pair.geometry], objA, shapeB, X_WB, objB,
                          impl.requests, impl.result, impl.contacts, impl.distance);
  }
  if (impl.distance.distance >= rho0) return;
  Proximity& p = data.proximities[data.count++];
  p.geometry = pair.geometry;
  p.body = geometry.body;
  p.obstacle = pair.self ? -1 : pair.other;
  p.otherGeometry = pair.self ? pair.other : -1;
  p.pointOnLink = impl.distance.pointOnA;
  p.pointOnOther = impl.distance.pointOnB;
  p.distance = impl.distance.distance;
  p.normal = impl.distance.normal;
  if (pair.self) {
    p.otherVelocity.setZero();
  } else {  // a turning obstacle's point r from its origin moves at v + ω × r
    const ObstacleMotion& motion = model.obstacles[pair.other].motion;
    p.otherVelocity = obstacleVelocityAt(motion, time) +
                      obstacleAngularVelocityAt(motion, time).cross(p.pointOnOther - X_WB.p);
  }
}

}  // namespace

void computeProximity(const CollisionModel& model, CollisionData& data, const Data& robotData,
                      double rho0, double time) {
  CollisionData::Impl& impl = *data.impl;
  for (const int o : impl.listedObstacles) {
    const Obstacle& obstacle = model.obstacles[o];
    if (!obstacle.motion.moving()) continue;
    data.oMo[o] = obstaclePoseAt(obstacle.pose, obstacle.motion, time);
    fcl::CollisionObjectd& object = *impl.obstacleObjects[o];
    object.setTransform(data.oMo[o].R, data.oMo[o].p);
    object.computeAABB();
    impl.placedObstacles[o] = detail::placedCapsule(impl.obstacleCapsules[o], data.oMo[o]);
  }
  const int ngeom = static_cast<int>(model.geometries.size());
  for (int g = 0; g < ngeom; ++g) {
    const LinkGeometry& geometry = model.geometries[g];
    data.oMg[g] = robotData.oMi[geometry.body] * geometry.placement;
    fcl::CollisionObjectd& object = *impl.geometryObjects[g];
    object.setTransform(data.oMg[g].R, data.oMg[g].p);
    object.computeAABB();
    impl.placedGeometry[g] = detail::placedCapsule(impl.geometryCapsules[g], data.oMg[g]);
  }

  data.count = 0;
  data.narrowPhaseCount = 0;
  for (int g = 0; g < ngeom; ++g) {
    const fcl::AABBd& box = impl.geometryObjects[g]->getAABB();
    impl.candidates.clear();
    placeProbe(impl, box, rho0);
    impl.fixedObstacles.collide(&impl.probe, &impl.candidates, collectCandidate);
    for (const int o : impl.listedObstacles)
      if (listedCandidate(model, data, o, box, rho0)) impl.candidates.push_back(o);
    std::sort(impl.candidates.begin(), impl.candidates.end());
    const char* invariant = impl.invariant.data() + g * model.obstacles.size();
    for (const int o : impl.candidates)
      if (!invariant[o]) queryPair(model, data, {g, o, false}, rho0, time);
  }
  for (const CollisionPair& pair : model.selfPairs)
    if (overlapInflated(impl.geometryObjects[pair.geometry]->getAABB(),
                        impl.geometryObjects[pair.other]->getAABB(), rho0))
      queryPair(model, data, pair, rho0, time);
}

}  // namespace cosmos
