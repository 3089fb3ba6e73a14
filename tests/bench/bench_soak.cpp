// The soak benchmark of issue 19 (not a unit test: it reports, it does not assert).
//
// Soak/<robot>/<law>/<mapping>: one random state per iteration on the PUMA 560 (frame link6) and
// the Panda (panda_link8), Pose task, through the whole servo step (fields/servo_step.hpp, the
// coefficients every tick, the controller reset at the state): q uniform over the joint limits
// widened by 0.2 rad, one state in three exactly singular (PUMA: q5 = 0 and q3 at the elbow
// singularity, found once as the q3 where the 3×3 Jacobian of the wrist centre on q1-q3 is most
// nearly singular; Panda: stretched, q = 0, q4 past its upper limit), q̇ uniform within ±2× the
// velocity limits, and 1-4 spheres and boxes kept only if within ρ0 = 0.1 m of the arm (some
// penetrating). Counters: `states`, `non_finite` (states with a non-finite commanded torque),
// `status_non_finite` (states where the step replaced a non-finite term, ServoStatus::NonFinite),
// `max_torque_over_limit` (max_i |Γ_i| / effort_i before saturation) and `applied_over_limit`
// (states whose saturated torque exceeds an effort limit: 0 by construction of the saturation).
//
// Worlds/<n>: n random worlds run to completion through the real Episode: the PUMA (puma_box.yaml)
// or the Panda (panda_floor.yaml) with their obstacles replaced by 0-6 random spheres and boxes,
// 1-3 random goals, a random start within the limits, the servo at 1 kHz, 500 Hz or 225 Hz
// (coefficients at 100 Hz), a random law among the soaked ones but the joint-space baselines, a
// random seed, 3 s. Counters: `crashes` (exceptions but LoadError), `load_errors` (worlds the
// Episode rejected, the first one's message as the label), `diverged`, `past_limit` (recorded
// samples with a joint past its position limit by more than 1e-6 rad) and `max_past_limit` [rad],
// `joint_stops`.
//
// 10⁷ states (60 rows: 166 667 each) and 1 000 worlds:
//   ./build/tests/bench_soak --soak_states=166667 --soak_worlds=1000
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "app/run/episode.hpp"
#include "core/controller_factory.hpp"
#include "core/error.hpp"
#include "core/jacobian.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"
#include "fields/servo_step.hpp"

namespace {

using namespace cosmos;

const std::string kRobots = COSMOS_ROBOTS_DIR;
const std::string kWorlds = COSMOS_WORLDS_DIR;

struct Robot {
  std::string urdf, frame;
  Model model;
  CollisionModel arm;
  VectorX singular;  ///< the exactly singular configuration (NaN entries are drawn)

  Robot(const std::string& file, const std::string& frameName)
      : urdf(kRobots + "/" + file),
        frame(frameName),
        model(loadUrdf(urdf)),
        arm(loadCollisionModel(model, urdf)),
        singular(VectorX::Constant(model.nq, std::nan(""))) {}
};

/// PUMA: q5 = 0 (wrist) and q3 where |det| of the wrist centre's Jacobian on q1-q3 is smallest.
Robot puma() {
  Robot r("puma560.urdf", "link6");
  Data data(r.model);
  Matrix6X J(6, r.model.nv);
  VectorX q = VectorX::Zero(r.model.nq);
  q[1] = 0.5;
  double best = INFINITY;
  for (double q3 = r.model.lowerPosition[2]; q3 <= r.model.upperPosition[2]; q3 += 1e-4) {
    q[2] = q3;
    computeFrameJacobian(r.model, data, q, r.model.frameIndex(r.frame), J);
    const double det = std::abs(J.topLeftCorner<3, 3>().determinant());
    if (det < best) {
      best = det;
      r.singular[2] = q3;
    }
  }
  r.singular[4] = 0.0;
  return r;
}

Robot panda() {
  Robot r("panda.urdf", "panda_link8");
  r.singular.setZero();
  return r;
}

const Robot& robot(bool isPuma) {
  static const Robot p = puma(), f = panda();
  return isPuma ? p : f;
}

ControllerConfig config(const Robot& r) {
  ControllerConfig c;
  c.frame = r.model.frameIndex(r.frame);
  c.task = TaskType::Pose;
  return c;
}

/// The laws of the factory that build on a fixed-base arm without a world's constraints.
const std::vector<std::string>& soakedLaws() {
  static const std::vector<std::string> laws = [] {
    std::vector<std::string> ok;
    for (const std::string& name : controllerNames()) {
      try {
        makeController(name, robot(true).model, config(robot(true)));
        ok.push_back(name);
      } catch (const std::exception&) {
      }
    }
    return ok;
  }();
  return laws;
}

void soak(benchmark::State& state, bool isPuma, const std::string& law, FieldMapping mapping) {
  const Robot& r = robot(isPuma);
  const Model& model = r.model;
  const auto controller = makeController(law, model, config(r));
  FieldOptions fields;  // ρ0 = 0.1 m
  fields.mapping = mapping;
  fields.damping = true;
  std::mt19937_64 rng(std::hash<std::string>{}(law) + (isPuma ? 1 : 2) +
                      (mapping == FieldMapping::Decoupled ? 10 : 0));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto pm = [&] { return 2.0 * u(rng) - 1.0; };
  VectorX q(model.nq), v(model.nv);
  long states = 0, nonFinite = 0, replaced = 0, appliedOver = 0, active = 0;
  double maxRatio = 0.0;
  for (auto _ : state) {
    const bool singular = states % 3 == 0;
    for (int k = 0; k < model.nq; ++k) {
      const double lo = model.lowerPosition[k] - 0.2, hi = model.upperPosition[k] + 0.2;
      q[k] = singular && !std::isnan(r.singular[k]) ? r.singular[k] : lo + (hi - lo) * u(rng);
    }
    for (int k = 0; k < model.nv; ++k) v[k] = 2.0 * model.velocityLimit[k] * pm();
    // Candidate obstacles beside random link origins; those within ρ0 of the arm are kept.
    Data data(model);
    forwardKinematics(model, data, q);
    CollisionModel candidates = r.arm, world = r.arm;
    const int count = 1 + static_cast<int>(rng() % 4);
    for (int o = 0; o < 2 * count; ++o) {
      const LinkGeometry& g = r.arm.geometries[rng() % r.arm.geometries.size()];
      const double size = 0.02 + 0.06 * u(rng);
      const Vector3 centre = (data.oMi[g.body] * g.placement).p +
                             (0.2 * u(rng)) * Vector3(pm(), pm(), pm()).normalized();
      candidates.addObstacle(std::to_string(o),
                             o % 2 == 0 ? Shape::sphere(size) : Shape::box(size, size, size),
                             SE3{Matrix3::Identity(), centre});
    }
    CollisionData probe(candidates);
    computeProximity(candidates, probe, data, proximityRange(fields));
    for (int p = 0; p < probe.count; ++p) {
      const int index = probe.proximities[p].obstacle;
      if (index < 0 || static_cast<int>(world.obstacles.size()) >= count) continue;
      const Obstacle& o = candidates.obstacles[index];
      if (std::none_of(world.obstacles.begin(), world.obstacles.end(),
                       [&](const Obstacle& w) { return w.name == o.name; }))
        world.addObstacle(o.name, o.shape, o.pose);
    }
    const ServoModel servo(model, world, fields, 1e-3);
    controller->reset(q, v);
    ServoData step(servo, *controller);
    TaskReference reference;
    reference.p = Vector3(0.6 * pm(), 0.6 * pm(), 0.3 + 0.6 * u(rng));
    reference.orientation = Eigen::Quaterniond::UnitRandom();
    replaced += servoStep(servo, step, q, v, reference, 0.0) == ServoStatus::NonFinite ? 1 : 0;
    ++states;
    active += step.fields.status.activePairs;
    if (!step.tau.allFinite()) {
      ++nonFinite;
      continue;
    }
    const VectorX ratio = step.tau.cwiseAbs().cwiseQuotient(model.effortLimit);
    maxRatio = std::max(maxRatio, ratio.maxCoeff());
    if ((step.applied.cwiseAbs() - model.effortLimit).maxCoeff() > 0.0) ++appliedOver;
  }
  state.counters["states"] = static_cast<double>(states);
  state.counters["non_finite"] = static_cast<double>(nonFinite);
  state.counters["status_non_finite"] = static_cast<double>(replaced);
  state.counters["max_torque_over_limit"] = maxRatio;
  state.counters["applied_over_limit"] = static_cast<double>(appliedOver);
  state.counters["active_pairs"] =
      benchmark::Counter(static_cast<double>(active), benchmark::Counter::kAvgIterations);
}

/// A random world from the PUMA's or the Panda's bundled one.
WorldSpec randomWorld(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto pm = [&] { return 2.0 * u(rng) - 1.0; };
  const bool isPuma = rng() % 2 == 0;
  WorldSpec w = loadWorld(kWorlds + (isPuma ? "/puma_box.yaml" : "/panda_floor.yaml"));
  w.planner.mode = PlannerMode::Never;
  w.simulation.duration = 3.0;
  w.simulation.seed = rng();
  const double rates[3][2] = {{0.0, 0.0}, {500.0, 0.0}, {225.0, 100.0}};
  const int rate = static_cast<int>(rng() % 3);
  w.simulation.rates = {rates[rate][0], rates[rate][1]};
  // The joint-space baselines take no task-space goal: the Episode rejects them (LoadError).
  std::vector<std::string> laws = soakedLaws();
  std::erase_if(
      laws, [](const std::string& law) { return law == "computed_torque" || law == "pd_gravity"; });
  w.controller.law = laws[rng() % laws.size()];
  for (int k = 0; k < w.robot.q0.size(); ++k)
    w.robot.q0[k] = w.robot.qLower[k] + (w.robot.qUpper[k] - w.robot.qLower[k]) * u(rng);
  w.robot.q0Range.setZero();
  w.obstacles.clear();
  const int obstacles = static_cast<int>(rng() % 7);
  for (int o = 0; o < obstacles; ++o) {
    ObstacleSpec s;
    s.name = std::to_string(o);
    const double size = 0.03 + 0.1 * u(rng);
    s.shape = o % 2 == 0 ? Shape::sphere(size) : Shape::box(size, size, size);
    s.pose.p = Vector3(0.8 * pm(), 0.8 * pm(), 0.2 + 0.8 * u(rng));
    w.obstacles.push_back(s);
  }
  const GoalSpec goal = w.goals.front();
  w.goals.clear();
  const int goals = 1 + static_cast<int>(rng() % 3);
  for (int g = 0; g < goals; ++g) {
    GoalSpec s = goal;
    s.position = Vector3(0.7 * pm(), 0.7 * pm(), 0.2 + 0.6 * u(rng));
    s.positionRange.setZero();
    w.goals.push_back(s);
  }
  return w;
}

void worlds(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  long crashes = 0, loadErrors = 0, diverged = 0, pastLimit = 0, stops = 0, runs = 0;
  double maxPast = 0.0;
  std::mt19937_64 rng(19);
  for (auto _ : state) {
    for (int i = 0; i < n; ++i) {
      const WorldSpec world = randomWorld(rng);
      EpisodeOptions options;
      options.record = true;
      try {
        Episode episode(instantiateWorld(world, world.simulation.seed), options);
        const EpisodeResult result = episode.run();
        ++runs;
        diverged += result.diverged ? 1 : 0;
        stops += result.jointStops;
        const Recording& rec = result.recording;
        const Model& model = episode.model();
        for (int s = 0; s < rec.samples(); ++s) {
          double past = 0.0;
          for (int k = 0; k < rec.nq; ++k) {
            const double qk = rec.q[static_cast<std::size_t>(s * rec.nq + k)];
            past = std::max({past, model.lowerPosition[k] - qk, qk - model.upperPosition[k]});
          }
          maxPast = std::max(maxPast, past);
          pastLimit += past > 1e-6 ? 1 : 0;
        }
      } catch (const LoadError& e) {
        if (loadErrors++ == 0) state.SetLabel(std::string("first load error: ") + e.what());
      } catch (const std::exception&) {
        ++crashes;
      }
    }
  }
  state.counters["worlds"] = static_cast<double>(runs + loadErrors + crashes);
  state.counters["crashes"] = static_cast<double>(crashes);
  state.counters["load_errors"] = static_cast<double>(loadErrors);
  state.counters["diverged"] = static_cast<double>(diverged);
  state.counters["past_limit"] = static_cast<double>(pastLimit);
  state.counters["max_past_limit"] = maxPast;
  state.counters["joint_stops"] = static_cast<double>(stops);
}

/// Registers the rows: `states` per soak row (0: as many as --benchmark_min_time gives), one
/// Worlds row of `count` worlds.
void registerRows(long states, int count) {
  for (const bool isPuma : {true, false})
    for (const std::string& law : soakedLaws())
      for (const FieldMapping mapping : {FieldMapping::Jacobian, FieldMapping::Decoupled}) {
        const std::string name = std::string("Soak/") + (isPuma ? "puma/" : "panda/") + law +
                                 (mapping == FieldMapping::Jacobian ? "/jacobian" : "/decoupled");
        auto* row = benchmark::RegisterBenchmark(
            name.c_str(), [=](benchmark::State& st) { soak(st, isPuma, law, mapping); });
        row->Unit(benchmark::kMicrosecond);
        if (states > 0) row->Iterations(states);
      }
  benchmark::RegisterBenchmark("Worlds", worlds)
      ->Arg(count)
      ->Iterations(1)
      ->Unit(benchmark::kSecond);
}

}  // namespace

/// --soak_states=N and --soak_worlds=N (default 100), then Google Benchmark's flags.
int main(int argc, char** argv) {
  long states = 0;
  int count = 100;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--soak_states=", 0) == 0)
      states = std::stol(arg.substr(14));
    else if (arg.rfind("--soak_worlds=", 0) == 0)
      count = std::stoi(arg.substr(14));
    else
      argv[kept++] = argv[i];
  }
  argc = kept;
  registerRows(states, count);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
