#include "core/constraint.hpp"

#include <stdexcept>
#include <string>

#include "core/jacobian.hpp"
#include "core/kinematics.hpp"
#include "core/operational_space.hpp"

namespace cosmos {

namespace {
int countRows(const Model& model, const std::vector<PointConstraint>& constraints) {
  int k = 0;
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    const PointConstraint& pc = constraints[c];
    if (pc.frame < 0 || pc.frame >= static_cast<int>(model.frames.size())) {
      throw std::invalid_argument("constraint " + std::to_string(c) + ": frame " +
                                  std::to_string(pc.frame) + " does not exist in model '" +
                                  model.name + "'");
    }
    int axes = 0;
    for (bool a : pc.axes) axes += a ? 1 : 0;
    if (axes == 0) {
      throw std::invalid_argument("constraint " + std::to_string(c) + " on frame '" +
                                  model.frames[pc.frame].name + "' holds no direction");
    }
    if (!(pc.from < pc.until)) {
      throw std::invalid_argument("constraint " + std::to_string(c) + " on frame '" +
                                  model.frames[pc.frame].name + "' needs from < until");
    }
    k += axes;
  }
  return k;
}
}  // namespace

bool holdsTaskRow(const PointConstraint& c, int frame, TaskType task, int row) {
  return c.frame == frame && c.axes[task == TaskType::Orientation ? row + 3 : row];
}

ConstraintSet::ConstraintSet(const Model& model, std::vector<PointConstraint> constraints)
    : constraints_(std::move(constraints)),
      active_(constraints_.size(), 0),
      J6_(Matrix6X::Zero(6, model.nv)) {
  const int k = countRows(model, constraints_);
  Jc = MatrixX::Zero(k, model.nv);
  JcDotV = VectorX::Zero(k);
  violation = VectorX::Zero(k);
  select(0.0);
}

bool ConstraintSet::activate(const Model& model, Data& data, const VectorX& q, double t) {
  bool placed = false;  // data's kinematics at q
  for (std::size_t k = 0; k < constraints_.size(); ++k) {
    PointConstraint& c = constraints_[k];
    if (!c.anchorOnActivation || active_[k] || !(c.from <= t && t < c.until)) continue;
    if (!placed) forwardKinematics(model, data, q);
    placed = true;
    const SE3 X = framePlacement(model, data, c.frame);
    c.position = X.p;
    c.orientation = Eigen::Quaterniond(X.R);
  }
  return select(t);
}

bool ConstraintSet::select(double t) {
  bool changed = false;
  activeRows_ = 0;
  for (std::size_t k = 0; k < constraints_.size(); ++k) {
    const PointConstraint& c = constraints_[k];
    const char now = c.from <= t && t < c.until ? 1 : 0;
    changed = changed || now != active_[k];
    active_[k] = now;
    for (bool a : c.axes) activeRows_ += now && a ? 1 : 0;
  }
  return changed;
}

void ConstraintSet::compute(const Model& model, const Data& data) {
  int row = 0;
  for (std::size_t k = 0; k < constraints_.size(); ++k) {
    const PointConstraint& c = constraints_[k];
    if (!active_[k]) {
      for (int r = 0; r < 6; ++r) {
        if (!c.axes[r]) continue;
        Jc.row(row).setZero();
        JcDotV[row] = 0.0;
        violation[row] = 0.0;
        ++row;
      }
      continue;
    }
    frameJacobian(model, data, c.frame, J6_);
    const Motion a = frameClassicalAcceleration(model, data, c.frame);  // J̇ q̇ at q̈ = 0
    const SE3 X = framePlacement(model, data, c.frame);
    const Eigen::AngleAxisd rotation(X.R * c.orientation.toRotationMatrix().transpose());
    for (int r = 0; r < 6; ++r) {
      if (!c.axes[r]) continue;
      Jc.row(row) = J6_.row(r);
      JcDotV[row] = a[r];
      violation[row] = r < 3 ? X.p[r] - c.position[r] : rotation.angle() * rotation.axis()[r - 3];
      ++row;
    }
  }
}

ConstrainedDynamics::ConstrainedDynamics(const Model& model, int k)
    : lambda(VectorX::Zero(k)),
      MinvJct(MatrixX::Zero(model.nv, k)),
      A(MatrixX::Zero(k, k)),
      Apinv(MatrixX::Zero(k, k)),
      qddFree(VectorX::Zero(model.nv)),
      work(VectorX::Zero(model.nv)),
      gamma(VectorX::Zero(k)),
      impulse(VectorX::Zero(k)),
      q(VectorX::Zero(model.nq)),
      pinv(k) {}

bool constrainedForwardDynamics(const Data& data, const VectorX& v, const VectorX& tau,
                                const ConstraintSet& constraints, double omega,
                                ConstrainedDynamics& cd, VectorX& qdd) {
  const MatrixX& Jc = constraints.Jc;
  cd.work = tau - data.nle;
  cd.qddFree.noalias() = data.Minv * cd.work;  // M⁻¹ (τ − h)
  cd.MinvJct.noalias() = data.Minv * Jc.transpose();
  cd.A.noalias() = Jc * cd.MinvJct;  // the Schur complement J_c M⁻¹ J_cᵀ
  cd.rank = cd.pinv.computeSymmetric(cd.A, cd.Apinv);
  // γ = −J̇_c q̇ − 2 ω J_c q̇ − ω² φ (Baumgarte), then λ = A⁺ (γ − J_c q̈_free).
  cd.gamma = -constraints.JcDotV - omega * omega * constraints.violation;
  cd.gamma.noalias() -= (2.0 * omega) * Jc * v;
  cd.gamma.noalias() -= Jc * cd.qddFree;
  cd.lambda.noalias() = cd.Apinv * cd.gamma;
  qdd = cd.qddFree;
  qdd.noalias() += cd.MinvJct * cd.lambda;
  return qdd.allFinite() && cd.lambda.allFinite();
}

void projectOnConstraints(const Model& model, Data& data, ConstraintSet& constraints,
                          ConstrainedDynamics& cd, VectorX& q, VectorX& v) {
  computeDynamicCoefficients(model, data, q, v);
  constraints.compute(model, data);
  const MatrixX& Jc = constraints.Jc;
  cd.MinvJct.noalias() = data.Minv * Jc.transpose();
  cd.A.noalias() = Jc * cd.MinvJct;
  cd.rank = cd.pinv.computeSymmetric(cd.A, cd.Apinv);
  // δq = −M⁻¹ J_cᵀ A⁺ φ, so that J_c δq = −φ; q ← q ⊕ δq.
  cd.impulse.noalias() = cd.Apinv * constraints.violation;
  cd.work.noalias() = -cd.MinvJct * cd.impulse;
  cd.q = q;
  integrate(model, cd.q, cd.work, q);
  // q̇ ← q̇ − M⁻¹ J_cᵀ A⁺ J_c q̇.
  cd.gamma.noalias() = Jc * v;
  cd.impulse.noalias() = cd.Apinv * cd.gamma;
  v.noalias() -= cd.MinvJct * cd.impulse;
}

}  // namespace cosmos
