#include "core/controller_khatib.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cosmos {

KhatibController::KhatibController(const Model& model, const ControllerConfig& config,
                                   const KhatibOptions& options)
    : Controller(model, config), options_(options), xdot_(TaskVector::Zero(os_.m)) {
  if (options_.selection.size() == 0) options_.selection = TaskVector::Ones(os_.m);
  if (options_.forceTarget.size() == 0) options_.forceTarget = TaskVector::Zero(os_.m);
  if (options_.selection.size() != os_.m || options_.forceTarget.size() != os_.m) {
    throw std::invalid_argument(
        "KhatibOptions: selection and forceTarget need one entry per task row");
  }
  sensed_ = TaskVector::Zero(os_.m);
  active_ = TaskVector::Zero(os_.m);
  updateSelection();
}

void KhatibController::updateSelection() {
  omega_ = options_.selection.asDiagonal();
  if (config_.task != TaskType::Orientation) {
    // Ω = Sᵀ Σ S on the position rows.
    const Matrix3& S = options_.taskFrame;
    omega_.topLeftCorner<3, 3>() = S.transpose() * options_.selection.head<3>().asDiagonal() * S;
  }
  omegaBar_ = TaskMatrix::Identity(os_.m, os_.m) - omega_;
}

void KhatibController::setForceTask(const TaskVector& selection, const Matrix3& taskFrame,
                                    double gain, double damping) {
  options_.selection = selection;
  options_.taskFrame = taskFrame;
  options_.forceGain = gain;
  options_.forceDamping = damping;
  updateSelection();
}

void KhatibController::setForce(const TaskVector& target, const TaskVector& sensed) {
  options_.forceTarget = target;
  sensed_ = sensed;
}

void KhatibController::control(const VectorX& q, const VectorX& v, const TaskReference& reference,
                               VectorX& tau) {
  const TaskGains& k = config_.gains;
  const bool position = config_.task != TaskType::Orientation;
  // F*_m: trajectory tracking (khatib (19), with nakanishi (77-78) for the rows).
  referenceAcceleration(reference, x_, k, config_.task, xr_);
  nu_ = 1.0;
  if (options_.attractor && position) {
    // khatib (20-21): a velocity-limited pull to the goal position.
    const Vector3 xdDesired = k.Kp.cwiseQuotient(k.Kd).cwiseProduct(reference.p - x_.p);
    const double speed = xdDesired.norm();
    nu_ = speed > options_.vMax ? options_.vMax / speed : 1.0;
    xr_.head<3>() = -k.Kd.cwiseProduct(x_.pd - nu_ * xdDesired);
  }
  if (options_.attractor && config_.task != TaskType::Position && std::isfinite(options_.wMax)) {
    // The same velocity limit on the angular rows, toward the goal orientation.
    const Vector3 wDesired = -k.Ko.cwiseQuotient(k.Ka).cwiseProduct(
        quaternionError(reference.orientation, x_.orientation));
    const double speed = wDesired.norm();
    const double nuO = speed > options_.wMax ? options_.wMax / speed : 1.0;
    xr_.segment<3>(position ? 3 : 0) = -k.Ka.cwiseProduct(x_.w - nuO * wDesired);
  }
  if (config_.task == TaskType::Position) {
    xdot_ = x_.pd;
  } else if (config_.task == TaskType::Orientation) {
    xdot_ = x_.w;
  } else {
    xdot_ << x_.pd, x_.w;
  }
  // F = Λ Ω (F*_m − Λ⁻¹ (F_a − F_s)) + F_a + μ + p with the active force
  // F_a = Ω̄ (F_d + K_f (F_d − F_s)) − Λ Ω̄ k_vf ẋ (khatib (17-19), Fig. 2). With the contact force
  // −F_s on the hand, Λ ẍ = F − μ − p − F_s gives ẍ = Ω F*_m + Ω̄ Λ⁻¹ (F_a − F_s): the motion rows
  // follow F*_m alone. Without the Λ⁻¹ term they take Ω Λ⁻¹ (F_a − F_s) through the off-diagonal
  // Λ⁻¹: the PUMA probe of worlds/puma_press.yaml slid 12 mm sideways while descending, and the
  // friction of worlds/puma_wipe.yaml tilted its light wrist by 0.5 rad.
  active_ = options_.forceTarget + options_.forceGain * (options_.forceTarget - sensed_);
  force_.noalias() = omegaBar_ * active_;
  active_.noalias() = omegaBar_ * xdot_;
  force_.noalias() -= options_.forceDamping * (os_.Lambda * active_);  // F_a
  active_ = force_;
  active_ -= sensed_;
  xr_.noalias() -= os_.LambdaInv * active_;  // F*_m − Λ⁻¹ (F_a − F_s)
  active_.noalias() = omega_ * xr_;
  force_.noalias() += os_.Lambda * active_;
  force_ += os_.mu + os_.p;
  // Γ₀ = −ξ_q M q̇ − α ∇g (+ g), applied through Nᵀ (khatib (34-38)).
  computeNullGradient(q);
  work_.noalias() = data_.M * v;
  work_ *= -options_.xi;
  work_ -= config_.alpha * nullGradient_;
  if (options_.nullSpaceGravity) work_ += data_.g;
  tau.noalias() = os_.J.transpose() * force_;
  tau.noalias() += os_.N.transpose() * work_;
}

}  // namespace cosmos
