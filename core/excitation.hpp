// Exciting trajectories for identification (Swevers, Ganseman, Tükel, De Schutter & Van Brussel,
// IEEE Trans. Robot. Autom. 13(5), 1997): per joint a finite Fourier series with base frequency
// ω_f = 2π / period,
//   q_j(t) = c_j + α_j Σ_l (a_jl sin(l ω_f t) − b_jl cos(l ω_f t)) / (l ω_f),  l = 1..harmonics,
// periodic, so the data can be averaged over periods. Coefficients a, b are drawn from N(0, 1); α_j
// and c_j then fit the joint's motion over one period (sampled 200 times per harmonic) inside
// [lower + margin·range, upper − margin·range] and |q̇_j| ≤ velocityFraction · velocity limit (1
// rad/s, or m/s, where the URDF gives none; ±π where a position limit is infinite), the
// amplitudes then shrunk by 0.8 at a time until the inverse-dynamics torque stays within the
// effort limits at `conditionSamples` states of one period. Of `candidates` such draws the one
// whose stacked regressor over those states has the smallest condition number
// (core/identification.hpp) is kept: a random search for the best excitation.
#pragma once

#include <random>

#include "core/identification.hpp"

namespace cosmos {

struct ExcitationOptions {
  double period = 10.0;           ///< [s]
  int harmonics = 5;              ///< l = 1..harmonics
  double margin = 0.1;            ///< fraction of each joint's range kept free at both ends
  double velocityFraction = 0.8;  ///< of the joint velocity limit
  int candidates = 20;            ///< random draws compared by condition number
  int conditionSamples = 200;     ///< states per period stacked for the condition number
};

/// A finite Fourier series per joint (fixed-base models: one coordinate per joint).
struct FourierTrajectory {
  double omega = 0.0;            ///< ω_f [rad/s]
  VectorX offset;                ///< c_j
  MatrixX sine, cosine;          ///< α_j a_jl and α_j b_jl, nv × harmonics
  double conditionNumber = 0.0;  ///< of the stacked regressor over one period (layout given)

  /// q, q̇, q̈ at time t [s].
  void evaluate(double t, VectorX& q, VectorX& v, VectorX& a) const;
};

/// The best of options.candidates random trajectories for `layout`. Throws std::invalid_argument
/// for a floating-base model, or when no draw fits the effort limits.
FourierTrajectory makeExcitation(const Model& model, const RegressorLayout& layout,
                                 const ExcitationOptions& options, std::mt19937& rng);

/// τ = rnea(q, q̇, q̈) + d ⊙ q̇ + N(0, σ²) on `duration` seconds of the trajectory at `rate` [Hz]:
/// the torques an arm with the model's dynamics and viscous friction d (size nv, empty = none)
/// would measure with torque noise σ [N·m].
IdentificationSamples simulateExcitation(const Model& model, const FourierTrajectory& trajectory,
                                         double duration, double rate, double noise,
                                         const VectorX& viscous, std::mt19937& rng);

}  // namespace cosmos
