// The constrained and underactuated operational-space laws of Mistry & Righetti 2011, "Operational
// Space Control of Constrained and Underactuated Systems" (RSS), in the paper's notation. With the
// constraint Jacobian J_c (core/constraint.hpp) and the orthogonal projection
//   P = I − J_c⁺ J_c,  M_c = P M + I − P,  C = −J_c⁺ J̇_c,           mistry (6-9)
// the projected operational-space dynamics of the task rows J are
//   Λ_c ẍ + μ_c + p_c = F,  Λ_c = (J M_c⁻¹ P Jᵀ)⁻¹,                    mistry (11)
//   μ_c = Λ_c (J M_c⁻¹ P (h − g) − (J̇ + J M_c⁻¹ C) q̇),  p_c = Λ_c J M_c⁻¹ P g,
// with the dynamically consistent inverse J^T# = Λ_c J M_c⁻¹ P (12) and N = I − Jᵀ J^T# (13).
// M_c⁻¹ P = (P M P)⁺ (37) needs no inverse of M_c (it is M⁻¹ − M⁻¹ J_cᵀ (J_c M⁻¹ J_cᵀ)⁺ J_c M⁻¹,
// a k×k pseudo-inverse), and M_c⁻¹ C q̇ = C q̇ − (P M P)⁺ M C q̇ since
// C q̇ lies in the range of I − P (from (9)). F = Λ_c ẍ_r + μ_c + p_c with ẍ_r of nakanishi (77-79)
// on the task rows (the paper's (29) for a regulation). Every law starts from the fully actuated
// torque τ_FA = Jᵀ F + N τ_0 (13), τ_0 = −K_q,d q̇ − α ∇g (zero in the paper's §IV), and maps it
// with one n×n matrix R evaluated at the coefficient rate, τ = R τ_FA:
//   FA    R = I                                                       (13)
//   FAR   R = P: τ_C = 0, no constraint force the motion does not need  (14)
//   UAN   R = I − N [(I − B) N]⁺, the minimum-norm null-space torque     (15-20)
//   UACF  R = [P B]⁺, only constraint forces resolve the underactuation (23-26)
//   UAPN  R = I − P N [(I − B) P N]⁺, only null-space motion            (28)
// B = diag(1 active, 0 passive) (2). With secondary rows configured (ConstrainedControl), the task
// torque is J₁ᵀ F₁ + N₁ J₂ᵀ F₂ and N is replaced by N_a of the augmented Jacobian [J₁; J₂]:
// FA is then mistry (21) and UAN mistry (22).
//
// Status: Singular when a task direction of Λ_c was faded (khatib §5, core/operational_space.hpp)
// or when the law cannot give the task the acceleration of τ_FA with the passive joints' torque
// removed, ‖J M_c⁻¹ P (B τ − τ_FA)‖ above 1e-6 of ‖J M_c⁻¹ P τ_FA‖ (e.g. UACF at the paper's
// Fig. 8 posture, where the constraint force cannot reach the passive joint): the pseudo-inverses
// are faded there (core/pseudo_inverse.hpp), so the torque stays bounded.
#pragma once

#include "core/controller.hpp"
#include "core/pseudo_inverse.hpp"

namespace cosmos {

/// The operational-space quantities of one set of task rows under the constraints (mistry (11-13)).
struct ConstrainedTaskSpace {
  ConstrainedTaskSpace(int nv, int rows, const OperationalSpaceOptions& options);
  int m;                 ///< task rows
  MatrixX J;             ///< m×nv
  TaskVector h;          ///< J̇ q̇
  MatrixX JMcInvP;       ///< J M_c⁻¹ P, m×nv
  MatrixX JP;            ///< J P, m×nv: the task on the motions the constraints allow
  TaskMatrix LambdaInv;  ///< J M_c⁻¹ P Jᵀ
  TaskMatrix Lambda;     ///< Λ_c
  TaskVector mu, p;      ///< μ_c, p_c
  MatrixX JtSharp;       ///< J^T# (12), m×nv
  MatrixX N;             ///< I − Jᵀ J^T# (13), nv×nv
  TaskMatrixInverse inverse;
  TaskVector work;
  int singular = 0;  ///< directions of Λ_c faded at the last evaluation
};

/// The shared part of the five laws: the coefficients above and the servo F, τ_FA, τ = R τ_FA.
class ConstrainedController : public Controller {
 public:
  ConstrainedController(const Model& model, const ControllerConfig& config);
  /// The constraints acting at t (PointConstraint from/until): an inactive one contributes no row
  /// to P, Λ_c, μ_c, p_c, and the task rows it holds are controlled again.
  bool activateConstraints(double t) override;
  /// P (6), the controller's model of the constraints, at the last coefficient update.
  const MatrixX& projector() const { return P_; }
  /// The primary task's Λ_c, μ_c, p_c, J^T#, N at the last coefficient update.
  const ConstrainedTaskSpace& taskSpace() const { return primary_; }
  /// τ_FA of the last servo tick (size nv).
  const VectorX& fullyActuatedTorque() const { return tauFA_; }
  /// ‖J M_c⁻¹ P (B τ − τ_FA)‖ at the last servo tick [m/s², rad/s²].
  double taskResidual() const { return residual_; }

 protected:
  void updateLawCoefficients() final;
  void control(const VectorX& q, const VectorX& v, const TaskReference& reference,
               VectorX& tau) final;
  /// The law's R, into R_, from P_, N_ (N or N_a), notB_ = I − B.
  virtual void computeResolution() = 0;

  MatrixX P_;                               ///< P (6)
  MatrixX N_;                               ///< N (13), or N_a with a secondary task (21)
  MatrixX notB_;                            ///< I − B (2)
  MatrixX R_;                               ///< τ = R τ_FA
  MatrixX scratchA_, scratchB_, scratchC_;  ///< nv×nv
  PseudoInverse pinvN_;  ///< nv×nv pseudo-inverses of the laws, faded near a loss of rank

 private:
  std::vector<int> rows_, secondaryRows_, augmentedRows_;  ///< rows of os_ in each task
  std::array<bool, 6> held_{};  ///< rows of os_ an active constraint holds (holdsTaskRow)
  ConstraintSet constraints_;
  ConstrainedTaskSpace primary_, secondary_, augmented_;
  PseudoInverse pinvC_;  ///< J_c⁺
  PseudoInverse pinvA_;  ///< A⁺, A = J_c M⁻¹ J_cᵀ, for M_c⁻¹ P = (P M P)⁺ (37)
  MatrixX JcPinv_, MinvJct_, MinvJctApinv_, A_, Apinv_, McInvP_;
  VectorX Cqd_, McInvCqd_, MCqd_, nleMinusG_;
  VectorX tauFA_, tauB_;
  TaskVector xrAll_, xr1_, f1_, xr2_, f2_, accel_;
  double residual_ = 0.0;
};

/// FA: the fully actuated constrained law τ = Jᵀ F + N τ_0 (mistry (13)).
class FullyActuated : public ConstrainedController {
 public:
  using ConstrainedController::ConstrainedController;
  std::string name() const override { return "fa"; }

 protected:
  void computeResolution() override;
};

/// FAR: the reduced torque τ = P Jᵀ F + P N τ_0 (mistry (14), τ_C = 0): the motion of FA with
/// the smallest torque, ‖P τ‖ ≤ ‖τ‖.
class FullyActuatedReduced : public ConstrainedController {
 public:
  using ConstrainedController::ConstrainedController;
  std::string name() const override { return "far"; }

 protected:
  void computeResolution() override;
};

/// UAN: τ = (I − N [(I − B) N]⁺) τ_FA (mistry (15-20)), the null-space torque of minimum norm
/// that zeroes the passive joints' torque; with a secondary task, mistry (22).
class UnderactuatedNullSpace : public ConstrainedController {
 public:
  using ConstrainedController::ConstrainedController;
  std::string name() const override { return "uan"; }

 protected:
  void computeResolution() override;
};

/// UACF: τ = [P B]⁺ τ_FA (mistry (23-26)): only constraint forces, (I − P) τ_C, resolve the
/// underactuation, so the joint motion is that of FA.
class UnderactuatedConstraintForce : public ConstrainedController {
 public:
  using ConstrainedController::ConstrainedController;
  std::string name() const override { return "uacf"; }

 protected:
  void computeResolution() override;
};

/// UAPN: τ = (I − P N [(I − B) P N]⁺) τ_FA (mistry (28), the motion-only counterpart of (27)):
/// only null-space motion resolves the underactuation.
class UnderactuatedNullMotion : public ConstrainedController {
 public:
  using ConstrainedController::ConstrainedController;
  std::string name() const override { return "uapn"; }

 protected:
  void computeResolution() override;
};

}  // namespace cosmos
