// Identification of the Panda from 60 s of excitation at 1 kHz (60 001 samples, 77 parameters):
// the regressor stacked into normal equations, then the identifiable subspace, OLS and the
// projection onto the consistent set (core/identification.hpp). Target: the whole ≤ 2 s on one
// core (issue 18).
#include <benchmark/benchmark.h>

#include <random>

#include "core/excitation.hpp"
#include "core/urdf.hpp"

namespace {

using namespace cosmos;

struct Problem {
  Model panda = loadUrdf(std::string(COSMOS_ROBOTS_DIR) + "/panda.urdf");
  RegressorLayout layout = makeRegressorLayout(panda, {});
  IdentificationSamples samples;
  Problem() {
    std::mt19937 rng(0);
    const FourierTrajectory f = makeExcitation(panda, layout, {}, rng);
    samples = simulateExcitation(panda, f, 60.0, 1000.0, 1.0, {}, rng);
  }
};

const Problem& problem() {
  static const Problem p;
  return p;
}

void identify(const Problem& p, benchmark::State& state, bool stack, bool solve) {
  const NormalEquations stacked = stackRegressor(p.panda, p.layout, p.samples);
  const IdentificationOptions options;
  const VectorX prior = modelParameters(p.panda, p.layout);
  for (auto _ : state) {
    const NormalEquations normal = stack ? stackRegressor(p.panda, p.layout, p.samples) : stacked;
    if (!solve) {
      benchmark::DoNotOptimize(normal.WtW.data());
      continue;
    }
    const IdentifiableSubspace s = identifiableSubspace(normal, options.rankTolerance);
    const VectorX ols = solveLeastSquares(normal, s, prior);
    const ProjectionResult r = projectConsistent(normal, s, p.layout, ols, prior, options);
    benchmark::DoNotOptimize(r.theta.data());
  }
}

void Identify_Panda60s1kHz(benchmark::State& state) { identify(problem(), state, true, true); }
void StackRegressor_Panda60s1kHz(benchmark::State& state) {
  identify(problem(), state, true, false);
}
void SubspaceOlsProjection_Panda(benchmark::State& state) {
  identify(problem(), state, false, true);
}

BENCHMARK(Identify_Panda60s1kHz)->Unit(benchmark::kMillisecond);
BENCHMARK(StackRegressor_Panda60s1kHz)->Unit(benchmark::kMillisecond);
BENCHMARK(SubspaceOlsProjection_Panda)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
