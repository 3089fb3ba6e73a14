// `cosmos benchmark mbm DIR`: the MotionBenchMaker problems (shared/benchmarks/mbm/README.md) read
// from their JSON files, judged with our collision model against validity.json, then (a) planned
// with OMPL alone: per-family plan success rate, median and 95th-percentile planning time; and (b)
// executed in closed loop: the problem as a world (mbmProblemWorld) run as an episode — planner
// intermediate goals, FIRAS on every link, the khatib controller on the simulated Panda — reached
// when every joint is within 0.05 rad of the goal for 0.2 s without any contact.
#pragma once

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "app/world.hpp"
#include "planner/mbm.hpp"

namespace cosmos {

struct MbmBenchmarkOptions {
  std::string dir;     ///< the benchmark folder: index.json, FAMILY.json, panda_spheres.json,
                       ///< validity.json
  std::string robot;   ///< URDF of the Panda with its hand (fingers fixed at MBM's 0.065 m)
  std::string family;  ///< only this family; empty: every family of index.json
  int limit = 0;       ///< the first N problems of each family; 0: all
  int jobs = 1;        ///< worker threads (plans stay the same only with 1, see planner.hpp)
  PlannerOptions planner;
  double recheckResolution = 1.0 / 320.0;  ///< [rad] dense re-check of every path; 0: none
  bool closedLoop = true;                  ///< also run every valid problem in closed loop
  double duration = 30.0;                  ///< [s] simulated time allowed per closed-loop run
  /// Planner of the closed loop (`planner.clearance` is its planning clearance); its mode:
  /// always (default) follows a route of waypoints at most waypoint_step apart even when the
  /// straight route is clear; auto goes straight to the goal then.
  PlannerMode closedLoopPlanner = PlannerMode::Always;
  double closedLoopClearance = 0.01;  ///< [m] planning clearance in closed loop
};

/// A problem as a world: the Panda with its hand at the origin, the obstacles, start = q0, one
/// joint-space goal (0.05 rad, 0.2 s dwell), the khatib pose task toward the hand's pose on the
/// way (W_max = 1 rad/s), default fields (ρ0 = 0.1 m, goal-consistent ranges), the planner
/// section from `options` with waypoints 0.1 rad apart passed at 0.12 rad, success = goal
/// reached without contact. `urdf` is the robot file, `disabledPairs` the SRDF's.
WorldSpec mbmProblemWorld(const MbmProblem& problem, const std::string& urdf,
                          const std::vector<std::pair<std::string, std::string>>& disabledPairs,
                          const MbmBenchmarkOptions& options, const std::string& file);

/// One problem in closed loop.
struct MbmClosedLoopOutcome {
  bool run = false;      ///< false: skipped (invalid start or goal) or closed loop off
  bool success = false;  ///< goal reached, no contact
  bool collided = false;
  double timeToGoal = -1.0;   ///< [s] simulated, −1 when not reached
  double minClearance = 0.0;  ///< [m] smallest link–obstacle distance (capped at the query range)
  int plans = 0, replans = 0, stalls = 0;
  double planningTime = 0.0;  ///< [s] planner calls in the episode
  std::string failure;        ///< the first failed criterion
};

/// Per-family closed-loop figures (the "all" row pools every problem).
struct MbmClosedLoopSummary {
  std::string family;
  int runs = 0, successes = 0, collisions = 0;
  double successRate = 0.0;
  double timeToGoalMedian = 0.0;  ///< [s] over the successful runs
  double minClearanceMin = 0.0;   ///< [m] over every run
  int replans = 0;
};

/// validity.json's verdict under the `urdf_capsule` model.
struct MbmReferenceValidity {
  bool startValid = true;
  bool goalValid = true;
};

struct MbmBenchmarkReport {
  std::vector<MbmOutcome> outcomes;              ///< in file order, family by family
  std::vector<MbmClosedLoopOutcome> closedLoop;  ///< aligned with outcomes
  std::vector<MbmFamilySummary> summaries;       ///< summarizeMbm(outcomes): families, then "all"
  std::vector<MbmClosedLoopSummary> closedLoopSummaries;  ///< same rows
  int validityStates = 0;  ///< start and goal states compared with validity.json
  int validityAgreements = 0;
  std::vector<std::string>
      validityDisagreements;  ///< "ID start: ours valid, validity.json invalid"
  double wallTime = 0.0;      ///< [s]
};

/// The family names of DIR/index.json ("families" keys), in file order.
std::vector<std::string> loadMbmFamilyNames(const std::string& dir);
/// The problems of one family file. Throws LoadError naming the file, the problem and the field.
std::vector<MbmProblem> loadMbmFamily(const std::string& file);
/// The SRDF link pairs never checked for self-collision (panda_spheres.json,
/// self_collision.disabled_pairs).
std::vector<std::pair<std::string, std::string>> loadMbmDisabledPairs(const std::string& file);
/// validity.json's `urdf_capsule` verdicts by problem id.
std::map<std::string, MbmReferenceValidity> loadMbmValidity(const std::string& file);

/// Loads, judges and plans every selected problem. `progress(done, total)` after each problem.
MbmBenchmarkReport runMbmBenchmark(const MbmBenchmarkOptions& options,
                                   const std::function<void(int, int)>& progress = {});

/// The per-family table, the validity comparison and the skipped problems, as plain text.
std::string formatMbmReport(const MbmBenchmarkReport& report, const MbmBenchmarkOptions& options);

/// {"families": {name: {"problems", "skipped", "plan_success", "plan_time_median",
/// "plan_time_p95", "plan_cpu_time_median", "states_checked_median", "recheck_failures",
/// "closed_loop_success", "collisions", "time_to_goal_median", "min_clearance_min", "replans"}},
/// "all": {…the same pooled…}, "problems": [{"id", "plan_success", "plan_time", "plan_cpu_time",
/// "states_checked", "recheck_valid", "attempts", "closed_loop_success", "collided",
/// "time_to_goal", "min_clearance", "replans", "stalls", "failure"}], "skipped": [{"id",
/// "reason"}], "validity": {"states", "agree", "disagreements"}, "planner": {…options…}}. Times
/// in seconds, distances in metres; closed-loop keys are null when the closed loop was off.
nlohmann::json mbmReportJson(const MbmBenchmarkReport& report, const MbmBenchmarkOptions& options);

}  // namespace cosmos
