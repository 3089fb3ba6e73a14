// Pairs whose distance no configuration changes (CollisionModel::invariantPair): the robot's base
// against any fixed obstacle, and a link that only turns about a floor's normal (or slides along
// it) against that floor. They are found for the PUMA, the Panda, a prismatic chain and a
// floating base as the joint axes say; their distance is indeed the same at random
// configurations; and they never reach computeProximity's output or inCollision's verdict.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "collision/collision_check.hpp"
#include "collision/collision_model.hpp"
#include "collision/fixtures.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"

namespace cosmos {
namespace {

using test::at;
using test::rotated;

const std::string kRobots = COSMOS_ROBOTS_DIR;

VectorX randomState(const Model& model, std::mt19937& rng) {
  VectorX q = model.neutralConfiguration();
  for (int i = 1; i < model.nbodies; ++i) {
    const int k = model.idxQ[i];
    if (model.jointType[i] == JointType::Floating) {
      q.segment<3>(k) = Vector3::Random();
      q.segment<4>(k + 3) = Eigen::Vector4d::Random().normalized();
      continue;
    }
    const double lo = std::max(model.lowerPosition[k], -3.0);
    const double hi = std::min(model.upperPosition[k], 3.0);
    q[k] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

/// For every (geometry, obstacle) pair: invariantPair agrees with `expected`; an invariant pair's
/// signed distance is the same at random configurations (to 1e-9 m); allPairs lists exactly the
/// others.
void expectInvariance(const CollisionModel& world, const Model& model,
                      const std::function<bool(const LinkGeometry&, int)>& expected) {
  std::mt19937 rng(3);
  std::vector<VectorX> states;
  for (int s = 0; s < 20; ++s) states.push_back(randomState(model, rng));
  Data data(model);
  int listed = 0;
  for (int g = 0; g < static_cast<int>(world.geometries.size()); ++g) {
    const LinkGeometry& geometry = world.geometries[g];
    for (int o = 0; o < static_cast<int>(world.obstacles.size()); ++o) {
      const Obstacle& obstacle = world.obstacles[o];
      const bool invariant = world.invariantPair(g, o);
      EXPECT_EQ(invariant, expected(geometry, o)) << geometry.name << " with " << obstacle.name;
      if (!invariant) {
        ++listed;
        continue;
      }
      double first = 0.0;
      for (std::size_t s = 0; s < states.size(); ++s) {
        forwardKinematics(model, data, states[s]);
        const double d =
            computeShapeDistance(geometry.shape, data.oMi[geometry.body] * geometry.placement,
                                 obstacle.shape, obstacle.pose)
                .distance;
        if (s == 0) first = d;
        EXPECT_NEAR(d, first, 1e-9) << geometry.name << " with " << obstacle.name;
      }
    }
  }
  const std::vector<CollisionPair> pairs = world.allPairs();
  EXPECT_EQ(pairs.size(), listed + world.selfPairs.size());
  for (const CollisionPair& p : pairs) {
    if (!p.self) {
      EXPECT_FALSE(world.invariantPair(p.geometry, p.other));
    }
  }
}

// The PUMA stands on the floor (its base cylinder touches z = 0) and joint 1 turns about the
// floor's normal: the base is invariant with the floor and the box, link 1 with the floor only.
// A tilted floor leaves only the base; a moving one nothing.
TEST(InvariantPairs, PumaBaseAndFirstLinkOnAFloor) {
  const std::string urdf = kRobots + "/puma560.urdf";
  const Model model = loadUrdf(urdf);
  CollisionModel world = loadCollisionModel(model, urdf);
  const int floor = world.addObstacle("floor", Shape::halfSpace(), SE3{});
  const int box = world.addObstacle("box", Shape::box(0.1, 0.1, 0.15), at(0.6, 0.0, 0.45));
  const int tilted = world.addObstacle("tilted", Shape::halfSpace(),
                                       rotated(Vector3::UnitX(), 0.1, Vector3(0, 0, -0.2)));
  ObstacleMotion slide;
  slide.type = MotionType::ConstantVelocity;
  slide.velocity = Vector3(0.1, 0.0, 0.0);  // along the floor: still a change of world
  const int moving = world.addObstacle("moving floor", Shape::halfSpace(), at(0, 0, -0.1), slide);
  expectInvariance(world, model, [&](const LinkGeometry& g, int o) {
    if (o == moving) return false;
    if (o == floor) return g.body <= 1;
    return g.body == 0 && (o == box || o == tilted);
  });
}

// The Panda on a floor at z = 0: link 1's capsule dips 6 cm below it, but joint 1 turns about
// the floor's normal, so only the pairs from link 2 on (joint 2's axis is horizontal) are queried.
TEST(InvariantPairs, PandaFirstLinkDippingIntoTheFloor) {
  const std::string urdf = kRobots + "/panda.urdf";
  const Model model = loadUrdf(urdf);
  CollisionModel world = loadCollisionModel(model, urdf);
  const int floor = world.addObstacle("floor", Shape::halfSpace(), SE3{});
  expectInvariance(world, model, [](const LinkGeometry& g, int) { return g.body <= 1; });
  Data data(model);
  forwardKinematics(model, data, model.neutralConfiguration());
  for (const LinkGeometry& g : world.geometries) {
    if (g.link != "panda_link1") continue;
    const Obstacle& o = world.obstacles[floor];
    EXPECT_NEAR(
        computeShapeDistance(g.shape, data.oMi[g.body] * g.placement, o.shape, o.pose).distance,
        -0.06, 1e-9);
  }
}

// A slider along x, then a turn about z, then a turn about y, each carrying a ball. On a floor
// (normal z) the first two keep their height, the third does not; beside a wall of normal −y
// the slider keeps its distance (it slides along the wall), the turn about z does not.
TEST(InvariantPairs, PrismaticAndContinuousJointsFollowTheirAxes) {
  const std::string urdf = testing::TempDir() + "cosmos_slider.urdf";
  const std::string inertial =
      "<inertial><mass value=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" "
      "ixz=\"0\" iyz=\"0\"/></inertial>";
  auto link = [&](const std::string& name) {
    return "<link name=\"" + name + "\">" + inertial +
           "<collision><origin xyz=\"0.1 0.05 0.3\"/><geometry><sphere radius=\"0.05\"/>"
           "</geometry></collision></link>";
  };
  auto joint = [](const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& axis) {
    return "<joint name=\"" + child + "_joint\" type=\"" + type + "\"><parent link=\"" + parent +
           "\"/><child link=\"" + child + "\"/><origin xyz=\"0.2 0 0.1\"/><axis xyz=\"" + axis +
           "\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
  };
  std::ofstream(urdf) << "<robot name=\"slider\"><link name=\"base\"/>" << link("carriage")
                      << link("turntable") << link("arm")
                      << joint("prismatic", "base", "carriage", "1 0 0")
                      << joint("continuous", "carriage", "turntable", "0 0 1")
                      << joint("revolute", "turntable", "arm", "0 1 0") << "</robot>";
  const Model model = loadUrdf(urdf);
  CollisionModel world = loadCollisionModel(model, urdf);
  ASSERT_EQ(world.geometries.size(), 3u);
  const int floor = world.addObstacle("floor", Shape::halfSpace(), at(0, 0, -0.5));
  world.addObstacle("wall", Shape::halfSpace(),
                    rotated(Vector3::UnitX(), M_PI / 2, Vector3(0, 2, 0)));
  expectInvariance(world, model, [&](const LinkGeometry& g, int o) {
    return g.link == "carriage" || (o == floor && g.link == "turntable");
  });
}

// A floating base moves everything: nothing of the space robot is invariant, even on the floor.
TEST(InvariantPairs, FloatingBaseMovesEveryLink) {
  const std::string urdf = kRobots + "/space_robot.urdf";
  const Model model = loadUrdf(urdf);
  ASSERT_TRUE(model.hasFloatingBase());
  CollisionModel world = loadCollisionModel(model, urdf);
  ASSERT_FALSE(world.geometries.empty());
  world.addObstacle("floor", Shape::halfSpace(), at(0, 0, -2.0));
  world.addObstacle("box", Shape::box(0.1, 0.1, 0.1), at(2.0, 0.0, 0.0));
  expectInvariance(world, model, [](const LinkGeometry& g, int) { return g.body == 0; });
}

// The PUMA with its base 0.3 m deep in the floor and a box: at random configurations the
// proximities hold no invariant pair, every other pair is there (ρ0 beyond the scene), and
// inCollision's contact verdict is theirs, never naming an invariant pair; at the start posture
// of the PUMA worlds, with the floor at z = 0 touching the base, nothing is in collision.
TEST(InvariantPairs, SkippedByComputeProximityAndInCollision) {
  const std::string urdf = kRobots + "/puma560.urdf";
  const Model model = loadUrdf(urdf);
  CollisionModel world = loadCollisionModel(model, urdf);
  world.addObstacle("floor", Shape::halfSpace(), at(0, 0, 0.3));
  world.addObstacle("box", Shape::box(0.1, 0.1, 0.15), at(0.6, 0.0, 0.45));
  CollisionData cdata(world);
  CollisionCheckData check(world);
  Data data(model);
  std::mt19937 rng(5);
  int hits = 0;
  for (int s = 0; s < 200; ++s) {
    forwardKinematics(model, data, randomState(model, rng));
    computeProximity(world, cdata, data, 10.0);
    EXPECT_EQ(cdata.count, static_cast<int>(cdata.pairs.size()));
    double d = 1e9;
    for (int k = 0; k < cdata.count; ++k) {
      const Proximity& p = cdata.proximities[k];
      if (p.obstacle >= 0) {
        EXPECT_FALSE(world.invariantPair(p.geometry, p.obstacle));
      }
      d = std::min(d, p.distance);
    }
    const bool hit = inCollision(world, check, data, 0.0);
    EXPECT_EQ(hit, d < 0.0) << "d = " << d;
    if (hit && !check.hit.self) {
      EXPECT_FALSE(world.invariantPair(check.hit.geometry, check.hit.other));
    }
    hits += hit;
  }
  EXPECT_GT(hits, 0);

  CollisionModel standing = loadCollisionModel(model, urdf);
  standing.addObstacle("floor", Shape::halfSpace(), SE3{});
  CollisionCheckData standingCheck(standing);
  VectorX q0(6);
  q0 << -0.7, 0.5, -2.5, 0, 0, 0;
  forwardKinematics(model, data, q0);
  EXPECT_FALSE(inCollision(standing, standingCheck, data, 0.0));
  EXPECT_FALSE(inCollision(standing, standingCheck, data, 0.02));  // the planner's clearance
}

}  // namespace
}  // namespace cosmos
