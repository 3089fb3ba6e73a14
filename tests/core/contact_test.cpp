// Compliant contact in the plant (core/contact.hpp, core/simulator.hpp): reference values of the
// laws, passive stability (a box at rest stays at rest, energy never grows through contact), deep
// penetration and several contacts stay finite, the force/torque sensor, no allocation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "allocation_counter.hpp"
#include "core/aba.hpp"
#include "core/energy.hpp"
#include "core/jacobian.hpp"
#include "core/kinematics.hpp"
#include "core/simulator.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

ContactPoint floorContact(int body, const Vector3& point, const ContactMaterial& material) {
  ContactPoint c;
  c.body = body;
  c.point = point;
  c.surfacePoint = Vector3::Zero();  // the plane z = 0
  c.normal = Vector3::UnitZ();
  c.material = material;
  return c;
}

TEST(ContactForce, HuntCrossleyAndRegularisedCoulombReferenceValues) {
  ContactMaterial m;
  m.stiffness = 1e4;
  m.damping = 2.0;
  m.friction = 0.5;
  m.slipSpeed = 0.01;
  const ContactPoint c = floorContact(1, Vector3::Zero(), m);
  double depth = 0.0;
  // δ = 1 cm, approaching at 0.1 m/s: f_n = 1e4 · (1e-2)^(3/2) · (1 + 2 · 0.1) = 12 N; sliding at
  // 0.3 m/s along x: f_t = −0.5 · 12 · 0.3 / √(0.09 + 1e-4) along x.
  Vector3 f = contactForce(c, Vector3(0, 0, -1e-2), Vector3(0.3, 0, -0.1), depth);
  EXPECT_DOUBLE_EQ(depth, 1e-2);
  EXPECT_NEAR(f.z(), 12.0, 1e-12);
  EXPECT_NEAR(f.x(), -6.0 * 0.3 / std::sqrt(0.0901), 1e-12);
  EXPECT_EQ(f.y(), 0.0);
  // Separating faster than 1/c = 0.5 m/s: the damping would pull, the force is zero.
  f = contactForce(c, Vector3(0, 0, -1e-2), Vector3(0.3, 0, 0.6), depth);
  EXPECT_EQ(f, Vector3::Zero());
  // Apart: δ < 0, no force.
  f = contactForce(c, Vector3(0, 0, 1e-3), Vector3::Zero(), depth);
  EXPECT_DOUBLE_EQ(depth, -1e-3);
  EXPECT_EQ(f, Vector3::Zero());
  // Stuck (|v_t| = v_s / 1000): the friction is viscous, μ f_n / v_s v_t, to (v_t / v_s)² = 1e-6.
  f = contactForce(c, Vector3(0, 0, -1e-2), Vector3(1e-5, 0, 0), depth);
  EXPECT_NEAR(f.x(), -0.5 * 10.0 / 0.01 * 1e-5, 1e-6 * 5e-3);
}

// A 2 kg box 0.2 × 0.1 m on its four bottom corners, centre of mass off centre (but inside the
// support), under gravity −z.
Model box() {
  Model model;
  model.addBody(0, JointType::Floating, Vector3::Zero(), SE3{},
                Inertia::fromMassComInertia(2.0, Vector3(0.03, -0.01, 0.05),
                                            Vector3(0.01, 0.02, 0.025).asDiagonal()),
                "box", "free");
  model.addFrame("box", 1, SE3{});
  return model;
}

std::vector<ContactPoint> boxCorners(const ContactMaterial& m) {
  std::vector<ContactPoint> corners;
  for (const double x : {-0.1, 0.1}) {
    for (const double y : {-0.05, 0.05}) corners.push_back(floorContact(1, Vector3(x, y, 0), m));
  }
  return corners;
}

TEST(ContactPlant, BoxAtRestStaysAtRestAndTheSensorReadsItsWeight) {
  // Put down touching the floor at rest: it sinks to δ ≈ (m g / 4k)^(2/3) ≈ 0.3 mm per corner in
  // the first second, then stays: drift bound 0.1 mm over the next 10 s (issue 17); friction on,
  // so a stick that creeps would show.
  const Model model = box();
  ContactMaterial m;
  m.friction = 0.8;
  std::vector<ContactPoint> corners = boxCorners(m);
  for (const Integrator integrator : {Integrator::RungeKutta4, Integrator::SemiImplicitEuler}) {
    PlantOptions options;
    options.integrator = integrator;
    Plant plant(model, options);
    plant.setContacts(corners);
    const VectorX q0 = model.neutralConfiguration();
    plant.reset(q0, VectorX::Zero(6));
    ForceTorqueSensor sensor(model, model.frameIndex("box"), 0.0, 0.0, options.dt, 1);
    Data data(model);
    double drift = 0.0;
    VectorX settled;
    for (int k = 0; k < 11000; ++k) {
      if (k == 1000) settled = plant.q();
      forwardKinematics(model, data, plant.q());
      const Vector3 origin = data.oMi[1].p;
      ASSERT_EQ(plant.step(VectorX::Zero(6)), StepStatus::Ok);
      sensor.update(corners, origin);
      if (k >= 1000) drift = std::max(drift, (plant.q().head<3>() - settled.head<3>()).norm());
    }
    EXPECT_LT(drift, 1e-4);
    EXPECT_NEAR(settled[2], -std::pow(2.0 * 9.81 / 4.0 / m.stiffness, 2.0 / 3.0), 1e-4);
    EXPECT_LT(plant.v().norm(), 1e-6);
    // At rest the box pushes down with its weight; the moment about the body origin balances the
    // weight's, (R c) × (m g) (c the centre of mass). Tolerance: the residual motion (measured
    // 1e-16).
    const double weight = 2.0 * 9.81;
    EXPECT_NEAR(sensor.wrench()[2], -weight, 1e-6);
    EXPECT_NEAR(sensor.wrench().head<2>().norm(), 0.0, 1e-6);
    forwardKinematics(model, data, plant.q());
    const Vector3 expected =
        (data.oMi[1].R * Vector3(0.03, -0.01, 0.05)).cross(Vector3(0, 0, -weight));

    EXPECT_LT((sensor.wrench().tail<3>() - expected).norm(), 1e-6);
  }
}

// A 1 kg ball of radius 5 cm dropped from 5 cm onto the floor, frictionless: E = T + V + ⅖ k
// δ^(5/2).
struct Bounce {
  double maxGain = 0.0;  ///< max_t E(t) − E(0) [J]
  double finalEnergy = 0.0;
  double initialEnergy = 0.0;
};

Bounce dropBall(double damping, Integrator integrator) {
  Model model;
  model.addBody(0, JointType::Floating, Vector3::Zero(), SE3{},
                Inertia::fromMassComInertia(1.0, Vector3::Zero(), Matrix3::Identity() * 1e-3),
                "ball", "free");
  ContactMaterial m;
  m.stiffness = 1e5;
  m.damping = damping;
  std::vector<ContactPoint> contact{floorContact(1, Vector3(0, 0, -0.05), m)};
  PlantOptions options;
  options.integrator = integrator;
  Plant plant(model, options);
  plant.setContacts(contact);
  VectorX q0 = model.neutralConfiguration();
  q0[2] = 0.1;
  plant.reset(q0, VectorX::Zero(6));
  Data data(model);
  auto energy = [&] {
    forwardKinematics(model, data, plant.q(), plant.v());
    const double depth = std::max(0.0, 0.05 - plant.q()[2]);
    return kineticEnergy(model, data, plant.v()) + potentialEnergy(model, data) +
           0.4 * m.stiffness * depth * depth * std::sqrt(depth);
  };
  Bounce b;
  b.initialEnergy = energy();
  for (int k = 0; k < 2000; ++k) {  // 2 s: several bounces
    EXPECT_EQ(plant.step(VectorX::Zero(6)), StepStatus::Ok);
    b.maxGain = std::max(b.maxGain, energy() - b.initialEnergy);
  }
  b.finalEnergy = energy();
  return b;
}

TEST(ContactPlant, EnergyNeverGrowsThroughContact) {
  // Undamped and frictionless: the contact is a conservative spring; RK4 holds E to its accuracy
  // (measured 2.3e-5 J of the 0.49 J of the drop over 2 s of bounces; bound 1e-4 J); the
  // semi-implicit Euler step's energy oscillates by O(ω dt) during each contact without growing
  // from bounce to bounce (measured ±0.03 J over 2 s; bound 0.05 J).
  for (const auto& [integrator, tol] :
       {std::pair{Integrator::RungeKutta4, 1e-4}, std::pair{Integrator::SemiImplicitEuler, 5e-2}}) {
    const Bounce elastic = dropBall(0.0, integrator);
    EXPECT_LT(elastic.maxGain, tol);
    EXPECT_NEAR(elastic.finalEnergy, elastic.initialEnergy, tol);
    // Damped: energy only leaves; after 2 s most of the drop's 0.49 J is gone.
    const Bounce damped = dropBall(10.0, integrator);
    EXPECT_LT(damped.maxGain, tol);
    EXPECT_LT(damped.finalEnergy - damped.initialEnergy, -0.2);
  }
}

TEST(ContactPlant, DeepPenetrationAndTwoContactsAtASingularityStayFinite) {
  // The planar arm stretched out along x (singular for its tip), its tip 5 cm inside a wall
  // normal to x and its middle link 2 cm inside a wall normal to y: both contacts push at once,
  // hundreds of times deeper than their rest depths. The plant must stay finite and not diverge.
  const Model model = test::loadRobot("planar3.urdf");
  Data data(model);
  const VectorX q0 = model.neutralConfiguration();
  forwardKinematics(model, data, q0);
  ContactMaterial m;
  m.friction = 0.5;
  const int tip = model.nbodies - 1;
  std::vector<ContactPoint> contacts(2);
  contacts[0].body = tip;
  contacts[0].point = Vector3(1, 0, 0);
  contacts[0].surfacePoint = data.oMi[tip].actPoint(contacts[0].point) - Vector3(0.05, 0, 0);
  contacts[0].normal = -Vector3::UnitX();
  contacts[0].material = m;
  contacts[1].body = 2;
  contacts[1].point = Vector3(0.5, 0, 0);
  contacts[1].surfacePoint = data.oMi[2].actPoint(contacts[1].point) + Vector3(0, 0.02, 0);
  contacts[1].normal = Vector3::UnitY();
  contacts[1].material = m;
  Plant plant(model, PlantOptions{});
  plant.reset(q0, VectorX::Zero(model.nv));
  plant.setContacts(contacts);
  ASSERT_EQ(plant.step(VectorX::Zero(model.nv)), StepStatus::Ok);
  EXPECT_NEAR(contacts[0].depth, 0.05, 1e-12);
  EXPECT_NEAR(contacts[1].depth, 0.02, 1e-12);
  for (int k = 0; k < 2000; ++k) {
    ASSERT_EQ(plant.step(VectorX::Zero(model.nv)), StepStatus::Ok) << "step " << k;
    ASSERT_TRUE(plant.q().allFinite() && plant.v().allFinite());
  }
}

TEST(ForceTorqueSensor, NoiseSpreadAndFirstOrderBandwidth) {
  const Model model = box();
  const int frame = model.frameIndex("box");
  std::vector<ContactPoint> c(1);
  c[0].force = Vector3(0, 0, 10.0);  // the floor pushes the box up with 10 N at the origin
  // Filter: after one time constant 1/(2π f_c) the step response is at 1 − 1/e.
  const double dt = 1e-3, fc = 10.0;
  ForceTorqueSensor filtered(model, frame, 0.0, fc, dt, 1);
  const int n = static_cast<int>(std::lround(1.0 / (2.0 * M_PI * fc) / dt));
  for (int k = 0; k < n; ++k) filtered.update(c, Vector3::Zero());
  EXPECT_NEAR(filtered.wrench()[2], -10.0 * (1.0 - std::exp(-n * dt * 2.0 * M_PI * fc)), 1e-9);
  EXPECT_EQ(filtered.trueWrench()[2], -10.0);
  // Noise: the unfiltered sample spread is the requested 0.5 N (4σ bound over 20 000 samples).
  ForceTorqueSensor noisy(model, frame, 0.5, 0.0, dt, 7);
  double sum = 0.0, sum2 = 0.0;
  const int samples = 20000;
  for (int k = 0; k < samples; ++k) {
    noisy.update(c, Vector3::Zero());
    sum += noisy.wrench()[2];
    sum2 += noisy.wrench()[2] * noisy.wrench()[2];
  }
  const double mean = sum / samples;
  EXPECT_NEAR(mean, -10.0, 4.0 * 0.5 / std::sqrt(samples));
  EXPECT_NEAR(std::sqrt(sum2 / samples - mean * mean), 0.5, 0.02);
  EXPECT_THROW(ForceTorqueSensor(model, 99, 0.0, 0.0, dt, 1), std::invalid_argument);
  EXPECT_THROW(ForceTorqueSensor(model, frame, -1.0, 0.0, dt, 1), std::invalid_argument);
}

TEST(ForceTorqueSensor, AnyFrameMeasuresTheContactsOfItsSubtree) {
  // The planar arm's three links each touched: a sensor reads the contacts of its frame's body and
  // the bodies below it, −Σ [f; (p − o) × f] about its origin o — the base and link1 all three,
  // link2 the last two, the fixed `tip` frame (on link3) only link3's — and none above it.
  const Model model = test::loadRobot("planar3.urdf");
  std::vector<ContactPoint> c(3);
  for (int k = 0; k < 3; ++k) {
    c[static_cast<std::size_t>(k)].body = k + 1;
    c[static_cast<std::size_t>(k)].position = Vector3(0.3 + k, 0.1 * k, 0.0);
    c[static_cast<std::size_t>(k)].force = Vector3(1.0, 2.0 * k, -3.0 + k);
  }
  const Vector3 o(0.2, -0.1, 0.05);
  const auto expected = [&](int firstBody) {
    Vector6 w = Vector6::Zero();
    for (const ContactPoint& p : c) {
      if (p.body < firstBody) continue;
      w.head<3>() -= p.force;
      w.tail<3>() -= (p.position - o).cross(p.force);
    }
    return w;
  };
  for (const auto& [frame, firstBody] : {std::pair{"base_link", 1}, std::pair{"link1", 1},
                                         std::pair{"link2", 2}, std::pair{"tip", 3}}) {
    ForceTorqueSensor sensor(model, model.frameIndex(frame), 0.0, 0.0, 1e-3, 1);
    sensor.update(c, o);
    EXPECT_TRUE(sensor.trueWrench().isApprox(expected(firstBody), 1e-15)) << frame;
    EXPECT_EQ(sensor.wrench(), sensor.trueWrench()) << frame;  // no noise, no filter
  }
}

TEST(ContactPlant, StickViscosityIsCappedAtWhatTheStepResolves) {
  // A 50 g ball pressed on the floor by 100 N and sliding at 0.1 m/s: the stick viscosity
  // μ f_n / v_s = 5000 N·s/m is 100 times what a 1 ms explicit step resolves on 50 g
  // (m / dt = 50 N·s/m), which made the tangential velocity flip sign every step (the PUMA probe
  // buzzed at ±1.5 N), and so is the normal damping's 100 N · 10 s/m. Capped at
  // 1 / (dt tr(J_P M⁻¹ J_Pᵀ)) = m / (3 dt) for a free point mass, the slide decays without
  // changing direction and the press stays finite.
  Model model;
  model.gravity.setZero();
  model.addBody(0, JointType::Floating, Vector3::Zero(), SE3{},
                Inertia::fromMassComInertia(0.05, Vector3::Zero(), Matrix3::Identity() * 1e-5),
                "ball", "free");
  ContactMaterial m;
  m.friction = 0.5;
  std::vector<ContactPoint> contact{floorContact(1, Vector3::Zero(), m)};
  for (const Integrator integrator : {Integrator::RungeKutta4, Integrator::SemiImplicitEuler}) {
    PlantOptions options;
    options.integrator = integrator;
    options.pushes = {Push{1, Vector3::Zero(), Vector3(0, 0, -100), 0.0, 10.0}};
    Plant plant(model, options);
    plant.setContacts(contact);
    VectorX q0 = model.neutralConfiguration();
    q0[2] = -std::pow(100.0 / m.stiffness, 2.0 / 3.0);  // at its rest depth under the push
    VectorX v0 = VectorX::Zero(6);
    v0[0] = 0.1;
    plant.reset(q0, v0);
    for (int k = 0; k < 500; ++k) {
      ASSERT_EQ(plant.step(VectorX::Zero(6)), StepStatus::Ok);
      ASSERT_GE(plant.v()[0], -1e-12) << "step " << k;  // never reversed (to round-off)
    }
    EXPECT_NEAR(contact[0].viscosityMax, 0.05 / (3.0 * options.dt), 1e-9);
    EXPECT_LT(plant.v()[0], 1e-3);  // the slide stopped [m/s]
  }
}

TEST(ContactPlant, StepWithContactsEqualsTheArticulatedBodyStep) {
  // The first stage of a step with contacts reuses the mobility's kinematics, Jacobians and M⁻¹:
  // q̈ = M⁻¹ (τ + Σ J_Pᵀ f − C q̇ − g). The same step by hand, through the articulated-body
  // algorithm at fresh kinematics, on the PUMA with rotor inertia, moving, two contacts with
  // friction (one sliding): equal to round-off (measured 1e-15 relative; bound 1e-12).
  Model model = test::loadRobot("puma560.urdf");
  model.armature = VectorX::LinSpaced(6, 0.2, 1.2);
  Data data(model);
  VectorX q(6), v(6), tau(6);
  q << 0.3, 0.45, -3.3, 0.1, -0.5, 0.2;
  v << 0.4, -0.3, 0.5, 1.0, -0.7, 0.9;
  tau << 5.0, -20.0, 8.0, 1.0, -0.5, 0.3;
  forwardKinematics(model, data, q);
  ContactMaterial m;
  m.friction = 0.5;
  std::vector<ContactPoint> contacts(2);
  for (std::size_t k = 0; k < 2; ++k) {
    ContactPoint& c = contacts[k];
    c.body = k == 0 ? 3 : 6;
    c.point = Vector3(0.02, 0.01 * static_cast<double>(k), 0.05);
    c.normal = Vector3(0.3, -0.2, 1.0).normalized();
    c.surfacePoint = data.oMi[c.body].actPoint(c.point) + 1e-3 * c.normal;  // 1 mm deep
    c.material = m;
  }
  std::vector<ContactPoint> byHand = contacts;
  PlantOptions options;
  Plant plant(model, options);
  plant.setContacts(contacts);
  plant.reset(q, v);
  ASSERT_EQ(plant.step(tau), StepStatus::Ok);
  Matrix6X J(6, model.nv);
  computeContactMobility(model, data, q, options.dt, byHand, J);
  computeJointJacobians(model, data, q);
  VectorX tauTotal = tau;
  for (ContactPoint& c : byHand) {
    const Vector3 p = data.oMi[c.body].actPoint(c.point);
    bodyPointJacobian(model, data, c.body, p, J);
    double depth = 0.0;
    tauTotal += J.topRows<3>().transpose() * contactForce(c, p, J.topRows<3>() * v, depth);
  }
  const VectorX v1 = v + options.dt * aba(model, data, q, v, tauTotal);
  VectorX q1(6);
  integrate(model, q, options.dt * v1, q1);
  EXPECT_LT((plant.v() - v1).norm(), 1e-12 * v1.norm());
  EXPECT_LT((plant.q() - q1).norm(), 1e-12 * q1.norm());
  EXPECT_GT(contacts[0].force.norm(), 1.0);  // both contacts pushed [N]
  EXPECT_GT(contacts[1].force.norm(), 1.0);
}

TEST(ContactPlant, StepWithContactsAllocatesNothing) {
  const Model model = box();
  std::vector<ContactPoint> corners = boxCorners(ContactMaterial{});
  for (const Integrator integrator : {Integrator::RungeKutta4, Integrator::SemiImplicitEuler}) {
    PlantOptions options;
    options.integrator = integrator;
    Plant plant(model, options);
    plant.setContacts(corners);
    plant.reset(model.neutralConfiguration(), VectorX::Zero(6));
    ForceTorqueSensor sensor(model, 0, 0.1, 50.0, options.dt, 1);
    const VectorX zero = VectorX::Zero(6);
    plant.step(zero);
    EXPECT_EQ(test::allocationsDuring([&] {
                plant.step(zero);
                sensor.update(corners, Vector3::Zero());
              }),
              0);
  }
}

}  // namespace
}  // namespace cosmos
