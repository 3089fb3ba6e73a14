// The law yields to the barriers (barrier_yield.hpp): its push on each active pair's point toward
// the obstacle limited to a share of what the pair's barrier resists.
#include "fields/barrier_yield.hpp"

#include <algorithm>

namespace cosmos {

int yieldToBarriers(const FieldOptions& options, const FieldData& fieldData, const VectorX& gravity,
                    VectorX& tau) {
  const FieldData& fd = fieldData;
  const int pairs = fd.status.activePairs;
  if (pairs == 0 || !(options.yieldShare > 0.0) || !tau.allFinite()) return 0;
  const bool decoupled = options.mapping == FieldMapping::Decoupled;
  // A correction along one pair's direction changes the others' pushes where they share joints;
  // a few passes settle the pairs a link point meets at once (a post and the table under it).
  constexpr int kPasses = 4;
  int limited = 0;
  for (int pass = 0; pass < kPasses; ++pass) {
    bool corrected = false;
    for (int k = 0; k < pairs; ++k) {
      const auto Jk = fd.normalJacobians.col(k);
      const auto MinvJk = fd.inverseInertiaNormals.col(k);
      const double inverseMass = Jk.dot(MinvJk);  // 1 / m_k = J_kᵀ M⁻¹ J_k
      if (!(inverseMass > 0.0)) continue;         // the joints cannot move the point along n
      // P_k = −m_k J_kᵀ M⁻¹ (Γ − g), with J_kᵀ M⁻¹ = (M⁻¹ J_k)ᵀ (M⁻¹ symmetric).
      const double push = -(MinvJk.dot(tau) - MinvJk.dot(gravity)) / inverseMass;
      const double forceMax = fd.forces[static_cast<std::size_t>(k)].forceMax;
      const double resist =
          decoupled ? std::min(forceMax / inverseMass, options.decoupledForceMax) : forceMax;
      const double excess = push - options.yieldShare * resist;
      if (!(excess > 1e-9 * resist)) continue;
      tau.noalias() += excess * Jk;  // Γ + J_k (P_k − σ R)
      corrected = true;
      if (pass == 0) ++limited;
    }
    if (!corrected) break;
  }
  return limited;
}

}  // namespace cosmos
