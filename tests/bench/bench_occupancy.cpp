// The PUMA 560's 17 link primitives against the room map (worlds/maps/room.bt, 2 cm voxels) at
// ρ0 = 0.1 m, at a few postures: the exact branch-and-bound query (occupancyDistance, what
// computeProximity uses) against the dynamicEDT3D field (edtDistance, surface samples 2 cm and
// 4 cm apart), and computeProximity with the room as its only obstacle, without and with the
// PUMA's self pairs. Counters: pairs within ρ0, narrow-phase calls, and for the field
// its largest distance error against the exact query and the pairs it gets wrong side of ρ0.
//
//   ./build/tests/bench_occupancy --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "collision/collision_model.hpp"
#include "collision/occupancy_map.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"

namespace {

using namespace cosmos;

constexpr double kRho0 = 0.1;  // [m]
const std::string kPuma = std::string(COSMOS_ROBOTS_DIR) + "/puma560.urdf";
const std::string kRoom = std::string(COSMOS_WORLDS_DIR) + "/maps/room.bt";

struct Posture {
  const char* name;
  std::array<double, 6> q;  // [rad]
};

// The robot at the origin, the table top at z = 0.42 for x in [0.40, 1.10], the pillar (r 0.15)
// at (0.2, −0.75), the floor at z = −0.04 (worlds/maps/room.scene).
const std::vector<Posture> kPostures = {
    {"upright", {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}},       // only the base, 4 cm over the floor
    {"over_table", {0.0, -0.2, -1.5, 0.0, 0.0, 0.0}},  // 12 primitives within ρ0
    {"by_pillar", {-1.2, -0.6, 0.3, 0.0, 0.0, 0.0}},   // 9
    {"reach_down", {2.4, -0.6, -2.1, 0.0, 1.0, 0.0}},  // 8, towards the floor
};

struct Setup {
  Model model = loadUrdf(kPuma);
  CollisionModel links = loadCollisionModel(model, kPuma);
  std::shared_ptr<const OccupancyMap> room = loadOccupancyMap(kRoom, "obstacle 'room'");
  // The arm's reach (0.9 m) and ρ0 with margin; the floor below.
  OccupancyEdt edt = makeOccupancyEdt(*room, Vector3(-1.2, -1.2, -0.16), Vector3(1.2, 1.2, 1.7),
                                      /*maxDistance=*/0.2);
  std::vector<std::vector<SE3>> oMg;  // per posture, per link geometry
  std::vector<Data> data;
  std::vector<EdtSamples> samples2cm, samples4cm;  // per link geometry

  Setup() {
    for (const LinkGeometry& g : links.geometries) {
      samples2cm.push_back(makeEdtSamples(g.shape, 0.02));
      samples4cm.push_back(makeEdtSamples(g.shape, 0.04));
    }
    for (const Posture& posture : kPostures) {
      Data d(model);
      forwardKinematics(model, d, Eigen::Map<const VectorX>(posture.q.data(), 6));
      std::vector<SE3> poses;
      for (const LinkGeometry& g : links.geometries) poses.push_back(d.oMi[g.body] * g.placement);
      oMg.push_back(poses);
      data.push_back(std::move(d));
    }
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

void exactQuery(benchmark::State& state, int p) {
  const Setup& s = setup();
  OccupancyQuery query;
  ShapeDistance out;
  int within = 0, exact = 0, penetrating = 0;
  for (auto _ : state) {
    within = exact = penetrating = 0;
    for (std::size_t g = 0; g < s.links.geometries.size(); ++g) {
      const bool found = occupancyDistance(*s.room, SE3{}, s.links.geometries[g].shape, s.oMg[p][g],
                                           kRho0, query, out);
      within += found;
      penetrating += found && out.distance < 0.0;
      exact += query.exactQueries;
    }
    benchmark::DoNotOptimize(out);
  }
  state.counters["within_rho0"] = within;
  state.counters["penetrating"] = penetrating;
  state.counters["narrow_phase_calls"] = exact;
}

void fieldQuery(benchmark::State& state, int p, bool fine) {
  const Setup& s = setup();
  const std::vector<EdtSamples>& samples = fine ? s.samples2cm : s.samples4cm;
  ShapeDistance out;
  int within = 0;
  for (auto _ : state) {
    within = 0;
    for (std::size_t g = 0; g < s.links.geometries.size(); ++g)
      within += edtDistance(s.edt, SE3{}, samples[g], s.oMg[p][g], kRho0, out);
    benchmark::DoNotOptimize(out);
  }
  // Accuracy against the exact query, outside the timing.
  OccupancyQuery query;
  ShapeDistance exact, field;
  double worst = 0.0;
  int wrongSide = 0;
  for (std::size_t g = 0; g < s.links.geometries.size(); ++g) {
    const Shape& shape = s.links.geometries[g].shape;
    const bool e = occupancyDistance(*s.room, SE3{}, shape, s.oMg[p][g], kRho0, query, exact);
    const bool f = edtDistance(s.edt, SE3{}, samples[g], s.oMg[p][g], kRho0, field);
    wrongSide += e != f;
    if (e && f) worst = std::max(worst, std::abs(field.distance - exact.distance));
  }
  int points = 0;
  for (const EdtSamples& e : samples) points += static_cast<int>(e.points.size());
  state.counters["within_rho0"] = within;
  state.counters["samples"] = points;
  state.counters["max_error_mm"] = 1e3 * worst;
  state.counters["wrong_side_of_rho0"] = wrongSide;
}

void computeProximityRoom(benchmark::State& state, int p, bool selfPairs) {
  const Setup& s = setup();
  CollisionModel world = s.links;
  if (!selfPairs) world.selfPairs.clear();
  world.addObstacle("room", Shape::occupancyMap(s.room), SE3{});
  CollisionData cdata(world);
  for (auto _ : state) {
    computeProximity(world, cdata, s.data[p], kRho0);
    benchmark::DoNotOptimize(cdata.count);
  }
  state.counters["within_rho0"] = cdata.count;
  state.counters["broad_phase_passed"] = cdata.narrowPhaseCount;
}

void loadRoom(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(loadOccupancyMap(kRoom));
  state.counters["occupied_leaves"] = setup().room->occupiedLeaves;
}

void buildField(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(
        makeOccupancyEdt(*setup().room, Vector3(-1.2, -1.2, -0.16), Vector3(1.2, 1.2, 1.7), 0.2));
}

int registerAll() {
  for (int p = 0; p < static_cast<int>(kPostures.size()); ++p) {
    const std::string name = kPostures[p].name;
    benchmark::RegisterBenchmark(("Exact/" + name).c_str(), exactQuery, p)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("Edt2cm/" + name).c_str(), fieldQuery, p, true)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("Edt4cm/" + name).c_str(), fieldQuery, p, false)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("ComputeProximity/" + name).c_str(), computeProximityRoom, p,
                                 false)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("ComputeProximityWithSelf/" + name).c_str(), computeProximityRoom,
                                 p, true)
        ->Unit(benchmark::kMicrosecond);
  }
  benchmark::RegisterBenchmark("LoadRoom", loadRoom)->Unit(benchmark::kMillisecond)->Iterations(3);
  benchmark::RegisterBenchmark("BuildEdt", buildField)
      ->Unit(benchmark::kMillisecond)
      ->Iterations(1);
  return 0;
}

const int registered = registerAll();

}  // namespace

BENCHMARK_MAIN();
