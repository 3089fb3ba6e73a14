#include "core/model_error.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cosmos {

namespace {

// Uniform in [1 − s, 1 + s] from one raw 32-bit draw: portable across standard libraries.
double drawFactor(std::mt19937& rng, double s) {
  const double u = (static_cast<double>(rng()) + 0.5) / 4294967296.0;  // in (0, 1)
  return 1.0 - s + 2.0 * s * u;
}

// A rotational inertia about the centre of mass with its principal second moments σ_k of
// Σ = ½ tr(I) E − I scaled by f_k: I' = I + tr(Δ) E − Δ with Δ = V diag((f − 1) σ) Vᵀ, so that
// factors of exactly 1 return I bit for bit. An indefinite Σ (triangle inequality already broken)
// gets the single factor f_x instead.
Matrix3 scaleRotationalInertia(const Matrix3& I, const Vector3& f) {
  const Matrix3 Sigma = 0.5 * I.trace() * Matrix3::Identity() - I;
  const Eigen::SelfAdjointEigenSolver<Matrix3> eigen(Sigma);
  const Vector3& sigma = eigen.eigenvalues();  // ascending
  // Round-off on a body whose triangle inequality is an equality (a thin rod) must not count as a
  // violation: relative tolerance on the size of Σ.
  const double tolerance = 1e-12 * std::max(Sigma.trace(), 0.0);
  if (sigma[0] < -tolerance) return f.x() * I;
  const Matrix3& V = eigen.eigenvectors();
  const Vector3 dSigma = (f.array() - 1.0) * sigma.cwiseMax(0.0).array();
  const Matrix3 Delta = V * dSigma.asDiagonal() * V.transpose();
  return I + Delta.trace() * Matrix3::Identity() - Delta;
}

}  // namespace

Model perturbModel(const Model& model, const ModelErrorSpec& spec, std::mt19937& rng) {
  const double s = spec.scale;
  if (!(s >= 0.0 && s < 1.0)) {
    throw std::invalid_argument("perturbModel: the model-error scale must be in [0, 1), got " +
                                std::to_string(s));
  }
  Model out = model;
  if (s == 0.0) return out;
  for (int i = 1; i < model.nbodies; ++i) {
    const double fm = drawFactor(rng, s);
    Vector3 fc, fsigma;
    for (int k = 0; k < 3; ++k) fc[k] = drawFactor(rng, s);
    for (int k = 0; k < 3; ++k) fsigma[k] = drawFactor(rng, s);
    const Inertia& Y = model.inertia[i];
    if (Y.m == 0.0) {
      out.inertia[i].I = scaleRotationalInertia(Y.I, fsigma);
      continue;
    }
    // Ī = I_c + m (cᵀc E − c cᵀ) (parallel-axis theorem), inverted for I_c.
    const Vector3 c = Y.h / Y.m;
    const Matrix3 Ic = Y.I - Y.m * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
    out.inertia[i] = Inertia::fromMassComInertia(fm * Y.m, fc.cwiseProduct(c),
                                                 scaleRotationalInertia(Ic, fsigma));
  }
  // Rotors: one factor per joint that has one, after the bodies (a model without rotors draws
  // the same factors as before rotors existed).
  for (int k = 0; k < model.nv; ++k) {
    if (model.armature[k] > 0.0) out.armature[k] = drawFactor(rng, s) * model.armature[k];
  }
  return out;
}

}  // namespace cosmos
