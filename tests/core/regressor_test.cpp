// The inverse-dynamics regressor (nakanishi (80)): Y θ equals RNEA on random states of the bundled
// arms (the PUMA 560 with its rotor inertias as armature) and of random trees with a floating base;
// the friction columns; θ ↔ Inertia round trip.
#include <gtest/gtest.h>

#include <random>

#include "core/regressor.hpp"
#include "core/rnea.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

// Reflected rotor inertia Jm·G² of the PUMA 560 (shared/robots/README.md §1.4).
void addPumaRotors(Model& model) {
  model.armature << 200e-6 * 62.6111 * 62.6111, 200e-6 * 107.815 * 107.815,
      200e-6 * 53.7063 * 53.7063, 33e-6 * 76.0364 * 76.0364, 33e-6 * 71.923 * 71.923,
      33e-6 * 76.686 * 76.686;
}

// max |Y θ − rnea| over 100 random states, relative to max(1, |τ|).
double worstMismatch(const Model& model, const RegressorOptions& options, std::mt19937& rng) {
  Data data(model);
  const RegressorLayout layout = makeRegressorLayout(model, options);
  const VectorX theta = modelParameters(model, layout);
  MatrixX Y(model.nv, layout.columns);
  double worst = 0.0;
  for (int n = 0; n < 100; ++n) {
    const VectorX q = test::randomConfiguration(model, rng);
    const VectorX v = test::randomVector(model.nv, rng, 2.0);
    const VectorX a = test::randomVector(model.nv, rng, 5.0);
    computeRegressor(model, data, layout, q, v, a, Y);
    const VectorX tau = rnea(model, data, q, v, a);
    worst = std::max(worst, (Y * theta - tau).cwiseAbs().maxCoeff() / std::max(1.0, tau.norm()));
  }
  return worst;
}

TEST(Regressor, EqualsRneaOnThePandaAndThePumaWithRotors) {
  std::mt19937 rng(18);
  const Model panda = test::loadRobot("panda.urdf");
  EXPECT_LT(worstMismatch(panda, {}, rng), 1e-10);  // round-off of two O(n²) sums
  Model puma = test::loadRobot("puma560.urdf");
  addPumaRotors(puma);
  EXPECT_LT(worstMismatch(puma, {true, true, true}, rng), 1e-10);
}

TEST(Regressor, EqualsRneaOnRandomTreesWithAFloatingBase) {
  std::mt19937 rng(7);
  for (int n = 0; n < 5; ++n) {
    const Model tree = test::randomTree(rng, 8, n % 2 == 0);
    EXPECT_LT(worstMismatch(tree, {}, rng), 1e-10) << "tree " << n;
  }
}

TEST(Regressor, FrictionAndArmatureColumns) {
  const Model model = test::loadRobot("planar3.urdf");
  const RegressorLayout layout = makeRegressorLayout(model, {true, true, true});
  ASSERT_EQ(layout.columns, 10 * 3 + 3 * 3);
  Data data(model);
  MatrixX Y(3, layout.columns);
  const VectorX q = VectorX::Zero(3), v = (VectorX(3) << 0.5, -2.0, 0.0).finished();
  const VectorX a = (VectorX(3) << 1.0, 2.0, 3.0).finished();
  computeRegressor(model, data, layout, q, v, a, Y);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(Y(k, layout.viscous(k)), v[k]);
    EXPECT_EQ(Y(k, layout.coulomb(k)), v[k] > 0 ? 1.0 : (v[k] < 0 ? -1.0 : 0.0));
    EXPECT_EQ(Y(k, layout.armature(k)), a[k]);
  }
}

TEST(Regressor, ParametersRoundTrip) {
  const Model model = test::loadRobot("panda.urdf");
  const RegressorLayout layout = makeRegressorLayout(model, {});
  const Model back = modelWithParameters(model, layout, modelParameters(model, layout));
  for (int i = 1; i < model.nbodies; ++i) {
    EXPECT_EQ(back.inertia[i].m, model.inertia[i].m);
    EXPECT_EQ(back.inertia[i].h, model.inertia[i].h);
    EXPECT_EQ(back.inertia[i].I, model.inertia[i].I);
  }
}

}  // namespace
}  // namespace cosmos
