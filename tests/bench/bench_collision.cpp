// The proximity query (placing the link geometry, broad phase within ρ0, narrow phase) for the
// PUMA 560's link primitives (capsules fused) against N spheres and boxes scattered in its
// workspace, cycling through 16 postures free of self-collision with every obstacle at least
// 1 cm from the arm in each (what an avoidance run sees); counters give the pairs reaching the
// narrow phase and those within ρ0.
//
//   ./build/tests/bench_collision --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>

#include "collision/collision_model.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"

namespace {

using namespace cosmos;

constexpr int kPostures = 16;
constexpr double kRho0 = 0.1;  // [m]

const std::string kPuma = std::string(COSMOS_ROBOTS_DIR) + "/puma560.urdf";

/// Whether `shape` at X keeps 1 cm from every link geometry in every posture.
bool clearOfArm(const CollisionModel& arm, const std::vector<Data>& postures, const Shape& shape,
                const SE3& X) {
  for (const Data& data : postures)
    for (const LinkGeometry& g : arm.geometries)
      if (computeShapeDistance(g.shape, data.oMi[g.body] * g.placement, shape, X).distance < 0.01)
        return false;
  return true;
}

/// N obstacles, half spheres and half boxes of 2-6 cm, uniformly in the shell 0.3-1.0 m around
/// the shoulder, clear of the arm, with a fixed seed.
void scatterObstacles(CollisionModel& world, int n, const std::vector<Data>& postures,
                      std::mt19937& rng) {
  const CollisionModel arm = world;
  std::uniform_real_distribution<double> u(-1.0, 1.0), size(0.02, 0.06);
  for (int k = 0; k < n;) {
    const Vector3 p(u(rng), u(rng), 0.65 + 0.6 * u(rng));
    const double r = (p - Vector3(0, 0, 0.67)).norm();
    const double s = size(rng);
    const Shape shape = k % 2 ? Shape::box(s, s, s) : Shape::sphere(s);
    const SE3 X(Eigen::Quaterniond::UnitRandom().toRotationMatrix(), p);
    if (r < 0.3 || r > 1.0 || !clearOfArm(arm, postures, shape, X)) continue;
    world.addObstacle(std::string("obstacle ").append(std::to_string(k++)), shape, X);
  }
}

/// kPostures postures with joints uniform in ±1.5 rad and no self pair within 1 cm.
std::vector<Data> freePostures(const Model& model, const CollisionModel& arm, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  CollisionData cdata(arm);
  std::vector<Data> postures;
  while (static_cast<int>(postures.size()) < kPostures) {
    VectorX q(model.nq);
    for (int k = 0; k < model.nq; ++k) q[k] = u(rng);
    Data data(model);
    forwardKinematics(model, data, q);
    computeProximity(arm, cdata, data, 0.01);
    if (cdata.count == 0) postures.push_back(std::move(data));
  }
  return postures;
}

void proximityQuery(benchmark::State& state) {
  const Model model = loadUrdf(kPuma);
  CollisionModel world = loadCollisionModel(model, kPuma);
  std::mt19937 rng(42);
  const std::vector<Data> postures = freePostures(model, world, rng);
  scatterObstacles(world, static_cast<int>(state.range(0)), postures, rng);
  CollisionData cdata(world);
  long narrow = 0, near = 0, k = 0;
  for (auto _ : state) {
    computeProximity(world, cdata, postures[k++ % kPostures], kRho0);
    narrow += cdata.narrowPhaseCount;
    near += cdata.count;
    benchmark::DoNotOptimize(cdata.proximities.data());
  }
  state.counters["narrow_phase_pairs"] = static_cast<double>(narrow) / static_cast<double>(k);
  state.counters["pairs_within_rho0"] = static_cast<double>(near) / static_cast<double>(k);
}
BENCHMARK(proximityQuery)->Arg(0)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
