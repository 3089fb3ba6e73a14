// Finite Fourier excitation (see the header) and the torques an arm would log along it.
#include "core/excitation.hpp"

#include <cmath>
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
  for (int candidate = 0; candidate < options.candidates; ++candidate) {
    FourierTrajectory f;
    f.omega = 2.0 * M_PI / options.period;
    f.offset = VectorX::Zero(n);
    f.sine = MatrixX::NullaryExpr(n, L, [&] { return normal(rng); });
    f.cosine = MatrixX::NullaryExpr(n, L, [&] { return normal(rng); });
    // The unscaled series' range and peak speed over one period, on the grid.
    VectorX lo = VectorX::Constant(n, INFINITY), hi = -lo, speed = VectorX::Zero(n);
    for (int k = 0; k < grid; ++k) {
      f.evaluate(options.period * k / grid, q, v, a);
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
      const double alpha = std::min(room / (hi[j] - lo[j]), vmax / speed[j]);
      f.sine.row(j) *= alpha;
      f.cosine.row(j) *= alpha;
      f.offset[j] = 0.5 * (lower + upper) - alpha * 0.5 * (lo[j] + hi[j]);
    }
    // The condition number of the regressor stacked over one period.
    Data data(model);
    MatrixX Y(n, layout.columns);
    NormalEquations normal(layout.columns);
    for (int k = 0; k < options.conditionSamples; ++k) {
      f.evaluate(options.period * k / options.conditionSamples, q, v, a);
      computeRegressor(model, data, layout, q, v, a, Y);
      normal.add(Y, VectorX::Zero(n));
    }
    f.conditionNumber =
        identifiableSubspace(normal, IdentificationOptions{}.rankTolerance).conditionNumber;
    if (candidate == 0 || f.conditionNumber < best.conditionNumber) best = f;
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
