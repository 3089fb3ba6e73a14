#include "core/operational_points.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "core/jacobian.hpp"

namespace cosmos {

namespace {

int stackedRows(const Model& model, const std::vector<OperationalPoint>& points, BaseMode base) {
  if (points.empty()) throw std::invalid_argument("OperationalPoints: no operational point");
  if ((base == BaseMode::Fixed) == model.hasFloatingBase()) {
    throw std::invalid_argument(std::string("OperationalPoints: model '") + model.name + "' " +
                                (base == BaseMode::Fixed
                                     ? "has a floating joint: not a fixed base"
                                     : "has no floating joint to fly or float"));
  }
  int m = 0;
  for (const OperationalPoint& point : points) {
    if (point.frame < 0 || point.frame >= static_cast<int>(model.frames.size())) {
      throw std::invalid_argument("OperationalPoints: frame " + std::to_string(point.frame) +
                                  " does not exist in model '" + model.name + "'");
    }
    m += taskRows(point.type);
  }
  if (m > kMaxStackedTaskRows) {
    throw std::invalid_argument("OperationalPoints: " + std::to_string(m) +
                                " task rows, more than " + std::to_string(kMaxStackedTaskRows));
  }
  return m;
}
}  // namespace

OperationalPoints::OperationalPoints(const Model& model, std::vector<OperationalPoint> taskPoints,
                                     BaseMode baseMode, const OperationalSpaceOptions& options)
    : points(std::move(taskPoints)),
      base(baseMode),
      m(stackedRows(model, points, baseMode)),
      nActuated(baseMode == BaseMode::FreeFloating ? model.nv - 6 : model.nv),
      J(MatrixX::Zero(m, model.nv)),
      h(VectorX::Zero(m)),
      Jtorque(MatrixX::Zero(m, nActuated)),
      LambdaInv(StackedTaskMatrix::Zero(m, m)),
      Lambda(StackedTaskMatrix::Zero(m, m)),
      mu(StackedTaskVector::Zero(m)),
      p(StackedTaskVector::Zero(m)),
      Jbar(MatrixX::Zero(nActuated, m)),
      N(MatrixX::Identity(nActuated, nActuated)),
      biasVelocity(StackedTaskVector::Zero(m)),
      biasGravity(StackedTaskVector::Zero(m)),
      J6(Matrix6X::Zero(6, model.nv)),
      MinvJt(MatrixX::Zero(model.nv, m)),
      inverse(m, options) {
  int row = 0;
  for (const OperationalPoint& point : points) {
    firstRow.push_back(row);
    row += taskRows(point.type);
  }
  if (base == BaseMode::FreeFloating) floating.emplace(model);
}

void computeOperationalPointJacobians(const Model& model, Data& data, OperationalPoints& ops) {
  for (std::size_t k = 0; k < ops.points.size(); ++k) {
    const OperationalPoint& point = ops.points[k];
    const int rows = taskRows(point.type);
    const int r0 = firstTaskRow(point.type);
    frameJacobian(model, data, point.frame, ops.J6);
    ops.J.middleRows(ops.firstRow[k], rows) = ops.J6.middleRows(r0, rows);
    ops.h.segment(ops.firstRow[k], rows) =
        frameClassicalAcceleration(model, data, point.frame).segment(r0, rows);
  }
  if (ops.base != BaseMode::FreeFloating) {
    ops.Jtorque = ops.J;
    return;
  }
  // J*_m = J_m + J_b J*_b, stacked (abiko (5)).
  FloatingBase& fb = *ops.floating;
  computeGeneralizedBaseJacobianRecursive(model, data, fb);
  ops.Jtorque = ops.J.rightCols(fb.n);
  ops.Jtorque.noalias() += ops.J.leftCols<6>() * fb.JbStar;
}

bool computeOperationalPointForces(OperationalPoints& ops) {
  ops.singularDirections = ops.inverse.compute(ops.Jtorque, ops.LambdaInv, ops.Lambda);
  // Λ ẍ + μ + p = F with ẍ = Λ⁻¹ F + biasVelocity + biasGravity (abiko (8, 11)).
  ops.mu.noalias() = -ops.Lambda * ops.biasVelocity;
  ops.p.noalias() = -ops.Lambda * ops.biasGravity;
  return ops.singularDirections == 0;
}

bool computeOperationalPointDynamics(const Model& model, Data& data, OperationalPoints& ops) {
  computeOperationalPointJacobians(model, data, ops);
  ops.MinvJt.noalias() = data.Minv * ops.J.transpose();
  // The actuated rows of M⁻¹ Jᵀ: all of them, or H*⁻¹ J*_mᵀ for a free-floating base.
  const auto MinvJtActuated = ops.MinvJt.bottomRows(ops.nActuated);
  ops.LambdaInv.noalias() = ops.Jtorque * MinvJtActuated;  // abiko (9, 11)
  ops.biasGravity.noalias() = -ops.MinvJt.transpose() * data.g;
  ops.biasVelocity = ops.h - ops.biasGravity;
  ops.biasVelocity.noalias() -= ops.MinvJt.transpose() * data.nle;
  return computeOperationalPointForces(ops);
}

bool computeOperationalPoints(const Model& model, Data& data, OperationalPoints& ops) {
  const bool regular = computeOperationalPointDynamics(model, data, ops);
  // J̄ = M⁻¹ Jᵀ Λ on the actuated rows (H*⁻¹ J*_mᵀ Λ for a free-floating base), N = E − J̄ J_τ.
  ops.Jbar.noalias() = ops.MinvJt.bottomRows(ops.nActuated) * ops.Lambda;
  ops.N.setIdentity();
  ops.N.noalias() -= ops.Jbar * ops.Jtorque;
  return regular;
}

}  // namespace cosmos
