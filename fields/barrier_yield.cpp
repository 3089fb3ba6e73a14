// The law yields to the barriers (barrier_yield.hpp): its push on each active pair's point toward
// the obstacle limited to a share of what the pair's barrier resists.
#include "fields/barrier_yield.hpp"

#include <algorithm>

#include "core/minverse.hpp"

namespace cosmos {

int yieldToBarriers(const Model& model, const FieldOptions& options, FieldData& fieldData,
                    const VectorX& q, const VectorX& gravity, VectorX& tau, const MatrixX* Minv) {
  FieldData& fd = fieldData;
  const int pairs = fd.status.activePairs;
  if (pairs == 0 || !(options.yieldShare > 0.0) || !tau.allFinite()) return 0;
  if (Minv == nullptr)
    Minv = fd.inverseInertiaComputed ? &fd.dynamics.Minv : &computeMinverse(model, fd.dynamics, q);
  const bool decoupled = options.mapping == FieldMapping::Decoupled;
  // A correction along one pair's direction changes the others' pushes where they share joints;
  // a few passes settle the pairs a link point meets at once (a post and the table under it).
  constexpr int kPasses = 4;
  int limited = 0;
  for (int pass = 0; pass < kPasses; ++pass) {
    bool corrected = false;
    for (int k = 0; k < pairs; ++k) {
      const auto Jk = fd.normalJacobians.col(k);
      fd.MinvJn.noalias() = *Minv * Jk;
      const double inverseMass = Jk.dot(fd.MinvJn);  // 1 / m_k = J_kᵀ M⁻¹ J_k
      if (!(inverseMass > 0.0)) continue;            // the joints cannot move the point along n
      // P_k = −m_k J_kᵀ M⁻¹ (Γ − g), with J_kᵀ M⁻¹ = (M⁻¹ J_k)ᵀ (M⁻¹ symmetric).
      const double push = -(fd.MinvJn.dot(tau) - fd.MinvJn.dot(gravity)) / inverseMass;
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
