// The closed-loop plant (core/simulator.hpp): properties, not snapshots.
//
// - A frictionless unactuated plant conserves E = T + V (core/energy.hpp) to the integrator's
//   accuracy. The classical RK4 has local error O(dt⁵)
//   and global error O(dt⁴) (Hairer, Nørsett & Wanner, "Solving ODEs I", §II.1-II.3): halving dt
//   divides the drift by ≈ 16. On the floating base the Munthe-Kaas bracket terms keep it fourth
//   order (without them the Lie-group RK4 is second order, error ratio ≈ 4). Semi-implicit Euler
//   is first order and, with a configuration-dependent M, not symplectic: its energy error is
//   O(dt) over a fixed time (ratio ≈ 2 on halving dt).
// - Viscous friction −b q̇ makes dE/dt = −q̇ᵀ B q̇ ≤ 0; saturation clamps to ±effortLimit and
//   counts; a push F over [t₀, t₁) on a free body changes its linear momentum by F (t₁ − t₀)
//   (Newton's second law for the centre of mass, whatever the point of application).
// - Same seed → bit-identical closed loop; the servo and coefficient rates of khatib §3, §7.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "core/aba.hpp"
#include "core/energy.hpp"
#include "core/kinematics.hpp"
#include "core/simulator.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

double totalEnergy(const Model& model, Data& data, const VectorX& q, const VectorX& v) {
  forwardKinematics(model, data, q, v);
  return kineticEnergy(model, data, v) + potentialEnergy(model, data);
}

struct EnergyRun {
  double maxDrift = 0.0;     ///< max_t |E(t) − E(0)| [J]
  double peakKinetic = 0.0;  ///< max_t T(t) [J]: the energy scale of the motion
};

// The model with its position limits removed: the plant's joint stops, inelastic, would take
// energy out of the free motion the energy checks measure.
Model withoutStops(Model model) {
  model.lowerPosition.setConstant(-std::numeric_limits<double>::infinity());
  model.upperPosition.setConstant(std::numeric_limits<double>::infinity());
  return model;
}

// Zero torque from a random state (seeded, within the joint limits), effort limits and joint stops
// off.
EnergyRun runUnactuated(const Model& model, Integrator integrator, double dt, double duration,
                        const VectorX& friction = {}, std::vector<double>* energies = nullptr) {
  PlantOptions options;
  options.dt = dt;
  options.integrator = integrator;
  options.limitEffort = false;
  options.viscousFriction = friction;
  Plant plant(withoutStops(model), options);
  std::mt19937 rng(3);
  const VectorX q0 = test::randomConfiguration(model, rng);
  const VectorX v0 = test::randomVector(model.nv, rng, 1.0);
  plant.reset(q0, v0);
  Data data(model);
  const double E0 = totalEnergy(model, data, q0, v0);
  EnergyRun run;
  run.peakKinetic = kineticEnergy(model, data, v0);
  if (energies != nullptr) energies->assign(1, E0);
  const VectorX zero = VectorX::Zero(model.nv);
  const long n = std::lround(duration / dt);
  for (long k = 0; k < n; ++k) {
    EXPECT_EQ(plant.step(zero), StepStatus::Ok);
    const double E = totalEnergy(model, data, plant.q(), plant.v());
    run.maxDrift = std::max(run.maxDrift, std::abs(E - E0));
    run.peakKinetic = std::max(run.peakKinetic, kineticEnergy(model, data, plant.v()));
    if (energies != nullptr) energies->push_back(E);
  }
  return run;
}

Model spaceRobotWithoutGravity() {
  Model model = test::loadRobot("space_robot.urdf");
  model.gravity.setZero();
  return model;
}

// One free-floating rigid box: m = 2 kg, centre of mass off the body origin, distinct principal
// moments (an asymmetric top), zero gravity.
Model freeBody() {
  Model model;
  model.gravity.setZero();
  const Matrix3 Ic = Vector3(0.1, 0.3, 0.35).asDiagonal();
  model.addBody(0, JointType::Floating, Vector3::Zero(), SE3{},
                Inertia::fromMassComInertia(2.0, Vector3(0.1, -0.05, 0.2), Ic), "box", "free");
  return model;
}

// A rod pendulum about y: m = 1 kg at 0.5 m along x, so q > 0 lowers it under gravity −z, with
// position limits [lower, upper] (infinite: a continuous joint).
Model pendulum(double lower, double upper) {
  Model model;
  JointLimits limits;
  limits.lower = lower;
  limits.upper = upper;
  const Matrix3 Ic = Vector3(1e-4, 0.02, 0.02).asDiagonal();
  model.addBody(0, JointType::Revolute, Vector3::UnitY(), SE3{},
                Inertia::fromMassComInertia(1.0, Vector3(0.5, 0.0, 0.0), Ic), "rod", "hinge",
                limits);
  return model;
}

bool bitIdentical(const VectorX& a, const VectorX& b) {
  return a.size() == b.size() && (a.array() == b.array()).all();
}

TEST(SimulatorEnergy, RungeKutta4ConservesEnergy) {
  // Panda under gravity, falling freely from a random state: T peaks near 75 J with joint speeds up
  // to 54 rad/s. The RK4 drift over 2 s at 1 ms is 3e-8 of that scale (≤ 5e-7 over seeds 1-7);
  // bound 1e-5.
  const EnergyRun panda =
      runUnactuated(test::loadRobot("panda.urdf"), Integrator::RungeKutta4, 1e-3, 2.0);
  EXPECT_LT(panda.maxDrift, 1e-5 * panda.peakKinetic) << "peak T " << panda.peakKinetic << " J";
  // The space robot (peak T 474 J, |q̇| ≤ 9 rad/s) drifts 5e-12 of T; bound 1e-10.
  const EnergyRun space =
      runUnactuated(spaceRobotWithoutGravity(), Integrator::RungeKutta4, 1e-3, 2.0);
  EXPECT_LT(space.maxDrift, 1e-10 * space.peakKinetic) << "peak T " << space.peakKinetic << " J";
}

TEST(SimulatorEnergy, RungeKutta4DriftShrinksAsDtToTheFourth) {
  // Global error O(dt⁴): halving dt divides the drift by ≈ 16; > 8 leaves room for the
  // pre-asymptotic terms and rules out a third-order (or lower) method.
  for (const Model& model : {test::loadRobot("panda.urdf"), spaceRobotWithoutGravity()}) {
    SCOPED_TRACE(model.name);
    const double coarse = runUnactuated(model, Integrator::RungeKutta4, 2e-3, 2.0).maxDrift;
    const double fine = runUnactuated(model, Integrator::RungeKutta4, 1e-3, 2.0).maxDrift;
    EXPECT_GT(coarse / fine, 8.0) << "drift " << coarse << " J at 2 ms, " << fine << " J at 1 ms";
  }
}

TEST(SimulatorEnergy, RungeKutta4IsFourthOrderOnTheFloatingBase) {
  // A spinning asymmetric top, state error after 1 s against a 0.1 ms reference: the error ratio
  // on halving dt is ≈ 16 with the dexp⁻¹ bracket terms and ≈ 4 without them.
  const Model model = freeBody();
  VectorX v0(6);
  v0 << 0.3, -0.2, 0.1, 1.0, 5.0, 0.5;
  const auto finalState = [&](double dt) {
    PlantOptions options;
    options.dt = dt;
    options.integrator = Integrator::RungeKutta4;
    Plant plant(model, options);
    plant.reset(model.neutralConfiguration(), v0);
    const VectorX zero = VectorX::Zero(6);
    for (long k = 0, n = std::lround(1.0 / dt); k < n; ++k) plant.step(zero);
    VectorX x(13);
    x << plant.q(), plant.v();
    return x;
  };
  const VectorX reference = finalState(1e-4);
  const double coarse = (finalState(4e-3) - reference).norm();
  const double fine = (finalState(2e-3) - reference).norm();
  EXPECT_GT(coarse / fine, 12.0) << coarse << " at 4 ms, " << fine << " at 2 ms";
  EXPECT_LT(fine, 1e-7);  // measured 1.2e-9 (and 1.9e-8 at 4 ms): a small error constant
}

TEST(SimulatorEnergy, SemiImplicitEulerDriftIsBoundedAndFirstOrder) {
  // First order and, with M(q), not symplectic in (q, q̇): the energy error over a fixed time is
  // O(dt), not bounded uniformly in time. At 1 ms over 2 s:
  // - the smoothly moving space robot drifts 0.17 % of its peak kinetic energy (bound 0.5 %), and
  //   halving dt halves the drift (measured ratio 2.03; band [1.5, 3]);
  // - the freely falling Panda spins its wrist up to 54 rad/s, so q̈ dt is large and the motion
  //   chaotic: 9.7 % (bound 20 %). Its drift is not yet asymptotic in dt (the ratio on halving dt
  //   ranges 0.8-10 over seeds), so only the bound is checked; use RK4 where energy matters.
  const Model space = spaceRobotWithoutGravity();
  const EnergyRun coarse = runUnactuated(space, Integrator::SemiImplicitEuler, 1e-3, 2.0);
  const EnergyRun fine = runUnactuated(space, Integrator::SemiImplicitEuler, 5e-4, 2.0);
  EXPECT_LT(coarse.maxDrift, 5e-3 * coarse.peakKinetic);
  const double ratio = coarse.maxDrift / fine.maxDrift;
  EXPECT_GT(ratio, 1.5);
  EXPECT_LT(ratio, 3.0);
  const EnergyRun panda =
      runUnactuated(test::loadRobot("panda.urdf"), Integrator::SemiImplicitEuler, 1e-3, 2.0);
  EXPECT_LT(panda.maxDrift, 0.2 * panda.peakKinetic);
}

TEST(SimulatorFriction, ViscousFrictionDissipatesEnergyMonotonically) {
  // dE/dt = −q̇ᵀ B q̇ ≤ 0. Per RK4 step the energy may rise only by the integrator's local error,
  // allowed 1e-8 J (the unactuated Panda drifts 2.5e-6 J over all 2000 steps); measured, every
  // step loses at least 3.9e-4 J (Panda) and 1.6e-3 J (space robot).
  for (const Model& model : {test::loadRobot("panda.urdf"), spaceRobotWithoutGravity()}) {
    SCOPED_TRACE(model.name);
    VectorX b = VectorX::Constant(model.nv, 0.5);
    if (model.hasFloatingBase()) b.head<6>().setZero();  // the base floats freely
    std::vector<double> E;
    runUnactuated(model, Integrator::RungeKutta4, 1e-3, 2.0, b, &E);
    for (std::size_t k = 1; k < E.size(); ++k) {
      ASSERT_LE(E[k], E[k - 1] + 1e-8) << "step " << k;
    }
    EXPECT_LT(E.back(), E.front() - 1e-3);  // and friction did remove energy [J]
  }
}

TEST(SimulatorSaturation, ClampsToTheEffortLimitAndCountsEachJointTick) {
  const Model model = test::loadRobot("panda.urdf");
  PlantOptions options;
  options.viscousFriction = VectorX::Constant(model.nv, 0.2);  // applied after saturation
  Plant plant(model, options);
  plant.reset(model.neutralConfiguration(), VectorX::Zero(model.nv));
  // Even joints ask twice their limit (alternating sign), odd joints half of it.
  VectorX command(model.nv), expected(model.nv);
  long overLimit = 0;
  for (int k = 0; k < model.nv; ++k) {
    const double limit = model.effortLimit[k];
    const double sign = k % 4 == 0 ? 1.0 : -1.0;
    command[k] = sign * (k % 2 == 0 ? 2.0 : 0.5) * limit;
    expected[k] = k % 2 == 0 ? sign * limit : command[k];
    overLimit += k % 2 == 0 ? 1 : 0;
  }
  const int ticks = 10;
  for (int t = 0; t < ticks; ++t) ASSERT_EQ(plant.step(command), StepStatus::Ok);
  EXPECT_EQ(plant.appliedTorque(), expected);  // exact: the clamp copies the limit
  EXPECT_EQ(plant.saturations(), ticks * overLimit);
  plant.reset(model.neutralConfiguration(), VectorX::Zero(model.nv));
  EXPECT_EQ(plant.saturations(), 0);
}

TEST(SimulatorSaturation, DisabledPassesTheCommandThrough) {
  const Model model = test::loadRobot("panda.urdf");
  PlantOptions options;
  options.limitEffort = false;
  Plant plant(model, options);
  const VectorX command = 3.0 * model.effortLimit;
  ASSERT_EQ(plant.step(command), StepStatus::Ok);
  EXPECT_EQ(plant.appliedTorque(), command);
  EXPECT_EQ(plant.saturations(), 0);
}

TEST(SimulatorJointStops, PendulumFallsOntoItsStopAndRestsThere) {
  // From rest at the lower limit, gravity swings it onto the upper one: the inelastic stop puts it
  // back on the limit and zeroes the speed into it, every step from the impact on (exact: the stop
  // copies the limit).
  const Model model = pendulum(-0.5, 0.5);
  for (Integrator integrator : {Integrator::SemiImplicitEuler, Integrator::RungeKutta4}) {
    SCOPED_TRACE(integrator == Integrator::RungeKutta4 ? "RK4" : "semi-implicit Euler");
    PlantOptions options;
    options.integrator = integrator;
    Plant plant(model, options);
    plant.reset(VectorX::Constant(1, -0.5), VectorX::Zero(1));
    const VectorX zero = VectorX::Zero(1);
    long onStop = 0;
    for (int k = 0; k < 1000; ++k) {
      ASSERT_EQ(plant.step(zero), StepStatus::Ok);
      ASSERT_LE(plant.q()[0], 0.5) << "step " << k;
      if (plant.q()[0] == 0.5) {
        ASSERT_EQ(plant.v()[0], 0.0) << "step " << k;
        ++onStop;
      }
    }
    EXPECT_GT(onStop, 500);  // the swing takes ~0.3 s; then it stays
    EXPECT_EQ(plant.limitStops(), onStop);
    plant.reset(VectorX::Zero(1), VectorX::Zero(1));
    EXPECT_EQ(plant.limitStops(), 0);
  }
}

TEST(SimulatorJointStops, ArmDrivenHardIntoItsLimitsNeverPassesThem) {
  // Planar arm (no gravity torque), every joint pushed at its full 50 N·m effort, alternately
  // towards its upper and lower limit, for 2 s: checked on every step.
  const Model model = test::loadRobot("planar3.urdf");
  for (Integrator integrator : {Integrator::SemiImplicitEuler, Integrator::RungeKutta4}) {
    SCOPED_TRACE(integrator == Integrator::RungeKutta4 ? "RK4" : "semi-implicit Euler");
    PlantOptions options;
    options.integrator = integrator;
    Plant plant(model, options);
    const VectorX command = Vector3(1.0, -1.0, 1.0).cwiseProduct(model.effortLimit);
    for (int k = 0; k < 2000; ++k) {
      ASSERT_EQ(plant.step(command), StepStatus::Ok) << "step " << k;
      for (int j = 0; j < model.nv; ++j) {
        ASSERT_GE(plant.q()[j], model.lowerPosition[j]) << "joint " << j << ", step " << k;
        ASSERT_LE(plant.q()[j], model.upperPosition[j]) << "joint " << j << ", step " << k;
      }
    }
    EXPECT_GT(plant.limitStops(), 0);
    // It comes to rest on a stop of every joint; which one is the coupling's doing (joint 1 ends on
    // its lower stop: the stops give no constraint torque, see simulator.hpp).
    for (int j = 0; j < model.nv; ++j) {
      EXPECT_TRUE(plant.q()[j] == model.lowerPosition[j] || plant.q()[j] == model.upperPosition[j])
          << "joint " << j << " at " << plant.q()[j];
      EXPECT_EQ(plant.v()[j], 0.0) << "joint " << j;
    }
  }
}

TEST(SimulatorStatus, HugeTorqueIsDivergedOnTheFirstStep) {
  // 1e9 N·m (effort limits off) on the arm's last joint: q̇ would pass kDivergenceSpeed in the
  // step, which is refused, the state left as it was.
  const Model model = test::loadRobot("planar3.urdf");
  for (Integrator integrator : {Integrator::SemiImplicitEuler, Integrator::RungeKutta4}) {
    PlantOptions options;
    options.integrator = integrator;
    options.limitEffort = false;
    Plant plant(model, options);
    const VectorX q = Vector3(0.1, 0.2, 0.3), v = Vector3(0.5, -0.5, 0.5);
    plant.reset(q, v);
    EXPECT_EQ(plant.step(Vector3(0.0, 0.0, 1e9)), StepStatus::Diverged);
    EXPECT_TRUE(bitIdentical(plant.q(), q));
    EXPECT_TRUE(bitIdentical(plant.v(), v));
    EXPECT_EQ(plant.time(), 0.0);
    EXPECT_EQ(plant.step(VectorX::Zero(3)), StepStatus::Ok);  // and it carries on
  }
}

TEST(SimulatorStatus, DivergedExactlyPastTheSpeedBound) {
  // A continuous joint (no stop, no velocity limit) spinning freely without gravity keeps its
  // speed: just under the bound steps on, just over it is Diverged.
  Model model =
      pendulum(-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  model.gravity.setZero();
  Plant plant(model, PlantOptions{});
  const VectorX zero = VectorX::Zero(1);
  plant.reset(zero, VectorX::Constant(1, 0.999 * Plant::kDivergenceSpeed));
  EXPECT_EQ(plant.step(zero), StepStatus::Ok);
  plant.reset(zero, VectorX::Constant(1, -1.001 * Plant::kDivergenceSpeed));
  EXPECT_EQ(plant.step(zero), StepStatus::Diverged);
}

// World linear momentum m ċ_W = m R (v + ω × c) of the free body (v, ω body-frame twist at the
// body origin, c its centre of mass in the body frame).
Vector3 linearMomentum(const Model& model, Data& data, const VectorX& q, const VectorX& v) {
  forwardKinematics(model, data, q);
  const Inertia& Y = model.inertia[1];
  const Vector3 c = Y.h / Y.m;
  return Y.m * (data.oMi[1].R * (v.head<3>() + v.tail<3>().cross(c)));
}

TEST(SimulatorPush, ImpulseOnAFreeBodyIsForceTimesWindow) {
  // Δp = ∫F dt = F (t₁ − t₀) for any point of application; a point off the centre of mass also
  // spins the body, so a force wrongly taken in the body frame would fail. Tolerances: RK4 to its
  // accuracy (measured 3.5e-13 N·s), semi-implicit Euler to O(dt) (measured 8.1e-4 N·s).
  const Model model = freeBody();
  Data data(model);
  const Vector3 F(1.0, -2.0, 3.0);
  const double t0 = 0.1, t1 = 0.3;
  for (const auto& [integrator, tol] :
       {std::pair{Integrator::RungeKutta4, 1e-9}, std::pair{Integrator::SemiImplicitEuler, 5e-3}}) {
    SCOPED_TRACE(integrator == Integrator::RungeKutta4 ? "RK4" : "semi-implicit Euler");
    PlantOptions options;
    options.integrator = integrator;
    options.pushes = {Push{1, Vector3(0.3, 0.1, -0.2), F, t0, t1}};
    Plant plant(model, options);
    plant.reset(model.neutralConfiguration(), VectorX::Zero(6));
    const VectorX zero = VectorX::Zero(6);
    for (int k = 0; k < 500; ++k) {
      ASSERT_EQ(plant.step(zero), StepStatus::Ok);
      const double t = plant.time();
      const Vector3 expected = F * std::clamp(t - t0, 0.0, t1 - t0);
      const Vector3 p = linearMomentum(model, data, plant.q(), plant.v());
      ASSERT_LT((p - expected).norm(), tol * F.norm()) << "t = " << t;
    }
    EXPECT_GT(plant.v().tail<3>().norm(), 0.1);  // the off-centre push did spin the body [rad/s]
  }
}

TEST(SimulatorStatus, NonFiniteTorqueLeavesTheStateUnchanged) {
  const Model model = test::loadRobot("panda.urdf");
  for (Integrator integrator : {Integrator::SemiImplicitEuler, Integrator::RungeKutta4}) {
    PlantOptions options;
    options.integrator = integrator;
    Plant plant(model, options);
    std::mt19937 rng(2);
    plant.reset(test::randomConfiguration(model, rng), test::randomVector(model.nv, rng));
    ASSERT_EQ(plant.step(VectorX::Zero(model.nv)), StepStatus::Ok);
    const VectorX q = plant.q(), v = plant.v();
    const double t = plant.time();
    VectorX bad = VectorX::Zero(model.nv);
    bad[3] = std::nan("");
    EXPECT_EQ(plant.step(bad), StepStatus::NonFinite);
    EXPECT_TRUE(bitIdentical(plant.q(), q));
    EXPECT_TRUE(bitIdentical(plant.v(), v));
    EXPECT_EQ(plant.time(), t);
    EXPECT_EQ(plant.step(VectorX::Zero(model.nv)), StepStatus::Ok);  // and it carries on
  }
}

TEST(SimulatorStatus, AccelerationIsTheForwardDynamicsOfTheStartState) {
  const Model model = test::loadRobot("panda.urdf");
  PlantOptions options;
  options.integrator = Integrator::RungeKutta4;
  Plant plant(model, options);
  std::mt19937 rng(6);
  const VectorX q = test::randomConfiguration(model, rng);
  const VectorX v = test::randomVector(model.nv, rng);
  const VectorX tau = test::randomVector(model.nv, rng, 5.0);
  plant.reset(q, v);
  ASSERT_EQ(plant.step(tau), StepStatus::Ok);
  Data data(model);
  // Same algorithm, same inputs: equal to round-off of nothing (bit for bit).
  EXPECT_TRUE(bitIdentical(plant.acceleration(), aba(model, data, q, v, tau)));
  EXPECT_DOUBLE_EQ(plant.time(), options.dt);
}

TEST(SimulatorDeterminism, SameSeedIsBitIdenticalDifferentSeedsDiffer) {
  // A PD loop on the measured (noisy) state, with friction, saturation and a push: every source of
  // randomness and every branch of the step is on the path.
  const Model model = test::loadRobot("panda.urdf");
  std::mt19937 rng(8);
  const VectorX q0 = test::randomConfiguration(model, rng);
  const VectorX qRef = test::randomConfiguration(model, rng);
  const auto run = [&](Integrator integrator, std::uint64_t seed) {
    PlantOptions options;
    options.integrator = integrator;
    options.viscousFriction = VectorX::Constant(model.nv, 0.1);
    options.noiseQ = 1e-3;
    options.noiseV = 1e-2;
    options.seed = seed;
    options.pushes = {Push{model.nbodies - 1, Vector3(0.0, 0.0, 0.1), Vector3(5, 0, -5), 0.1, 0.2}};
    Plant plant(model, options);
    plant.reset(q0, VectorX::Zero(model.nv));
    VectorX qm(model.nq), vm(model.nv), tau(model.nv);
    for (int k = 0; k < 500; ++k) {
      plant.measure(qm, vm);
      tau = 400.0 * (qRef - qm) - 20.0 * vm;  // saturates at first
      EXPECT_EQ(plant.step(tau), StepStatus::Ok);
    }
    VectorX x(model.nq + model.nv + 1);
    x << plant.q(), plant.v(), static_cast<double>(plant.saturations());
    return x;
  };
  for (Integrator integrator : {Integrator::SemiImplicitEuler, Integrator::RungeKutta4}) {
    const VectorX a = run(integrator, 7), b = run(integrator, 7), c = run(integrator, 8);
    EXPECT_GT(a[a.size() - 1], 0.0);  // saturation was exercised
    EXPECT_TRUE(bitIdentical(a, b));
    EXPECT_FALSE(bitIdentical(a, c));
  }
}

TEST(SimulatorNoise, MeasurementIsExactWithoutNoise) {
  const Model model = test::loadRobot("space_robot.urdf");
  Plant plant(model, PlantOptions{});
  std::mt19937 rng(4);
  const VectorX q = test::randomConfiguration(model, rng);
  const VectorX v = test::randomVector(model.nv, rng);
  plant.reset(q, v);
  VectorX qm, vm;
  plant.measure(qm, vm);
  EXPECT_TRUE(bitIdentical(qm, q));
  EXPECT_TRUE(bitIdentical(vm, v));
}

TEST(SimulatorNoise, NoiseHasTheRequestedSpreadAndKeepsTheQuaternionUnit) {
  const Model model = test::loadRobot("space_robot.urdf");
  PlantOptions options;
  options.noiseQ = 1e-3;
  options.noiseV = 2e-2;
  options.seed = 11;
  Plant plant(model, options);
  std::mt19937 rng(4);
  const VectorX q = test::randomConfiguration(model, rng);
  const VectorX v = test::randomVector(model.nv, rng);
  plant.reset(q, v);
  VectorX qm(model.nq), vm(model.nv);
  const int samples = 2000;
  double sumQ2 = 0.0, sumV2 = 0.0;
  long nQ = 0, nV = 0;
  for (int k = 0; k < samples; ++k) {
    plant.measure(qm, vm);
    const Eigen::Vector4d quat = qm.segment<4>(3);
    ASSERT_NEAR(quat.norm(), 1.0, 1e-12);  // q ⊕ n_q stays on the unit sphere (round-off)
    for (int j = 7; j < model.nq; ++j, ++nQ) sumQ2 += std::pow(qm[j] - q[j], 2);
    for (int j = 0; j < model.nv; ++j, ++nV) sumV2 += std::pow(vm[j] - v[j], 2);
  }
  // 36 000 and 48 000 samples: the relative standard error of the sample std-dev is 1/√(2N) <
  // 0.4 %, so 3 % is a > 7σ margin.
  EXPECT_NEAR(std::sqrt(sumQ2 / static_cast<double>(nQ)) / options.noiseQ, 1.0, 0.03);
  EXPECT_NEAR(std::sqrt(sumV2 / static_cast<double>(nV)) / options.noiseV, 1.0, 0.03);
  // The true state is untouched by measuring.
  EXPECT_TRUE(bitIdentical(plant.q(), q));
  EXPECT_TRUE(bitIdentical(plant.v(), v));
}

TEST(SimulatorActuator, LagStepResponseMatchesTheClosedForm) {
  // A constant command below the limits from τ_a = 0: τ_a(k dt) = τ_c (1 − e^{−2π f_c k dt}).
  const Model model = test::loadRobot("panda.urdf");
  PlantOptions options;
  options.actuatorBandwidth = 50.0;
  Plant plant(model, options);
  plant.reset(model.neutralConfiguration(), VectorX::Zero(model.nv));
  const VectorX command = 0.1 * model.effortLimit;
  for (int k = 1; k <= 50; ++k) {
    ASSERT_EQ(plant.step(command), StepStatus::Ok);
    const double response = 1.0 - std::exp(-2.0 * M_PI * 50.0 * k * options.dt);
    // Round-off of k recursive updates against one exponential: 1e-13 of the command.
    EXPECT_LT((plant.appliedTorque() - response * command).norm(), 1e-13 * command.norm()) << k;
  }
  plant.reset(model.neutralConfiguration(), VectorX::Zero(model.nv));  // the lag restarts at 0
  ASSERT_EQ(plant.step(command), StepStatus::Ok);
  EXPECT_NEAR(plant.appliedTorque()[0], (1.0 - std::exp(-2.0 * M_PI * 0.05)) * command[0], 1e-12);
}

TEST(SimulatorActuator, TorqueNoiseHasTheSpreadIsSeededAndLeavesTheSensorNoiseAlone) {
  const Model model = test::loadRobot("panda.urdf");
  const auto run = [&](double torqueNoise, std::uint64_t seed, VectorX& firstMeasurement) {
    PlantOptions options;
    options.torqueNoise = torqueNoise;
    options.noiseV = 1e-3;
    options.seed = seed;
    options.passiveJoints = {6};
    Plant plant(model, options);
    plant.reset(model.neutralConfiguration(), VectorX::Zero(model.nv));
    VectorX q(model.nq);
    plant.measure(q, firstMeasurement);  // at rest: the sensor noise draw alone
    std::vector<double> samples;
    for (int k = 0; k < 400; ++k) {
      EXPECT_EQ(plant.step(VectorX::Zero(model.nv)), StepStatus::Ok);
      EXPECT_EQ(plant.appliedTorque()[6], 0.0);  // no actuator, no actuator noise
      for (int j = 0; j < 6; ++j) samples.push_back(plant.appliedTorque()[j]);
    }
    return Eigen::Map<const VectorX>(samples.data(), static_cast<Eigen::Index>(samples.size()))
        .eval();
  };
  VectorX v1, v2, v3, vQuiet;
  const VectorX a = run(0.5, 7, v1), b = run(0.5, 7, v2), c = run(0.5, 8, v3);
  run(0.0, 7, vQuiet);
  EXPECT_TRUE(bitIdentical(a, b));
  EXPECT_FALSE(bitIdentical(a, c));
  EXPECT_TRUE(bitIdentical(v1, vQuiet));  // the sensor noise draws do not depend on torqueNoise
  // 2400 samples: the relative standard error of the sample std-dev is 1/√(2N) ≈ 1.4 %, 6 % > 4σ.
  EXPECT_NEAR(std::sqrt(a.squaredNorm() / static_cast<double>(a.size())) / 0.5, 1.0, 0.06);
}

TEST(SimulatorDelay, MeasureReturnsExactlyTheStateKStepsAgo) {
  const Model model = test::loadRobot("panda.urdf");
  const int k = 3;
  PlantOptions delayed;
  delayed.delaySteps = k;
  Plant plant(model, delayed), reference(model, PlantOptions{});
  std::mt19937 rng(9);
  const VectorX q0 = test::randomConfiguration(model, rng);
  const VectorX v0 = test::randomVector(model.nv, rng);
  plant.reset(q0, v0);
  reference.reset(q0, v0);
  std::vector<VectorX> qTrue{q0}, vTrue{v0};
  VectorX qm(model.nq), vm(model.nv);
  for (int step = 0; step < 20; ++step) {
    plant.measure(qm, vm);
    // Before k steps have passed the sensors still see the state at reset.
    const std::size_t seen = qTrue.size() > k ? qTrue.size() - 1 - k : 0;
    ASSERT_TRUE(bitIdentical(qm, qTrue[seen])) << step;
    ASSERT_TRUE(bitIdentical(vm, vTrue[seen])) << step;
    const VectorX tau = test::randomVector(model.nv, rng, 5.0);
    ASSERT_EQ(plant.step(tau), StepStatus::Ok);
    ASSERT_EQ(reference.step(tau), StepStatus::Ok);
    ASSERT_TRUE(bitIdentical(plant.q(), reference.q()));  // the delay changes only what is seen
    qTrue.push_back(plant.q());
    vTrue.push_back(plant.v());
  }
}

TEST(SimulatorImperfections, ZeroSettingsAreTheIdealPlant) {
  // Zero bandwidth, torque noise and delay: the applied torque is the saturated command and the
  // sensors see the current state, bit for bit.
  const Model model = test::loadRobot("panda.urdf");
  PlantOptions options;
  options.actuatorBandwidth = 0.0;
  options.torqueNoise = 0.0;
  options.delaySteps = 0;
  Plant plant(model, options);
  std::mt19937 rng(10);
  plant.reset(test::randomConfiguration(model, rng), VectorX::Zero(model.nv));
  VectorX qm(model.nq), vm(model.nv);
  for (int step = 0; step < 5; ++step) {
    const VectorX tau = test::randomVector(model.nv, rng, 5.0);
    ASSERT_EQ(plant.step(tau), StepStatus::Ok);
    EXPECT_TRUE(bitIdentical(plant.appliedTorque(), tau));
    plant.measure(qm, vm);
    EXPECT_TRUE(bitIdentical(qm, plant.q()));
    EXPECT_TRUE(bitIdentical(vm, plant.v()));
  }
}

TEST(SimulatorOptions, RejectsInconsistentOptions) {
  const Model model = test::loadRobot("planar3.urdf");
  const auto message = [&](const PlantOptions& options) {
    try {
      Plant plant(model, options);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  PlantOptions dt;
  dt.dt = 0.0;
  EXPECT_EQ(message(dt), "Plant: dt must be > 0 [s], got 0.000000");
  PlantOptions friction;
  friction.viscousFriction = VectorX::Ones(2);
  EXPECT_EQ(message(friction), "Plant: viscousFriction has 2 entries, expected 0 or nv = 3");
  PlantOptions negativeFriction;
  negativeFriction.viscousFriction = -VectorX::Ones(3);
  EXPECT_EQ(message(negativeFriction),
            "Plant: viscousFriction must be >= 0 [N·m·s/rad] (a negative one adds energy)");
  PlantOptions noise;
  noise.noiseV = -1.0;
  EXPECT_EQ(message(noise), "Plant: sensor noise standard deviations must be >= 0");
  PlantOptions body;
  body.pushes = {Push{4, Vector3::Zero(), Vector3::UnitX(), 0.0, 1.0}};
  EXPECT_EQ(message(body), "Plant: push 0: body 4 is not a moving body (1..3)");
  PlantOptions window;
  window.pushes = {Push{1, Vector3::Zero(), Vector3::UnitX(), 1.0, 0.5}};
  EXPECT_EQ(message(window), "Plant: push 0: the window needs finite start <= end [s]");
  PlantOptions bandwidth;
  bandwidth.actuatorBandwidth = -1.0;
  EXPECT_EQ(message(bandwidth),
            "Plant: actuatorBandwidth must be finite and >= 0 [Hz] (0 = no lag)");
  PlantOptions torqueNoise;
  torqueNoise.torqueNoise = -0.1;
  EXPECT_EQ(message(torqueNoise), "Plant: torqueNoise must be finite and >= 0 [N·m]");
  PlantOptions delay;
  delay.delaySteps = -1;
  EXPECT_EQ(message(delay), "Plant: delaySteps must be >= 0, got -1");
  Plant plant(model, PlantOptions{});
  EXPECT_THROW(plant.reset(VectorX::Zero(2), VectorX::Zero(3)), std::invalid_argument);
}

// Ticks in [0, duration) on which the servo (or the coefficient update) is due.
long dueTicks(double dt, double rate, double duration) {
  RateSchedule schedule(dt, RateOptions{rate, 0.0});
  long due = 0;
  for (long k = 0, n = std::lround(duration / dt); k < n; ++k) {
    due += schedule.servoDue(static_cast<double>(k) * dt) ? 1 : 0;
  }
  return due;
}

TEST(SimulatorRateSchedule, ServoAndCoefficientRates) {
  // 225 Hz on a 1 kHz clock: due every 4 or 5 ticks, 225 ± 1 per second (the first tick is due);
  // over 10 s still 2250 ± 1 (due times come from the origin, so nothing accumulates).
  EXPECT_NEAR(dueTicks(1e-3, 225.0, 1.0), 225, 1);
  EXPECT_NEAR(dueTicks(1e-3, 225.0, 10.0), 2250, 1);
  // 100 Hz: exactly every 10th tick.
  RateSchedule schedule(1e-3, RateOptions{0.0, 100.0});
  long due = 0;
  for (long k = 0; k < 1000; ++k) {
    const bool now = schedule.coefficientsDue(static_cast<double>(k) * 1e-3);
    EXPECT_EQ(now, k % 10 == 0) << "tick " << k;
    due += now ? 1 : 0;
    EXPECT_TRUE(schedule.servoDue(static_cast<double>(k) * 1e-3));  // rate 0: every tick
  }
  EXPECT_EQ(due, 100);
}

TEST(SimulatorRateSchedule, Cosmos1987PresetAndReset) {
  const RateOptions rates = RateOptions::cosmos1987();
  EXPECT_EQ(rates.servoRate, 225.0);        // khatib §7: servo at 225 Hz
  EXPECT_EQ(rates.coefficientRate, 100.0);  // and dynamic coefficients at 100 Hz
  EXPECT_EQ(RateOptions{}.servoRate, 0.0);  // default: everything every tick
  RateSchedule schedule(1e-3, rates);
  EXPECT_TRUE(schedule.servoDue(0.0));
  EXPECT_FALSE(schedule.servoDue(1e-3));
  schedule.reset();
  EXPECT_TRUE(schedule.servoDue(2e-3));  // the first call after reset is due
  EXPECT_FALSE(schedule.servoDue(3e-3));
  EXPECT_THROW(RateSchedule(0.0, rates), std::invalid_argument);
  EXPECT_THROW(RateSchedule(1e-3, RateOptions{-1.0, 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace cosmos
