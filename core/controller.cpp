#include "core/controller.hpp"

#include "core/crba.hpp"
#include "core/jacobian.hpp"
#include "core/kinematics.hpp"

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
}

void Controller::reset(const VectorX& q, const VectorX& v) {
  if (!restGiven_) config_.qRest = q;
  updateCoefficients(q, v);
}

void Controller::setRestPosture(const VectorX& qRest) {
  config_.qRest = qRest;
  restGiven_ = true;
}

void Controller::updateCoefficients(const VectorX& q, const VectorX& v) {
  computeDynamicCoefficients(model_, data_, q, v);
  computeOperationalSpace(model_, data_, os_);
  crba(model_, data_);  // at the placements of the coefficient pass
  // J† = Jᵀ (J Jᵀ)⁻¹ (nakanishi (5)), singular directions treated as for Λ.
  JJt_.noalias() = os_.J * os_.J.transpose();
  pinvInverse_.compute(JJt_, JJtInv_);
  Jpinv_.noalias() = os_.J.transpose() * JJtInv_;
  nullPinv_.setIdentity();
  nullPinv_.noalias() -= Jpinv_ * os_.J;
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

void Controller::computeNullCommand(const VectorX& q, const VectorX& v) {
  computeNullGradient(q);
  nullCommand_ = -config_.Kqd.cwiseProduct(v) - config_.alpha * nullGradient_;
}

ControlStatus Controller::computeTorque(const VectorX& q, const VectorX& v,
                                        const TaskReference& reference, const VectorX& extraTorque,
                                        VectorX& tau) {
  // The coefficient or kinematics pass of this tick already placed the bodies at (q, v);
  // otherwise measure anew.
  if (!kinematicsAt(q, v)) forwardKinematics(model_, data_, q, v);
  x_ = measureTask(model_, data_, config_.frame);
  control(q, v, reference, tau);
  kinematicsCurrent_ = false;  // laws may run RNEA at other states in data_
  if (extraTorque.size() == model_.nv) tau += extraTorque;
  if (!tau.allFinite()) {
    tau = -config_.Kqd.cwiseProduct(v);
    if (!tau.allFinite()) tau.setZero();
    return ControlStatus::NonFinite;
  }
  return os_.singularDirections > 0 ? ControlStatus::Singular : ControlStatus::Ok;
}

}  // namespace cosmos
