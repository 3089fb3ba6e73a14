// The planner's sphere model (planner/sphere_model.hpp): the cover of every link geometry holds
// the true surface (random surface points at random configurations lie in an outer ball), its
// inner balls lie inside, its overshoot is within the stated bound (measured); its verdicts are
// certificates of the exact check's (free ⇒ exact free, collision ⇒ exact collision) on 10 000
// random states of several scenes; the check allocates nothing; the planner with it gives the
// exact check's path.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "allocation_counter.hpp"
#include "app/commands/benchmark_command.hpp"
#include "collision/collision_check.hpp"
#include "collision/distance.hpp"
#include "core/kinematics.hpp"
#include "planner/planner.hpp"
#include "planner/sphere_model.hpp"
#include "test_world.hpp"

namespace cosmos {
namespace {

constexpr double kOvershoot = 0.01;  // [m] the default bound
// GJK/EPA distances of the exact check are good to 1e-5 m (tests/collision): a verdict within
// that of the margin is not judged.
constexpr double kBoundaryBand = 1e-5;  // [m]

VectorX randomState(const Model& model, std::mt19937& rng) {
  VectorX q(model.nq);
  for (int i = 0; i < model.nq; ++i)
    q[i] =
        std::uniform_real_distribution<double>(model.lowerPosition[i], model.upperPosition[i])(rng);
  return q;
}

Vector3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Vector3(n(rng), n(rng), n(rng)).normalized();
}

/// The shape's closest surface point to p and p's signed distance, both in the shape frame.
ShapeDistance toSurface(const Shape& shape, const Vector3& p) {
  constexpr double kProbe = 1e-6;  // [m] a ball standing in for the point
  ShapeDistance d =
      computeShapeDistance(Shape::sphere(kProbe), {Matrix3::Identity(), p}, shape, {});
  d.distance += kProbe;
  return d;
}

/// A closed octahedron mesh of half-diagonal a (as a general mesh and as a convex one).
std::shared_ptr<const TriangleMesh> octahedron(double a) {
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->name = "octahedron";
  mesh->vertices = {{a, 0, 0}, {-a, 0, 0}, {0, a, 0}, {0, -a, 0}, {0, 0, a}, {0, 0, -a}};
  mesh->triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                     {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return mesh;
}

/// Checks the three properties of a cover of `shape` on random points: surface points are in
/// some outer ball, points of inner balls are inside, points of outer balls are within each
/// ball's overshoot bound (≤ kOvershoot) of the shape. Returns the largest overshoot measured.
double checkCover(const Shape& shape, const std::vector<CoverSphere>& cover, std::mt19937& rng,
                  const std::string& name) {
  EXPECT_FALSE(cover.empty()) << name;
  const double reach = shapeBoundingRadius(shape);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 300; ++k) {
    const Vector3 p = toSurface(shape, reach * Vector3(u(rng), u(rng), u(rng))).pointOnB;
    double gap = std::numeric_limits<double>::infinity();  // > 0: outside every outer ball
    for (const CoverSphere& c : cover) gap = std::min(gap, (p - c.centre).norm() - c.outer);
    EXPECT_LE(gap, 1e-9) << name << ": surface point " << p.transpose() << " not covered";
  }
  double measured = 0.0;
  for (const CoverSphere& c : cover) {
    EXPECT_LE(c.overshoot, kOvershoot + 1e-12) << name;
    for (int k = 0; k < 20; ++k) {
      const Vector3 p = c.centre + c.outer * randomUnit(rng);  // the ball's farthest reach
      const double d = toSurface(shape, p).distance;
      EXPECT_LE(d, c.overshoot + 1e-6) << name;
      measured = std::max(measured, d);
      if (c.inner > 0.0) {
        EXPECT_LE(toSurface(shape, c.centre + c.inner * randomUnit(rng)).distance, 1e-6) << name;
      }
    }
  }
  return measured;
}

// Every link geometry of the Panda (capsules, finger boxes) and the other shapes a URDF may give,
// at the default bound.
TEST(SphereModel, CoverHoldsEveryShapeWithinTheOvershoot) {
  std::mt19937 rng(7);
  const CollisionModel& robot = test::panda().robot;
  double measured = 0.0;
  for (const LinkGeometry& g : robot.geometries)
    measured =
        std::max(measured, checkCover(g.shape, coverShape(g.shape, kOvershoot), rng, g.name));
  EXPECT_GT(measured, 0.003);  // the capsules' bound is nearly reached: R − r = 6–10 mm
  const std::pair<const char*, Shape> others[] = {
      {"sphere", Shape::sphere(0.05)},
      {"box", Shape::box(0.1, 0.02, 0.04)},
      {"cylinder", Shape::cylinder(0.04, 0.2)},
      {"disc", Shape::cylinder(0.05, 0.005)},
      {"cone", Shape::cone(0.04, 0.1)},
      {"mesh", Shape::mesh(octahedron(0.06))},
      {"convex mesh", Shape::convexMesh(octahedron(0.06))},
  };
  for (const auto& [name, shape] : others)
    checkCover(shape, coverShape(shape, kOvershoot), rng, name);
  EXPECT_TRUE(coverShape(Shape::halfSpace(), kOvershoot).empty());
}

// The same in the world: at random configurations, points of every link's true surface lie in
// the cover (the model's body-frame centres moved by forward kinematics).
TEST(SphereModel, PlacedCoverHoldsTheLinksAtRandomConfigurations) {
  const test::PandaWorld& panda = test::panda();
  const SphereModel model = makeSphereModel(panda.robot);
  ASSERT_TRUE(model.usable);
  EXPECT_LE(model.overshoot, kOvershoot);
  Data robot(panda.model);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    forwardKinematics(panda.model, robot, randomState(panda.model, rng));
    for (int g = 0; g < static_cast<int>(panda.robot.geometries.size()); ++g) {
      const LinkGeometry& geometry = panda.robot.geometries[g];
      const SE3 X = robot.oMi[geometry.body] * geometry.placement;
      const double reach = shapeBoundingRadius(geometry.shape);
      for (int j = 0; j < 10; ++j) {
        const Vector3 p =
            X.actPoint(toSurface(geometry.shape, reach * Vector3(u(rng), u(rng), u(rng))).pointOnB);
        double gap = std::numeric_limits<double>::infinity();
        for (int i = model.geometryBegin[g]; i < model.geometryEnd[g]; ++i)
          gap = std::min(
              gap,
              (p - robot.oMi[geometry.body].actPoint({model.x[i], model.y[i], model.z[i]})).norm() -
                  model.outer[i]);
        EXPECT_LE(gap, 1e-9) << geometry.name << " at state " << k;
      }
    }
  }
}

SE3 at(double x, double y, double z, double yaw = 0.0) {
  return {Eigen::AngleAxisd(yaw, Vector3::UnitZ()).toRotationMatrix(), Vector3(x, y, z)};
}

/// Scenes: the wall, a cluttered one with every primitive the model decides, and MotionBenchMaker
/// problems of three families when the data is there.
std::vector<std::pair<std::string, CollisionModel>> scenes() {
  std::vector<std::pair<std::string, CollisionModel>> out;
  out.emplace_back("wall", test::wallWorld());
  CollisionModel clutter = test::panda().robot;
  clutter.addObstacle("table", Shape::box(0.3, 0.5, 0.02), at(0.6, 0.0, 0.3, 0.1));
  clutter.addObstacle("post", Shape::cylinder(0.04, 0.6), at(0.45, -0.35, 0.6));
  clutter.addObstacle(
      "bar", Shape::capsule(0.03, 0.4),
      {Eigen::AngleAxisd(0.7, Vector3::UnitX()).toRotationMatrix(), {0.5, 0.2, 0.4}});
  clutter.addObstacle("ball", Shape::sphere(0.08), at(0.2, 0.45, 0.7));
  clutter.addObstacle("cone", Shape::cone(0.1, 0.2), at(-0.4, -0.3, 0.5));
  clutter.addObstacle("floor", Shape::halfSpace(), at(0.0, 0.0, -0.1));
  out.emplace_back("clutter", std::move(clutter));
  const std::string mbm = COSMOS_MBM_DIR;
  if (std::filesystem::exists(mbm + "/index.json"))
    for (const char* family : {"bookshelf_thin", "cage", "table_under_pick"}) {
      const MbmProblem p = loadMbmFamily(mbm + "/" + family + ".json").front();
      out.emplace_back(p.id, mbmWorld(test::panda().robot, p));
    }
  return out;
}

// Free ⇒ the exact check finds no pair closer than the margin; collision ⇒ it finds one; on
// 10 000 random states of each scene, at contact and at a 2 cm clearance.
TEST(SphereModel, VerdictsAreTheExactChecks) {
  const Model& model = test::panda().model;
  std::mt19937 rng(11);
  for (const auto& [name, world] : scenes()) {
    const SphereModel spheres = makeSphereModel(world);
    SphereCheckData sdata(spheres, world);
    CollisionCheckData check(world);
    CollisionData proximity(world);
    Data data(model);
    int decided = 0, free = 0, judged = 0;
    for (int k = 0; k < 10000; ++k) {
      forwardKinematics(model, data, randomState(model, rng));
      for (const double margin : {0.0, 0.02}) {
        const SphereVerdict v = checkSpheres(spheres, sdata, data, margin);
        if (v == SphereVerdict::Unknown) continue;
        ++judged;
        const bool exact = inCollision(world, check, data, margin);
        if (exact == (v == SphereVerdict::Collision)) {
          decided += 1;
          free += v == SphereVerdict::Free;
          continue;
        }
        // A disagreement is allowed only at the exact check's tolerance.
        computeProximity(world, proximity, data, 10.0);
        double d = std::numeric_limits<double>::infinity();
        for (int j = 0; j < proximity.count; ++j)
          d = std::min(d, proximity.proximities[j].distance);
        EXPECT_LT(std::abs(d - margin), kBoundaryBand)
            << name << " state " << k << " margin " << margin << ": spheres say "
            << (v == SphereVerdict::Free ? "free" : "collision") << ", exact distance " << d;
      }
    }
    // Most states are decided without the exact check (here ~90 %; the band is ≤ 1 cm wide).
    EXPECT_GT(judged, 20000 * 6 / 10) << name;
    EXPECT_GT(free, 0) << name;
    EXPECT_GE(decided, judged - 2) << name;
  }
}

// Separate margins to the obstacles and between the links of self pairs (the verification's
// pieces): free ⇒ every obstacle pair is at least the first apart and every self pair the
// second (computeProximity's distances); collision ⇒ some pair is closer than its margin; on
// 2 000 random states of each scene, with either margin the larger.
TEST(SphereModel, SelfMarginHoldsForSelfPairsOnly) {
  const Model& model = test::panda().model;
  std::mt19937 rng(12);
  for (const auto& [name, world] : scenes()) {
    const SphereModel spheres = makeSphereModel(world);
    SphereCheckData sdata(spheres, world);
    CollisionData proximity(world);
    Data data(model);
    int free = 0, collision = 0;
    for (int k = 0; k < 2000; ++k) {
      forwardKinematics(model, data, randomState(model, rng));
      computeProximity(world, proximity, data, 10.0);
      for (const auto& [margin, selfMargin] : {std::pair{0.03, 0.0}, std::pair{0.0, 0.06}}) {
        const SphereVerdict v = checkSpheres(spheres, sdata, data, margin, selfMargin);
        if (v == SphereVerdict::Unknown) continue;
        // The largest shortfall of a pair's distance below its margin.
        double shortfall = -std::numeric_limits<double>::infinity();
        for (int j = 0; j < proximity.count; ++j) {
          const Proximity& p = proximity.proximities[j];
          shortfall = std::max(shortfall, (p.obstacle < 0 ? selfMargin : margin) - p.distance);
        }
        if (v == SphereVerdict::Free) {
          ++free;
          EXPECT_LT(shortfall, kBoundaryBand) << name << " state " << k << " free";
        } else {
          ++collision;
          EXPECT_GT(shortfall, -kBoundaryBand) << name << " state " << k << " collision";
        }
      }
    }
    EXPECT_GT(free, 0) << name;
    EXPECT_GT(collision, 0) << name;
  }
}

TEST(SphereModel, CheckAllocatesNothing) {
  const CollisionModel world = test::wallWorld();
  const SphereModel spheres = makeSphereModel(world);
  SphereCheckData sdata(spheres, world);
  Data data(test::panda().model);
  forwardKinematics(test::panda().model, data, test::ready(0.3));
  EXPECT_EQ(test::allocationsDuring([&] { checkSpheres(spheres, sdata, data, 0.01); }), 0);
}

// A link geometry without a finite cover (a half-space) or a negative margin: never decided.
TEST(SphereModel, UncoverableGeometryAndNegativeMarginAreUnknown) {
  const test::PandaWorld& panda = test::panda();
  Data data(panda.model);
  forwardKinematics(panda.model, data, test::ready());
  const SphereModel spheres = makeSphereModel(panda.robot);
  SphereCheckData sdata(spheres, panda.robot);
  EXPECT_EQ(checkSpheres(spheres, sdata, data, 0.0), SphereVerdict::Free);
  EXPECT_EQ(checkSpheres(spheres, sdata, data, -0.001), SphereVerdict::Unknown);
  CollisionModel plate = panda.robot;
  plate.geometries.push_back({"plate", "panda_link0", 0, {}, Shape::halfSpace()});
  const SphereModel uncovered = makeSphereModel(plate);
  EXPECT_FALSE(uncovered.usable);
  SphereCheckData udata(uncovered, plate);
  EXPECT_EQ(checkSpheres(uncovered, udata, data, 0.0), SphereVerdict::Unknown);
}

// The planner with the sphere model plans the wall problem as with the exact check alone: the
// same path, far fewer exact checks, no path rejected by the final exact check.
TEST(SphereModel, PlannerGivesTheExactChecksPath) {
  const CollisionModel world = test::wallWorld();
  PlannerOptions options;
  options.clearance = 0.02;
  const PlanResult fast =
      planPath(test::panda().model, world, test::ready(-1.2), test::ready(1.2), options);
  options.sphereOvershoot = 0.0;
  const PlanResult exact =
      planPath(test::panda().model, world, test::ready(-1.2), test::ready(1.2), options);
  ASSERT_TRUE(fast.success) << fast.status;
  ASSERT_TRUE(exact.success) << exact.status;
  EXPECT_EQ(fast.exactRejections, 0);
  EXPECT_EQ(exact.exactChecks, exact.statesChecked);
  EXPECT_LT(fast.exactChecks, fast.statesChecked / 2);
  ASSERT_EQ(fast.path.size(), exact.path.size());
  for (std::size_t k = 0; k < fast.path.size(); ++k)
    EXPECT_TRUE(fast.path[k].isApprox(exact.path[k], 1e-12)) << k;
}

}  // namespace
}  // namespace cosmos
