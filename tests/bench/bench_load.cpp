// Loading a world of many primitive obstacles (issue 19: 10⁵ of them in under 1 s), in stages:
// yaml-cpp's bare YAML::LoadFile of the file and its bare parse events (no handler work: the floor
// of any reader on yaml-cpp; the world reader builds its tree from the events), the located tree
// (loadWorldTree), `cosmos validate` (loadWorld: the WorldSpec and its start check, which
// registers every obstacle in FCL), and `cosmos run` up to its first tick (loadWorld, the seed's
// instance, the Episode's collision models and one step). The world: the PUMA of the bundled
// worlds and N spheres and boxes of 4-6 cm on a grid 3 m in front of it, written once to a
// temporary folder (outside the timing).
//
//   ./build/tests/bench_load --benchmark_filter=/100000
#include <benchmark/benchmark.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "app/run/episode.hpp"
#include "app/world/world_node.hpp"

namespace {

using namespace cosmos;

std::string gridWorld(int n) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("cosmos_bench_load_" + std::to_string(n) + ".yaml");
  {
    std::ofstream out(path);
    out << "include: " << COSMOS_WORLDS_DIR << "/common/puma560.yaml\n"
        << "simulation:\n  duration: 0.01\nobstacles:\n";
    for (int k = 0; k < n; ++k) {
      const double x = 3.0 + 0.1 * (k % 50), y = -2.5 + 0.1 * (k / 50 % 50), z = 0.1 * (k / 2500);
      const std::string at =
          "position: [" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z);
      if (k % 2 == 0) {
        out << "  o" << k << ": {type: box, size: [0.04, 0.04, 0.04], " << at << "]}\n";
      } else {
        out << "  o" << k << ": {type: sphere, radius: 0.03, " << at << "]}\n";
      }
    }
    out << "goals:\n  - position: [0.55, 0.45, 0.5]\n    tolerance: 0.01\n";
  }
  return path.string();
}

void yamlLoadFile(benchmark::State& state) {
  const std::string path = gridWorld(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(YAML::LoadFile(path));
}

// Parse events that do nothing.
struct NoHandler : YAML::EventHandler {
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

void yamlEvents(benchmark::State& state) {
  const std::string path = gridWorld(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    std::ifstream in(path);
    YAML::Parser parser(in);
    NoHandler handler;
    parser.HandleNextDocument(handler);
  }
}

void worldTree(benchmark::State& state) {
  const std::string path = gridWorld(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    Problems problems(path);
    benchmark::DoNotOptimize(loadWorldTree(path, problems));
  }
}

void validate(benchmark::State& state) {
  const std::string path = gridWorld(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(loadWorld(path));
}

void runToFirstTick(benchmark::State& state) {
  const std::string path = gridWorld(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    Episode episode(instantiateWorld(loadWorld(path), 0));
    benchmark::DoNotOptimize(episode.step());
  }
}

}  // namespace

BENCHMARK(yamlLoadFile)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(yamlEvents)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(worldTree)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(validate)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(runToFirstTick)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
