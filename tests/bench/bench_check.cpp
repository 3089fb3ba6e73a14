// One configuration check of the Panda against MotionBenchMaker scenes: the planner's sphere
// model (planner/sphere_model.hpp, falling back to the exact check in its unknown band, as the
// planner does) and the exact check alone (collision/collision_check.hpp), on the same scenes
// (the first problem of each family) and the same states (uniform in the joint limits, as the
// planner samples them); forward kinematics included in both. Prints the ratio of the two.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <random>

#include "app/commands/benchmark_command.hpp"
#include "collision/collision_check.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"
#include "planner/sphere_model.hpp"

namespace cosmos {
namespace {

const std::string kRobot = std::string(COSMOS_ROBOTS_DIR) + "/panda_hand.urdf";
const std::string kMbm = COSMOS_MBM_DIR;

struct Scene {
  CollisionModel world;
  SphereModel spheres;
};

struct Fixture {
  Model model = loadUrdf(kRobot);
  std::vector<Scene> scenes;
  std::vector<VectorX> states;
  Fixture() {
    CollisionOptions options;
    options.disabledLinkPairs = loadMbmDisabledPairs(kMbm + "/panda_spheres.json");
    const CollisionModel robot = loadCollisionModel(model, kRobot, options);
    for (const std::string& family : loadMbmFamilyNames(kMbm)) {
      const MbmProblem p = loadMbmFamily(kMbm + "/" + family + ".json").front();
      Scene scene{mbmWorld(robot, p), {}};
      scene.spheres = makeSphereModel(scene.world);
      scenes.push_back(std::move(scene));
    }
    std::mt19937 rng(1);
    for (int k = 0; k < 1024; ++k) {
      VectorX q(model.nq);
      for (int i = 0; i < model.nq; ++i)
        q[i] = std::uniform_real_distribution<double>(model.lowerPosition[i],
                                                      model.upperPosition[i])(rng);
      states.push_back(q);
    }
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void CheckConfiguration_Fast(benchmark::State& state) {
  const Fixture& f = fixture();
  Data data(f.model);
  std::vector<SphereCheckData> sdata;
  std::vector<CollisionCheckData> cdata;
  for (const Scene& s : f.scenes) {
    sdata.emplace_back(s.spheres, s.world);
    cdata.emplace_back(s.world);
  }
  std::size_t k = 0;
  long collisions = 0, exact = 0;
  for (auto _ : state) {
    const std::size_t scene = k % f.scenes.size();
    const Scene& s = f.scenes[scene];
    forwardKinematics(f.model, data, f.states[k % f.states.size()]);
    const SphereVerdict v = checkSpheres(s.spheres, sdata[scene], data, 0.0);
    bool hit = v == SphereVerdict::Collision;
    if (v == SphereVerdict::Unknown) {
      ++exact;
      hit = inCollision(s.world, cdata[scene], data, 0.0);
    }
    collisions += hit;
    benchmark::DoNotOptimize(hit);
    ++k;
  }
  state.counters["collision_rate"] = static_cast<double>(collisions) / static_cast<double>(k);
  state.counters["exact_rate"] = static_cast<double>(exact) / static_cast<double>(k);
}

void CheckConfiguration_Exact(benchmark::State& state) {
  const Fixture& f = fixture();
  Data data(f.model);
  std::vector<CollisionCheckData> cdata;
  for (const Scene& s : f.scenes) cdata.emplace_back(s.world);
  std::size_t k = 0;
  long collisions = 0;
  for (auto _ : state) {
    const std::size_t scene = k % f.scenes.size();
    forwardKinematics(f.model, data, f.states[k % f.states.size()]);
    const bool hit = inCollision(f.scenes[scene].world, cdata[scene], data, 0.0);
    collisions += hit;
    benchmark::DoNotOptimize(hit);
    ++k;
  }
  state.counters["collision_rate"] = static_cast<double>(collisions) / static_cast<double>(k);
}

// The floor of both: the forward kinematics of every body.
void ForwardKinematics(benchmark::State& state) {
  const Fixture& f = fixture();
  Data data(f.model);
  std::size_t k = 0;
  for (auto _ : state) {
    forwardKinematics(f.model, data, f.states[k++ % f.states.size()]);
    benchmark::DoNotOptimize(data.oMi.back().p);
  }
}

BENCHMARK(ForwardKinematics);
BENCHMARK(CheckConfiguration_Fast);
BENCHMARK(CheckConfiguration_Exact);

/// The console report, remembering each row's time per iteration.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) time[r.benchmark_name()] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> time;
};

}  // namespace
}  // namespace cosmos

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  cosmos::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto fast = reporter.time.find("CheckConfiguration_Fast");
  const auto exact = reporter.time.find("CheckConfiguration_Exact");
  if (fast != reporter.time.end() && exact != reporter.time.end() && fast->second > 0.0)
    std::printf("CheckConfiguration_Exact / CheckConfiguration_Fast = %.1f\n",
                exact->second / fast->second);
  benchmark::Shutdown();
  return 0;
}
