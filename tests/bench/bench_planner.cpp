// Benchmarks of the planner's collision check and of whole plans on MotionBenchMaker problems
// (COSMOS_MBM_DIR, the Panda with its hand). Named "<kernel>/<family>":
//   inCollision/F   one early-exit check (forward kinematics included) at uniform random states of
//                   the first problem of family F; counters: share of states in collision and
//                   pairs that reached the narrow phase per check
//   computeProximity/F  the full proximity query at the same states, for comparison (ρ0 = 0)
//   plan/F          RRTConnect + shortcutting on the first 10 problems of F, one plan per
//                   iteration (seed 1), states checked per plan as a counter
//
//   ./build/tests/bench_planner --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "app/commands/benchmark_command.hpp"
#include "collision/collision_check.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"

namespace {

using namespace cosmos;

constexpr int kStates = 256;
const std::string kMbm = COSMOS_MBM_DIR;
const std::string kRobot = std::string(COSMOS_ROBOTS_DIR) + "/panda_hand.urdf";

struct Setup {
  Model model = loadUrdf(kRobot);
  CollisionModel robot;
  Setup() {
    CollisionOptions options;
    options.disabledLinkPairs = loadMbmDisabledPairs(kMbm + "/panda_spheres.json");
    robot = loadCollisionModel(model, kRobot, options);
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

std::vector<VectorX> randomStates(const Model& model) {
  std::mt19937 rng(5489u);
  std::vector<VectorX> states;
  for (int k = 0; k < kStates; ++k) {
    VectorX q(model.nq);
    for (int i = 0; i < model.nq; ++i)
      q[i] = std::uniform_real_distribution<double>(model.lowerPosition[i],
                                                    model.upperPosition[i])(rng);
    states.push_back(q);
  }
  return states;
}

void benchInCollision(benchmark::State& state, const std::string& family) {
  const Setup& s = setup();
  const CollisionModel world = mbmWorld(s.robot, loadMbmFamily(kMbm + "/" + family + ".json")[0]);
  CollisionCheckData cdata(world);
  Data data(s.model);
  const std::vector<VectorX> states = randomStates(s.model);
  long k = 0, colliding = 0, narrow = 0;
  for (auto _ : state) {
    forwardKinematics(s.model, data, states[k++ % kStates]);
    const bool hit = inCollision(world, cdata, data, 0.0);
    benchmark::DoNotOptimize(hit);
    colliding += hit ? 1 : 0;
    narrow += cdata.narrowPhaseCount;
  }
  state.counters["colliding"] = static_cast<double>(colliding) / k;
  state.counters["narrow"] = static_cast<double>(narrow) / k;
}

void benchProximity(benchmark::State& state, const std::string& family) {
  const Setup& s = setup();
  const CollisionModel world = mbmWorld(s.robot, loadMbmFamily(kMbm + "/" + family + ".json")[0]);
  CollisionData cdata(world);
  Data data(s.model);
  const std::vector<VectorX> states = randomStates(s.model);
  long k = 0;
  for (auto _ : state) {
    forwardKinematics(s.model, data, states[k++ % kStates]);
    computeProximity(world, cdata, data, 0.0);
    benchmark::DoNotOptimize(cdata.count);
  }
}

void benchPlan(benchmark::State& state, const std::string& family, bool simplify) {
  const Setup& s = setup();
  std::vector<MbmProblem> problems = loadMbmFamily(kMbm + "/" + family + ".json");
  problems.resize(10);
  long k = 0, checked = 0, failures = 0;
  for (auto _ : state) {
    PlannerOptions options;
    options.simplify = simplify;
    const MbmOutcome out = planMbmProblem(s.model, s.robot, problems[k++ % 10], options);
    checked += out.statesChecked;
    failures += !out.skipped && !out.planSuccess ? 1 : 0;
  }
  state.counters["states"] = static_cast<double>(checked) / k;
  state.counters["failures"] = static_cast<double>(failures) / k;
}

const char* const kFamilies[] = {
    "bookshelf_small", "bookshelf_tall",  "bookshelf_thin", "box", "cage",
    "table_pick",      "table_under_pick"};

const bool registered = [] {
  for (const char* f : kFamilies) {
    benchmark::RegisterBenchmark((std::string("inCollision/") + f).c_str(), benchInCollision, f);
    benchmark::RegisterBenchmark((std::string("computeProximity/") + f).c_str(), benchProximity, f);
  }
  for (const char* f : kFamilies)
    for (const bool simplify : {true, false})
      benchmark::RegisterBenchmark(
          (std::string(simplify ? "plan/" : "planUnsimplified/") + f).c_str(), benchPlan, f,
          simplify)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(10);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
