#include "core/operational_space.hpp"

#include <algorithm>
#include <cmath>

#include "core/jacobian.hpp"
#include "core/kinematics.hpp"
#include "core/minverse.hpp"
#include "core/rnea.hpp"

namespace cosmos {

OperationalSpace::OperationalSpace(const Model& model, int frameIndex, TaskType taskType,
                                   const OperationalSpaceOptions& opts)
    : frame(frameIndex),
      type(taskType),
      m(taskType == TaskType::Pose ? 6 : 3),
      J(MatrixX::Zero(m, model.nv)),
      h(TaskVector::Zero(m)),
      LambdaInv(TaskMatrix::Zero(m, m)),
      Lambda(TaskMatrix::Zero(m, m)),
      mu(TaskVector::Zero(m)),
      p(TaskVector::Zero(m)),
      Jbar(MatrixX::Zero(model.nv, m)),
      N(MatrixX::Identity(model.nv, model.nv)),
      J6(Matrix6X::Zero(6, model.nv)),
      MinvJt(MatrixX::Zero(model.nv, m)),
      inverse(m, opts) {}

TaskMatrixInverse::TaskMatrixInverse(int m, const OperationalSpaceOptions& options)
    : m_(m),
      options_(options),
      scale_(TaskVector::Zero(m)),
      scaled_(TaskMatrix::Zero(m, m)),
      eigen_(m),
      llt_(m) {}

void computeDynamicCoefficients(const Model& model, Data& data, const VectorX& q,
                                const VectorX& v) {
  data.ddq.setZero();
  forwardKinematics(model, data, q, v, data.ddq);
  computeJointJacobians(model, data);
  computeMinverse(model, data);
  computeNonLinearEffectsAndGravity(model, data);
}

double singularDirectionWeight(double sigma, double lo, double hi) {
  if (sigma <= lo) return 0.0;
  if (sigma >= hi) return 1.0;
  const double t = (sigma - lo) / (hi - lo);
  return t * t * (3.0 - 2.0 * t);
}

int TaskMatrixInverse::compute(const TaskMatrix& A, TaskMatrix& inverse) {
  const int m = m_;
  const double maxDiag = A.diagonal().maxCoeff();
  const double tiny = 1e-12 * std::max(maxDiag, 1e-300);
  int unmoved = 0;  // task directions no joint moves at all: singular by definition
  for (int r = 0; r < m; ++r) {
    const double d = A(r, r);
    scale_[r] = d > tiny ? 1.0 / std::sqrt(d) : 0.0;
    unmoved += d > tiny ? 0 : 1;
  }
  // Â = D^-½ A D^-½; a zero-scale row gets a unit diagonal so Â stays factorable (the scale zeroes
  // it again in the result).
  auto scaleInto = [&](TaskMatrix& S) {
    S = scale_.asDiagonal() * A * scale_.asDiagonal();
    for (int r = 0; r < m; ++r) {
      if (scale_[r] == 0.0) S(r, r) = 1.0;
    }
  };
  TaskMatrix& S = scaled_;
  scaleInto(S);
  llt_.compute(S);
  if (llt_.info() == Eigen::Success) {
    S = llt_.solve(TaskMatrix::Identity(m, m));
    // λ_min(Â) ≥ 1 / trace(Â⁻¹): if that bound clears singularHigh, every w is 1.
    const double lowerBound = 1.0 / S.trace();
    if (lowerBound >= options_.singularHigh) {
      minScaledEigenvalue_ = unmoved > 0 ? 0.0 : lowerBound;
      inverse = scale_.asDiagonal() * S * scale_.asDiagonal();
      return unmoved;
    }
    scaleInto(S);
  }
  eigen_.compute(S);
  const auto& sigma = eigen_.eigenvalues();
  const auto& V = eigen_.eigenvectors();
  minScaledEigenvalue_ = unmoved > 0 ? 0.0 : sigma[0];
  int singular = unmoved;
  TaskVector wInv = TaskVector::Zero(m);
  for (int k = 0; k < m; ++k) {
    const double w = singularDirectionWeight(sigma[k], options_.singularLow, options_.singularHigh);
    if (w < 1.0) ++singular;
    wInv[k] = w > 0.0 ? w / sigma[k] : 0.0;
  }
  S.noalias() = V * wInv.asDiagonal() * V.transpose();
  inverse = scale_.asDiagonal() * S * scale_.asDiagonal();
  return singular;
}

bool computeOperationalSpace(const Model& model, const Data& data, OperationalSpace& os) {
  frameJacobian(model, data, os.frame, os.J6);
  const Motion h6 = frameClassicalAcceleration(model, data, os.frame);
  const int r0 = os.type == TaskType::Orientation ? 3 : 0;
  os.J = os.J6.middleRows(r0, os.m);
  os.h = h6.segment(r0, os.m);

  os.MinvJt.noalias() = data.Minv * os.J.transpose();  // M⁻¹ Jᵀ
  os.LambdaInv.noalias() = os.J * os.MinvJt;           // J M⁻¹ Jᵀ (khatib (27))
  os.singularDirections = os.inverse.compute(os.LambdaInv, os.Lambda);

  os.Jbar.noalias() = os.MinvJt * os.Lambda;  // J̄ = M⁻¹ Jᵀ Λ (khatib (28))
  // μ = J̄ᵀ b − Λ h with b = C q̇ = nle − g; p = J̄ᵀ g (khatib (27)).
  os.p.noalias() = os.Jbar.transpose() * data.g;
  os.mu.noalias() = os.Jbar.transpose() * data.nle;
  os.mu -= os.p;
  os.mu.noalias() -= os.Lambda * os.h;
  os.N.setIdentity();
  os.N.noalias() -= os.Jbar * os.J;
  return os.singularDirections == 0;
}

}  // namespace cosmos
