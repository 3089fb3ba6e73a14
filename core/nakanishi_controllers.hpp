// The eight operational-space controllers compared by Nakanishi et al. 2008, "Operational Space
// Control: A Theoretical and Empirical Comparison" (IJRR 27(6), §3), in the paper's notation:
//   velocity level      1 VelIntegration (10-14), 2 VelNoIntegration (23);
//   acceleration level  3 AccHsu (26-36), 4 AccSimplifiedM (38-42), 5 AccSimplified (43-48);
//   force level         6 Gauss (53-57), 7 DynDecoupling (58-62), 8 DynDecouplingM (63-68).
// The task reference is ẋ_r of nakanishi (74-76) for the velocity laws (gains K_p, K_o) and ẍ_r of
// nakanishi (77-79) for the others (K_p, K_d, K_o, K_a), over the rows of the task (Position: 3,
// Pose: 6). The null-space cost is g(q) = ½ (q − q_rest)ᵀ K_w (q − q_rest), nakanishi (9),
// ∇g = K_w (q − q_rest).
//
// J, J̇ q̇, J† = Jᵀ (J Jᵀ)⁻¹, I − J† J, Λ, μ, p, J̄, N = I − J̄ J, M, C q̇ + g are the coefficients of
// Controller::updateCoefficients(). The joint-space laws 1-5 evaluate M q̈_r + C + g with one RNEA
// at the servo state, O(n) as the paper stresses (§3.3.1); the force laws 6-8 use M, Λ, μ, p, J̄ and
// C q̇ + g explicitly. The numerical derivatives and integrals of laws 1-2 step with Δt =
// ControllerConfig::servoPeriod, so computeTorque() must run once per Δt; law 3 differences J†
// between coefficient updates over the servo ticks that separate them, so it works at any
// coefficient rate.
#pragma once

#include "core/controller.hpp"

namespace cosmos {

/// 1. Velocity-based control with joint velocity integration (nakanishi §3.1.1):
///   ẋ_r = ẋ_d + K_p (x_d − x)                                           (10, 74-76)
///   q̇_r = J† ẋ_r − α (I − J† J) ∇g                                      (11)
///   q̈_r = (q̇_r(t) − q̇_r(t − Δt)) / Δt,   q_r = q_r(t − Δt) ⊕ q̇_r(t) Δt    (12, 13)
///   τ = M(q_r) q̈_r + C(q_r, q̇_r) + g(q_r) + K_q,d (q̇_r − q̇) + K_q,p (q_r − q)   (14)
/// The computed torque at the reference state is one RNEA. reset() restarts q_r at the measured q
/// and q̇_r(t − Δt) at the measured q̇.
class VelIntegration : public Controller {
 public:
  VelIntegration(const Model& model, const ControllerConfig& config);
  std::string name() const override { return "vel_integration"; }
  bool usesPseudoInverse() const override { return true; }
  void reset(const VectorX& q, const VectorX& v) override;
  /// q_r of nakanishi (13) after the last servo tick (size nq).
  const VectorX& referencePosition() const { return qr_; }

 protected:
  void control(const VectorX& q, const VectorX& v, const TaskReference& reference,
               VectorX& tau) override;

 private:
  VectorX qr_;            ///< q_r (13), size nq [rad, m]
  VectorX qdr_;           ///< q̇_r (11), size nv
  VectorX qdrPrev_;       ///< q̇_r(t − Δt) (12)
  VectorX qddr_;          ///< q̈_r (12)
  VectorX step_;          ///< q̇_r Δt, the increment of (13)
  bool started_ = false;  ///< false until reset() or the first tick set q_r and q̇_r(t − Δt)
};

/// 2. Velocity-based control without joint velocity integration (nakanishi §3.1.2):
///   q̇_r from (10-11), q̈_r by the numerical derivative (12),
///   τ = M(q) q̈_r + C(q, q̇) + g(q) + K_q,d (q̇_r − q̇)                     (23)
class VelNoIntegration : public Controller {
 public:
  VelNoIntegration(const Model& model, const ControllerConfig& config);
  std::string name() const override { return "vel_no_integration"; }
  bool usesPseudoInverse() const override { return true; }
  void reset(const VectorX& q, const VectorX& v) override;

 protected:
  void control(const VectorX& q, const VectorX& v, const TaskReference& reference,
               VectorX& tau) override;

 private:
  VectorX qdr_;      ///< q̇_r (11), size nv
  VectorX qdrPrev_;  ///< q̇_r(t − Δt) (12)
  VectorX qddr_;     ///< q̈_r (12)
  bool started_ = false;
};

/// 3. Acceleration-based control of Hsu et al. 1989 (nakanishi §3.2.1):
///   τ = M (J† (ẍ_r − J̇ q̇) + φ_N) + C + g                                  (27, 32-34)
///   φ_N = (I − J† J) ξ₂,                                                    (31)
///   ξ₂ = J̇† J (q̇ − ξ₁) + ξ̇₁ − K_N (I − J† J)(q̇ − ξ₁),  ξ₁ = h = −α ∇g      (35-36)
/// which is (28) with e_N of (29) rearranged by the paper (31) using J̇ J† = −J J̇†; in this
/// form J φ_N = 0 holds exactly whatever the estimate of J̇†, so the task error dynamics are (30)
/// ë + K_d ė + K_p e = 0. J̇† is the backward difference of J† over Δt (the paper differentiates
/// numerically too, §6.2); ξ̇₁ = −α K_w q̇ exactly. K_N = diag(ControllerConfig::Kqd) [1/s].
class AccHsu : public Controller {
 public:
  AccHsu(const Model& model, const ControllerConfig& config);
  std::string name() const override { return "acc_hsu"; }
  bool usesPseudoInverse() const override { return true; }
  void reset(const VectorX& q, const VectorX& v) override;

 protected:
  void control(const VectorX& q, const VectorX& v, const TaskReference& reference,
               VectorX& tau) override;

 private:
  MatrixX JpinvPrev_;  ///< J† at the previous coefficient update, nv×m
  MatrixX JpinvDot_;  ///< J̇† ≈ ΔJ† / (time between the last two coefficient updates), nv×m
  long lastUpdate_ = -1;      ///< coefficientUpdates() when J† was last differenced
  int ticksSinceUpdate_ = 0;  ///< servo ticks since then
  VectorX xi1dot_;            ///< ξ̇₁ = −α K_w q̇
  VectorX xi2_;               ///< ξ₂ (36)
  VectorX qddr_;              ///< q̈_r (33)
  TaskVector Jv_;             ///< J (q̇ − ξ₁)
  bool started_ = false;
};

/// 4. Simplified acceleration-based control with the null space premultiplied by M (nakanishi
/// §3.2.2):
///   q̈_r = J† (ẍ_r − J̇ q̇) + (I − J† J) ξ₂,   ξ₂ = −K_q,d q̇ − α ∇g        (39, 40)
///   τ = M q̈_r + C + g                                                        (38, 42)
/// Task error dynamics ë + K_d ė + K_p e = 0 (41). K_q,d here is an acceleration gain [1/s].
class AccSimplifiedM : public Controller {
 public:
  AccSimplifiedM(const Model& model, const ControllerConfig& config);
  std::string name() const override { return "acc_simplified_m"; }
  bool usesPseudoInverse() const override { return true; }

 protected:
  void control(const VectorX& q, const VectorX& v, const TaskReference& reference,
               VectorX& tau) override;

 private:
  VectorX qddr_;  ///< q̈_r (39)
};

/// 5. Simplified acceleration-based control without M in the null space (nakanishi §3.2.3), the
/// paper's best performer:
///   q̈_r = J† (ẍ_r − J̇ q̇),   ξ₂ = −K_q,d q̇ − α ∇g                            (45, 46)
///   τ = M q̈_r + C + g + (I − J† J) ξ₂                                        (43, 44)
/// The null-space torque leaks into the task: ẍ − ẍ_r = J M⁻¹ (I − J† J) ξ₂ (47-48).
class AccSimplified : public Controller {
 public:
  AccSimplified(const Model& model, const ControllerConfig& config);
  std::string name() const override { return "acc_simplified"; }
  bool usesPseudoInverse() const override { return true; }

 protected:
  void control(const VectorX& q, const VectorX& v, const TaskReference& reference,
               VectorX& tau) override;

 private:
  VectorX qddr_;  ///< q̈_r (45)
};

/// 6. The Gauss controller, Khatib's operational-space law (nakanishi §3.3.1):
///   F = M̄ ẍ_r + C̄ + ḡ = Λ ẍ_r + μ + p                                     (49-54)
///   τ = Jᵀ F + (I − Jᵀ J̄ᵀ) τ_null,   τ_null = −K_q,d q̇ − α ∇g               (55-56)
/// Task error dynamics ë + K_d ė + K_p e = 0 (57); τ_null produces no task acceleration.
class Gauss : public Controller {
 public:
  Gauss(const Model& model, const ControllerConfig& config);
  std::string name() const override { return "gauss"; }

 protected:
  void control(const VectorX& q, const VectorX& v, const TaskReference& reference,
               VectorX& tau) override;
};

/// 7. Dynamical decoupling, variation 1: C + g compensated in joint space, no M in the null space
/// (nakanishi §3.3.2):
///   F = Λ (ẍ_r − J̇ q̇),   τ_null = −K_q,d q̇ − α ∇g                           (59, 60)
///   τ = C + g + Jᵀ F + (I − Jᵀ J̄ᵀ) τ_null                                    (58)
/// Task error dynamics (61); null space (I − Jᵀ J̄ᵀ)(M q̈ + K_q,d q̇ + α K_w (q − q_rest)) = 0 (62).
class DynDecoupling : public Controller {
 public:
  DynDecoupling(const Model& model, const ControllerConfig& config);
  std::string name() const override { return "dyn_decoupling"; }

 protected:
  void control(const VectorX& q, const VectorX& v, const TaskReference& reference,
               VectorX& tau) override;
};

/// 8. Dynamical decoupling, variation 2: the null-space command premultiplied by M (nakanishi
/// §3.3.3):
///   F = Λ (ẍ_r − J̇ q̇),   q̈₀ = −K_q,d q̇ − α ∇g                             (65, 66)
///   τ = C + g + Jᵀ F + (I − Jᵀ J̄ᵀ) M q̈₀ = C + g + Jᵀ F + M (I − J̄ J) q̈₀       (63, 64)
/// Task error dynamics (67); null space (I − J̄ J)(q̈ + K_q,d q̇ + α K_w (q − q_rest)) = 0 (68).
/// K_q,d here is an acceleration gain [1/s].
class DynDecouplingM : public Controller {
 public:
  DynDecouplingM(const Model& model, const ControllerConfig& config);
  std::string name() const override { return "dyn_decoupling_m"; }

 protected:
  void control(const VectorX& q, const VectorX& v, const TaskReference& reference,
               VectorX& tau) override;
};

}  // namespace cosmos
