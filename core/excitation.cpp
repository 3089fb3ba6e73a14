// Finite Fourier excitation (see the header) and the torques an arm would log along it.
#include "core/excitation.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/rnea.hpp"

namespace cosmos {

void FourierTrajectory::evaluate(double t, VectorX& q, VectorX& v, VectorX& a) const {
  q = offset;
  v.setZero(offset.size());
  a.setZero(offset.size());
  for (int l = 1; l <= sine.cols(); ++l) {
    const double w = l * omega;
    const double s = std::sin(w * t), c = std::cos(w * t);
    // q = (a sin − b cos) / w, q̇ = a cos + b sin, q̈ = w (−a sin + b cos)
    q += (sine.col(l - 1) * s - cosine.col(l - 1) * c) / w;
    v += sine.col(l - 1) * c + cosine.col(l - 1) * s;
    a += w * (cosine.col(l - 1) * c - sine.col(l - 1) * s);
  }
}

FourierTrajectory makeExcitation(const Model& model, const RegressorLayout& layout,
                                 const ExcitationOptions& options, std::mt19937& rng) {
  if (model.hasFloatingBase() || model.nq != model.nv) {
    throw std::invalid_argument("makeExcitation: '" + model.name +
                                "' has a floating base; excitation needs a fixed-base arm");
  }
  const int n = model.nv, L = options.harmonics;
  const int grid = 200 * L;
  std::normal_distribution<double> normal;
  FourierTrajectory best;
  VectorX q(n), v(n), a(n);
  bool found = false;
  for (int candidate = 0; candidate < options.candidates; ++candidate) {
    FourierTrajectory unit;
    unit.omega = 2.0 * M_PI / options.period;
    unit.offset = VectorX::Zero(n);
    unit.sine = MatrixX::NullaryExpr(n, L, [&] { return normal(rng); });
    unit.cosine = MatrixX::NullaryExpr(n, L, [&] { return normal(rng); });
    // The unscaled series' range and peak speed over one period, on the grid.
    VectorX lo = VectorX::Constant(n, std::numeric_limits<double>::infinity()), hi = -lo;
    VectorX speed = VectorX::Zero(n), alpha(n), middle(n);
    for (int k = 0; k < grid; ++k) {
      unit.evaluate(options.period * k / grid, q, v, a);
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
      speed = speed.cwiseMax(v.cwiseAbs());
    }
    for (int j = 0; j < n; ++j) {
      const bool bounded =
          std::isfinite(model.lowerPosition[j]) && std::isfinite(model.upperPosition[j]);
      const double lower = bounded ? model.lowerPosition[j] : -M_PI;
      const double upper = bounded ? model.upperPosition[j] : M_PI;
      const double room = (upper - lower) * (1.0 - 2.0 * options.margin);
      const double vmax = options.velocityFraction *
                          (std::isfinite(model.velocityLimit[j]) ? model.velocityLimit[j] : 1.0);
      alpha[j] = std::min(room / (hi[j] - lo[j]), vmax / speed[j]);
      middle[j] = 0.5 * (lower + upper);
    }
    // Amplitudes shrunk by 0.8 at a time (at most 10 times) until the inverse-dynamics torque at
    // the conditionSamples states of one period is within the effort limits; then the condition
    // number of the regressor stacked over those states.
    for (int shrink = 0; shrink < 10; ++shrink) {
      const VectorX scale = alpha * std::pow(0.8, shrink);
      FourierTrajectory f = unit;
      f.sine = scale.asDiagonal() * unit.sine;
      f.cosine = scale.asDiagonal() * unit.cosine;
      f.offset = middle - scale.cwiseProduct(0.5 * (lo + hi));
      Data data(model);
      MatrixX Y(n, layout.columns);
      NormalEquations normal(layout.columns);
      double effort = 0.0;  // max_j |τ_j| / effort limit_j
      for (int k = 0; k < options.conditionSamples; ++k) {
        f.evaluate(options.period * k / options.conditionSamples, q, v, a);
        computeRegressor(model, data, layout, q, v, a, Y);
        normal.add(Y, VectorX::Zero(n));
        effort = std::max(
            effort,
            rnea(model, data, q, v, a).cwiseQuotient(model.effortLimit).cwiseAbs().maxCoeff());
      }
      if (effort > 1.0) continue;
      f.conditionNumber =
          identifiableSubspace(normal, IdentificationOptions{}.rankTolerance).conditionNumber;
      if (!found || f.conditionNumber < best.conditionNumber) best = f;
      found = true;
      break;
    }
  }
  if (!found) {
    throw std::invalid_argument("makeExcitation: no excitation of '" + model.name +
                                "' stays within its effort limits (gravity alone may exceed them)");
  }
  return best;
}

IdentificationSamples simulateExcitation(const Model& model, const FourierTrajectory& trajectory,
                                         double duration, double rate, double noise,
                                         const VectorX& viscous, std::mt19937& rng) {
  const int n = model.nv;
  const Eigen::Index N = static_cast<Eigen::Index>(std::floor(duration * rate)) + 1;
  IdentificationSamples s;
  s.t = VectorX::LinSpaced(N, 0.0, static_cast<double>(N - 1) / rate);
  s.q.resize(n, N);
  s.v.resize(n, N);
  s.a.resize(n, N);
  s.tau.resize(n, N);
  Data data(model);
  std::normal_distribution<double> gauss(0.0, noise);
  VectorX q(n), v(n), a(n);
  for (Eigen::Index k = 0; k < N; ++k) {
    trajectory.evaluate(s.t[k], q, v, a);
    s.q.col(k) = q;
    s.v.col(k) = v;
    s.a.col(k) = a;
    s.tau.col(k) = rnea(model, data, q, v, a);
    if (viscous.size() > 0) s.tau.col(k) += viscous.cwiseProduct(v);
    if (noise > 0.0) {
      for (int j = 0; j < n; ++j) s.tau(j, k) += gauss(rng);
    }
  }
  return s;
}

}  // namespace cosmos
