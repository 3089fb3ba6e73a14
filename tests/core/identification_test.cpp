// Identification (nakanishi (80-89)): excitation inside the limits, least squares that reproduce
// noise-free torques, and on noisy data the projection that turns an OLS model whose M(q) is not
// positive definite somewhere into a consistent one.
#include <gtest/gtest.h>

#include <random>

#include "core/crba.hpp"
#include "core/excitation.hpp"
#include "core/model_error.hpp"
#include "core/rnea.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

struct Fit {
  VectorX prior, ols;
  ProjectionResult projected;
  IdentifiableSubspace subspace;
};

Fit identifyFrom(const Model& priorModel, const RegressorLayout& layout,
                 const IdentificationSamples& samples) {
  Fit fit;
  const NormalEquations normal = stackRegressor(priorModel, layout, samples);
  const IdentificationOptions options;
  fit.subspace = identifiableSubspace(normal, options.rankTolerance);
  fit.prior = modelParameters(priorModel, layout);
  fit.ols = solveLeastSquares(normal, fit.subspace, fit.prior);
  fit.projected = projectConsistent(normal, fit.subspace, layout, fit.ols, fit.prior, options);
  return fit;
}

// Reflected rotor inertia Jm·G² of the PUMA 560 (shared/robots/README.md §1.4).
void addPumaRotors(Model& model) {
  model.armature << 200e-6 * 62.6111 * 62.6111, 200e-6 * 107.815 * 107.815,
      200e-6 * 53.7063 * 53.7063, 33e-6 * 76.0364 * 76.0364, 33e-6 * 71.923 * 71.923,
      33e-6 * 76.686 * 76.686;
}

// 10 s at 100 Hz of the best of 20 excitations (seed 1 unless given) with torque noise σ,
// identified from a prior whose inertias are the truth's scaled by up to ±30 % (seed 2): the prior
// is not the truth.
struct Case {
  Model truth;
  RegressorLayout layout;
  IdentificationSamples samples;
  Fit fit;
};
Case simulate(Model truth, const RegressorOptions& columns, double sigma, unsigned seed = 1) {
  Case c{std::move(truth), {}, {}, {}};
  c.layout = makeRegressorLayout(c.truth, columns);
  std::mt19937 rng(seed);
  const FourierTrajectory f = makeExcitation(c.truth, c.layout, {}, rng);
  c.samples = simulateExcitation(c.truth, f, 10.0, 100.0, sigma, {}, rng);
  std::mt19937 priorRng(2);
  c.fit = identifyFrom(perturbModel(c.truth, {0.3}, priorRng), c.layout, c.samples);
  return c;
}

double minEigenvalue(const Case& c, const VectorX& theta) {
  std::mt19937 rng(3);  // the same 10⁴ configurations for every model
  return minInertiaEigenvalue(modelWithParameters(c.truth, c.layout, theta), 10000, rng);
}

bool everyBodyConsistent(const Case& c, const VectorX& theta) {
  bool all = true;
  for (int i = 1; i <= c.layout.bodies; ++i) {
    const BodyConsistency b =
        checkConsistency(inertiaOfParameters(theta.segment<10>(c.layout.inertial(i))));
    all = all && b.consistent() && b.minPseudoInertiaEigenvalue > 0.0;
  }
  return all;
}

TEST(Excitation, StaysWithinPositionVelocityAndEffortLimitsAndKeepsTheBestConditionedDraw) {
  const Model panda = test::loadRobot("panda.urdf");
  const RegressorLayout layout = makeRegressorLayout(panda, {});
  std::mt19937 rng(1);
  const FourierTrajectory best = makeExcitation(panda, layout, {}, rng);
  ExcitationOptions one;
  one.candidates = 1;
  std::mt19937 same(1);  // the same first draw
  const FourierTrajectory first = makeExcitation(panda, layout, one, same);
  EXPECT_LE(best.conditionNumber, first.conditionNumber);
  EXPECT_GT(best.conditionNumber, 1.0);
  VectorX q(7), v(7), a(7);
  Data data(panda);
  for (int k = 0; k <= 10000; ++k) {
    best.evaluate(1e-3 * k, q, v, a);
    for (int j = 0; j < 7; ++j) {
      ASSERT_GE(q[j], panda.lowerPosition[j]) << "joint " << j << " at " << 1e-3 * k << " s";
      ASSERT_LE(q[j], panda.upperPosition[j]) << "joint " << j << " at " << 1e-3 * k << " s";
      ASSERT_LE(std::abs(v[j]), panda.velocityLimit[j]) << "joint " << j;
    }
    // Checked at 200 states per period; between them the torque may pass the limit by a little.
    const VectorX tau = rnea(panda, data, q, v, a);
    for (int j = 0; j < 7; ++j) ASSERT_LE(std::abs(tau[j]), 1.02 * panda.effortLimit[j]);
  }
}

TEST(Excitation, ShrinksIntoLowerEffortLimitsOrSaysItCannot) {
  Model panda = test::loadRobot("panda.urdf");
  const RegressorLayout layout = makeRegressorLayout(panda, {});
  panda.effortLimit *= 0.5;
  std::mt19937 rng(1);
  const FourierTrajectory f = makeExcitation(panda, layout, {}, rng);
  Data data(panda);
  VectorX q(7), v(7), a(7);
  double peak = 0.0;  // max |τ_j| / effort_j
  for (int k = 0; k <= 10000; ++k) {
    f.evaluate(1e-3 * k, q, v, a);
    peak = std::max(
        peak, rnea(panda, data, q, v, a).cwiseQuotient(panda.effortLimit).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(peak, 1.02);      // between the 200 checked states per period, by a little
  panda.effortLimit *= 0.01;  // below the holding torque against gravity
  try {
    makeExcitation(panda, layout, {}, rng);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "makeExcitation: no excitation of 'panda' stays within its effort limits (gravity "
              "alone may exceed them)");
  }
}

TEST(Identification, LeastSquaresReproduceNoiseFreeTorquesAndTheInertiaMatrix) {
  const Case c = simulate(test::loadRobot("panda.urdf"), {}, 0.0);
  EXPECT_EQ(c.fit.subspace.rank, 50);  // 43 base inertial combinations + 7 viscous frictions
  EXPECT_LT(rmsTorqueResidual(c.truth, c.layout, c.samples, c.fit.ols).maxCoeff(), 1e-9);
  // The unidentifiable combinations kept from the wrong prior do not change M(q).
  const Model ols = modelWithParameters(c.truth, c.layout, c.fit.ols);
  Data dTruth(c.truth), dOls(ols);
  std::mt19937 rng(4);
  for (int n = 0; n < 100; ++n) {
    const VectorX q = test::randomConfiguration(c.truth, rng);
    EXPECT_LT((crba(ols, dOls, q) - crba(c.truth, dTruth, q)).cwiseAbs().maxCoeff(), 1e-9);
  }
}

// Noise-free data, a prior 30 % off: the OLS parameters reproduce the truth's torques, but the
// prior's unidentifiable part makes some bodies inconsistent. The projection must move only what
// the data does not see. With a pull to the prior of μ = 1e-6 and a duality gap of 1e-10 (units
// of H's mean diagonal) it moved the weakly excited wrist parameters instead: ≈ 0.01 rad/s² of
// acceleration error, 5.7 % more tracking error in `compare --model` (Panda, 60 s, prior 30 % off).
TEST(Identification, ProjectionOfNoiseFreeDataKeepsTheTruthsDynamics) {
  const Case c = simulate(test::loadRobot("panda.urdf"), {}, 0.0);
  const VectorX truth = modelParameters(c.truth, c.layout);
  ASSERT_FALSE(everyBodyConsistent(c, c.fit.ols));
  EXPECT_TRUE(c.fit.projected.converged);
  EXPECT_TRUE(everyBodyConsistent(c, c.fit.projected.theta));
  Data data(c.truth);
  MatrixX Y(c.truth.nv, c.layout.columns);
  std::mt19937 rng(6);
  std::normal_distribution<double> normal;
  double worst = 0.0;  // max |M⁻¹ Y (θ − θ_true)| [rad/s²]
  for (int n = 0; n < 100; ++n) {
    const VectorX q = test::randomConfiguration(c.truth, rng);
    const VectorX v = VectorX::NullaryExpr(c.truth.nv, [&] { return normal(rng); });
    const VectorX a = VectorX::NullaryExpr(c.truth.nv, [&] { return normal(rng); });
    computeRegressor(c.truth, data, c.layout, q, v, a, Y);
    const VectorX error = Y * (c.fit.projected.theta - truth);
    worst = std::max(worst, crba(c.truth, data, q).llt().solve(error).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-3);  // 1.2e-4 on 2026-12-21 (the margin 1e-6 on panda_link2's 8.6e-7)
}

// The barrier method converges (every centring within its 100 Newton steps) on both arms, six
// excitation seeds and three noise levels. With the centrings held to 1e-3 of the final tolerance
// instead of their own gap bound, the PUMA with seeds 3 (σ = 0.5, 1) and 5 (σ = 0) did not: the
// barrier's round-off at t = 1 hid the last decrements.
TEST(Identification, ProjectionConvergesOnBothArmsEverySeedAndNoise) {
  for (const char* robot : {"panda.urdf", "puma560.urdf"}) {
    for (unsigned seed = 1; seed <= 6; ++seed) {
      for (const double sigma : {0.0, 0.5, 1.0}) {
        const Case c = simulate(test::loadRobot(robot), {}, sigma, seed);
        EXPECT_TRUE(c.fit.projected.converged) << robot << " seed " << seed << " σ " << sigma;
        EXPECT_TRUE(everyBodyConsistent(c, c.fit.projected.theta));
      }
    }
  }
}

// nakanishi Appendix B: OLS on noisy data gives a model whose M(q) is not positive definite
// somewhere; the projection makes every body consistent and M(q) positive definite at all 10⁴
// configurations, for a small loss of fit.
void expectProjectionRepairs(const Case& c, double sigma) {
  EXPECT_LT(minEigenvalue(c, c.fit.ols), 0.0);
  EXPECT_FALSE(everyBodyConsistent(c, c.fit.ols));
  EXPECT_TRUE(c.fit.projected.converged);
  EXPECT_TRUE(everyBodyConsistent(c, c.fit.projected.theta));
  EXPECT_GT(minEigenvalue(c, c.fit.projected.theta), 0.0);
  // The fit lost is a small part of the noise variance σ² (1e-3 σ² in the runs of 2026-12-21).
  EXPECT_LT(c.fit.projected.costIncrease, 0.01 * sigma * sigma);
  const VectorX ols = rmsTorqueResidual(c.truth, c.layout, c.samples, c.fit.ols);
  const VectorX projected = rmsTorqueResidual(c.truth, c.layout, c.samples, c.fit.projected.theta);
  EXPECT_LT((projected - ols).maxCoeff(), 0.01 * sigma);
}

TEST(Identification, ProjectionRepairsTheNoisyPanda) {
  expectProjectionRepairs(simulate(test::loadRobot("panda.urdf"), {}, 1.0), 1.0);
}

TEST(Identification, ProjectionRepairsTheNoisyPuma) {
  expectProjectionRepairs(simulate(test::loadRobot("puma560.urdf"), {}, 0.5), 0.5);
}

TEST(Identification, ProjectionRepairsTheNoisyPumaWithRotors) {
  // With its rotors (reflected inertias 0.19-2.3 kg·m²) the PUMA's OLS model stays positive
  // definite at σ = 0.5, 1 and 2 N·m over 10 s (min eigenvalue 0.17, 0.16, 0.13 kg·m² with seed 1):
  // the armature dominates M(q). At σ = 5 N·m, excitation seed 3, it is not (−0.014 kg·m²).
  Model puma = test::loadRobot("puma560.urdf");
  addPumaRotors(puma);
  const Case c = simulate(puma, {true, false, true}, 5.0, 3);
  expectProjectionRepairs(c, 5.0);
  for (const int k : c.layout.jointDofs)
    EXPECT_GT(c.fit.projected.theta[c.layout.armature(k)], 0.0);
}

}  // namespace
}  // namespace cosmos
