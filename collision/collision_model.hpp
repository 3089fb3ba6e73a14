// The collision world: robot link geometry from the URDF <collision> elements, attached to the
// bodies of a core Model, and fixed obstacles; and the per-tick proximity query
//
//   computeKinematics → computeProximity(ρ0) → fields
//
// which, for every (link geometry, obstacle) pair and every self-collision pair closer than ρ0,
// writes the closest points, the signed distance and the unit normal into a preallocated array.
//
// CollisionModel is built once and is const afterwards (add obstacles before making a
// CollisionData). CollisionData holds the FCL objects, request and result (one per thread).
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "collision/distance.hpp"
#include "collision/geometry.hpp"
#include "collision/obstacle_motion.hpp"
#include "core/data.hpp"
#include "core/model.hpp"

namespace cosmos {

/// One primitive or mesh rigidly attached to a robot body.
struct LinkGeometry {
  std::string name;  ///< URDF collision name, or LINK_collision_K when unnamed
  std::string link;  ///< URDF link it came from
  int body = 0;      ///< Model body the link is merged into
  SE3 placement;     ///< X_body,shape
  Shape shape;
  /// How the joints between the world and `body` move the geometry along a unit direction n:
  /// when nᵀ·heightMobility·n = 0, no configuration changes n·x of any of its points (its
  /// distance to a fixed half-space of normal n is invariant). The sum over those joints,
  /// world axes a at the neutral configuration, of I − a aᵀ (revolute: zero for a ∥ n), a aᵀ
  /// (prismatic: zero for a ⊥ n) and I (floating); zero on body 0. Since a turn about n keeps n
  /// and a slide ⊥ n keeps every n·x, the joints downstream keep their axes' relation to n for
  /// every q: what holds at the neutral configuration holds everywhere. loadCollisionModel fills
  /// it; the default (identity) claims no invariance.
  Matrix3 heightMobility = Matrix3::Identity();
};

/// An obstacle of the world, fixed or moving.
struct Obstacle {
  std::string name;
  Shape shape;
  SE3 pose;               ///< X_world,shape at t = 0
  ObstacleMotion motion;  ///< pose(t) = obstaclePoseAt(pose, motion, t)
};

/// A pair whose distance is queried. For obstacle pairs `other` is an obstacle index, for self
/// pairs a link-geometry index.
struct CollisionPair {
  int geometry = 0;
  int other = 0;
  bool self = false;
};

struct CollisionOptions {
  /// Merge a cylinder and two spheres of its radius centred on its end faces (the way URDF writes
  /// a capsule) into one capsule: the same solid, one exact and cheaper distance query instead of
  /// three. The capsule keeps the cylinder's name.
  bool fuseCapsules = true;
  /// Link-name pairs never checked for self-collision (order within a pair does not matter).
  std::vector<std::pair<std::string, std::string>> disabledLinkPairs;
  /// Also skip the self pairs already touching or overlapping at the neutral configuration
  /// (Model::neutralConfiguration): geometry that always overlaps by design, such as the links
  /// around a spherical wrist centre, as MoveIt's setup assistant disables "default" collisions.
  bool disableTouchingAtNeutral = true;
  /// Load each URDF <mesh> as the convex hull of its vertices (ShapeType::ConvexMesh: GJK/EPA,
  /// signed, faster) instead of the general triangle mesh (ShapeType::Mesh).
  bool convexMeshes = false;
};

struct CollisionModel {
  std::vector<LinkGeometry> geometries;
  std::vector<Obstacle> obstacles;
  /// Self pairs: geometries of different bodies that are not parent and child and whose links
  /// are not in CollisionOptions::disabledLinkPairs; first geometry index < second.
  std::vector<CollisionPair> selfPairs;
  /// Self pairs left out because they touch at the neutral configuration (reported to users).
  std::vector<CollisionPair> touchingAtNeutral;

  /// Adds an obstacle after validating its shape, pose and motion (LoadError naming it). Returns
  /// its index. Every CollisionData made afterwards sees it.
  int addObstacle(std::string name, const Shape& shape, const SE3& pose,
                  const ObstacleMotion& motion = {});

  /// Whether no configuration changes the distance between link geometry `geometry` and obstacle
  /// `obstacle`: a fixed obstacle and (a) geometry on body 0 (the world, the robot's fixed base
  /// placed in it), or (b) a half-space whose normal n has nᵀ·heightMobility·n ≤ 1e-12 (joint
  /// axes within 1 µrad of their relation to n: the first link of an arm turning about a
  /// floor's normal). A moving obstacle never. Such a pair is a fact of the world, not of the
  /// motion (a base standing on the floor touches it throughout): computeProximity, inCollision
  /// and allPairs leave it out.
  bool invariantPair(int geometry, int obstacle) const;

  /// Every pair queried by computeProximity: each geometry with each obstacle (geometry-major)
  /// but the invariant pairs, then the self pairs. Its size is the capacity of
  /// CollisionData::proximities.
  std::vector<CollisionPair> allPairs() const;
};

/// Reads the <collision> elements of every link of `urdfPath` (box, sphere, cylinder, and mesh:
/// the file resolved by resolveUrdfResource, read by loadMesh with the <mesh> scale, a general
/// mesh or its convex hull per CollisionOptions::convexMeshes) and attaches each to the body its
/// link was merged into, found through model.frames (capsules fused as in
/// CollisionOptions::fuseCapsules). Throws LoadError for a link without a frame in `model`, a
/// degenerate shape, or a mesh file loadMesh or convexHull rejects.
CollisionModel loadCollisionModel(const Model& model, const std::string& urdfPath,
                                  const CollisionOptions& options = {});

/// One pair closer than ρ0.
struct Proximity {
  int geometry = 0;        ///< link geometry index
  int body = 0;            ///< its body
  int obstacle = -1;       ///< obstacle index, −1 for a self pair
  int otherGeometry = -1;  ///< the other link geometry of a self pair, −1 for an obstacle
  Vector3 pointOnLink = Vector3::Zero();   ///< world [m]
  Vector3 pointOnOther = Vector3::Zero();  ///< world [m]
  double distance = 0.0;                   ///< signed [m], negative when penetrating
  Vector3 normal = Vector3::UnitZ();  ///< unit, world: moving the link point along it increases
                                      ///< the distance; (pointOnLink − pointOnOther) / distance
  Vector3 otherVelocity = Vector3::Zero();  ///< world velocity of the obstacle at pointOnOther
                                            ///< [m/s]; zero for a self pair (the other link's
                                            ///< velocity is the field's to compute)
};

/// Workspace of computeProximity, sized from a CollisionModel: one per thread.
struct CollisionData {
  explicit CollisionData(const CollisionModel& model);
  ~CollisionData();
  CollisionData(CollisionData&&) noexcept;
  CollisionData& operator=(CollisionData&&) noexcept;
  CollisionData(const CollisionData&) = delete;
  CollisionData& operator=(const CollisionData&) = delete;

  std::vector<CollisionPair> pairs;    ///< CollisionModel::allPairs() at construction
  std::vector<SE3> oMg;                ///< X_world,shape of each link geometry
  std::vector<SE3> oMo;                ///< X_world,shape of each obstacle at the last call
  std::vector<Proximity> proximities;  ///< capacity = pairs.size(); the first `count` are valid
  int count = 0;                       ///< pairs closer than ρ0 at the last call
  int narrowPhaseCount = 0;  ///< pairs that passed the AABB and bounding-capsule tests at the
                             ///< last call (whose distance was computed)

  struct Impl;  ///< FCL objects, request, result (private)
  std::unique_ptr<Impl> impl;
};

/// Places the link geometry from robotData.oMi (call forwardKinematics first) and the obstacles
/// at `time` [s] (obstaclePoseAt), and, for every pair but the invariant ones whose bounding
/// boxes inflated by ρ0 [m] overlap and whose bounding capsules are not ρ0 apart, computes the
/// signed distance; pairs with distance < ρ0 are
/// written to data.proximities[0, data.count) in pair order. `data` must have been made from
/// `model` after its last addObstacle. Allocates nothing itself.
void computeProximity(const CollisionModel& model, CollisionData& data, const Data& robotData,
                      double rho0, double time = 0.0);

}  // namespace cosmos
