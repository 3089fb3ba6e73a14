// Operational-space quantities of one operational point (khatib (9, 13-14, 27-28)):
//   Λ = (J M⁻¹ Jᵀ)⁻¹,  J̄ = M⁻¹ Jᵀ Λ,  μ = J̄ᵀ b − Λ J̇ q̇,  p = J̄ᵀ g,  N = I − J̄ J,
// so that Λ ẍ + μ + p = F for joint torques Γ = Jᵀ F, and Nᵀ Γ₀ produces no task acceleration.
//
// Singular configurations (khatib §5) are kinematic: a direction of the task is singular when the
// Jacobian cannot move the point along it. The test uses the singular values σ of the row-scaled
// Jacobian Ĵ = D⁻¹ J, D = diag of the row norms of J, so that σ is dimensionless (metres versus
// radians do not matter) and σ ≤ √m. Where every σ ≥ `singularHigh` (J has full rank, detected
// cheaply from a Cholesky factor of Ĵ Ĵᵀ) Λ is the exact inverse of Λ⁻¹ (a Cholesky solve of the
// diagonally scaled Λ⁻¹: relative error ≈ 1e-16 × its condition number, whatever the mass ratio
// of the links). A direction whose σ falls below `singularLow` is singular: the point is treated
// as redundant in the subspace orthogonal to it, i.e. Λ is the inverse of Λ⁻¹ restricted to the
// non-singular subspace and the singular direction gets no operational force (it is left to the
// null space). In between the direction fades out with a smooth weight w(σ) (0 at singularLow, 1 at
// singularHigh): in the basis U of the left singular vectors of Ĵ, with B = Uᵀ Λ̂⁻¹ U and
// W = diag(w),
//   Λ̂ = U W (W B W + (I − W²) C)⁻¹ W Uᵀ,  C = diag(σ_hi² B_kk / σ_k²),
// which is B⁻¹ when W = I, the restricted inverse when a w is 0, continuous in between, and
// bounded: a fading direction's inertia stays below what it was at σ = σ_hi (B_kk/σ_k² is the
// joint-space inverse inertia along the direction's right singular vector, so C is B at σ_hi).
// Inside the band N = I − J̄ J is not an exact projector (J J̄ ≠ I on the fading directions).
// Defaults: the band σ ∈ [2e-3, 1e-2] is, on the PUMA wrist (σ ≈ 0.8 q5 at the test poses), q5
// ≈ 2.5-12 mrad, and keeps ‖Λ‖ within 5× its value at q5 = 20 mrad all the way through q5 = 0.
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
  double singularLow = 2e-3;   ///< scaled singular value of J below which a direction is dropped
  double singularHigh = 1e-2;  ///< scaled singular value of J above which a direction is kept
};

/// w(σ) of the fade described above: 0 for σ ≤ lo, 1 for σ ≥ hi, a C¹ smoothstep in between.
double singularDirectionWeight(double sigma, double lo, double hi);

using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
/// Several operational points stacked (core/operational_points.hpp): at most 36 rows, six poses.
/// A bounded size keeps every temporary, the eigen-solver's included, off the heap.
constexpr int kMaxStackedTaskRows = 36;
using StackedTaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0,
                                        kMaxStackedTaskRows, kMaxStackedTaskRows>;
using StackedTaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStackedTaskRows, 1>;

/// Inverse of A = J W Jᵀ (W symmetric positive definite) with the treatment of the kinematically
/// singular directions of J described above: Λ = (J M⁻¹ Jᵀ)⁻¹ (W = M⁻¹) and (J Jᵀ)⁻¹ in
/// pseudo-inverses (W = I). Mat is TaskMatrix (one operational point, m ≤ 6) or StackedTaskMatrix
/// (several). Scratch is sized once; compute() allocates nothing.
template <typename Mat>
class BasicTaskMatrixInverse {
 public:
  using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, Mat::MaxRowsAtCompileTime, 1>;

  explicit BasicTaskMatrixInverse(int m, const OperationalSpaceOptions& options = {});
  /// inverse = D⁻¹ Λ̂ D⁻¹ with Λ̂ the weighted inverse above of Â = D⁻¹ A D⁻¹. Returns the number
  /// of directions with w < 1 (including rows of J that are zero: nothing moves them).
  int compute(const Eigen::Ref<const MatrixX>& J, const Mat& A, Mat& inverse);
  /// Smallest singular value of Ĵ at the last compute() (a lower bound when nothing was singular).
  double minSingularValue() const { return minSingularValue_; }
  const OperationalSpaceOptions& options() const { return options_; }

 private:
  /// S = D⁻¹ X D⁻¹, with a unit diagonal on the rows J does not move (so S stays factorable; the
  /// scale zeroes them again in the result).
  void scale(const Mat& X, Mat& S) const;

  int m_;
  OperationalSpaceOptions options_;
  Vec scale_, weight_, fill_;
  Mat G_, scaled_, inner_, product_;
  Eigen::SelfAdjointEigenSolver<Mat> eigen_;
  Eigen::LLT<Mat> llt_;
  double minSingularValue_ = 0.0;
};

using TaskMatrixInverse = BasicTaskMatrixInverse<TaskMatrix>;
extern template class BasicTaskMatrixInverse<TaskMatrix>;
extern template class BasicTaskMatrixInverse<StackedTaskMatrix>;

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
  TaskMatrixInverse inverse;  ///< Λ⁻¹ → Λ; its minSingularValue() tells how near a singularity
};

/// The dynamic coefficients every operational point needs, evaluated once per coefficient tick:
/// forward kinematics with q̈ = 0 (placements, velocities, J̇ q̇ terms), the joint Jacobian columns
/// data.J, M⁻¹ (data.Minv), C q̇ + g (data.nle) and g (data.g).
void computeDynamicCoefficients(const Model& model, Data& data, const VectorX& q, const VectorX& v);

/// Λ, μ, p, J̄, N of one operational point from the dynamic coefficients in data.
/// Returns true when no direction was singular.
bool computeOperationalSpace(const Model& model, const Data& data, OperationalSpace& os);

}  // namespace cosmos
