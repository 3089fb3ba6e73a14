// The field stage on the PUMA 560 (17 link primitives): computeFields alone, and the whole
// avoidance step (computeJointJacobians + computeProximity + computeFields) against 10, 100 and
// 1000 spheres and boxes scattered in the workspace (fixed seed), and against 10 primitives all
// within ρ0 = 0.1 m of the arm. The arm moves through 64 states near a working pose; obstacles
// closer than 1 cm to the arm in any of them are redrawn (so no query is a penetration).
// ServoStep_PumaNearby10 is the whole servo step (fields/servo_step.hpp, coefficients every tick)
// in the nearby scene, PairCosts_PumaNearby10 the narrow-phase costs of its proximities alone:
// their ratio, from --benchmark_format=json, is the step's cost over the distance queries.
//
//   ./build/tests/bench_fields --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "collision/collision_model.hpp"
#include "collision/gjk.hpp"
#include "core/controller_khatib.hpp"
#include "core/jacobian.hpp"
#include "core/urdf.hpp"
#include "fields/fields.hpp"
#include "fields/servo_step.hpp"

namespace {

using namespace cosmos;

constexpr int kStates = 64;
const std::string kPuma = std::string(COSMOS_ROBOTS_DIR) + "/puma560.urdf";

CollisionOptions pumaOptions() {
  // The wrist primitives overlap by design and the link-2 shoulder sits 8 cm above the base.
  CollisionOptions o;
  o.disabledLinkPairs = {
      {"link3", "link5"}, {"link3", "link6"}, {"link4", "link6"}, {"base_link", "link2"}};
  return o;
}

struct World {
  Model model = loadUrdf(kPuma);
  CollisionModel world = loadCollisionModel(model, kPuma, pumaOptions());
  std::vector<VectorX> q, v;
  FieldOptions options;  ///< defaults: ρ0 = 0.1 m, joint limits on

  /// `count` obstacles: scattered in the workspace, or (nearby) beside random link primitives and
  /// kept only if within 9 cm of the arm in the first state.
  World(int count, bool nearby) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    VectorX q0(6);
    q0 << 0.2, 0.6, -2.2, 0.3, 0.7, 0.1;
    for (int s = 0; s < kStates; ++s) {
      VectorX qs = q0, vs(6);
      for (int k = 0; k < 6; ++k) {
        qs[k] += 0.05 * u(rng);
        vs[k] = 0.3 * u(rng);
      }
      q.push_back(qs);
      v.push_back(vs);
    }
    std::vector<Data> data(kStates, Data(model));
    for (int s = 0; s < kStates; ++s) computeJointJacobians(model, data[s], q[s]);
    const Data& d0 = data[0];
    CollisionModel probe;
    probe.geometries = world.geometries;
    while (static_cast<int>(world.obstacles.size()) < count) {
      const int k = static_cast<int>(world.obstacles.size());
      const double size = 0.03 + 0.03 * (0.5 + 0.5 * u(rng));
      const Shape shape = k % 2 == 0 ? Shape::sphere(size) : Shape::box(size, size, size);
      Vector3 centre;
      if (nearby) {
        // Beside a random moving primitive, in a random direction.
        const LinkGeometry& g = world.geometries[1 + rng() % (world.geometries.size() - 1)];
        const Vector3 dir = Vector3(u(rng), u(rng), u(rng)).normalized();
        const double gap = 0.05 + 0.03 * u(rng);
        centre = (d0.oMi[g.body] * g.placement).p + (0.12 + size + gap) * dir;
      } else {
        centre = Vector3(0.9 * u(rng), 0.9 * u(rng), 0.7 + 0.7 * u(rng));
      }
      const SE3 pose{Eigen::AngleAxisd(M_PI * u(rng), Vector3(u(rng), u(rng), u(rng)).normalized())
                         .toRotationMatrix(),
                     centre};
      // Keep it only if it clears the arm by 1 cm in every state (and, nearby, acts in the first),
      // tested against the arm alone.
      probe.obstacles.clear();
      probe.addObstacle("candidate", shape, pose);
      CollisionData cdata(probe);
      bool keep = true, active = !nearby;
      for (int s = 0; s < kStates && keep; ++s) {
        computeProximity(probe, cdata, data[s], 0.1);
        for (int p = 0; p < cdata.count; ++p) {
          keep = keep && cdata.proximities[p].distance > 0.01;
          active = active || (s == 0 && cdata.proximities[p].distance < 0.09);
        }
      }
      if (keep && active) world.addObstacle(std::to_string(k), shape, pose);
    }
  }
};

struct Step {
  const World& w;
  Data data;
  CollisionData cdata;
  FieldData fields;
  explicit Step(const World& world)
      : w(world), data(world.model), cdata(world.world), fields(world.model, world.world) {}
  void run(int s) {
    computeJointJacobians(w.model, data, w.q[s]);
    computeProximity(w.world, cdata, data, proximityRange(w.options));
    computeFields(w.model, data, w.world, cdata, w.options, fields, w.q[s], w.v[s]);
  }
};

/// Worlds are built once per (count, nearby) and shared by the benchmarks.
const World& world(int count, bool nearby) {
  static std::map<std::pair<int, bool>, std::unique_ptr<World>> cache;
  auto& w = cache[{count, nearby}];
  if (!w) w = std::make_unique<World>(count, nearby);
  return *w;
}

/// computeFields alone, at states whose proximities were computed beforehand.
void fieldsOnly(benchmark::State& state, bool nearby, FieldMapping mapping) {
  World w = world(static_cast<int>(state.range(0)), nearby);
  w.options.mapping = mapping;
  w.options.damping = true;
  std::vector<std::unique_ptr<Step>> steps;
  for (int s = 0; s < kStates; ++s) {
    steps.push_back(std::make_unique<Step>(w));
    steps.back()->run(s);
  }
  int s = 0, active = 0;
  for (auto _ : state) {
    Step& st = *steps[s];
    benchmark::DoNotOptimize(
        computeFields(w.model, st.data, w.world, st.cdata, w.options, st.fields, w.q[s], w.v[s]));
    active += st.fields.status.activePairs;
    s = (s + 1) % kStates;
  }
  state.counters["active_pairs"] = benchmark::Counter(active, benchmark::Counter::kAvgIterations);
}

/// The avoidance stages of one tick: kinematics, proximity within ρ0, fields.
void avoidanceStep(benchmark::State& state, bool nearby) {
  const World& w = world(static_cast<int>(state.range(0)), nearby);
  Step step(w);
  int s = 0, active = 0, narrow = 0;
  for (auto _ : state) {
    step.run(s);
    active += step.fields.status.activePairs;
    narrow += step.cdata.narrowPhaseCount;
    s = (s + 1) % kStates;
  }
  state.counters["active_pairs"] = benchmark::Counter(active, benchmark::Counter::kAvgIterations);
  state.counters["narrow_phase"] = benchmark::Counter(narrow, benchmark::Counter::kAvgIterations);
}

void BM_Fields_Scattered(benchmark::State& state) {
  fieldsOnly(state, false, FieldMapping::Jacobian);
}
void BM_Fields_Nearby(benchmark::State& state) { fieldsOnly(state, true, FieldMapping::Jacobian); }
void BM_Fields_Nearby_Decoupled(benchmark::State& state) {
  fieldsOnly(state, true, FieldMapping::Decoupled);
}
void BM_AvoidanceStep_Scattered(benchmark::State& state) { avoidanceStep(state, false); }
void BM_AvoidanceStep_Nearby(benchmark::State& state) { avoidanceStep(state, true); }

/// The Khatib attractor on the PUMA's flange, reset at the first state of the world.
std::unique_ptr<KhatibController> flangeAttractor(const World& w) {
  ControllerConfig config;
  config.frame = w.model.frameIndex("flange");
  KhatibOptions attractor;
  attractor.attractor = true;
  auto law = std::make_unique<KhatibController>(w.model, config, attractor);
  law->reset(w.q[0], w.v[0]);
  return law;
}

/// The whole servo step (fields/servo_step.hpp) with the coefficients every tick: the Khatib
/// attractor's coefficient pass (kinematics, Jacobians, M⁻¹, C q̇ + g, Λ, μ, p, N, J†), the
/// proximity query on its Data, the fields with its M⁻¹, the law and saturation.
void BM_ServoStep_PumaNearby10(benchmark::State& state) {
  const World& w = world(10, true);
  const ServoModel model(w.model, w.world, w.options, 1e-3);
  const std::unique_ptr<KhatibController> attractor = flangeAttractor(w);
  KhatibController& law = *attractor;
  ServoData data(model, law);
  TaskReference reference;
  reference.p = Vector3(0.3, 0.4, 0.5);
  int s = 0, active = 0, proximities = 0, narrow = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(servoStep(model, data, w.q[s], w.v[s], reference, 1e-3 * s));
    active += data.fields.status.activePairs;
    proximities += data.collision.count;
    narrow += data.collision.narrowPhaseCount;
    s = (s + 1) % kStates;
  }
  state.counters["active_pairs"] = benchmark::Counter(active, benchmark::Counter::kAvgIterations);
  state.counters["proximities"] =
      benchmark::Counter(proximities, benchmark::Counter::kAvgIterations);
  state.counters["narrow_phase"] = benchmark::Counter(narrow, benchmark::Counter::kAvgIterations);
}

/// The same tick wired as the episode did before the servo step: kinematics and Jacobians on a
/// Data of its own, the fields computing M⁻¹ again, the coefficient pass on the controller's Data.
/// ServoStep_PumaNearby10 subtracted from this is the double work the step removed.
void BM_StagesByHand_PumaNearby10(benchmark::State& state) {
  const World& w = world(10, true);
  const std::unique_ptr<KhatibController> attractor = flangeAttractor(w);
  KhatibController& law = *attractor;
  Step step(w);
  TaskReference reference;
  reference.p = Vector3(0.3, 0.4, 0.5);
  VectorX tau = VectorX::Zero(w.model.nv);
  int s = 0;
  for (auto _ : state) {
    step.run(s);
    law.updateCoefficients(w.q[s], w.v[s]);
    benchmark::DoNotOptimize(law.computeTorque(w.q[s], w.v[s], reference, step.fields.tau, tau));
    s = (s + 1) % kStates;
  }
}

/// The raw narrow-phase costs of the same states' proximities (every pair computeProximity
/// reports within ρ0, obstacle and self pairs), summed per state: GJK on the placed shapes alone,
/// without the broad phase, FCL or the fields. ServoStep_PumaNearby10 / this is the step's
/// overhead over the distance queries it cannot avoid.
void BM_PairCosts_PumaNearby10(benchmark::State& state) {
  struct Pair {
    const Shape* a;
    SE3 X_WA;
    const Shape* b;
    SE3 X_WB;
  };
  const World& w = world(10, true);
  std::vector<std::vector<Pair>> pairs(kStates);
  Step step(w);
  for (int s = 0; s < kStates; ++s) {
    step.run(s);
    for (int k = 0; k < step.cdata.count; ++k) {
      const Proximity& p = step.cdata.proximities[k];
      const bool self = p.obstacle < 0;
      const int other = self ? p.otherGeometry : p.obstacle;
      pairs[s].push_back({&w.world.geometries[p.geometry].shape, step.cdata.oMg[p.geometry],
                          self ? &w.world.geometries[other].shape : &w.world.obstacles[other].shape,
                          self ? step.cdata.oMg[other] : step.cdata.oMo[other]});
    }
  }
  ShapeDistance d;
  int s = 0, count = 0;
  for (auto _ : state) {
    for (const Pair& p : pairs[s]) {
      if (!detail::convexCoreDistance(*p.a, p.X_WA, *p.b, p.X_WB, d)) state.SkipWithError("EPA");
      benchmark::DoNotOptimize(d.distance);
    }
    count += static_cast<int>(pairs[s].size());
    s = (s + 1) % kStates;
  }
  state.counters["pairs"] = benchmark::Counter(count, benchmark::Counter::kAvgIterations);
}

BENCHMARK(BM_Fields_Scattered)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Fields_Nearby)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Fields_Nearby_Decoupled)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AvoidanceStep_Scattered)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AvoidanceStep_Nearby)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ServoStep_PumaNearby10)->Name("ServoStep_PumaNearby10")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StagesByHand_PumaNearby10)
    ->Name("StagesByHand_PumaNearby10")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PairCosts_PumaNearby10)->Name("PairCosts_PumaNearby10")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
