// Physically consistent identification of the parameters θ of τ = Y θ (core/regressor.hpp) in the
// two stages of nakanishi Appendix B:
//
// 1. Ordinary least squares on the identifiable (base) parameters. The stacked regressor W (every
//    sample's Y) is summarised by its normal equations H = WᵀW / r, b = Wᵀτ / r (r rows).
//    Columns are scaled to unit diagonal (D = diag(H)^−½) and S = D H D = V Λ Vᵀ; the
//    identifiable subspace is spanned by the eigenvectors with λ > rankTolerance · λ_max (so
//    directions the data excites with a relative singular value below √rankTolerance count as
//    unidentifiable). θ_ols = θ_0 + D V_r Λ_r⁻¹ V_rᵀ D (b − H θ_0): the unidentifiable
//    combinations keep the prior θ_0's values (the URDF given), the identifiable ones come from
//    the data alone. The condition number reported is √(λ_max / λ_min) over V_r.
// 2. Projection onto the physically consistent set, the convex form of nakanishi (81-89): for each
//    body the pseudo-inertia J = [[Σ, h], [hᵀ, m]] with Σ = ½ tr(Ī) E − Ī must be positive definite
//    (Wensing, Kim & Slotine, IEEE RA-L 3(1), 2018: J ≻ 0 ⟺ m > 0 and a mass distribution with
//    I_c ≻ 0 and strict triangle inequalities exists; the virtual parameters of (81-88) are a
//    Cholesky factor of I_c and give the same set without the triangle inequalities), friction and
//    armature > 0 as (89). The projection minimises the torque-fit increase
//    ½ (θ − θ_ols)ᵀ H (θ − θ_ols) + ½ μ ‖(E − V_r V_rᵀ) D⁻¹ (θ − θ_0)‖², H in units of its mean
//    diagonal (the pull acts only on the directions the data does not see, so it never biases the
//    identified ones), subject to J_i − margin·E ≻ 0 and the joint entries > 0, by the barrier
//    method (Boyd & Vandenberghe, Convex Optimization, §11.3): Newton steps on F + t φ,
//    φ = −Σ log det(J_i − margin E) − Σ log x_j, for t = 1, 0.1, … until the duality-gap bound
//    m t (m = 4 per body + 1 per joint entry) is below `tolerance`, F measured in units of H's
//    mean diagonal. Every iterate is strictly feasible, so the result is consistent whatever the
//    tolerance.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "core/regressor.hpp"

namespace cosmos {

/// Normal equations of a stacked regressor, accumulated block by block.
struct NormalEquations {
  explicit NormalEquations(int columns);
  /// Adds rows Y (k × columns) with their measured torques τ (k).
  void add(const MatrixX& Y, const VectorX& tau);
  MatrixX WtW;         ///< Σ Yᵀ Y, lower triangle only (normalMatrix() fills both)
  VectorX Wttau;       ///< Σ Yᵀ τ
  long long rows = 0;  ///< rows added
  /// H = WᵀW / rows, both triangles.
  MatrixX normalMatrix() const;
};

/// Logged or simulated samples: column n holds the state at t_n.
struct IdentificationSamples {
  VectorX t;             ///< [s]
  MatrixX q, v, a, tau;  ///< nq × N, nv × N ×3 (q̇, q̈, measured τ)
};

/// Stacks the regressor of every sample (blocks of 64) into normal equations.
NormalEquations stackRegressor(const Model& model, const RegressorLayout& layout,
                               const IdentificationSamples& samples);

/// RMS over the samples of τ − Y θ per joint [N·m].
VectorX rmsTorqueResidual(const Model& model, const RegressorLayout& layout,
                          const IdentificationSamples& samples, const VectorX& theta);

/// The identifiable subspace of the stacked regressor (stage 1 above).
struct IdentifiableSubspace {
  VectorX scale;        ///< D: column scaling, size p
  MatrixX basis;        ///< V_r (p × rank), in scaled coordinates
  VectorX eigenvalues;  ///< Λ_r, descending
  int rank = 0;
  double conditionNumber = 0.0;  ///< √(λ_max / λ_min) of the scaled regressor over V_r
};
IdentifiableSubspace identifiableSubspace(const NormalEquations& normal, double rankTolerance);

/// The condition of one body's ten parameters (every flag false when m ≤ 0 except as noted).
struct BodyConsistency {
  bool massPositive = false;                ///< m > 0
  bool inertiaPositive = false;             ///< I_c ≻ 0 (I_c = Ī − (hᵀh E − h hᵀ) / m)
  bool triangle = false;                    ///< principal moments of I_c: J_a < J_b + J_c
  double minPseudoInertiaEigenvalue = 0.0;  ///< λ_min(J); > 0 ⟺ all three flags
  bool consistent() const { return massPositive && inertiaPositive && triangle; }
};
BodyConsistency checkConsistency(const Inertia& Y);
/// J = [[½ tr(Ī) E − Ī, h], [hᵀ, m]] of a body (Wensing et al. 2018).
Eigen::Matrix4d pseudoInertia(const Inertia& Y);

struct IdentificationOptions {
  double rankTolerance = 1e-10;  ///< on the eigenvalues of the scaled normal matrix
  double priorWeight = 1e-8;     ///< μ: pull of the prior on what the data does not fix
  double margin = 1e-6;      ///< λ_min(J_i) ≥ margin [kg, kg·m, kg·m²]: strictly consistent
  double tolerance = 1e-14;  ///< duality-gap bound of the projection, units of H's mean diagonal
};

/// Both stages' parameters and what the projection did.
struct ProjectionResult {
  VectorX theta;           ///< consistent θ
  int iterations = 0;      ///< Newton steps in all
  bool converged = false;  ///< every centring converged within 100 Newton steps
  double costIncrease = 0.0;  ///< (θ − θ_ols)ᵀ H (θ − θ_ols): mean-square torque residual added
                              ///< to the OLS one [N²·m²]
};

/// θ_ols of stage 1.
VectorX solveLeastSquares(const NormalEquations& normal, const IdentifiableSubspace& subspace,
                          const VectorX& prior);
/// Stage 2: θ_ols projected onto the consistent set of `layout`; the prior pulls only on what
/// `subspace` (of `normal`) leaves unidentifiable.
ProjectionResult projectConsistent(const NormalEquations& normal,
                                   const IdentifiableSubspace& subspace,
                                   const RegressorLayout& layout, const VectorX& ols,
                                   const VectorX& prior, const IdentificationOptions& options);

/// True when b has a's tree: the same joints (names, types, parents, axes and placements within
/// 1e-9) — as an identified model of a has, whatever its inertias.
bool sameKinematics(const Model& a, const Model& b);

/// min over `count` configurations drawn uniformly within the joint limits (±π where a limit is
/// infinite; a floating base at its neutral pose) of the smallest eigenvalue of M(q) [kg·m²].
double minInertiaEigenvalue(const Model& model, int count, std::mt19937& rng);

}  // namespace cosmos
