#include "core/multi_point_controller.hpp"

#include <stdexcept>
#include <string>

#include "core/crba.hpp"

namespace cosmos {

namespace {
std::vector<OperationalPoint> pointsOf(const std::vector<PointTask>& tasks) {
  std::vector<OperationalPoint> points;
  for (const PointTask& t : tasks) points.push_back({t.frame, t.type});
  return points;
}
}  // namespace

MultiPointController::MultiPointController(const Model& model, const std::vector<PointTask>& tasks,
                                           BaseMode base, const VectorX& qRest, double Kw,
                                           double Kqd, const OperationalSpaceOptions& options)
    : model_(model),
      tasks_(tasks),
      qRest_(qRest),
      Kw_(Kw),
      Kqd_(Kqd),
      data_(model),
      ops_(model, pointsOf(tasks), base, options),
      states_(tasks.size()),
      xdd_(StackedTaskVector::Zero(ops_.m)),
      force_(StackedTaskVector::Zero(ops_.m)),
      rows_(TaskVector::Zero(6)),
      posture_(VectorX::Zero(ops_.nActuated)),
      gamma0_(VectorX::Zero(ops_.nActuated)),
      tauActuated_(VectorX::Zero(ops_.nActuated)) {
  if (qRest_.size() != model.nq) {
    throw std::invalid_argument("MultiPointController: rest posture of size " +
                                std::to_string(qRest_.size()) +
                                ", the model has nq = " + std::to_string(model.nq));
  }
}

ControlStatus MultiPointController::computeTorque(const VectorX& q, const VectorX& v,
                                                  const std::vector<TaskReference>& references,
                                                  VectorX& tau) {
  computeDynamicCoefficients(model_, data_, q, v);
  const bool regular = computeOperationalPoints(model_, data_, ops_);
  // ẍ_r per point (nakanishi (77-79)), stacked.
  for (std::size_t k = 0; k < tasks_.size(); ++k) {
    states_[k] = measureTask(model_, data_, tasks_[k].frame);
    referenceAcceleration(references[k], states_[k], tasks_[k].gains, tasks_[k].type, rows_);
    xdd_.segment(ops_.firstRow[k], rows_.size()) = rows_;
  }
  // Γ₀ = A (−K_q,d q̇ − K_w (q − q_rest)) on the actuated DOFs (khatib (34-38), nakanishi (9)).
  const int first = model_.nv - ops_.nActuated;  // first actuated velocity index
  posture_ = -Kqd_ * v.tail(ops_.nActuated);
  for (int i = 1; i < model_.nbodies; ++i) {
    if (model_.nvJoint[i] != 1 || model_.idxV[i] < first) continue;
    posture_[model_.idxV[i] - first] -= Kw_ * (q[model_.idxQ[i]] - qRest_[model_.idxQ[i]]);
  }
  crba(model_, data_);
  if (ops_.base == BaseMode::FreeFloating) {
    gamma0_.noalias() = computeGeneralizedInertia(model_, data_, *ops_.floating) * posture_;
  } else {
    gamma0_.noalias() = data_.M * posture_;
  }
  // Γ = J_τᵀ (Λ ẍ_r + μ + p) + Nᵀ Γ₀ (abiko (8, 11)).
  force_.noalias() = ops_.Lambda * xdd_;
  force_ += ops_.mu + ops_.p;
  tauActuated_.noalias() = ops_.Jtorque.transpose() * force_;
  tauActuated_.noalias() += ops_.N.transpose() * gamma0_;
  tau.setZero();
  tau.tail(ops_.nActuated) = tauActuated_;
  if (!tau.allFinite()) {
    tau.setZero();
    tau.tail(ops_.nActuated) = -Kqd_ * v.tail(ops_.nActuated);
    return ControlStatus::NonFinite;
  }
  return regular ? ControlStatus::Ok : ControlStatus::Singular;
}

void MultiPointController::addNullSpaceTorque(const VectorX& extraTorque, VectorX& tau) {
  tauActuated_.noalias() = ops_.N.transpose() * extraTorque.tail(ops_.nActuated);
  tau.tail(ops_.nActuated) += tauActuated_;
}

}  // namespace cosmos
