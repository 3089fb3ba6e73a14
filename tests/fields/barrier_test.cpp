// The capped FIRAS barrier: closed-form values, f = −dU/dρ in every region, continuity at ρ0 and
// ρ_min, the bound F_max whatever ρ (contact and penetration included), the stiffness-limited
// form (slope ≤ k_max, still f = −dU/dρ), and the load errors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include "core/error.hpp"
#include "fields/barrier.hpp"

namespace cosmos {
namespace {

TEST(Barrier, ClosedFormInsideTheBarrierRegion) {
  // η = 0.005 N·m³, ρ0 = 0.1 m at ρ = 0.05 m: 1/ρ − 1/ρ0 = 10 m⁻¹, U = ½ η 100 = 0.25 J,
  // f = η 10 / 0.0025 = 20 N.
  const Barrier b(0.005, 0.1, 200.0);
  const BarrierValue v = b.evaluate(0.05);
  EXPECT_TRUE(v.active);
  EXPECT_FALSE(v.saturated);
  EXPECT_NEAR(v.potential, 0.25, 1e-15);
  EXPECT_NEAR(v.force, 20.0, 1e-12);
  // Beyond ρ0 nothing acts; at ρ0 itself neither (the region is ρ < ρ0).
  for (double rho : {0.1, 0.2, 10.0}) {
    EXPECT_FALSE(b.evaluate(rho).active);
    EXPECT_EQ(b.evaluate(rho).force, 0.0);
    EXPECT_EQ(b.evaluate(rho).potential, 0.0);
  }
}

TEST(Barrier, RhoMinIsWhereTheUncappedForceReachesTheCap) {
  for (const auto& [eta, rho0, cap] : {std::tuple{0.005, 0.1, 200.0}, std::tuple{1.0, 0.5, 1e3},
                                       std::tuple{1e-6, 0.05, 1.0}, std::tuple{2.0, 0.1, 1e-3}}) {
    const Barrier b(eta, rho0, cap);
    const double r = b.rhoMin();
    ASSERT_GT(r, 0.0);
    ASSERT_LT(r, rho0);
    const double uncapped = eta * (1.0 / r - 1.0 / rho0) / (r * r);
    // 1/ρ_min − 1/ρ0 cancels when the cap is tiny (last case: ρ_min within 1e-8 of ρ0), which costs
    // this check ~7 digits there.
    EXPECT_NEAR(uncapped / cap, 1.0, cap < 0.01 ? 1e-8 : 1e-12) << eta << " " << rho0 << " " << cap;
  }
}

TEST(Barrier, ForceIsMinusTheDerivativeOfThePotentialInEveryRegion) {
  const Barrier b(0.005, 0.1, 200.0);
  const double rm = b.rhoMin();
  // Beyond ρ0, just inside it, the barrier region, both sides of ρ_min, contact, penetration.
  for (double rho : {0.15, 0.0999, 0.07, 0.05, 1.01 * rm, 0.99 * rm, 0.01, 0.0, -0.02}) {
    const double h = 1e-7;  // [m]; U is C¹ at ρ_min and ρ0, so central differences hold there
    const double dU = (b.evaluate(rho + h).potential - b.evaluate(rho - h).potential) / (2.0 * h);
    // Round-off of U (≤ 1 J) over 2h: ~1e-9 N; truncation h² U''' ≪ that.
    EXPECT_NEAR(b.evaluate(rho).force, -dU, 1e-6 * std::max(1.0, std::abs(dU))) << rho;
  }
}

TEST(Barrier, ContinuousAtRho0AndAtRhoMin) {
  const Barrier b(0.005, 0.1, 200.0);
  const double e = 1e-10;
  EXPECT_NEAR(b.evaluate(0.1 - e).potential, 0.0, 1e-12);
  EXPECT_NEAR(b.evaluate(0.1 - e).force, 0.0, 1e-6);
  const double rm = b.rhoMin();
  const BarrierValue below = b.evaluate(rm - e), above = b.evaluate(rm + e);
  EXPECT_TRUE(below.saturated);
  EXPECT_FALSE(above.saturated);
  EXPECT_NEAR(below.potential, above.potential, 1e-6);
  EXPECT_NEAR(below.force, above.force, 1e-3);
  EXPECT_EQ(below.force, 200.0);
}

TEST(Barrier, BoundedByTheCapWhateverTheDistance) {
  const Barrier b(0.005, 0.1, 200.0);
  double previous = std::numeric_limits<double>::infinity();
  for (double rho = -1.0; rho <= 1.0; rho += 1e-4) {
    const BarrierValue v = b.evaluate(rho);
    ASSERT_TRUE(std::isfinite(v.potential) && std::isfinite(v.force)) << rho;
    EXPECT_GE(v.force, 0.0);
    EXPECT_LE(v.force, 200.0);
    EXPECT_LE(v.potential, previous + 1e-12) << "U decreases with ρ";
    previous = v.potential;
  }
  // Penetration by 1 cm: U keeps growing linearly with the cap as its slope.
  EXPECT_NEAR(b.evaluate(-0.01).potential - b.evaluate(0.0).potential, 2.0, 1e-9);
}

TEST(Barrier, StiffnessLimitIsWhereTheSlopeReachesTheBound) {
  const Barrier b(0.005, 0.1, 200.0);
  // −f'(ρ) = η (3/ρ⁴ − 2/(ρ0 ρ³)): 1600 N/m at 5 cm (η (480000 − 160000)).
  EXPECT_NEAR(b.stiffnessLimit(1600.0), 0.05, 1e-12);
  for (double k : {1e3, 1e4, 1e5}) {
    const double r = b.stiffnessLimit(k);
    EXPECT_NEAR(0.005 * (3.0 / std::pow(r, 4) - 2.0 / (0.1 * std::pow(r, 3))) / k, 1.0, 1e-12);
  }
  // Below the slope at ρ0, η/ρ0⁴ = 50 N/m, the whole barrier is limited.
  EXPECT_EQ(b.stiffnessLimit(10.0), 0.1);
}

TEST(Barrier, LimitedSlopeIsTheSpringBelowRhoKAndStillMinusDUDRho) {
  const Barrier b(0.005, 0.1, 200.0);
  const double k = 1600.0, rk = b.stiffnessLimit(k);  // ρ_k = 5 cm, f(ρ_k) = 20 N
  // Above ρ_k the barrier itself; below, 20 N + k (ρ_k − ρ) up to the cap, reached 11.25 cm below
  // ρ_k (ρ = −6.25 cm: deep in penetration, where the plain barrier was capped from 2.6 cm).
  for (double rho : {0.09, 0.06, 0.0501}) {
    const BarrierValue v = b.evaluate(rho, k);
    EXPECT_FALSE(v.limited);
    EXPECT_EQ(v.force, b.evaluate(rho).force);
    EXPECT_EQ(v.potential, b.evaluate(rho).potential);
  }
  for (double rho : {0.04, 0.02, 0.0, -0.05}) {
    const BarrierValue v = b.evaluate(rho, k);
    EXPECT_TRUE(v.limited);
    EXPECT_FALSE(v.saturated);
    EXPECT_NEAR(v.force, 20.0 + k * (rk - rho), 1e-9) << rho;
    EXPECT_LE(v.force, b.evaluate(rho).force);
  }
  EXPECT_TRUE(b.evaluate(-0.07, k).saturated);
  EXPECT_EQ(b.evaluate(-0.07, k).force, 200.0);
  // f = −dU/dρ on both sides of ρ_k and of the cap, and at a bound below the slope at ρ0.
  for (const double bound : {k, 10.0}) {
    for (double rho : {0.0999, 0.07, 0.0501, 0.0499, 0.03, 0.0, -0.06, -0.065, -0.2}) {
      const double h = 1e-7;  // U is C¹ at ρ_k and at the cap: central differences hold there
      const double dU =
          (b.evaluate(rho + h, bound).potential - b.evaluate(rho - h, bound).potential) / (2 * h);
      EXPECT_NEAR(b.evaluate(rho, bound).force, -dU, 1e-6 * std::max(1.0, std::abs(dU)))
          << bound << " " << rho;
    }
  }
  // The slope never exceeds the bound (differences of f over 0.1 mm, anywhere).
  for (double rho = -0.3; rho < 0.1; rho += 1e-4)
    EXPECT_LE(b.evaluate(rho, k).force - b.evaluate(rho + 1e-4, k).force, k * 1e-4 * (1 + 1e-9))
        << rho;
  // +∞: the barrier itself.
  EXPECT_EQ(b.evaluate(0.01, std::numeric_limits<double>::infinity()).force, 200.0);
  // Limited exactly below ρ_k, for bounds either side of the slope at the cap.
  for (const double bound : {10.0, 1600.0, 1e5, 1e7}) {
    const double r = b.stiffnessLimit(bound);
    for (const double rho : {1.001 * r, 0.999 * r})
      EXPECT_EQ(b.evaluate(rho, bound).limited, rho < r && r > b.rhoMin()) << bound << " " << rho;
  }
}

TEST(Barrier, ZeroGainActsNowhere) {
  const Barrier b(0.0, 0.1, 200.0);
  EXPECT_EQ(b.rhoMin(), 0.0);
  for (double rho : {-0.1, 0.0, 0.05}) {
    EXPECT_EQ(b.evaluate(rho).force, 0.0);
    EXPECT_EQ(b.evaluate(rho).potential, 0.0);
  }
}

TEST(Barrier, InvalidParametersAreLoadErrorsNamingTheBarrier) {
  auto message = [](double eta, double rho0, double cap) {
    try {
      Barrier(eta, rho0, cap, "obstacle 'ball' barrier");
    } catch (const LoadError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(-1.0, 0.1, 10.0),
            "obstacle 'ball' barrier: eta must be finite and ≥ 0 (got -1.000000)");
  EXPECT_EQ(message(0.1, 0.0, 10.0),
            "obstacle 'ball' barrier: rho0 must be finite and > 0 (got 0.000000)");
  EXPECT_EQ(message(0.1, 0.1, std::numeric_limits<double>::infinity()),
            "obstacle 'ball' barrier: the force cap must be finite and > 0 (got inf) (hint: a cap "
            "keeps the torques bounded at contact and in penetration)");
  EXPECT_EQ(message(std::nan(""), 0.1, 10.0),
            "obstacle 'ball' barrier: eta must be finite and ≥ 0 (got nan)");
}

}  // namespace
}  // namespace cosmos
