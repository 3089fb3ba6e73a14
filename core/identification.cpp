// The two stages of nakanishi Appendix B (see the header): least squares on the base parameters,
// then the projection onto the consistent set of nakanishi (81-89) in its convex pseudo-inertia
// form, by a log-det barrier method.
#include "core/identification.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "core/crba.hpp"

namespace cosmos {

namespace {

using Svec = Eigen::Matrix<double, 10, 1>;
const double kSqrt2 = std::sqrt(2.0);
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// svec(J): the diagonal, then the lower triangle column by column scaled by √2, so that the
// Euclidean norm of svec is the Frobenius norm of J and the projection onto {J ⪰ δ E} is an
// eigenvalue clip in either.
Svec svecOfMatrix(const Eigen::Matrix4d& J) {
  Svec z;
  z << J(0, 0), J(1, 1), J(2, 2), J(3, 3), kSqrt2 * J(1, 0), kSqrt2 * J(2, 0), kSqrt2 * J(3, 0),
      kSqrt2 * J(2, 1), kSqrt2 * J(3, 1), kSqrt2 * J(3, 2);
  return z;
}

Svec svecOfParameters(const InertialParameters& theta) {
  return svecOfMatrix(pseudoInertia(inertiaOfParameters(theta)));
}

Eigen::Matrix4d matrixOfSvec(const Svec& z) {
  Eigen::Matrix4d J;
  J.diagonal() = z.head<4>();
  J(1, 0) = J(0, 1) = z[4] / kSqrt2;
  J(2, 0) = J(0, 2) = z[5] / kSqrt2;
  J(3, 0) = J(0, 3) = z[6] / kSqrt2;
  J(2, 1) = J(1, 2) = z[7] / kSqrt2;
  J(3, 1) = J(1, 3) = z[8] / kSqrt2;
  J(3, 2) = J(2, 3) = z[9] / kSqrt2;
  return J;
}

// The inverse of svecOfParameters: Ī = tr(Σ) E − Σ, h and m read off J.
InertialParameters parametersOfSvec(const Svec& z) {
  const Eigen::Matrix4d J = matrixOfSvec(z);
  Inertia Y;
  const Matrix3 Sigma = J.topLeftCorner<3, 3>();
  Y.I = Sigma.trace() * Matrix3::Identity() - Sigma;
  Y.h = J.topRightCorner<3, 1>();
  Y.m = J(3, 3);
  return inertialParameters(Y);
}

// θ ↦ z (svec of each pseudo-inertia, joint entries as they are): linear, built column by column.
MatrixX consistencyMap(const RegressorLayout& layout) {
  MatrixX T = MatrixX::Identity(layout.columns, layout.columns);
  for (int i = 1; i <= layout.bodies; ++i) {
    for (int c = 0; c < 10; ++c) {
      T.block<10, 10>(layout.inertial(i), layout.inertial(i)).col(c) =
          svecOfParameters(InertialParameters::Unit(c));
    }
  }
  return T;
}

}  // namespace

NormalEquations::NormalEquations(int columns)
    : WtW(MatrixX::Zero(columns, columns)), Wttau(VectorX::Zero(columns)) {}

void NormalEquations::add(const MatrixX& Y, const VectorX& tau) {
  WtW.selfadjointView<Eigen::Lower>().rankUpdate(Y.transpose());
  Wttau.noalias() += Y.transpose() * tau;
  rows += Y.rows();
}

MatrixX NormalEquations::normalMatrix() const {
  MatrixX H = WtW.selfadjointView<Eigen::Lower>();
  return H / static_cast<double>(rows);
}

NormalEquations stackRegressor(const Model& model, const RegressorLayout& layout,
                               const IdentificationSamples& samples) {
  // Blocks of 64 samples: one rank-(64 nv) update of WᵀW instead of one per sample.
  constexpr int kBlock = 64;
  Data data(model);
  NormalEquations normal(layout.columns);
  MatrixX Y(model.nv, layout.columns), W(kBlock * model.nv, layout.columns);
  VectorX tau(kBlock * model.nv), q(model.nq), v(model.nv), a(model.nv);
  const Eigen::Index N = samples.t.size();
  for (Eigen::Index first = 0; first < N; first += kBlock) {
    const int count = static_cast<int>(std::min<Eigen::Index>(kBlock, N - first));
    for (int n = 0; n < count; ++n) {
      const Eigen::Index s = first + n;
      q = samples.q.col(s);
      v = samples.v.col(s);
      a = samples.a.col(s);
      computeRegressor(model, data, layout, q, v, a, Y);
      W.middleRows(n * model.nv, model.nv) = Y;
      tau.segment(n * model.nv, model.nv) = samples.tau.col(s);
    }
    normal.add(W.topRows(count * model.nv), tau.head(count * model.nv));
  }
  return normal;
}

VectorX rmsTorqueResidual(const Model& model, const RegressorLayout& layout,
                          const IdentificationSamples& samples, const VectorX& theta) {
  Data data(model);
  MatrixX Y(model.nv, layout.columns);
  VectorX sum = VectorX::Zero(model.nv), q(model.nq), v(model.nv), a(model.nv);
  const Eigen::Index N = samples.t.size();
  for (Eigen::Index s = 0; s < N; ++s) {
    q = samples.q.col(s);
    v = samples.v.col(s);
    a = samples.a.col(s);
    computeRegressor(model, data, layout, q, v, a, Y);
    sum += (samples.tau.col(s) - Y * theta).cwiseAbs2();
  }
  return (sum / static_cast<double>(std::max<Eigen::Index>(N, 1))).cwiseSqrt();
}

IdentifiableSubspace identifiableSubspace(const NormalEquations& normal, double rankTolerance) {
  const MatrixX H = normal.normalMatrix();
  const Eigen::Index p = H.rows();
  IdentifiableSubspace s;
  // Columns no sample excites (round-off only) are left out: scale 0 makes them unidentifiable.
  const double largest = H.diagonal().maxCoeff();
  s.scale = VectorX::Zero(p);
  for (Eigen::Index j = 0; j < p; ++j) {
    if (H(j, j) > 1e-16 * largest) s.scale[j] = 1.0 / std::sqrt(H(j, j));
  }
  const MatrixX S = s.scale.asDiagonal() * H * s.scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<MatrixX> eigen(S);
  const VectorX& lambda = eigen.eigenvalues();  // ascending
  const double lambdaMax = lambda[p - 1];
  while (s.rank < p && lambda[p - 1 - s.rank] > rankTolerance * lambdaMax) ++s.rank;
  s.basis = eigen.eigenvectors().rightCols(s.rank).rowwise().reverse();
  s.eigenvalues = lambda.tail(s.rank).reverse();
  s.conditionNumber = s.rank > 0 ? std::sqrt(lambdaMax / s.eigenvalues[s.rank - 1]) : 0.0;
  return s;
}

VectorX solveLeastSquares(const NormalEquations& normal, const IdentifiableSubspace& subspace,
                          const VectorX& prior) {
  const MatrixX H = normal.normalMatrix();
  const VectorX b = normal.Wttau / static_cast<double>(normal.rows);
  const VectorX g = subspace.scale.asDiagonal() * (b - H * prior);
  const VectorX step =
      subspace.basis * (subspace.basis.transpose() * g).cwiseQuotient(subspace.eigenvalues);
  return prior + subspace.scale.asDiagonal() * step;
}

Eigen::Matrix4d pseudoInertia(const Inertia& Y) {
  Eigen::Matrix4d J;
  J.topLeftCorner<3, 3>() = 0.5 * Y.I.trace() * Matrix3::Identity() - Y.I;
  J.topRightCorner<3, 1>() = Y.h;
  J.bottomLeftCorner<1, 3>() = Y.h.transpose();
  J(3, 3) = Y.m;
  return J;
}

BodyConsistency checkConsistency(const Inertia& Y) {
  BodyConsistency c;
  c.minPseudoInertiaEigenvalue =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(pseudoInertia(Y), Eigen::EigenvaluesOnly)
          .eigenvalues()[0];
  c.massPositive = Y.m > 0.0;
  if (!c.massPositive) return c;
  // Ī = I_c + m (cᵀc E − c cᵀ) (parallel-axis theorem) with h = m c, inverted for I_c.
  const Matrix3 Ic = Y.I - (Y.h.squaredNorm() * Matrix3::Identity() - Y.h * Y.h.transpose()) / Y.m;
  const Vector3 d =
      Eigen::SelfAdjointEigenSolver<Matrix3>(Ic, Eigen::EigenvaluesOnly).eigenvalues();
  c.inertiaPositive = d[0] > 0.0;
  c.triangle = d[0] + d[1] > d[2];
  return c;
}

ProjectionResult projectConsistent(const NormalEquations& normal,
                                   const IdentifiableSubspace& subspace,
                                   const RegressorLayout& layout, const VectorX& ols,
                                   const VectorX& prior, const IdentificationOptions& options) {
  const int p = layout.columns;
  const int joints = p - 10 * layout.bodies;
  MatrixX H = normal.normalMatrix();
  const double unit = H.trace() / p;  // F in units of H's mean diagonal
  H /= unit;
  // The prior's pull P = μ D⁻¹ (E − V_r V_rᵀ) D⁻¹ acts on the unidentifiable directions only
  // (scaled coordinates x = D⁻¹ θ; D⁻¹ = 1 on columns no sample excites), so that θ_ols, whose
  // unidentifiable part is the prior's, stays the unconstrained minimum.
  VectorX scaleInverse = VectorX::Ones(p);
  for (int j = 0; j < p; ++j) {
    if (subspace.scale[j] > 0.0) scaleInverse[j] = 1.0 / (subspace.scale[j] * std::sqrt(unit));
  }
  MatrixX pull = -subspace.basis * subspace.basis.transpose();
  pull.diagonal().array() += 1.0;
  pull = options.priorWeight * scaleInverse.asDiagonal() * pull * scaleInverse.asDiagonal();
  // F(θ) = ½ (θ − θ_ols)ᵀ H (θ − θ_ols) + ½ (θ − θ_0)ᵀ P (θ − θ_0), Hessian Q = H + P.
  const MatrixX Q = H + pull;
  const MatrixX T = consistencyMap(layout);
  const double delta = options.margin;

  // φ(θ) = −Σ log det(J_i − δ E) − Σ log x_j, +∞ outside; its gradient and Hessian in z = T θ.
  VectorX gradZ(p);
  MatrixX hessZ = MatrixX::Zero(p, p);
  auto barrier = [&](const VectorX& theta, bool derivatives) {
    const VectorX z = T * theta;
    double phi = 0.0;
    for (int i = 1; i <= layout.bodies; ++i) {
      const int c = layout.inertial(i);
      const Eigen::Matrix4d J =
          matrixOfSvec(z.segment<10>(c)) - delta * Eigen::Matrix4d::Identity();
      const Eigen::LLT<Eigen::Matrix4d> llt(J);
      if (llt.info() != Eigen::Success) return kInfinity;
      phi -= 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
      if (!derivatives) continue;
      // d(−log det J) = −⟨J⁻¹, dJ⟩, d² = ⟨dJ, J⁻¹ dJ J⁻¹⟩ (Boyd & Vandenberghe, A.4.1).
      const Eigen::Matrix4d G = llt.solve(Eigen::Matrix4d::Identity());
      gradZ.segment<10>(c) = -svecOfMatrix(G);
      for (int k = 0; k < 10; ++k) {
        hessZ.block<10, 1>(c, c + k) = svecOfMatrix(G * matrixOfSvec(Svec::Unit(k)) * G);
      }
    }
    for (int j = p - joints; j < p; ++j) {
      if (!(z[j] > 0.0)) return kInfinity;
      phi -= std::log(z[j]);
      if (!derivatives) continue;
      gradZ[j] = -1.0 / z[j];
      hessZ(j, j) = 1.0 / (z[j] * z[j]);
    }
    return phi;
  };

  // A strictly feasible start: θ_ols with every pseudo-inertia eigenvalue raised to ≥ 2δ and the
  // joint entries to ≥ δ.
  VectorX z = T * ols;
  for (int i = 1; i <= layout.bodies; ++i) {
    auto zi = z.segment<10>(layout.inertial(i));
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(matrixOfSvec(zi));
    const Eigen::Vector4d lambda = eigen.eigenvalues().cwiseMax(2.0 * delta);
    zi =
        svecOfMatrix(eigen.eigenvectors() * lambda.asDiagonal() * eigen.eigenvectors().transpose());
  }
  z.tail(joints) = z.tail(joints).cwiseMax(delta);
  VectorX theta = z;
  for (int i = 1; i <= layout.bodies; ++i) {
    theta.segment<10>(layout.inertial(i)) = parametersOfSvec(z.segment<10>(layout.inertial(i)));
  }

  // Barrier method (Boyd & Vandenberghe §11.3): minimise F + t φ by Newton with backtracking for
  // t = 1, 10⁻¹, … until the duality gap bound m t (m = 4 per body + 1 per joint entry) is below
  // the tolerance. F's gradient H (θ − θ_ols) + P (θ − θ_0) and its change along a step,
  // F(θ + s d) − F(θ) = s ∇Fᵀd + ½ s² dᵀQd, are formed from differences: F itself would lose to
  // round-off the decrements of the last centrings, which fix the weakly excited parameters.
  ProjectionResult result;
  const double m = 4.0 * layout.bodies + joints;
  result.converged = true;
  for (double t = 1.0; m * t > options.tolerance; t *= 0.1) {
    for (int newton = 0;; ++newton, ++result.iterations) {
      const double phi = barrier(theta, true);
      const VectorX gradF = H * (theta - ols) + pull * (theta - prior);
      const VectorX grad = gradF + t * (T.transpose() * gradZ);
      const MatrixX hess = Q + t * (T.transpose() * hessZ * T);
      // Jacobi-equilibrated Cholesky: the Hessian's diagonal spans many decades.
      const VectorX d = hess.diagonal().cwiseSqrt().cwiseInverse();
      const VectorX step =
          -(d.asDiagonal() *
            (d.asDiagonal() * hess * d.asDiagonal()).llt().solve(d.cwiseProduct(grad)));
      const double decrement = -grad.dot(step);  // λ², the Newton decrement squared
      // Each centring to a thousandth of its gap bound: the barrier's round-off, t |φ| 1e-16, stays
      // below it, and the last one ends within 1e-3 of the tolerance.
      if (decrement <= 1e-3 * m * t) break;
      if (newton == 100) {
        result.converged = false;
        break;
      }
      const double slope = gradF.dot(step), curvature = step.dot(Q * step);
      auto change = [&](double s) {
        return s * slope + 0.5 * s * s * curvature + t * (barrier(theta + s * step, false) - phi);
      };
      double s = 1.0;
      while (s > 1e-20 && !(change(s) <= -0.25 * s * decrement)) s *= 0.5;
      theta += s * step;
    }
  }
  result.theta = theta;
  const VectorX e = theta - ols;
  result.costIncrease = unit * e.dot(H * e);
  return result;
}

bool sameKinematics(const Model& a, const Model& b) {
  if (a.jointName != b.jointName || a.parent != b.parent || a.jointType != b.jointType)
    return false;
  for (int i = 1; i < a.nbodies; ++i) {
    if (!a.axis[i].isApprox(b.axis[i], 1e-9) ||
        (a.jointPlacement[i].R - b.jointPlacement[i].R).cwiseAbs().maxCoeff() > 1e-9 ||
        (a.jointPlacement[i].p - b.jointPlacement[i].p).cwiseAbs().maxCoeff() > 1e-9) {
      return false;
    }
  }
  return true;
}

double minInertiaEigenvalue(const Model& model, int count, std::mt19937& rng) {
  Data data(model);
  VectorX q = model.neutralConfiguration();
  double lowest = std::numeric_limits<double>::infinity();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int n = 0; n < count; ++n) {
    for (int i = 1; i < model.nbodies; ++i) {
      if (model.jointType[i] == JointType::Floating) continue;
      const int iq = model.idxQ[i];
      const bool bounded =
          std::isfinite(model.lowerPosition[iq]) && std::isfinite(model.upperPosition[iq]);
      const double lo = bounded ? model.lowerPosition[iq] : -M_PI;
      const double hi = bounded ? model.upperPosition[iq] : M_PI;
      q[iq] = lo + (hi - lo) * unit(rng);
    }
    crba(model, data, q);
    lowest = std::min(
        lowest,
        Eigen::SelfAdjointEigenSolver<MatrixX>(data.M, Eigen::EigenvaluesOnly).eigenvalues()[0]);
  }
  return lowest;
}

}  // namespace cosmos
