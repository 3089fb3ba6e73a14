// The law yields to the barriers: a capped barrier (fields/barrier.hpp) is a constant force F_max
// below ρ_min, not a wall, so a law that pushes a link point toward an obstacle harder than F_max
// drives it in (clutter routes 1 cm from posts, the barrier compressed to a few millimetres by
// the goal-consistent ranges: the carrot posture and the attractor took links 0.1-0.3 mm from
// obstacles and through them). For each active pair k, with J_k = J_pᵀ n the joint direction of
// its normal (fields.hpp), the law's torque Γ (gravity g excluded: it holds the arm, it pushes
// nothing) accelerates the point along n by
//
//   a_k = J_kᵀ M⁻¹ (Γ − g),     a push P_k = −m_k a_k toward the obstacle, m_k = 1 / (J_kᵀ M⁻¹
//   J_k),
//
// and where P_k exceeds the share σ of what the barrier can resist (R = F_max; decoupled mapping:
// min(m_k F_max, decoupledForceMax)), the excess is taken out along the pair's own direction:
//
//   Γ ← Γ + J_k (P_k − σ R),   which leaves P_k = σ R and nothing else of a_k changed.
//
// So the law never pushes a point into an obstacle harder than σ F_max: the barrier, which
// reaches F_max before contact, always has an equilibrium outside the obstacle and (1 − σ) F_max
// left to brake the point's own momentum. Pairs share joints: the corrections are applied pair
// by pair and repeated (a few passes) until none is needed. Allocates nothing.
#pragma once

#include "fields/fields.hpp"

namespace cosmos {

/// Limits the push of the law's torque `tau` (size nv, the fields' torques not included) on every
/// active pair of the last computeFields(…, fieldData, q, …) to `options.yieldShare` of what its
/// barrier resists (file comment), with the M⁻¹ J_k that computeFields kept
/// (FieldData::inverseInertiaNormals). `gravity`: the law's gravity torque g(q) (size nv). Returns
/// the number of pairs whose push was limited on the first pass. Allocates nothing; tau stays
/// finite.
int yieldToBarriers(const FieldOptions& options, const FieldData& fieldData, const VectorX& gravity,
                    VectorX& tau);

}  // namespace cosmos
