// Joint-space motion planning with OMPL geometric planners on the collision world (khatib §6: the
// high level that gives the field a global strategy as intermediate goals).
//
// A state q is valid when every joint is within its limits (1e-9 rad tolerance, inclusive) and no
// link geometry comes closer than the clearance to an obstacle (placed at the planning time) or to
// the other geometry of a self pair (collision/collision_check.hpp), as decided by the planner's
// sphere cover where it certifies the answer and by that exact check elsewhere
// (planner/sphere_model.hpp). During the search a motion between two valid states is valid when
// the states on the straight joint-space segment, spaced at most `resolution` apart in ‖Δq‖₂, are
// valid, checked in bisection order (MotionBenchMaker/VAMP check at 1/32 rad).
//
// Verification: a found path is checked again, segment by segment, by bisection. With ρ_k a bound
// on the distance of any robot point from joint k's axis (the chain length from the joint to the
// point), a joint step Δq moves every robot point by at most D = Σ_k ρ_k |Δq_k|. A piece of a
// segment (first those of the planning resolution) is certified when the sphere model certifies
// its middle state clear by clearance + D/2 of the obstacles and clearance + D between self
// pairs, D the bound over the piece (a point moves ≤ D/2 from where it is at the middle: its
// distance to a fixed obstacle changes by ≤ D/2, to another link by ≤ D); a piece that does not
// pass (or without the spheres does not keep clearance + D under the exact check) is halved,
// down to pieces of `verifyResolution` whose ends are tested for the clearance.
// Then every state of the path at the planning resolution that the sphere model does not
// certify free goes to the exact check (a path it rejects is planned again with it alone). A path
// that fails is planned again at half the resolution (the same seed), until one passes or the
// resolution reaches verifyResolution; so a returned path can violate the clearance only between
// two states verifyResolution apart near an obstacle, by at most ‖ρ‖₂ · verifyResolution / 2 (≤ 3.3
// mm for the Panda at 1/320 rad), and is certified elsewhere. Planning is outside the servo loop:
// it allocates.
//
// Determinism: a plan depends on its model, world, query, options and seed only — not on the
// thread it runs on, on plans running concurrently, or on what the process planned before. OMPL
// gives every RNG it makes a seed from one process-wide generator (ompl::RNG::setSeed only resets
// that generator), so the planner seeds each RNG of a search itself, from a std::mt19937 seeded
// with options.seed: the state samplers (made through the state space's sampler allocator), the
// planner's own rng_ and the path simplifier's. The motion validator has no RNG, nor has
// RRTConnect's nearest-neighbour structure (a linear scan). Elsewhere OMPL's (GNAT) draws its
// pivots from an RNG out of reach, but its queries are exact, so the pivots change its speed, not
// its answers. Planners with other RNGs out of reach (the informed samplers of InformedRRTstar,
// SORRTstar, BITstar, ABITstar, AITstar; the random projections of KPIECE1, BKPIECE1, LBKPIECE1,
// ProjEST, SBL, PDST; STRIDE's tree) search one at a time in the process after
// ompl::RNG::setSeed(seed), and no other search makes an OMPL RNG meanwhile: they are reproducible
// too, but do not plan in parallel (time spent waiting does not count against a time limit). PRM,
// PRMstar, SPARS and SPARStwo grow their roadmap while a second thread of theirs looks for a
// solution: their paths depend on timing. A result says whether it can be reproduced
// (PlanResult::reproducible): not when a time limit ended the search, the simplification or the
// verification, nor for seed = 0, optimize = true with an asymptotically optimal planner (it
// refines until the time limit) or the threaded ones.
//
// Time limits hold whatever the resolution: after a deadline every state check fails, so a motion
// check of any length ends there. The search has timeLimit (all attempts together), the
// simplification and verification of each path found have simplifyTimeLimit.
//
// OMPL's console messages are switched off by the first planner made (its outcome is reported in
// PlanResult::status).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "collision/collision_model.hpp"
#include "core/model.hpp"

namespace cosmos {

/// The ranges checkPlannerOptions enforces beyond "finite": a resolution below a micro-radian (a
/// micrometre of hand motion per metre of reach) only multiplies the states of a motion check (OMPL
/// counts them in an unsigned int), and a deadline a day away is as good as none.
inline constexpr double kMinPlannerResolution = 1e-6;    ///< [rad]
inline constexpr double kMaxPlannerTimeLimit = 86400.0;  ///< [s]

struct PlannerOptions {
  /// An OMPL geometric planner by name, see plannerNames().
  std::string algorithm = "RRTConnect";
  /// [s] for the planner's search, all attempts together (wall clock), in (0, 86400].
  double timeLimit = 1.0;
  /// [m] minimum distance of every link to the world and to the links of its self pairs, ≥ 0.
  double clearance = 0.0;
  /// [rad] largest ‖Δq‖₂ between the states checked on a motion (VAMP/MBM: 1/32), ≥ 1e-6.
  double resolution = 1.0 / 32.0;
  /// [rad] every path found is verified at this finer spacing near obstacles (see the file
  /// comment) and planned again at half the resolution if it fails; 0: no verification, else
  /// ≥ 1e-6.
  double verifyResolution = 1.0 / 320.0;
  /// [rad] longest motion of one tree extension (OMPL's "range") for the planners that have one;
  /// 0: OMPL's default, 0.2 × the space's L2 diameter (2.6 rad for the Panda). 0.5 rad halves
  /// the states checked on the MotionBenchMaker problems.
  double range = 0.5;
  /// Shortcut the path (OMPL PathSimplifier: vertex and segment shortcuts, at most 5 passes each).
  bool simplify = true;
  /// Then smooth it with B-splines (OMPL's full simplify(): many more waypoints).
  bool smooth = false;
  /// [s] bound on the simplification and the verification of each path found, in (0, 86400]; the
  /// passes are bounded, so it binds only on slow machines or at fine resolutions (and then the
  /// result is not reproducible; a verification it cuts short fails the plan).
  double simplifyTimeLimit = 1.0;
  /// Asymptotically optimal planners: false stops at the first solution, true refines it until
  /// the time limit (machine-dependent).
  bool optimize = false;
  /// [m] bound on how far the planner's sphere cover of the robot (planner/sphere_model.hpp)
  /// reaches beyond its geometry: the states the cover decides skip the exact check; 0: the
  /// exact check for every state.
  double sphereOvershoot = 0.01;
  /// Seed of every RNG of a search (see the file comment); 0: a seed from std::random_device
  /// (nondeterministic).
  std::uint32_t seed = 1;
};

/// Names accepted by PlannerOptions::algorithm: RRTConnect, RRT, RRTstar, PRM, BITstar, KPIECE1, …
const std::vector<std::string>& plannerNames();

/// Throws LoadError naming the option when the algorithm is unknown (the message lists the known
/// names) or a number is outside the range given at its member, e.g. element "planner resolution",
/// reason "is 1e-09 rad (must be finite and ≥ 1e-06 rad)".
void checkPlannerOptions(const PlannerOptions& options);

/// Why a configuration is invalid for the planner, or that it is valid.
struct StateCheck {
  bool valid = true;
  int joint = -1;          ///< first joint outside its limits, −1 if none
  bool collision = false;  ///< some pair closer than the clearance
  CollisionPair pair;      ///< the pair, when collision
  std::string reason;      ///< empty when valid, else e.g. "panda_joint4 = 0.0166 above its upper
                           ///< limit -0.0698" or "panda_hand_collision_0 (panda_hand) within
                           ///< 0 m of obstacle 'Cube1'"
};

struct PlanResult {
  bool success = false;
  std::string status;         ///< OMPL's status ("Exact solution", "Timeout", …) or the invalid
                              ///< start or goal
  std::vector<VectorX> path;  ///< start, waypoints, goal (size nq each); empty when no success
  double planningTime = 0.0;  ///< [s] the planner's search
  double simplifyTime = 0.0;  ///< [s]
  double totalTime = 0.0;     ///< [s] the whole query: checks, setup, search, simplification
  double cpuTime = 0.0;       ///< [s] CPU time of the calling thread over the whole query (on a
                              ///< loaded machine: below totalTime)
  int attempts = 0;           ///< searches run (each failed verification adds one)
  double resolution = 0.0;    ///< [rad] planning resolution of the last search
  long statesChecked = 0;     ///< collision queries: search, simplification, verification
  long exactChecks = 0;       ///< of those, decided by the exact check (the sphere model's
                              ///< unknown band, and the final check of the path)
  int exactRejections = 0;    ///< paths the sphere model passed and the exact check rejected
  /// The same inputs and seed give this result again, on any machine and thread: false when a
  /// time limit ended the search, the simplification or the verification (or may have), for
  /// seed = 0 and for the planners whose threads race (PRM, PRMstar, SPARS, SPARStwo).
  bool reproducible = true;
};

/// A planner on one robot and collision world (both must outlive it). Holds its own kinematics and
/// collision workspaces: one per thread.
class JointSpacePlanner {
 public:
  /// Throws LoadError for bad options (checkPlannerOptions), a floating-base model or a joint
  /// without finite limits.
  JointSpacePlanner(const Model& model, const CollisionModel& collision, PlannerOptions options);
  ~JointSpacePlanner();
  JointSpacePlanner(JointSpacePlanner&&) noexcept;
  JointSpacePlanner& operator=(JointSpacePlanner&&) noexcept;

  const PlannerOptions& options() const;

  /// A collision-free path from start to goal (size nq each) with obstacles frozen at their poses
  /// at `time` [s]. An invalid start or goal is reported in status without searching.
  PlanResult plan(const VectorX& start, const VectorX& goal, double time = 0.0);
  /// The same to the first reachable of several goal configurations (IK solutions of one pose).
  PlanResult plan(const VectorX& start, const std::vector<VectorX>& goals, double time = 0.0);

  /// Validity of one configuration as plan() judges it, with the reason when invalid.
  StateCheck checkState(const VectorX& q, double time = 0.0);
  /// Whether the straight joint-space segment from a to b is valid when checked at spacing
  /// `resolution` [rad] (the planner's own when ≤ 0), both ends included; false also when the
  /// check does not end within the planner's time limit.
  bool checkMotion(const VectorX& a, const VectorX& b, double time = 0.0, double resolution = 0.0);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One query with a planner made for it.
PlanResult planPath(const Model& model, const CollisionModel& collision, const VectorX& start,
                    const VectorX& goal, const PlannerOptions& options = {}, double time = 0.0);

}  // namespace cosmos
