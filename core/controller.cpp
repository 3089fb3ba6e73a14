#include "core/controller.hpp"

#include <algorithm>

#include "core/crba.hpp"
#include "core/jacobian.hpp"
#include "core/kinematics.hpp"
#include "core/rnea.hpp"

namespace cosmos {

namespace {
VectorX orDefault(const VectorX& v, int n, double value) {
  return v.size() == n ? v : VectorX::Constant(n, value);
}
}  // namespace

Controller::Controller(const Model& model, const ControllerConfig& config)
    : model_(model),
      config_(config),
      data_(model),
      os_(model, config.frame, config.task, config.singular),
      JJt_(TaskMatrix::Zero(os_.m, os_.m)),
      JJtInv_(TaskMatrix::Zero(os_.m, os_.m)),
      pinvInverse_(os_.m, config.singular),
      nullGradient_(VectorX::Zero(model.nv)),
      nullCommand_(VectorX::Zero(model.nv)),
      xr_(TaskVector::Zero(os_.m)),
      force_(TaskVector::Zero(os_.m)),
      work_(VectorX::Zero(model.nv)),
      work2_(VectorX::Zero(model.nv)),
      qKinematics_(model.neutralConfiguration()),
      vKinematics_(VectorX::Zero(model.nv)) {
  config_.Kw = orDefault(config.Kw, model.nv, 1.0);
  config_.Kqd = orDefault(config.Kqd, model.nv, 1.0);
  config_.Kqp = orDefault(config.Kqp, model.nv, 0.0);
  restGiven_ = config.qRest.size() == model.nq;
  if (!restGiven_) config_.qRest = model.neutralConfiguration();
  Jpinv_ = MatrixX::Zero(model.nv, os_.m);
  nullPinv_ = MatrixX::Identity(model.nv, model.nv);
  if (config_.velocityProducts) {
    const int products = model.nv * (model.nv + 1) / 2;
    coriolisProducts_ = MatrixX::Zero(model.nv, products);
    hProducts_ = MatrixX::Zero(os_.m, products);
    muProducts_ = MatrixX::Zero(os_.m, products);
    products_ = VectorX::Zero(products);
  }
}

void Controller::reset(const VectorX& q, const VectorX& v) {
  if (!restGiven_) config_.qRest = q;
  updateCoefficients(q, v);
}

void Controller::setRestPosture(const VectorX& qRest) {
  config_.qRest = qRest;
  restGiven_ = true;
}

void Controller::computeVelocityProducts(const VectorX& q) {
  const int n = model_.nv;
  const int r0 = os_.type == TaskType::Orientation ? 3 : 0;
  // Column c of f ∈ {C q̇, J̇ q̇} at the unit velocity u: f(u), with q̈ = 0 and b = nle − g; the
  // n (n + 1) / 2 evaluations share the placements at q, computed once.
  forwardKinematics(model_, data_, q);
  auto evaluate = [&](int c) {
    forwardMotion(model_, data_, work_, work2_);
    computeNonLinearEffectsAndGravity(model_, data_);
    coriolisProducts_.col(c) = data_.nle - data_.g;
    hProducts_.col(c) = frameClassicalAcceleration(model_, data_, os_.frame).segment(r0, os_.m);
  };
  work2_.setZero();
  for (int i = 0; i < n; ++i) {  // [q̇²]: f(eᵢ)
    work_.setZero();
    work_[i] = 1.0;
    evaluate(i);
  }
  int c = n;
  for (int i = 0; i < n; ++i) {  // [q̇ᵢq̇ⱼ], i < j: f(eᵢ + eⱼ) − f(eᵢ) − f(eⱼ)
    for (int j = i + 1; j < n; ++j, ++c) {
      work_.setZero();
      work_[i] = work_[j] = 1.0;
      evaluate(c);
      coriolisProducts_.col(c) -= coriolisProducts_.col(i) + coriolisProducts_.col(j);
      hProducts_.col(c) -= hProducts_.col(i) + hProducts_.col(j);
    }
  }
}

void Controller::applyVelocityProducts(const VectorX& v) {
  const int n = model_.nv;
  int c = 0;
  for (int i = 0; i < n; ++i) products_[c++] = v[i] * v[i];
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) products_[c++] = v[i] * v[j];
  }
  data_.nle.noalias() = coriolisProducts_ * products_;
  data_.nle += data_.g;
  os_.h.noalias() = hProducts_ * products_;
  os_.mu.noalias() = muProducts_ * products_;
}

void Controller::updateCoefficients(const VectorX& q, const VectorX& v) {
  if (config_.velocityProducts) computeVelocityProducts(q);
  computeDynamicCoefficients(model_, data_, q, v);
  computeOperationalSpace(model_, data_, os_);
  if (config_.velocityProducts) {
    // μ = J̄ᵀ C q̇ − Λ J̇ q̇ column by column: khatib (22-23) with Appendix I (A2), in operational
    // space.
    muProducts_.noalias() = os_.Jbar.transpose() * coriolisProducts_;
    muProducts_.noalias() -= os_.Lambda * hProducts_;
  }
  crba(model_, data_);  // at the placements of the coefficient pass
  if (usesPseudoInverse()) {
    // J† = Jᵀ (J Jᵀ)⁻¹ (nakanishi (5)), singular directions treated as for Λ.
    JJt_.noalias() = os_.J * os_.J.transpose();
    pinvInverse_.compute(os_.J, JJt_, JJtInv_);
    Jpinv_.noalias() = os_.J.transpose() * JJtInv_;
    nullPinv_.setIdentity();
    nullPinv_.noalias() -= Jpinv_ * os_.J;
  }
  updateGainScales();
  updateLawCoefficients();
  ++coefficientUpdates_;
  qKinematics_ = q;
  vKinematics_ = v;
  kinematicsCurrent_ = true;  // the passes above leave oMi, v and J at (q, v)
}

bool Controller::kinematicsAt(const VectorX& q, const VectorX& v) const {
  return kinematicsCurrent_ && q == qKinematics_ && v == vKinematics_;
}

const Data& Controller::computeKinematics(const VectorX& q, const VectorX& v) {
  if (kinematicsAt(q, v)) return data_;
  forwardKinematics(model_, data_, q, v);
  computeJointJacobians(model_, data_);
  qKinematics_ = q;
  vKinematics_ = v;
  kinematicsCurrent_ = true;
  return data_;
}

void Controller::computeNullGradient(const VectorX& q) {
  // For a floating base the first six entries of q and v differ in meaning; the cost acts on the
  // joints only.
  nullGradient_.setZero();
  for (int i = 1; i < model_.nbodies; ++i) {
    if (model_.jointType[i] == JointType::Floating) continue;
    const int iq = model_.idxQ[i], iv = model_.idxV[i];
    nullGradient_[iv] = config_.Kw[iv] * (q[iq] - config_.qRest[iq]);
  }
}

void Controller::updateGainScales() {
  if (!config_.servoGainBound) return;
  // r = Σ K_ii (N M⁻¹)_ii with (N M⁻¹)_ii = M⁻¹_ii − J̄_i · (M⁻¹ Jᵀ)_i (header).
  double rd = 0.0, rk = 0.0;
  for (int i = 0; i < model_.nv; ++i) {
    const double p = std::max(0.0, data_.Minv(i, i) - os_.Jbar.row(i).dot(os_.MinvJt.row(i)));
    rd += config_.Kqd[i] * p;
    rk += config_.alpha * config_.Kw[i] * p;
  }
  const double T = config_.servoPeriod;
  const double rj = config_.Kqd.dot(data_.Minv.diagonal()) * T;
  gainScales_.nullDamping = rd * T > 1.0 ? 1.0 / (rd * T) : 1.0;
  gainScales_.nullStiffness = rk * T * T > 1.0 ? 1.0 / (rk * T * T) : 1.0;
  gainScales_.joint = rj > 1.0 ? 1.0 / rj : 1.0;
}

void Controller::computeNullCommand(const VectorX& q, const VectorX& v, bool torque) {
  computeNullGradient(q);
  const double damping = torque ? gainScales_.nullDamping : 1.0;
  const double stiffness = torque ? gainScales_.nullStiffness : 1.0;
  nullCommand_ = -damping * config_.Kqd.cwiseProduct(v) - stiffness * config_.alpha * nullGradient_;
}

ControlStatus Controller::computeTorque(const VectorX& q, const VectorX& v,
                                        const TaskReference& reference, const VectorX& extraTorque,
                                        VectorX& tau) {
  // The coefficient or kinematics pass of this tick already placed the bodies at (q, v);
  // otherwise measure anew.
  if (!kinematicsAt(q, v)) forwardKinematics(model_, data_, q, v);
  if (config_.velocityProducts) applyVelocityProducts(v);
  x_ = measureTask(model_, data_, config_.frame);
  control(q, v, reference, tau);
  kinematicsCurrent_ = false;  // laws may run RNEA at other states in data_
  if (extraTorque.size() == model_.nv) addExtraTorque(extraTorque, tau);
  if (!tau.allFinite()) {
    tau = -config_.Kqd.cwiseProduct(v);
    if (!tau.allFinite()) tau.setZero();
    return ControlStatus::NonFinite;
  }
  return os_.singularDirections > 0 ? ControlStatus::Singular : ControlStatus::Ok;
}

}  // namespace cosmos
