// Operational-space quantities of one operational point (khatib (9, 13-14, 27-28)):
//   Λ = (J M⁻¹ Jᵀ)⁻¹,  J̄ = M⁻¹ Jᵀ Λ,  μ = J̄ᵀ b − Λ J̇ q̇,  p = J̄ᵀ g,  N = I − J̄ J,
// so that Λ ẍ + μ + p = F for joint torques Γ = Jᵀ F, and Nᵀ Γ₀ produces no task acceleration.
//
// Singular configurations (khatib §5). Λ⁻¹ is first scaled by its diagonal, Â = D^-½ Λ⁻¹ D^-½, so
// that its eigenvalues are dimensionless and the test does not depend on metres versus radians. A
// direction whose eigenvalue σ of Â falls below `singularLow` is singular: the operational point is
// treated as redundant in the subspace orthogonal to it, i.e. Λ is the inverse of Λ⁻¹ restricted to
// the non-singular subspace and the singular direction gets no operational force (it is left to the
// null space). Between `singularLow` and `singularHigh` the direction is faded out with a smooth
// weight w(σ), so Λ stays continuous and bounded: |Λ| ≤ 1/singularLow in the scaled metric, never
// infinite, never NaN. Far from singularities (the common case, detected cheaply) Λ is the exact
// inverse from a Cholesky factorisation.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "core/data.hpp"

namespace cosmos {

enum class TaskType {
  Position,     ///< 3 rows: the frame origin's position
  Orientation,  ///< 3 rows: the frame's orientation (angular velocity rows)
  Pose,         ///< 6 rows: position then orientation
};

struct OperationalSpaceOptions {
  double singularLow = 1e-6;   ///< scaled eigenvalue below which a direction is dropped
  double singularHigh = 1e-5;  ///< scaled eigenvalue above which a direction is fully kept
};

/// w(σ) of the fade described above: 0 for σ ≤ lo, 1 for σ ≥ hi, a C¹ smoothstep in between.
double singularDirectionWeight(double sigma, double lo, double hi);

using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

/// Inverse of a symmetric positive semi-definite m×m task matrix (m ≤ 6) with the treatment of
/// singular directions described above: used for Λ = (J M⁻¹ Jᵀ)⁻¹ and for (J Jᵀ)⁻¹ in
/// pseudo-inverses. Scratch is sized once; compute() allocates nothing.
class TaskMatrixInverse {
 public:
  explicit TaskMatrixInverse(int m, const OperationalSpaceOptions& options = {});
  /// inverse = D^-½ Â⁺_w D^-½ with Â = D^-½ A D^-½. Returns the number of directions with w < 1
  /// (including directions with a zero diagonal: nothing moves them).
  int compute(const TaskMatrix& A, TaskMatrix& inverse);
  /// Smallest eigenvalue of Â at the last compute() (a lower bound when nothing was singular).
  double minScaledEigenvalue() const { return minScaledEigenvalue_; }
  const OperationalSpaceOptions& options() const { return options_; }

 private:
  int m_;
  OperationalSpaceOptions options_;
  TaskVector scale_;
  TaskMatrix scaled_;
  Eigen::SelfAdjointEigenSolver<TaskMatrix> eigen_;
  Eigen::LLT<TaskMatrix> llt_;
  double minScaledEigenvalue_ = 0.0;
};

/// The task definition and every operational-space quantity of one operational point, sized once.
struct OperationalSpace {
  OperationalSpace(const Model& model, int frame, TaskType type,
                   const OperationalSpaceOptions& options = {});

  int frame;
  TaskType type;
  int m;  ///< task dimension: 3 or 6

  MatrixX J;             ///< m×nv task Jacobian (world-aligned, at the frame origin)
  TaskVector h;          ///< J̇ q̇ (khatib (14))
  TaskMatrix LambdaInv;  ///< J M⁻¹ Jᵀ
  TaskMatrix Lambda;     ///< Λ [kg, kg·m²]
  TaskVector mu;         ///< μ, Coriolis and centrifugal forces in operational space
  TaskVector p;          ///< p, gravity forces in operational space
  MatrixX Jbar;          ///< nv×m dynamically consistent generalized inverse
  MatrixX N;             ///< nv×nv null-space projector I − J̄ J (torques project with Nᵀ)
  int singularDirections = 0;  ///< directions faded out (w < 1) at the last evaluation

  // Scratch, sized at construction.
  Matrix6X J6;
  MatrixX MinvJt;             ///< nv×m
  TaskMatrixInverse inverse;  ///< Λ⁻¹ → Λ; its minScaledEigenvalue() tells how near a singularity
};

/// The dynamic coefficients every operational point needs, evaluated once per coefficient tick:
/// forward kinematics with q̈ = 0 (placements, velocities, J̇ q̇ terms), the joint Jacobian columns
/// data.J, M⁻¹ (data.Minv), C q̇ + g (data.nle) and g (data.g).
void computeDynamicCoefficients(const Model& model, Data& data, const VectorX& q, const VectorX& v);

/// Λ, μ, p, J̄, N of one operational point from the dynamic coefficients in data.
/// Returns true when no direction was singular.
bool computeOperationalSpace(const Model& model, const Data& data, OperationalSpace& os);

}  // namespace cosmos
