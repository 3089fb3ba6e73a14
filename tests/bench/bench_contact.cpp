// One plant step of the PUMA 560 (semi-implicit Euler: one dynamics evaluation) with 20 contact
// points pressing into planes, against the same step without contact: the difference is one
// contact evaluation for 20 link–obstacle pairs (core/contact.hpp: M⁻¹ and the viscosity caps,
// then per contact its point Jacobian, Hunt-Crossley and friction force and J_Pᵀ f), on top of
// the proximity query that finds the pairs (bench_collision).
//
//   ./build/tests/bench_contact --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <vector>

#include "core/kinematics.hpp"
#include "core/simulator.hpp"
#include "core/urdf.hpp"

namespace {

using namespace cosmos;

void plantStep(benchmark::State& state) {
  const Model model = loadUrdf(std::string(COSMOS_ROBOTS_DIR) + "/puma560.urdf");
  VectorX q(6);
  q << 0.3, 0.45, -3.3, 0.1, -0.5, 0.2;
  Data data(model);
  forwardKinematics(model, data, q);
  // Every moving body gets contacts spread over its length, each 0.1 mm into a plane through it.
  std::vector<ContactPoint> contacts;
  const int count = static_cast<int>(state.range(0));
  ContactMaterial material;
  material.friction = 0.5;
  for (int k = 0; k < count; ++k) {
    ContactPoint c;
    c.body = 1 + k % (model.nbodies - 1);
    c.point = Vector3(0.01 * k, 0.0, 0.02);
    c.normal = Vector3(0.0, (k % 2 == 0) ? 1.0 : -1.0, 1.0).normalized();
    c.surfacePoint = data.oMi[c.body].actPoint(c.point) + 1e-4 * c.normal;
    c.material = material;
    contacts.push_back(c);
  }
  Plant plant(model, PlantOptions{});
  plant.setContacts(contacts);
  const VectorX v = VectorX::Constant(6, 0.01);
  const VectorX tau = VectorX::Zero(6);
  for (auto _ : state) {
    plant.reset(q, v);
    benchmark::DoNotOptimize(plant.step(tau));
  }
}
BENCHMARK(plantStep)->Arg(0)->Arg(20);

}  // namespace

BENCHMARK_MAIN();
