// Seeded model errors (core/model_error.hpp): the perturbed inertias stay physically consistent in
// the sense of nakanishi Appendix B (m > 0, I_c positive definite, parallel-axis theorem;
// nakanishi (80-89)) and keep the triangle inequality of the principal moments, every factor lies
// in [1 − s, 1 + s], s = 0 changes nothing, and the result depends only on the seed.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "core/aba.hpp"
#include "core/crba.hpp"
#include "core/model_error.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

using test::NamedModel;

std::vector<NamedModel> models() {
  std::vector<NamedModel> all = test::bundledRobots();
  all.push_back({"random_tree", [] {
                   std::mt19937 rng(21);
                   return test::randomTree(rng, 40, true);
                 }});
  return all;
}

// (m, c, I_c) of a body; c = 0 and I_c = Ī for a massless body.
struct ComParameters {
  double m;
  Vector3 c;
  Matrix3 Ic;
};
ComParameters comParameters(const Inertia& Y) {
  if (Y.m == 0.0) return {0.0, Vector3::Zero(), Y.I};
  const Vector3 c = Y.h / Y.m;
  return {Y.m, c, Y.I - Y.m * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose())};
}

// Principal moments of I_c, ascending.
Vector3 principalMoments(const Matrix3& Ic) {
  return Eigen::SelfAdjointEigenSolver<Matrix3>(Ic, Eigen::EigenvaluesOnly).eigenvalues();
}
// Triangle inequality J_max ≤ J_a + J_b, with an allowance `tol` [kg·m²].
bool triangleInequality(const Matrix3& Ic, double tol) {
  const Vector3 J = principalMoments(Ic);
  return J[2] <= J[0] + J[1] + tol;
}

bool sameInertias(const Model& a, const Model& b) {
  for (int i = 0; i < a.nbodies; ++i) {
    if (a.inertia[i].m != b.inertia[i].m || a.inertia[i].h != b.inertia[i].h ||
        a.inertia[i].I != b.inertia[i].I) {
      return false;
    }
  }
  return true;
}

TEST(ModelError, ZeroScaleIsAnExactCopyAndDrawsNothing) {
  for (const auto& named : models()) {
    SCOPED_TRACE(named.name);
    const Model model = named.make();
    std::mt19937 rng(3), untouched(3);
    const Model copy = perturbModel(model, ModelErrorSpec{0.0}, rng);
    EXPECT_TRUE(sameInertias(model, copy));
    EXPECT_EQ(rng(), untouched());
    // Identical dynamics, bit for bit: the same inertias through the same algorithm.
    Data d0(model), d1(copy);
    std::mt19937 state(4);
    const VectorX q = test::randomConfiguration(model, state);
    const VectorX v = test::randomVector(model.nv, state);
    const VectorX tau = test::randomVector(model.nv, state, 5.0);
    EXPECT_EQ(aba(model, d0, q, v, tau), aba(copy, d1, q, v, tau));
  }
}

TEST(ModelError, PerturbedBodiesStayPhysicallyConsistent) {
  const double s = 0.3;
  for (const auto& named : models()) {
    SCOPED_TRACE(named.name);
    const Model model = named.make();
    for (unsigned seed = 1; seed <= 20; ++seed) {
      std::mt19937 rng(seed);
      const Model perturbed = perturbModel(model, ModelErrorSpec{s}, rng);
      for (int i = 1; i < model.nbodies; ++i) {
        SCOPED_TRACE("body " + model.bodyName[i] + ", seed " + std::to_string(seed));
        const ComParameters before = comParameters(model.inertia[i]);
        const ComParameters after = comParameters(perturbed.inertia[i]);
        const double size = before.Ic.trace();
        // Round-off of the (m, c, I_c) ↔ (m, h, Ī) conversions, relative to the body's inertia.
        const double tol = 1e-12 * std::max(size, 1e-12);
        if (before.m > 0.0) {
          EXPECT_GT(after.m, 0.0);
          EXPECT_GE(after.m / before.m, 1.0 - s);
          EXPECT_LE(after.m / before.m, 1.0 + s);
        } else {
          EXPECT_EQ(after.m, 0.0);
          EXPECT_TRUE(perturbed.inertia[i].h.isZero(0.0));
        }
        for (int k = 0; k < 3; ++k) {
          if (std::abs(before.c[k]) < 1e-9) continue;  // ratio meaningless at c_k ≈ 0 [m]
          // Relative round-off of c = h / m after the parallel-axis round trip.
          EXPECT_GE(after.c[k] / before.c[k], 1.0 - s - 1e-12);
          EXPECT_LE(after.c[k] / before.c[k], 1.0 + s + 1e-12);
        }
        EXPECT_GE(principalMoments(after.Ic)[0], -tol) << "I_c is not positive semi-definite";
        if (triangleInequality(before.Ic, tol)) {
          EXPECT_TRUE(triangleInequality(after.Ic, 10 * tol)) << principalMoments(after.Ic);
        }
        // Principal axes kept: along each principal axis of I_c the moment is scaled by a factor
        // within [1 − s, 1 + s] (a weighted mean of two second-moment factors).
        const Eigen::SelfAdjointEigenSolver<Matrix3> axes(before.Ic);
        for (int k = 0; k < 3; ++k) {
          const Vector3 e = axes.eigenvectors().col(k);
          const double J = axes.eigenvalues()[k];
          if (J < 1e-9 * size) continue;  // a zero moment (thin rod) has no ratio
          const double ratio = e.dot(after.Ic * e) / J;
          EXPECT_GE(ratio, 1.0 - s - 1e-9);
          EXPECT_LE(ratio, 1.0 + s + 1e-9);
        }
      }
      // Kinematics untouched.
      for (int i = 1; i < model.nbodies; ++i) {
        EXPECT_EQ(perturbed.jointPlacement[i].R, model.jointPlacement[i].R);
        EXPECT_EQ(perturbed.jointPlacement[i].p, model.jointPlacement[i].p);
        EXPECT_EQ(perturbed.axis[i], model.axis[i]);
      }
      // The perturbed model's joint-space inertia is positive definite: what the controllers of
      // nakanishi §5 needed from consistent parameters.
      Data data(perturbed);
      std::mt19937 state(seed);
      crba(perturbed, data, test::randomConfiguration(perturbed, state));
      EXPECT_EQ(Eigen::LLT<MatrixX>(data.M).info(), Eigen::Success);
    }
  }
}

TEST(ModelError, FactorsCoverTheRange) {
  // 41 bodies × 20 seeds: the mass factors reach both ends of [1 − s, 1 + s] (uniform draws: the
  // chance that none of 820 lands in the outer 10 % at one end is 0.95⁸²⁰ ≈ 6e-19).
  const double s = 0.3;
  const Model model = models().back().make();
  double lowest = 2.0, highest = 0.0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    const Model perturbed = perturbModel(model, ModelErrorSpec{s}, rng);
    for (int i = 1; i < model.nbodies; ++i) {
      const double f = perturbed.inertia[i].m / model.inertia[i].m;
      lowest = std::min(lowest, f);
      highest = std::max(highest, f);
    }
  }
  EXPECT_LT(lowest, 1.0 - 0.9 * s);
  EXPECT_GT(highest, 1.0 + 0.9 * s);
}

TEST(ModelError, ExistingTriangleViolationKeepsPositiveSemiDefinite) {
  // I_c = diag(1, 0.1, 0.1) breaks the triangle inequality (1 > 0.2): a single factor scales it.
  Model model;
  const Matrix3 Ic = Vector3(1.0, 0.1, 0.1).asDiagonal();
  model.addBody(0, JointType::Revolute, Vector3::UnitZ(), SE3{},
                Inertia::fromMassComInertia(1.0, Vector3(0.1, 0.2, 0.0), Ic), "link", "joint");
  std::mt19937 rng(9);
  const Model perturbed = perturbModel(model, ModelErrorSpec{0.4}, rng);
  const Matrix3 after = comParameters(perturbed.inertia[1]).Ic;
  const double f = after(0, 0) / Ic(0, 0);
  EXPECT_GE(f, 0.6);
  EXPECT_LE(f, 1.4);
  EXPECT_TRUE(after.isApprox(f * Ic, 1e-12));  // proportional up to the conversions' round-off
}

TEST(ModelError, DeterministicPerSeed) {
  const Model model = test::loadRobot("panda.urdf");
  std::mt19937 a(42), b(42), c(43);
  const Model pa = perturbModel(model, ModelErrorSpec{0.3}, a);
  const Model pb = perturbModel(model, ModelErrorSpec{0.3}, b);
  const Model pc = perturbModel(model, ModelErrorSpec{0.3}, c);
  EXPECT_TRUE(sameInertias(pa, pb));
  EXPECT_FALSE(sameInertias(pa, pc));
  EXPECT_FALSE(sameInertias(pa, model));
}

TEST(ModelError, RotorsArePerturbedAfterTheBodiesWithinTheRange) {
  Model model = test::loadRobot("puma560.urdf");
  std::mt19937 a(5), b(5);
  const Model bare = perturbModel(model, ModelErrorSpec{0.2}, a);
  model.armature << 0.78, 2.32, 0.58, 0.19, 0.17, 0.19;
  const Model rotors = perturbModel(model, ModelErrorSpec{0.2}, b);
  EXPECT_TRUE(sameInertias(bare, rotors));  // the bodies' draws come first, unchanged
  for (int k = 0; k < model.nv; ++k) {
    EXPECT_NE(rotors.armature[k], model.armature[k]);
    EXPECT_GE(rotors.armature[k], 0.8 * model.armature[k]);
    EXPECT_LE(rotors.armature[k], 1.2 * model.armature[k]);
  }
  EXPECT_TRUE(bare.armature.isZero(0.0));  // no rotors, nothing drawn for them
}

TEST(ModelError, RejectsScalesOutsideTheUnitInterval) {
  const Model model = test::loadRobot("planar3.urdf");
  std::mt19937 rng(1);
  for (double s : {-0.1, 1.0, 2.0, std::nan("")}) {
    try {
      perturbModel(model, ModelErrorSpec{s}, rng);
      ADD_FAILURE() << "accepted s = " << s;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("perturbModel: the model-error scale must be in [0, 1)"),
                std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace cosmos
