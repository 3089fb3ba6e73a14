// The coefficients and the servo shared by the laws of Mistry & Righetti 2011 (see
// core/mistry_controllers.hpp): P, M_c⁻¹ P, C q̇, Λ_c, μ_c, p_c, J^T#, N (mistry (6-13, 37)) at the
// coefficient rate; F, τ_FA (13) and τ = R τ_FA at the servo.
#include <stdexcept>
#include <string>

#include "core/mistry_controllers.hpp"

namespace cosmos {

namespace {
// Rows of an os_ of `available` rows selected by `axes`.
std::vector<int> selectRows(const std::array<bool, 6>& axes, int available) {
  std::vector<int> rows;
  for (int r = 0; r < available; ++r) {
    if (axes[r]) rows.push_back(r);
  }
  return rows;
}

std::vector<int> concatenate(std::vector<int> a, const std::vector<int>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Λ_c, μ_c, p_c, J^T#, N of the task rows `rows` of os (mistry (11-13)). A row an active
// constraint holds (`held`) is a zero row of J: no joint moves it, so Λ_c, μ_c, p_c, J^T# are zero
// there and the task leaves it to the constraint; it is not counted as singular.
void evaluateTask(const std::vector<int>& rows, const std::array<bool, 6>& held,
                  const OperationalSpace& os, const Data& data, const MatrixX& P,
                  const MatrixX& McInvP, const VectorX& McInvCqd, const VectorX& nleMinusG,
                  ConstrainedTaskSpace& t) {
  int heldRows = 0;
  for (int i = 0; i < t.m; ++i) {
    if (held[rows[i]]) {
      t.J.row(i).setZero();
      t.h[i] = 0.0;
      ++heldRows;
    } else {
      t.J.row(i) = os.J.row(rows[i]);
      t.h[i] = os.h[rows[i]];
    }
  }
  t.JMcInvP.noalias() = t.J * McInvP;
  t.LambdaInv.noalias() = t.JMcInvP * t.J.transpose();
  // Λ_c, its singular directions those of J on the motions the constraints allow (J P).
  t.JP.noalias() = t.J * P;
  t.singular = t.inverse.compute(t.JP, t.LambdaInv, t.Lambda) - heldRows;
  t.JtSharp.noalias() = t.Lambda * t.JMcInvP;  // J^T# (12)
  t.N.setIdentity();
  t.N.noalias() -= t.J.transpose() * t.JtSharp;  // N = I − Jᵀ J^T# (13)
  // p_c = Λ_c J M_c⁻¹ P g, μ_c = Λ_c (J M_c⁻¹ P (h − g) − J̇ q̇ − J M_c⁻¹ C q̇) (11).
  t.work.noalias() = t.JMcInvP * data.g;
  t.p.noalias() = t.Lambda * t.work;
  t.work.noalias() = t.JMcInvP * nleMinusG;
  t.work -= t.h;
  t.work.noalias() -= t.J * McInvCqd;
  t.mu.noalias() = t.Lambda * t.work;
}
}  // namespace

ConstrainedTaskSpace::ConstrainedTaskSpace(int nv, int rows, const OperationalSpaceOptions& options)
    : m(rows),
      J(MatrixX::Zero(rows, nv)),
      h(TaskVector::Zero(rows)),
      JMcInvP(MatrixX::Zero(rows, nv)),
      JP(MatrixX::Zero(rows, nv)),
      LambdaInv(TaskMatrix::Zero(rows, rows)),
      Lambda(TaskMatrix::Zero(rows, rows)),
      mu(TaskVector::Zero(rows)),
      p(TaskVector::Zero(rows)),
      JtSharp(MatrixX::Zero(rows, nv)),
      N(MatrixX::Identity(nv, nv)),
      inverse(rows, options),
      work(TaskVector::Zero(rows)) {}

ConstrainedController::ConstrainedController(const Model& model, const ControllerConfig& config)
    : Controller(model, config),
      P_(MatrixX::Identity(model.nv, model.nv)),
      N_(MatrixX::Identity(model.nv, model.nv)),
      notB_(MatrixX::Zero(model.nv, model.nv)),
      R_(MatrixX::Identity(model.nv, model.nv)),
      scratchA_(MatrixX::Zero(model.nv, model.nv)),
      scratchB_(MatrixX::Zero(model.nv, model.nv)),
      scratchC_(MatrixX::Zero(model.nv, model.nv)),
      pinvN_(model.nv, 1e-8, 1e-6),
      rows_(selectRows(config.constrained.taskAxes, os_.m)),
      secondaryRows_(selectRows(config.constrained.secondaryAxes, os_.m)),
      augmentedRows_(concatenate(rows_, secondaryRows_)),
      constraints_(model, config.constrained.constraints),
      primary_(model.nv, static_cast<int>(rows_.size()), config.singular),
      secondary_(model.nv, static_cast<int>(secondaryRows_.size()), config.singular),
      augmented_(model.nv, static_cast<int>(augmentedRows_.size()), config.singular),
      pinvC_(constraints_.rows()),
      pinvA_(constraints_.rows()),
      JcPinv_(MatrixX::Zero(model.nv, constraints_.rows())),
      MinvJct_(MatrixX::Zero(model.nv, constraints_.rows())),
      MinvJctApinv_(MatrixX::Zero(model.nv, constraints_.rows())),
      A_(MatrixX::Zero(constraints_.rows(), constraints_.rows())),
      Apinv_(MatrixX::Zero(constraints_.rows(), constraints_.rows())),
      McInvP_(MatrixX::Zero(model.nv, model.nv)),
      Cqd_(VectorX::Zero(model.nv)),
      McInvCqd_(VectorX::Zero(model.nv)),
      MCqd_(VectorX::Zero(model.nv)),
      nleMinusG_(VectorX::Zero(model.nv)),
      tauFA_(VectorX::Zero(model.nv)),
      tauB_(VectorX::Zero(model.nv)),
      xrAll_(TaskVector::Zero(os_.m)),
      xr1_(TaskVector::Zero(primary_.m)),
      f1_(TaskVector::Zero(primary_.m)),
      xr2_(TaskVector::Zero(secondary_.m)),
      f2_(TaskVector::Zero(secondary_.m)),
      accel_(TaskVector::Zero(primary_.m)) {
  if (rows_.empty()) throw std::invalid_argument("constrained controller: no task row selected");
  if (augmentedRows_.size() > 6) {
    throw std::invalid_argument("constrained controller: the two tasks have more than 6 rows");
  }
  for (int j : config.constrained.passiveJoints) {
    if (j < 0 || j >= model.nv) {
      throw std::invalid_argument("constrained controller: passive joint index " +
                                  std::to_string(j) + " is not a joint (0.." +
                                  std::to_string(model.nv - 1) + ")");
    }
    notB_(j, j) = 1.0;
  }
}

bool ConstrainedController::activateConstraints(double t) { return constraints_.select(t); }

void ConstrainedController::updateLawCoefficients() {
  constraints_.compute(model_, data_);  // data_ holds the coefficient pass (q̈ = 0)
  held_.fill(false);
  for (std::size_t c = 0; c < constraints_.constraints().size(); ++c) {
    if (!constraints_.active(c)) continue;
    for (int r = 0; r < os_.m; ++r) {
      held_[r] =
          held_[r] || holdsTaskRow(constraints_.constraints()[c], config_.frame, config_.task, r);
    }
  }
  if (constraints_.activeRows() > 0) {
    pinvC_.compute(constraints_.Jc, JcPinv_);
    P_.setIdentity();
    P_.noalias() -= JcPinv_ * constraints_.Jc;        // P = I − J_c⁺ J_c (6)
    Cqd_.noalias() = -JcPinv_ * constraints_.JcDotV;  // C q̇ = −J_c⁺ J̇_c q̇ (8)
    // M_c⁻¹ P = (P M P)⁺ (37) = M⁻¹ − M⁻¹ J_cᵀ A⁺ J_c M⁻¹, A = J_c M⁻¹ J_cᵀ: that X is symmetric,
    // X J_cᵀ = 0 (A A⁺ J_c = J_c) and X M u = u for J_c u = 0, so X (P M P) = P = (P M P) X with
    // the range of P. A k×k pseudo-inverse instead of an n×n one.
    MinvJct_.noalias() = data_.Minv * constraints_.Jc.transpose();
    A_.noalias() = constraints_.Jc * MinvJct_;
    pinvA_.computeSymmetric(A_, Apinv_);
    MinvJctApinv_.noalias() = MinvJct_ * Apinv_;
    McInvP_ = data_.Minv;
    McInvP_.noalias() -= MinvJctApinv_ * MinvJct_.transpose();
    // M_c⁻¹ C q̇ = C q̇ − (P M P)⁺ M C q̇: C q̇ = (I − P) C q̇, and M_c x = C q̇ splits by P (9).
    MCqd_.noalias() = data_.M * Cqd_;
    McInvCqd_ = Cqd_;
    McInvCqd_.noalias() -= McInvP_ * MCqd_;
  } else {
    // No constraint (or none active): P = I, M_c = M, C = 0.
    P_.setIdentity();
    McInvP_ = data_.Minv;
    McInvCqd_.setZero();
  }
  nleMinusG_ = data_.nle - data_.g;
  evaluateTask(rows_, held_, os_, data_, P_, McInvP_, McInvCqd_, nleMinusG_, primary_);
  N_ = primary_.N;
  if (!secondaryRows_.empty()) {
    evaluateTask(secondaryRows_, held_, os_, data_, P_, McInvP_, McInvCqd_, nleMinusG_, secondary_);
    evaluateTask(augmentedRows_, held_, os_, data_, P_, McInvP_, McInvCqd_, nleMinusG_, augmented_);
    N_ = augmented_.N;  // N_a (21)
  }
  computeResolution();
}

void ConstrainedController::control(const VectorX& q, const VectorX& v,
                                    const TaskReference& reference, VectorX& tau) {
  // ẍ_r on the task rows (nakanishi (77-79)); F = Λ_c ẍ_r + μ_c + p_c (11).
  referenceAcceleration(reference, x_, config_.gains, config_.task, xrAll_);
  for (int i = 0; i < primary_.m; ++i) xr1_[i] = xrAll_[rows_[i]];
  f1_.noalias() = primary_.Lambda * xr1_;
  f1_ += primary_.mu + primary_.p;
  tauFA_.noalias() = primary_.J.transpose() * f1_;
  if (!secondaryRows_.empty()) {
    // + N₁ J₂ᵀ F₂ (21).
    for (int i = 0; i < secondary_.m; ++i) xr2_[i] = xrAll_[secondaryRows_[i]];
    f2_.noalias() = secondary_.Lambda * xr2_;
    f2_ += secondary_.mu + secondary_.p;
    work_.noalias() = secondary_.J.transpose() * f2_;
    tauFA_.noalias() += primary_.N * work_;
  }
  computeNullCommand(q, v, true);
  tauFA_.noalias() += N_ * nullCommand_;  // τ_FA = Jᵀ F + N τ_0 (13)
  tau.noalias() = R_ * tauFA_;
  // Does B τ give the task the acceleration of τ_FA? J M_c⁻¹ P (B τ − τ_FA), (15-17).
  tauB_ = tau;
  tauB_.noalias() -= notB_ * tau;
  tauB_ -= tauFA_;
  accel_.noalias() = primary_.JMcInvP * tauB_;
  residual_ = accel_.norm();
  accel_.noalias() = primary_.JMcInvP * tauFA_;
  const bool lawSingular = residual_ > 1e-6 * accel_.norm() + 1e-12;
  // The status computeTorque reports counts os_.singularDirections: the constrained task's.
  os_.singularDirections = primary_.singular + (lawSingular ? 1 : 0);
}

}  // namespace cosmos
