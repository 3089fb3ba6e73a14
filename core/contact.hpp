// Compliant contact between robot bodies and the environment, and a 6-axis force/torque sensor.
//
// A contact is a point P on a body (body frame) facing a surface point S with unit normal n (world,
// out of the surface toward the body), as collision/ reports them for a pair at signed distance d:
// P − S = d n. Within a physics step the surface is held as the plane through S normal to n, so
// that the penetration at any configuration q of the step is δ(q) = n · (S − p_P(q)) (δ = −d at the
// configuration the geometry came from), and its rate δ̇ = −n · v_rel with v_rel = J_P q̇ − v_S the
// velocity of P relative to the surface.
//
// Normal force, Hunt-Crossley (K. H. Hunt, F. R. E. Crossley, "Coefficient of restitution
// interpreted as damping in vibroimpact", J. Appl. Mech. 42, 1975) on the Hertz spring:
//   f_n = max(0, k δ^(3/2) (1 + c δ̇))  for δ > 0, else 0,
// k the stiffness [N/m^(3/2)], c the damping [s/m]. Both terms vanish with δ, so the force and its
// slope are continuous at first touch (no Kelvin-Voigt jump; RK4 keeps its accuracy across the
// touch, 40 times less energy error than with a linear spring, tests/core/contact_test.cpp), and
// it never pulls (the max). The spring stores ⅖ k δ^(5/2); the damping only takes energy out
// (power −k c δ^(3/2) δ̇² ≤ 0, and the clamp only lowers the force on the way out): contact never
// adds energy. A load F sinks δ = (F / k)^(2/3), at a local stiffness 3/2 k^(2/3) F^(1/3).
//
// Friction, Coulomb regularised in the slip speed: with v_t = v_rel − (n · v_rel) n,
//   f_t = −μ f_n v_t / √(|v_t|² + v_s²),
// μ the Coulomb coefficient, v_s the regularisation speed [m/s]: full Coulomb f_t = μ f_n when
// slipping at |v_t| ≫ v_s, a viscous stick with coefficient μ f_n / v_s below it. Its power is ≤ 0.
// A tangential load F_t < μ f_n makes a "stuck" point creep at about v_s F_t / (μ f_n): v_s trades
// that creep against the viscosity of the stick, μ f_n / v_s, which an explicit step of dt
// resolves only below 1 / (dt λ), λ the inverse mass of P (λ ≤ tr J_P M⁻¹ J_Pᵀ): beyond it the
// tangential velocity flips sign every step (the PUMA's probe, 10 cm from its light wrist, buzzed
// at ±1.5 N under a 10 N press). So the plant caps the stick viscosity at 1 / (dt tr J_P M⁻¹ J_Pᵀ)
// (computeContactMobility, once per step): light points stick more softly, never unstably. The
// Hunt-Crossley damping's viscosity k δ^(3/2) c takes the same cap (100 N on 50 g with c = 10 s/m
// diverged); both stay ≥ 0, so contact stays passive.
//
// The generalized force of the contacts is τ_c = Σ J_Pᵀ (f_n n + f_t), J_P the linear rows of
// P's Jacobian. The plant (core/simulator.hpp) evaluates it at every stage of its integrator; core/
// never computes geometry: the contacts come from collision/ through the caller (DESIGN.md).
#pragma once

#include <cstdint>
#include <limits>
#include <random>
#include <span>

#include "core/data.hpp"

namespace cosmos {

/// Contact law parameters of a surface (Hunt-Crossley normal force, regularised Coulomb friction).
struct ContactMaterial {
  double stiffness = 1e6;   ///< k [N/m^(3/2)]: 10 N sink 0.46 mm, at 3.2e4 N/m
  double damping = 10.0;    ///< Hunt-Crossley c [s/m]
  double friction = 0.0;    ///< Coulomb μ, ≥ 0
  double slipSpeed = 1e-2;  ///< regularisation speed v_s [m/s], > 0
};

/// One candidate contact: a body point facing a surface plane. Inputs first; the plant writes the
/// outputs at the state each step starts from.
struct ContactPoint {
  int body = 1;                               ///< body index, ≥ 1
  Vector3 point = Vector3::Zero();            ///< P on the body, body frame [m]
  Vector3 surfacePoint = Vector3::Zero();     ///< S, world [m]
  Vector3 normal = Vector3::UnitZ();          ///< n, unit, world, out of the surface
  Vector3 surfaceVelocity = Vector3::Zero();  ///< v_S, world [m/s]
  ContactMaterial material;
  /// Largest viscosity the step resolves [N·s/m], of the stick and of the normal damping
  /// (computeContactMobility; ∞ = no cap).
  double viscosityMax = std::numeric_limits<double>::infinity();
  // Outputs of Plant::step at the state the step started from.
  Vector3 position = Vector3::Zero();  ///< p_P, world [m]
  Vector3 force = Vector3::Zero();     ///< f_n n + f_t on the body, world [N]; zero when δ ≤ 0
  double depth = 0.0;                  ///< δ [m], negative when apart
};

/// The force on the body at a contact whose point is at p_P with velocity v_P (world), and the
/// penetration δ (into `depth`): the laws at the top of this file. Zero when δ ≤ 0.
Vector3 contactForce(const ContactPoint& contact, const Vector3& p_P, const Vector3& v_P,
                     double& depth);

/// Sets each contact's viscosityMax = 1 / (dt tr(J_P M⁻¹ J_Pᵀ)) at configuration q: one M⁻¹ and
/// one point Jacobian per contact (J: 6×nv scratch). Allocates nothing.
void computeContactMobility(const Model& model, Data& data, const VectorX& q, double dt,
                            std::span<ContactPoint> contacts, Matrix6X& J);

/// A 6-axis force/torque sensor at a frame: the wrench the frame's body and the bodies below it
/// exert on the environment through the contacts, −Σ [f; (p − o) × f] about the frame origin o,
/// world-aligned axes (DESIGN.md "Conventions"): a hand pressing down on a table reads f_z < 0,
/// the force it applies (khatib's F_d convention). With Gaussian noise
/// (standard deviation `noise` on every component, [N] and [N·m]) and a first-order low-pass of
/// cut-off `bandwidth` [Hz] (0: none) updated once per physics step.
class ForceTorqueSensor {
 public:
  /// `frame`: Model::frames index. Throws std::invalid_argument for an unknown frame, noise < 0,
  /// bandwidth < 0 or dt ≤ 0.
  ForceTorqueSensor(const Model& model, int frame, double noise, double bandwidth, double dt,
                    std::uint64_t seed);
  /// One physics step: the contacts as the plant's last step wrote them, o the frame origin at the
  /// state that step started from (world [m]). Allocates nothing.
  void update(std::span<const ContactPoint> contacts, const Vector3& origin);
  /// Restarts the filter at zero and reseeds the noise.
  void reset();
  /// [f; m] measured: filtered, with noise [N; N·m].
  const Vector6& wrench() const { return measured_; }
  /// [f; m] without noise or filter [N; N·m].
  const Vector6& trueWrench() const { return true_; }
  int frame() const { return frame_; }

 private:
  int frame_;
  int first_, end_;       ///< the frame's subtree: bodies [first_, end_) (Model::subtreeEnd)
  double noise_, alpha_;  ///< noise std-dev; filter gain 1 − exp(−2π f_c dt) (1: no filter)
  std::uint64_t seed_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  Vector6 true_ = Vector6::Zero(), measured_ = Vector6::Zero();
};

}  // namespace cosmos
