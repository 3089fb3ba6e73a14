// The real-time factor of every bundled world: one whole episode (seed 0) per iteration, the
// setup (URDF, collision world, fields) outside the timing; `rtf` = simulated seconds per CPU
// second. And a batch of the PUMA box world on 1 and 2 threads (wall time), to see it scale.
//
//   ./build/tests/bench_worlds --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

#include "app/commands/batch.hpp"
#include "app/run/episode.hpp"

namespace {

using namespace cosmos;

const std::string kWorlds = COSMOS_WORLDS_DIR;

void worldEpisode(benchmark::State& state, const std::string& name) {
  const WorldSpec world = instantiateWorld(loadWorld(kWorlds + "/" + name + ".yaml"), 0);
  double simulated = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    auto episode = std::make_unique<Episode>(world);
    state.ResumeTiming();
    while (episode->step()) {
    }
    state.PauseTiming();
    simulated += episode->time();
    episode.reset();
    state.ResumeTiming();
  }
  state.counters["sim_s"] = simulated / static_cast<double>(state.iterations());
  state.counters["rtf"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void batchOfPumaBox(benchmark::State& state) {
  BatchOptions options;
  options.worlds = {kWorlds + "/puma_box.yaml"};
  options.seeds = 8;
  options.jobs = static_cast<int>(state.range(0));
  double simulated = 0.0;
  for (auto _ : state) {
    const BatchReport report = runBatch(options, nullptr);
    for (const BatchRun& r : report.runs) simulated += r.summary["sim_time"].get<double>();
  }
  state.counters["rtf"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(worldEpisode, puma_box, std::string("puma_box"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(worldEpisode, puma_sphere, std::string("puma_sphere"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(worldEpisode, puma_trap, std::string("puma_trap"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(worldEpisode, puma_trap_planner, std::string("puma_trap_planner"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(worldEpisode, puma_room, std::string("puma_room"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(worldEpisode, panda_figure8, std::string("panda_figure8"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(worldEpisode, panda_shelf, std::string("panda_shelf"))
    ->Unit(benchmark::kMillisecond);
// The contact worlds (issue 17's target: ≥ 200× real time on one core).
BENCHMARK_CAPTURE(worldEpisode, puma_press, std::string("puma_press"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(worldEpisode, puma_wipe, std::string("puma_wipe"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(worldEpisode, panda_insert, std::string("panda_insert"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK(batchOfPumaBox)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
