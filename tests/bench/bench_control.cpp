// One servo step of every controller on the Franka Panda (7 DOF, Pose task at panda_link8): the
// coefficient update (M⁻¹, C q̇ + g, g, J, J̇ q̇, Λ, μ, p, J̄, N, J†, M) plus the law, and the law
// alone, as at the servo rate of the two-level architecture; and one plant step. The constrained
// laws of mistry §II-III also with constraints and a passive joint: the Panda's hand held in a
// plane (z, two tilts; task x, y, yaw; joint 7 passive), and the §IV planar arm (tip x held, task
// y, joint 3 passive); the constrained plant step on the Panda.
//
//   ./build/tests/bench_control --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>

#include "core/controller_factory.hpp"
#include "core/kinematics.hpp"
#include "core/simulator.hpp"
#include "core/urdf.hpp"

namespace {

using namespace cosmos;

constexpr int kStates = 64;

struct Setup {
  Model model = loadUrdf(std::string(COSMOS_ROBOTS_DIR) + "/panda.urdf");
  std::vector<VectorX> q, v;
  std::vector<TaskReference> ref;
  Setup() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int s = 0; s < kStates; ++s) {
      VectorX qs(7), vs(7);
      for (int k = 0; k < 7; ++k) {
        const double lo = model.lowerPosition[k], hi = model.upperPosition[k];
        qs[k] = lo + (hi - lo) * (0.5 + 0.4 * u(rng));
        vs[k] = 0.5 * u(rng);
      }
      q.push_back(qs);
      v.push_back(vs);
      TaskReference r;
      r.p = Vector3(0.4 + 0.1 * u(rng), 0.1 * u(rng), 0.5 + 0.1 * u(rng));
      r.pd = Vector3(u(rng), u(rng), u(rng)) * 0.1;
      ref.push_back(r);
    }
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

ControllerConfig config(const Model& model) {
  ControllerConfig c;
  c.frame = model.frameIndex("panda_link8");
  c.task = TaskType::Pose;
  return c;
}

void servoStep(benchmark::State& state, const std::string& name, bool withCoefficients) {
  const Setup& s = setup();
  const auto controller = makeController(name, s.model, config(s.model));
  controller->reset(s.q[0], s.v[0]);
  VectorX tau(7);
  const VectorX none;
  int k = 0;
  for (auto _ : state) {
    const int i = k++ & (kStates - 1);
    if (withCoefficients) controller->updateCoefficients(s.q[i], s.v[i]);
    controller->computeTorque(s.q[i], s.v[i], s.ref[i], none, tau);
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
  }
}

void plantStep(benchmark::State& state, Integrator integrator) {
  const Setup& s = setup();
  PlantOptions options;
  options.integrator = integrator;
  Plant plant(s.model, options);
  plant.reset(s.q[0], s.v[0]);
  const VectorX tau = VectorX::Constant(7, 1.0);
  for (auto _ : state) {
    plant.step(tau);
    benchmark::DoNotOptimize(plant.q().data());
  }
}

// The constrained, underactuated configuration of one robot: `axes` of `frame` held where the
// frame is at q0, task `task` rows, joint nv − 1 passive.
ControllerConfig constrainedConfig(const Model& model, const VectorX& q0, const std::string& frame,
                                   const std::array<bool, 6>& axes,
                                   const std::array<bool, 6>& task) {
  Data data(model);
  forwardKinematics(model, data, q0);
  ControllerConfig c;
  c.frame = model.frameIndex(frame);
  c.task = TaskType::Pose;
  PointConstraint constraint;
  constraint.frame = c.frame;
  constraint.axes = axes;
  constraint.position = framePlacement(model, data, c.frame).p;
  constraint.orientation = Eigen::Quaterniond(framePlacement(model, data, c.frame).R);
  c.constrained.constraints = {constraint};
  c.constrained.passiveJoints = {model.nv - 1};
  c.constrained.taskAxes = task;
  return c;
}

ControllerConfig pandaPlane(const Model& model, const VectorX& q0) {
  return constrainedConfig(model, q0, "panda_link8", {false, false, true, true, true, false},
                           {true, true, false, false, false, true});
}

void constrainedPandaStep(benchmark::State& state, const std::string& name) {
  const Setup& s = setup();
  const auto controller = makeController(name, s.model, pandaPlane(s.model, s.q[0]));
  controller->reset(s.q[0], s.v[0]);
  VectorX tau(7);
  const VectorX none;
  int k = 0;
  for (auto _ : state) {
    const int i = k++ & (kStates - 1);
    controller->updateCoefficients(s.q[i], s.v[i]);
    controller->computeTorque(s.q[i], s.v[i], s.ref[i], none, tau);
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
  }
}

void constrainedPlanarStep(benchmark::State& state, const std::string& name) {
  static const Model model = loadUrdf(std::string(COSMOS_ROBOTS_DIR) + "/planar3.urdf");
  const VectorX q = Vector3(1.0, 2.3, -0.8), v = Vector3(0.1, -0.2, 0.3);
  ControllerConfig c = constrainedConfig(model, q, "tip", {true, false, false, false, false, false},
                                         {false, true, false, false, false, false});
  c.task = TaskType::Position;
  const auto controller = makeController(name, model, c);
  controller->reset(q, v);
  TaskReference ref;
  ref.p = c.constrained.constraints[0].position - Vector3(0.0, 1.0, 0.0);
  VectorX tau(3);
  const VectorX none;
  for (auto _ : state) {
    controller->updateCoefficients(q, v);
    controller->computeTorque(q, v, ref, none, tau);
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
  }
}

void constrainedPlantStep(benchmark::State& state) {
  const Setup& s = setup();
  PlantOptions options;
  options.constraints = pandaPlane(s.model, s.q[0]).constrained.constraints;
  Plant plant(s.model, options);
  plant.reset(s.q[0], VectorX::Zero(7));
  const VectorX tau = VectorX::Constant(7, 1.0);
  for (auto _ : state) {
    plant.step(tau);
    benchmark::DoNotOptimize(plant.q().data());
  }
}

const int registered = [] {
  for (const std::string& name : mistryControllerNames()) {
    benchmark::RegisterBenchmark(("Panda/constrained_step/" + name).c_str(),
                                 [name](benchmark::State& st) { constrainedPandaStep(st, name); });
    benchmark::RegisterBenchmark(("Planar3/constrained_step/" + name).c_str(),
                                 [name](benchmark::State& st) { constrainedPlanarStep(st, name); });
  }
  benchmark::RegisterBenchmark("Panda/plant/constrained_semi_implicit_euler", constrainedPlantStep);
  for (const std::string& name : controllerNames()) {
    if (name == "computed_torque" || name == "pd_gravity") {
      benchmark::RegisterBenchmark(("Panda/servo/" + name).c_str(),
                                   [name](benchmark::State& st) { servoStep(st, name, false); });
      continue;
    }
    benchmark::RegisterBenchmark(("Panda/step/" + name).c_str(),
                                 [name](benchmark::State& st) { servoStep(st, name, true); });
    benchmark::RegisterBenchmark(("Panda/servo/" + name).c_str(),
                                 [name](benchmark::State& st) { servoStep(st, name, false); });
  }
  benchmark::RegisterBenchmark("Panda/plant/semi_implicit_euler", [](benchmark::State& st) {
    plantStep(st, Integrator::SemiImplicitEuler);
  });
  benchmark::RegisterBenchmark(
      "Panda/plant/rk4", [](benchmark::State& st) { plantStep(st, Integrator::RungeKutta4); });
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
