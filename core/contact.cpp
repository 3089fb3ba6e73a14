// Hunt-Crossley normal force, regularised Coulomb friction, the force/torque sensor
// (core/contact.hpp).
#include "core/contact.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/jacobian.hpp"
#include "core/kinematics.hpp"
#include "core/minverse.hpp"

namespace cosmos {

Vector3 contactForce(const ContactPoint& c, const Vector3& p_P, const Vector3& v_P, double& depth) {
  depth = c.normal.dot(c.surfacePoint - p_P);
  if (!(depth > 0.0)) return Vector3::Zero();
  const ContactMaterial& m = c.material;
  const Vector3 vRel = v_P - c.surfaceVelocity;
  const double vn = c.normal.dot(vRel);  // δ̇ = −vn
  // f_n = max(0, k δ^(3/2) (1 + c δ̇)) (Hunt & Crossley 1975), its viscosity k δ^(3/2) c capped
  // at what the step resolves.
  const double spring = m.stiffness * depth * std::sqrt(depth);
  const double fn = std::max(0.0, spring - std::min(spring * m.damping, c.viscosityMax) * vn);
  const Vector3 vt = vRel - vn * c.normal;
  // f_t = −μ f_n v_t / √(|v_t|² + v_s²), its viscosity capped at what the step resolves.
  const double scale = std::min(
      m.friction * fn / std::sqrt(vt.squaredNorm() + m.slipSpeed * m.slipSpeed), c.viscosityMax);
  return fn * c.normal - scale * vt;
}

void computeContactMobility(const Model& model, Data& data, const VectorX& q, double dt,
                            std::span<ContactPoint> contacts, Matrix6X& J) {
  // The placements once: M⁻¹ from those the Jacobians' forward kinematics leaves in data. The
  // plant's first stage then reuses data's kinematics, J and M⁻¹ at q (Plant::computeAcceleration).
  computeJointJacobians(model, data, q);
  computeMinverse(model, data);
  for (ContactPoint& c : contacts) {
    bodyPointJacobian(model, data, c.body, data.oMi[c.body].actPoint(c.point), J);
    // tr(J_P M⁻¹ J_Pᵀ) = Σ_r Σ_ij J_ri M⁻¹_ij J_rj, without a temporary.
    double trace = 0.0;
    for (int r = 0; r < 3; ++r) {
      for (int i = 0; i < model.nv; ++i) {
        if (J(r, i) == 0.0) continue;
        trace += J(r, i) * data.Minv.col(i).dot(J.row(r).transpose());
      }
    }
    c.viscosityMax = trace > 0.0 ? 1.0 / (dt * trace) : std::numeric_limits<double>::infinity();
  }
}

ForceTorqueSensor::ForceTorqueSensor(const Model& model, int frame, double noise, double bandwidth,
                                     double dt, std::uint64_t seed)
    : frame_(frame), noise_(noise), alpha_(1.0), seed_(seed), rng_(seed) {
  if (frame < 0 || frame >= static_cast<int>(model.frames.size())) {
    throw std::invalid_argument("ForceTorqueSensor: no frame " + std::to_string(frame));
  }
  if (!(noise >= 0.0) || !(bandwidth >= 0.0) || !(dt > 0.0)) {
    throw std::invalid_argument("ForceTorqueSensor: noise and bandwidth must be >= 0 and dt > 0");
  }
  first_ = model.frames[static_cast<std::size_t>(frame)].body;
  end_ = model.subtreeEnd[static_cast<std::size_t>(first_)];
  // The exact discretisation of ẏ = 2π f_c (x − y) over dt with x held.
  if (bandwidth > 0.0) alpha_ = 1.0 - std::exp(-2.0 * std::numbers::pi * bandwidth * dt);
}

void ForceTorqueSensor::reset() {
  true_.setZero();
  measured_.setZero();
  rng_.seed(seed_);
  normal_.reset();
}

void ForceTorqueSensor::update(std::span<const ContactPoint> contacts, const Vector3& origin) {
  true_.setZero();
  for (const ContactPoint& c : contacts) {
    if (c.body < first_ || c.body >= end_) continue;
    // The environment pushes the body with f at p: the body pushes back with −f.
    true_.head<3>() -= c.force;
    true_.tail<3>() -= (c.position - origin).cross(c.force);
  }
  for (int k = 0; k < 6; ++k) {
    const double sample = noise_ > 0.0 ? true_[k] + noise_ * normal_(rng_) : true_[k];
    measured_[k] += alpha_ * (sample - measured_[k]);
  }
}

}  // namespace cosmos
