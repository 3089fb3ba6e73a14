// Seeded model errors for a controller's model, kept physically consistent.
//
// Every moving body's mass m, centre of mass c and rotational inertia about the centre of mass I_c
// are scaled by independent factors drawn uniformly from [1 − s, 1 + s]. A rigid body's parameters
// are physically consistent (nakanishi (80-89), Appendix B: positive mass, I_c positive
// definite, the first moment h = m c and the origin inertia Ī = I_c + m (cᵀc E − c cᵀ) related by
// the parallel-axis theorem) and, beyond Appendix B, satisfy the triangle inequality of the
// principal moments J_a ≤ J_b + J_c, which holds exactly when the second moment of the mass
// distribution about the centre of mass, Σ = ∫ r rᵀ dm = ½ tr(I_c) E − I_c, is positive
// semi-definite (Wensing, Kim & Slotine, "Linear Matrix Inequalities for Physically Consistent
// Inertial Parameter Identification", IEEE RA-L 3(1), 2018). The perturbation is built so that both
// survive:
//
// - m' = f_m m with f_m ∈ [1 − s, 1 + s] and s < 1, so m' > 0 wherever m > 0;
// - c' = diag(f_cx, f_cy, f_cz) c, componentwise in the body frame (the centre of mass moves, but
//   the parallel-axis relation is rebuilt from (m', c', I_c') by Inertia::fromMassComInertia);
// - I_c: the principal second moments σ_k of Σ = V diag(σ) Vᵀ are scaled by f_σk, Σ' = V diag(f_σ
// σ)
//   Vᵀ, and I_c' = tr(Σ') E − Σ'. Σ' stays positive semi-definite, so I_c' is positive
//   semi-definite and keeps the triangle inequality; the principal axes are kept and each principal
//   moment J_a = σ_b + σ_c is scaled by a weighted mean of two factors, itself in [1 − s, 1 + s].
//   When the input already violates the triangle inequality (Σ indefinite), I_c' = f_σx I_c: one
//   factor keeps it positive semi-definite without claiming more.
//
// Bodies with m = 0 (the published PUMA 560 link 1) have no centre of mass: their origin inertia Ī
// is perturbed as I_c is above and h is kept (zero). A joint's reflected rotor inertia (armature)
// > 0 is scaled by one more factor, drawn after all bodies. Kinematics, limits and gravity are
// copied unchanged. Factors come from the raw std::mt19937 output (1 − s + 2 s (k + ½) / 2³²), not
// from a std distribution, so a seed gives the same model with every standard library.
#pragma once

#include <random>

#include "core/model.hpp"

namespace cosmos {

/// How much the controller's model differs from the plant's.
struct ModelErrorSpec {
  double scale = 0.0;  ///< s ∈ [0, 1): every factor is drawn uniformly from [1 − s, 1 + s]
};

/// A copy of `model` whose moving-body inertias (inertia[i], i ≥ 1) are scaled as described above,
/// seven draws per body in body order (f_m, f_c ×3, f_σ ×3), then one per joint with armature > 0.
/// s = 0 returns an exact copy and draws nothing. Throws std::invalid_argument unless 0 ≤ s < 1.
Model perturbModel(const Model& model, const ModelErrorSpec& spec, std::mt19937& rng);

}  // namespace cosmos
