// MotionBenchMaker problems (Chamzas et al., RA-L 2022, as packed by VAMP; see
// shared/benchmarks/mbm/README.md): a start and a goal configuration of the Panda among box and
// cylinder obstacles. This file holds the problems once read (the JSON files are read by the app,
// app/commands/benchmark_command.hpp: nothing below app parses files other than URDF, meshes and
// octomaps), planning one, and the per-family statistics of the benchmark.
#pragma once

#include <string>
#include <vector>

#include "collision/collision_model.hpp"
#include "planner/planner.hpp"

namespace cosmos {

struct MbmObstacle {
  std::string name;
  Shape shape;
  SE3 pose;  ///< X_world,shape (world = robot base panda_link0)
};

struct MbmProblem {
  std::string id;  ///< "family/NNNN"
  std::string family;
  VectorX start, goal;  ///< joint angles [rad], panda_joint1 … 7
  std::vector<MbmObstacle> obstacles;
};

/// The robot's collision model with the problem's obstacles added.
CollisionModel mbmWorld(const CollisionModel& robot, const MbmProblem& problem);

/// What planning one problem gave.
struct MbmOutcome {
  std::string id, family;
  bool skipped = false;                      ///< start or goal invalid under our model: not planned
  std::string skipReason;                    ///< "start: …" or "goal: …" (StateCheck::reason)
  bool startValid = true, goalValid = true;  ///< our model's verdicts (limits + collision at 0 m)
  bool planSuccess = false;
  double planTime = 0.0;     ///< [s] the whole query (PlanResult::totalTime)
  double planCpuTime = 0.0;  ///< [s] its CPU time (PlanResult::cpuTime)
  long statesChecked = 0;
  long exactChecks = 0;     ///< of those, decided by the exact check (PlanResult::exactChecks)
  int exactRejections = 0;  ///< paths the final exact check rejected (PlanResult::exactRejections)
  int attempts = 0;    ///< searches (PlanResult::attempts: > 1 when a path failed verification)
  std::string status;  ///< PlanResult::status
  std::vector<VectorX> path;
  /// The path re-checked at a finer resolution (planMbmProblem's recheckResolution, the
  /// planner's clearance): false when some re-checked state is invalid; true when not re-checked.
  bool recheckValid = true;
};

/// Judges start and goal with the planner's state check at zero clearance (the validity.json
/// `urdf_capsule` rule: limits inclusive, no contact), then plans when both are valid, and
/// re-checks a found path at recheckResolution [rad] (0: no re-check).
MbmOutcome planMbmProblem(const Model& model, const CollisionModel& robot,
                          const MbmProblem& problem, const PlannerOptions& options,
                          double recheckResolution = 0.0);

struct MbmFamilySummary {
  std::string family;
  int problems = 0;                ///< in the family (as loaded)
  int skipped = 0;                 ///< start or goal invalid under our model
  int planSuccesses = 0;           ///< among problems − skipped
  double planSuccessRate = 0.0;    ///< planSuccesses / (problems − skipped); 0 when none planned
  double planTimeMedian = 0.0;     ///< [s] over the planned problems, failures at their time spent
  double planTimeP95 = 0.0;        ///< [s] same, 95th percentile (nearest rank)
  double planCpuTimeMedian = 0.0;  ///< [s] median CPU time of the same queries
  double statesCheckedMedian = 0.0;
  int recheckFailures = 0;  ///< planned paths whose re-check found an invalid state
  /// Σ exactChecks / Σ statesChecked over the planned problems: the share of states the
  /// planner's sphere model left to the exact check (0 when none was checked).
  double exactCheckShare = 0.0;
  int exactRejections = 0;  ///< Σ exactRejections: paths replanned with the exact check alone
};

/// Per family, in order of first appearance; then one "all" row pooling every problem.
std::vector<MbmFamilySummary> summarizeMbm(const std::vector<MbmOutcome>& outcomes);

/// Nearest-rank percentile p ∈ (0, 100] of the values (0 for none).
double percentile(std::vector<double> values, double p);

}  // namespace cosmos
