// Operational-space quantities of several points (abiko §VI): the recursions (abiko (35-42),
// core/operational_points_recursive.hpp) against the direct path through M⁻¹ (abiko (9-11),
// core/operational_points.hpp), for generated models of n joints:
// - "chain": one serial arm of n bodies on a fixed base;
// - "two_arms": two arms of n/2 bodies on a free-floating base (the space robot's shape).
// and p = 1, 2, 3 points: the last body's tool pose; the other arm's (or the chain's middle) last
// body position; a body half-way up the first arm (the chain's quarter) position. And the 24-DOF
// space robot (worlds/robots/space_robot.urdf, zero gravity, free-floating) with the three points
// of abiko §VII: right hand pose, head orientation, base orientation.
// Paths, each from (q, v) to Λ, μ, p of the stack:
// - recursive: computeOperationalPointsRecursive;
// - direct: computeDynamicCoefficients (kinematics, Jacobians, M⁻¹, C q̇ + g) then
//   computeOperationalPointDynamics: the same outputs as the recursion (Λ, μ, p, J, J_τ; no J̄, N);
// - minv: computeDynamicCoefficients alone, the part of the direct path every M⁻¹ method pays.
// Each iteration runs on the next of 64 random states (fixed seed).
//
//   ./build/tests/bench_abiko --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "core/operational_points_recursive.hpp"
#include "core/urdf.hpp"
#include "test_models.hpp"

namespace {

using namespace cosmos;

constexpr int kStates = 64;  // a power of two: the state index wraps with a mask

enum class Shape { Chain, TwoArms, SpaceRobot };
enum class Path { Recursive, Direct, Minv };

struct Setup {
  Setup(Shape shape, int n, int p)
      : model(make(shape, n)),
        data(model),
        ops(model, points(shape, n, p),
            shape == Shape::Chain ? BaseMode::Fixed : BaseMode::FreeFloating),
        rec(model, ops) {
    std::mt19937 rng(5489u);
    for (int k = 0; k < kStates; ++k) {
      q.push_back(test::randomConfiguration(model, rng));
      v.push_back(test::randomVector(model.nv, rng));
    }
  }
  static Model make(Shape shape, int n) {
    if (shape == Shape::SpaceRobot) {
      Model model = loadUrdf(std::string(COSMOS_ROBOTS_DIR) + "/space_robot.urdf");
      model.gravity.setZero();
      return model;
    }
    std::mt19937 rng(17);
    return shape == Shape::Chain ? test::randomArms(rng, 1, n, false)
                                 : test::randomArms(rng, 2, n / 2, true);
  }
  // Frames are named by body ("link<index>"); the floating base is body 1.
  std::vector<OperationalPoint> points(Shape shape, int n, int p) const {
    if (shape == Shape::SpaceRobot) {
      return {{model.frameIndex("right_hand"), TaskType::Pose},
              {model.frameIndex("head"), TaskType::Orientation},
              {model.frameIndex("base"), TaskType::Orientation}};
    }
    const auto body = [&](int index) { return model.frameIndex("link" + std::to_string(index)); };
    const int root = shape == Shape::Chain ? 0 : 1;
    const int arm = n / 2;  // the last body of arm 1, or the middle of the chain
    std::vector<OperationalPoint> out = {{model.frameIndex("tool"), TaskType::Pose}};
    if (p >= 2) out.push_back({body(root + arm), TaskType::Position});
    if (p >= 3) out.push_back({body(root + std::max(arm / 2, 1)), TaskType::Position});
    return out;
  }
  Model model;
  Data data;
  OperationalPoints ops;
  OperationalPointsRecursion rec;
  std::vector<VectorX> q, v;
};

void run(benchmark::State& state, Shape shape, Path path) {
  const int n = static_cast<int>(state.range(0));
  const int p = static_cast<int>(state.range(1));
  Setup s(shape, n, p);
  int k = 0;
  for (auto _ : state) {
    const VectorX& q = s.q[k];
    const VectorX& v = s.v[k];
    k = (k + 1) & (kStates - 1);
    switch (path) {
      case Path::Recursive:
        benchmark::DoNotOptimize(
            computeOperationalPointsRecursive(s.model, s.data, q, v, s.ops, s.rec));
        break;
      case Path::Direct:
        computeDynamicCoefficients(s.model, s.data, q, v);
        benchmark::DoNotOptimize(computeOperationalPointDynamics(s.model, s.data, s.ops));
        break;
      case Path::Minv:
        computeDynamicCoefficients(s.model, s.data, q, v);
        benchmark::DoNotOptimize(s.data.Minv.data());
        break;
    }
    benchmark::ClobberMemory();
  }
  state.counters["n"] = n;
  state.counters["p"] = p;
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int p : {1, 2, 3}) {
    for (int n : {6, 12, 24, 48, 96}) b->Args({n, p});
  }
}

BENCHMARK_CAPTURE(run, chain_recursive, Shape::Chain, Path::Recursive)->Apply(sizes);
BENCHMARK_CAPTURE(run, chain_direct, Shape::Chain, Path::Direct)->Apply(sizes);
BENCHMARK_CAPTURE(run, chain_minv, Shape::Chain, Path::Minv)->Apply(sizes);
BENCHMARK_CAPTURE(run, two_arms_recursive, Shape::TwoArms, Path::Recursive)->Apply(sizes);
BENCHMARK_CAPTURE(run, two_arms_direct, Shape::TwoArms, Path::Direct)->Apply(sizes);
BENCHMARK_CAPTURE(run, two_arms_minv, Shape::TwoArms, Path::Minv)->Apply(sizes);
BENCHMARK_CAPTURE(run, space_robot_recursive, Shape::SpaceRobot, Path::Recursive)->Args({18, 3});
BENCHMARK_CAPTURE(run, space_robot_direct, Shape::SpaceRobot, Path::Direct)->Args({18, 3});
BENCHMARK_CAPTURE(run, space_robot_minv, Shape::SpaceRobot, Path::Minv)->Args({18, 3});

}  // namespace

BENCHMARK_MAIN();
