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

template <typename Mat>
BasicTaskMatrixInverse<Mat>::BasicTaskMatrixInverse(int m, const OperationalSpaceOptions& options)
    : m_(m),
      options_(options),
      scale_(Vec::Zero(m)),
      weight_(Vec::Zero(m)),
      fill_(Vec::Zero(m)),
      G_(Mat::Zero(m, m)),
      scaled_(Mat::Zero(m, m)),
      inner_(Mat::Zero(m, m)),
      product_(Mat::Zero(m, m)),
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

template <typename Mat>
void BasicTaskMatrixInverse<Mat>::scale(const Mat& X, Mat& S) const {
  S = scale_.asDiagonal() * X * scale_.asDiagonal();
  for (int r = 0; r < m_; ++r) {
    if (scale_[r] == 0.0) S(r, r) = 1.0;
  }
}

template <typename Mat>
int BasicTaskMatrixInverse<Mat>::compute(const Eigen::Ref<const MatrixX>& J, const Mat& A,
                                         Mat& inverse) {
  const int m = m_;
  const double lo = options_.singularLow, hi = options_.singularHigh;
  G_.noalias() = J * J.transpose();
  const double tiny = 1e-24 * std::max(G_.diagonal().maxCoeff(), 1e-300);
  int unmoved = 0;  // task directions no joint moves at all: singular by definition
  for (int r = 0; r < m; ++r) {
    const double d = G_(r, r);  // squared row norm of J
    scale_[r] = d > tiny ? 1.0 / std::sqrt(d) : 0.0;
    unmoved += d > tiny ? 0 : 1;
  }
  scale(G_, G_);  // Ĵ Ĵᵀ
  llt_.compute(G_);
  if (llt_.info() == Eigen::Success) {
    // σ_min² = λ_min(Ĵ Ĵᵀ) ≥ 1 / trace((Ĵ Ĵᵀ)⁻¹) = 1 / ‖L⁻¹‖²_F (Ĵ Ĵᵀ = L Lᵀ): if that bound
    // clears σ_hi², every w is 1.
    product_.setIdentity();
    llt_.matrixL().solveInPlace(product_);
    const double lowerBound = 1.0 / product_.squaredNorm();
    if (lowerBound >= hi * hi) {
      scale(A, scaled_);
      llt_.compute(scaled_);
      if (llt_.info() == Eigen::Success) {
        minSingularValue_ = unmoved > 0 ? 0.0 : std::sqrt(lowerBound);
        inverse = scale_.asDiagonal() * llt_.solve(Mat::Identity(m, m)) * scale_.asDiagonal();
        return unmoved;
      }
    }
  }
  // Ĵ Ĵᵀ = U diag(σ²) Uᵀ; B = Uᵀ Â U; Λ̂ = U W (W B W + (I − W²) C)⁻¹ W Uᵀ (header).
  eigen_.compute(G_);
  const auto& sigma2 = eigen_.eigenvalues();
  const auto& U = eigen_.eigenvectors();
  minSingularValue_ = unmoved > 0 ? 0.0 : std::sqrt(std::max(sigma2[0], 0.0));
  scale(A, scaled_);
  product_.noalias() = U.transpose() * scaled_;
  inner_.noalias() = product_ * U;  // B
  int singular = unmoved;
  for (int k = 0; k < m; ++k) {
    const double s = std::sqrt(std::max(sigma2[k], 0.0));
    const double w = singularDirectionWeight(s, lo, hi);
    weight_[k] = w;
    // σ > lo wherever 0 < w < 1, so the quotient is well defined where C matters.
    fill_[k] =
        w > 0.0 && w < 1.0 ? (1.0 - w * w) * hi * hi * inner_(k, k) / sigma2[k] : 1.0 - w * w;
    if (w < 1.0) ++singular;
  }
  inner_ = weight_.asDiagonal() * inner_ * weight_.asDiagonal();
  inner_.diagonal() += fill_;
  llt_.compute(inner_);
  scaled_ = llt_.solve(Mat::Identity(m, m));
  // U W (…)⁻¹ W Uᵀ, one product at a time so that no temporary is allocated.
  product_.noalias() = U * weight_.asDiagonal();
  inner_.noalias() = product_ * scaled_;
  product_.noalias() = inner_ * weight_.asDiagonal();
  inner_.noalias() = product_ * U.transpose();
  inverse = scale_.asDiagonal() * inner_ * scale_.asDiagonal();
  return singular;
}

template class BasicTaskMatrixInverse<TaskMatrix>;
template class BasicTaskMatrixInverse<StackedTaskMatrix>;

bool computeOperationalSpace(const Model& model, const Data& data, OperationalSpace& os) {
  frameJacobian(model, data, os.frame, os.J6);
  const Motion h6 = frameClassicalAcceleration(model, data, os.frame);
  const int r0 = os.type == TaskType::Orientation ? 3 : 0;
  os.J = os.J6.middleRows(r0, os.m);
  os.h = h6.segment(r0, os.m);

  os.MinvJt.noalias() = data.Minv * os.J.transpose();  // M⁻¹ Jᵀ
  os.LambdaInv.noalias() = os.J * os.MinvJt;           // J M⁻¹ Jᵀ (khatib (27))
  os.singularDirections = os.inverse.compute(os.J, os.LambdaInv, os.Lambda);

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
