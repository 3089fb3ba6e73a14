// Task-space goals as joint-space goals: damped-least-squares inverse kinematics from several
// seeds (Wampler 1986; Buss, "Introduction to inverse kinematics with Jacobian transpose,
// pseudoinverse and damped least squares methods", 2004):
//
//   Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e,   e = [p_d − p ; θ u]   (θ u: rotation vector of R_d Rᵀ, world)
//
// with J the frame Jacobian of core/jacobian.hpp (world-aligned, linear rows first), each step
// shortened to at most maxStep and q clamped to the joint limits. The first seed is the given
// configuration, the others uniform in the joint limits from a seeded std::mt19937. Every
// converged solution becomes a goal state of the planner (OMPL GoalStates), which connects to
// whichever valid one it reaches first: a goal set of IK samples, not a goal region sampled
// during the search.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "core/data.hpp"
#include "planner/planner.hpp"

namespace cosmos {

struct IkOptions {
  bool orientation = true;             ///< match the frame's orientation too, else position only
  int attempts = 16;                   ///< seeds tried (the initial configuration first)
  int maxIterations = 200;             ///< per seed
  double damping = 0.05;               ///< λ
  double maxStep = 0.3;                ///< [rad] largest ‖Δq‖₂ per iteration
  double positionTolerance = 1e-5;     ///< [m]
  double orientationTolerance = 1e-4;  ///< [rad]
  double distinct = 1e-3;  ///< [rad] solutions closer than this (‖Δq‖∞) are the same one
  std::uint32_t seed = 1;  ///< of the random seeds
};

/// Runs DLS from q (size nq, overwritten with the result) towards the pose X_WF = target of
/// `frame`. Returns whether the position (and orientation) tolerances were met.
bool solveIk(const Model& model, Data& data, int frame, const SE3& target, VectorX& q,
             const IkOptions& options = {});

/// Distinct converged solutions from options.attempts seeds, the first seed being qInit, sorted
/// by ‖q − qInit‖₂. Allocates.
std::vector<VectorX> ikSolutions(const Model& model, int frame, const SE3& target,
                                 const VectorX& qInit, const IkOptions& options = {});

/// ikSolutions without those `planner` finds invalid at `time` (outside the joint limits, or in
/// collision at the planner's clearance), seeds drawn in rounds of options.attempts until one is
/// valid or `rounds` rounds are spent: a goal among clutter whose nearest solutions put the elbow
/// through a post. When none is valid, the first round's solutions, so that planning says why.
/// Allocates.
std::vector<VectorX> validIkSolutions(JointSpacePlanner& planner, const Model& model, int frame,
                                      const SE3& target, const VectorX& qInit,
                                      const IkOptions& options, double time, int rounds = 4);

/// How close DLS from the seeds of ikSolutions brings the frame to a pose: the first converged
/// attempt, or else the attempt that ended nearest in position.
struct IkReach {
  bool converged = false;
  double positionError = std::numeric_limits<double>::infinity();     ///< ‖p_d − p‖ [m]
  double orientationError = std::numeric_limits<double>::infinity();  ///< angle of R_d Rᵀ [rad]
  VectorX q;  ///< the configuration that attempt ended at
};

/// The reach of `frame` towards `target` (a goal check at load time: whether any configuration
/// within the joint limits puts the frame there, and by how much the closest one misses).
/// Allocates.
IkReach ikReach(const Model& model, int frame, const SE3& target, const VectorX& qInit,
                const IkOptions& options = {});

/// Plans from start to any valid IK solution of the pose; status "no IK solution" when none
/// converged.
PlanResult planToPose(JointSpacePlanner& planner, const Model& model, const VectorX& start,
                      int frame, const SE3& target, const IkOptions& options = {},
                      double time = 0.0);

}  // namespace cosmos
