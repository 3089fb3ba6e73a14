// One mesh distance query through computeProximity: a CollisionModel with one link geometry
// (sphere or capsule on the hand of the Panda) and one obstacle, prepared once, so each
// iteration is the placement, the AABB test and the narrow phase of exactly one pair. The
// obstacles are the bundled bin (worlds/meshes/bin.dae, 60 triangles) as a general mesh and as
// its convex hull, and a 1280-triangle icosphere as a general mesh; the link geometry hangs 2 cm
// above the bin's bottom, the hull's top or the sphere's top, with ρ0 = 0.1 m.
//
// Median over repetitions, as reported:
//   ./build/tests/bench_collision_mesh --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "collision/collision_model.hpp"
#include "collision/fixtures.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"

namespace {

using namespace cosmos;

constexpr double kRho0 = 0.1;  // [m]

/// The collision tests' icosphere (20 · 4^levels triangles on the sphere of radius r), shared.
std::shared_ptr<const TriangleMesh> icosphere(double r, int levels) {
  return std::make_shared<const TriangleMesh>(test::icosphere(r, levels));
}

struct Scene {
  Model model = loadUrdf(std::string(COSMOS_ROBOTS_DIR) + "/panda.urdf");
  Data data{model};
  CollisionModel world;
  std::unique_ptr<CollisionData> cdata;

  /// `link` at the hand, its lowest point `linkReachBelow` under the hand's origin; `obstacle`
  /// placed so that the point `surface` of its frame is 2 cm under that lowest point.
  Scene(const Shape& link, double linkReachBelow, const Shape& obstacle, const Vector3& surface) {
    VectorX q(model.nq);
    q << 0.3, -0.4, 0.2, -2.0, 0.1, 1.6, 0.7;
    forwardKinematics(model, data, q);
    constexpr int kHand = 7;
    const SE3& X_WH = data.oMi[kHand];
    const Vector3 bottom = X_WH.p - Vector3(0, 0, linkReachBelow);  // lowest point of the link
    // World-aligned at the hand's origin.
    const SE3 placement = X_WH.inverse() * SE3{Matrix3::Identity(), X_WH.p};
    world.geometries.push_back({"probe", "panda_link7", kHand, placement, link});
    world.addObstacle("obstacle", obstacle,
                      SE3{Matrix3::Identity(), bottom - Vector3(0, 0, 0.02) - surface});
    cdata = std::make_unique<CollisionData>(world);
    computeProximity(world, *cdata, data, kRho0);
    if (cdata->count != 1 || cdata->proximities[0].distance <= 0.0)
      throw std::runtime_error("bench scene: expected one separated pair within ρ0");
  }
};

void runProximity(benchmark::State& state, Scene& scene) {
  for (auto _ : state) {
    computeProximity(scene.world, *scene.cdata, scene.data, kRho0);
    benchmark::DoNotOptimize(scene.cdata->proximities[0].distance);
  }
}

const Shape& sphereProbe() {
  static const Shape s = Shape::sphere(0.05);
  return s;
}
const Shape& capsuleProbe() {  // vertical: its lowest point is 0.1 below the hand
  static const Shape s = Shape::capsule(0.05, 0.1);
  return s;
}

// The bin's bottom plate top face is at z = 0.01 in its frame; the probe hangs above its centre.
std::shared_ptr<const TriangleMesh> bin() {
  static const auto mesh =
      loadMesh(std::string(COSMOS_ROBOTS_DIR) + "/../meshes/bin.dae", Vector3::Ones(), "bin");
  return mesh;
}

void BM_MeshSphere_Bin(benchmark::State& state) {
  static Scene scene(sphereProbe(), 0.05, Shape::mesh(bin()), {0, 0, 0.01});
  runProximity(state, scene);
}
void BM_MeshCapsule_Bin(benchmark::State& state) {
  static Scene scene(capsuleProbe(), 0.1, Shape::mesh(bin()), {0, 0, 0.01});
  runProximity(state, scene);
}
// The hull's top face is the bin's rim at z = 0.2.
void BM_ConvexSphere_BinHull(benchmark::State& state) {
  static Scene scene(sphereProbe(), 0.05, Shape::convexMesh(convexHull(*bin(), "bin")),
                     {0, 0, 0.2});
  runProximity(state, scene);
}
void BM_ConvexCapsule_BinHull(benchmark::State& state) {
  static Scene scene(capsuleProbe(), 0.1, Shape::convexMesh(convexHull(*bin(), "bin")),
                     {0, 0, 0.2});
  runProximity(state, scene);
}
// The icosphere's top is at z ≤ r (no vertex at the pole): the pair is 2 to 3 cm apart.
void BM_MeshSphere_Icosphere1280(benchmark::State& state) {
  static Scene scene(sphereProbe(), 0.05, Shape::mesh(icosphere(0.2, 3)), {0, 0, 0.2});
  runProximity(state, scene);
}
void BM_MeshCapsule_Icosphere1280(benchmark::State& state) {
  static Scene scene(capsuleProbe(), 0.1, Shape::mesh(icosphere(0.2, 3)), {0, 0, 0.2});
  runProximity(state, scene);
}

BENCHMARK(BM_MeshSphere_Bin);
BENCHMARK(BM_MeshCapsule_Bin);
BENCHMARK(BM_ConvexSphere_BinHull);
BENCHMARK(BM_ConvexCapsule_BinHull);
BENCHMARK(BM_MeshSphere_Icosphere1280);
BENCHMARK(BM_MeshCapsule_Icosphere1280);

}  // namespace

BENCHMARK_MAIN();
