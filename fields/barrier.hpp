// The FIRAS barrier of Khatib 1986 (quoted in khatib §6, DESIGN.md "Fields") as a function of one
// distance ρ, with a cap near contact:
//
//   U(ρ) = ½ η (1/ρ − 1/ρ0)²                       ρ_min ≤ ρ ≤ ρ0
//   U(ρ) = U(ρ_min) + F_max (ρ_min − ρ)             ρ < ρ_min (penetration ρ ≤ 0 included)
//   U(ρ) = 0                                        ρ > ρ0
//
//   f(ρ) = −dU/dρ = η (1/ρ − 1/ρ0) / ρ²  on [ρ_min, ρ0],  F_max below ρ_min,  0 beyond ρ0,
//
// where ρ_min is the distance at which the barrier force reaches F_max: η (1/ρ_min − 1/ρ0) / ρ_min²
// = F_max. The force is continuous (C¹ potential) and never exceeds F_max, and f = −dU/dρ holds
// everywhere, so every field built on it stays a gradient field. ρ_min is the root s = 1/ρ_min >
// 1/ρ0 of the cubic η s² (s − 1/ρ0) = F_max, found once by Newton's method when the barrier is
// made.
//
// The same barrier serves obstacles (ρ [m], f [N]), joint limits (ρ [rad] or [m], f [N·m] or [N])
// and, under the decoupled mapping, operational accelerations (f [m/s²]).
//
// Stiffness-limited form (evaluate(ρ, k_max), the sampled loop's bound of fields.hpp): the slope
// k(ρ) = −df/dρ = η s³ (3 s − 2/ρ0), s = 1/ρ, grows without bound towards contact. Below ρ_k, where
// k(ρ_k) = k_max (ρ_k = ρ0 when k(ρ0) = η/ρ0⁴ is already above k_max), the force goes on as the
// spring of slope k_max, still capped at F_max:
//
//   f(ρ) = min(F_max, f(ρ_k) + k_max (ρ_k − ρ)),   U(ρ) = U(ρ_k) + ∫_ρ^ρ_k f,   ρ < ρ_k,
//
// so f = −dU/dρ and 0 ≤ f ≤ F_max hold as before. ρ_k is the root of the increasing, convex
// η s³ (3 s − 2/ρ0) = k_max (Newton's method from above, a few steps).
#pragma once

namespace cosmos {

/// U(ρ) and f(ρ) = −dU/dρ at one distance.
struct BarrierValue {
  double potential = 0.0;  ///< U [J] (η's units × length⁻²)
  double force = 0.0;      ///< f = −dU/dρ ≥ 0, pushing ρ up [N], [N·m] or [m/s²]
  bool active = false;     ///< ρ < ρ0
  bool saturated = false;  ///< f = F_max (ρ < ρ_min, or deeper when the slope is limited)
  bool limited = false;    ///< evaluate(ρ, k_max) only: ρ < ρ_k, the slope is held at k_max
};

/// One FIRAS barrier: parameters fixed at construction, ρ_min derived from them.
class Barrier {
 public:
  /// η ≥ 0 (gain; [N·m³] for an obstacle force in newtons), ρ0 > 0 (influence distance), F_max > 0
  /// (cap on f), all finite. η = 0 makes a barrier that is zero everywhere. Throws LoadError naming
  /// `element` otherwise.
  Barrier(double eta, double rho0, double forceMax, const char* element = "barrier");

  double eta() const { return eta_; }
  double rho0() const { return rho0_; }
  double forceMax() const { return forceMax_; }
  /// Distance below which the force is capped (0 when η = 0).
  double rhoMin() const { return rhoMin_; }

  /// U and f at ρ (any finite value; ρ ≤ 0 is penetration). Allocates nothing.
  BarrierValue evaluate(double rho) const;
  /// The same with the slope −df/dρ limited to stiffnessMax > 0 (+∞: evaluate(ρ)); see the file
  /// comment. Allocates nothing.
  BarrierValue evaluate(double rho, double stiffnessMax) const;
  /// ρ_k: the distance below which the slope would exceed stiffnessMax > 0 (ρ0 at most).
  double stiffnessLimit(double stiffnessMax) const;

 private:
  double eta_, rho0_, forceMax_;
  double rhoMin_ = 0.0;
  double potentialAtRhoMin_ = 0.0;  ///< U(ρ_min)
};

}  // namespace cosmos
