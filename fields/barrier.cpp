// The capped FIRAS barrier (Khatib 1986, khatib §6): ρ_min by Newton's method on the cubic
// η s² (s − s0) = F_max, s = 1/ρ_min, s0 = 1/ρ0; its stiffness-limited form, ρ_k by Newton's
// method on the quartic η s³ (3 s − 2 s0) = k_max.
#include "fields/barrier.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace cosmos {

Barrier::Barrier(double eta, double rho0, double forceMax, const char* element)
    : eta_(eta), rho0_(rho0), forceMax_(forceMax) {
  if (!std::isfinite(eta) || eta < 0.0)
    throw LoadError({}, 0, element, "eta must be finite and ≥ 0 (got " + std::to_string(eta) + ")");
  if (!std::isfinite(rho0) || rho0 <= 0.0)
    throw LoadError({}, 0, element,
                    "rho0 must be finite and > 0 (got " + std::to_string(rho0) + ")");
  if (!std::isfinite(forceMax) || forceMax <= 0.0)
    throw LoadError({}, 0, element,
                    "the force cap must be finite and > 0 (got " + std::to_string(forceMax) + ")",
                    "a cap keeps the torques bounded at contact and in penetration");
  if (eta == 0.0) return;
  // In w = s − s0 > 0 (which keeps its digits when ρ_min is close to ρ0), g(w) = η (s0 + w)² w − F
  // is increasing and convex, and g(∛(F/η)) ≥ η (F/η) − F = 0, so Newton's method started there
  // decreases monotonically to the root.
  const double s0 = 1.0 / rho0;
  double w = std::cbrt(forceMax / eta);
  for (int k = 0; k < 100; ++k) {
    const double s = s0 + w;
    const double g = eta * s * s * w - forceMax;
    const double dg = eta * s * (s + 2.0 * w);
    const double step = g / dg;
    w -= step;
    if (!(std::abs(step) > 1e-15 * w)) break;
  }
  rhoMin_ = 1.0 / (s0 + w);
  potentialAtRhoMin_ = 0.5 * eta * w * w;
}

BarrierValue Barrier::evaluate(double rho) const {
  BarrierValue b;
  if (!(rho < rho0_) || eta_ == 0.0) return b;
  b.active = true;
  if (rho < rhoMin_) {
    b.saturated = true;
    b.force = forceMax_;
    b.potential = potentialAtRhoMin_ + forceMax_ * (rhoMin_ - rho);
    return b;
  }
  const double inv = 1.0 / rho;
  const double w = inv - 1.0 / rho0_;
  b.potential = 0.5 * eta_ * w * w;
  b.force = eta_ * w * inv * inv;
  return b;
}

double Barrier::stiffnessLimit(double stiffnessMax) const {
  // k(s) = η s³ (3 s − 2 s0) is increasing and convex for s ≥ s0, k(s0) = η s0⁴, and at
  // s = ∜(k_max/η) ≥ s0 it is ≥ η s⁴ = k_max: Newton's method started there decreases
  // monotonically to the root.
  const double s0 = 1.0 / rho0_;
  double s = std::sqrt(std::sqrt(stiffnessMax / eta_));
  if (!(s > s0)) return rho0_;
  for (int k = 0; k < 100; ++k) {
    const double g = eta_ * s * s * s * (3.0 * s - 2.0 * s0) - stiffnessMax;
    const double dg = 6.0 * eta_ * s * s * (2.0 * s - s0);
    const double step = g / dg;
    s -= step;
    if (!(std::abs(step) > 1e-15 * s)) break;
  }
  return 1.0 / s;
}

BarrierValue Barrier::evaluate(double rho, double stiffnessMax) const {
  BarrierValue b = evaluate(rho);
  if (!b.active || !std::isfinite(stiffnessMax)) return b;
  // The slope η s³ (3 s − 2 s0) grows as ρ shrinks, so ρ ≥ ρ_k exactly when the slope at ρ is
  // within the bound: most active pairs need no ρ_k (rounding at ρ = ρ_k aside, where both sides
  // agree). Past the cap the slope is 0, and ρ_k decides.
  if (!b.saturated) {
    const double s = 1.0 / rho, s0 = 1.0 / rho0_;
    if (eta_ * s * s * s * (3.0 * s - 2.0 * s0) <= stiffnessMax) return b;
  }
  const double rhoK = stiffnessLimit(stiffnessMax);
  if (!(rho < rhoK) || !(rhoK > rhoMin_)) return b;
  // The spring f(ρ_k) + k_max (ρ_k − ρ) below ρ_k, reaching F_max at depth `toCap` below ρ_k.
  const BarrierValue k = evaluate(rhoK);  // f, U at ρ_k (0 at ρ_k = ρ0)
  const double depth = rhoK - rho;
  const double toCap = (forceMax_ - k.force) / stiffnessMax;
  const double spring = std::min(depth, toCap);
  b.limited = true;
  b.saturated = depth > toCap;
  b.force = b.saturated ? forceMax_ : k.force + stiffnessMax * spring;
  b.potential =
      k.potential + (k.force + 0.5 * stiffnessMax * spring) * spring + forceMax_ * (depth - spring);
  return b;
}

}  // namespace cosmos
