// `cosmos benchmark mbm DIR`: the MotionBenchMaker problems (shared/benchmarks/mbm/README.md) read
// from their JSON files, judged with our collision model against validity.json, then (a) planned
// with OMPL alone: per-family plan success rate, median and 95th-percentile planning time; and (b)
// executed in closed loop: the problem as a world (mbmProblemWorld) run as an episode — planner
// intermediate goals, FIRAS on every link, the khatib controller on the simulated Panda — reached
// when every joint is within 0.05 rad of the goal for 0.2 s without any contact.
//
// Any folder of problems in the MotionBenchMaker neutral JSON format runs: index.json,
// validity.json and panda_spheres.json are optional (the families are then the folder's family
// files, the start/goal verdicts ours alone, the self-collision exclusions the Panda SRDF's), and
// the report says so. Failures can be looked at: --html writes the replay page of every
// closed-loop failure, recorded as it ran, and --export-worlds every problem as a world file that
// `cosmos run` executes with the benchmark's closed loop.
#pragma once

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "app/world/world.hpp"
#include "planner/mbm.hpp"

namespace cosmos {

struct MbmBenchmarkOptions {
  std::string dir;     ///< the benchmark folder: FAMILY.json files; optional index.json,
                       ///< panda_spheres.json, validity.json
  std::string robot;   ///< URDF of the Panda with its hand (fingers fixed at MBM's 0.065 m)
  std::string family;  ///< only this family; empty: every family of index.json
  int limit = 0;       ///< the first N problems of each family; 0: all
  int jobs = 1;        ///< worker threads (plans do not depend on them, see planner.hpp)
  PlannerOptions planner;
  double recheckResolution = 1.0 / 320.0;  ///< [rad] dense re-check of every path; 0: none
  bool closedLoop = true;                  ///< also run every valid problem in closed loop
  double duration = 30.0;                  ///< [s] simulated time allowed per closed-loop run
  /// Planner of the closed loop (`planner.clearance` is its planning clearance); its mode:
  /// always (default) follows a route of waypoints at most waypoint_step apart even when the
  /// straight route is clear; auto goes straight to the goal then.
  PlannerMode closedLoopPlanner = PlannerMode::Always;
  double closedLoopClearance = 0.01;  ///< [m] planning clearance in closed loop
  double modelError = 0.0;            ///< robot.model_error of every closed-loop world
  double payload = 0.0;         ///< [kg] robot.payload at the hand's operational point; 0: none
  bool payloadUnknown = false;  ///< the controller's model lacks the payload
  /// Folder for the replay pages of the closed-loop failures, mbmFileStem(…).html, and their
  /// index.html (empty: none). The failing runs are recorded as they run (exact with any jobs).
  std::string html;
  /// Folder for every selected problem as a world file, mbmFileStem(…).yaml (empty: none).
  std::string exportWorlds;
};

/// The file name stem of a problem's replay page and world file: FAMILY_N for the id FAMILY/N,
/// FAMILY_ID otherwise, every character but letters, digits, '.', '-' and '_' as '_'.
std::string mbmFileStem(const std::string& family, const std::string& id);

/// The self-collision exclusions of the Panda SRDF (robowflex_resources / VAMP panda.srdf: its
/// "Adjacent", "Never" and "Default" pairs), as panda_spheres.json lists them: used when a folder
/// has no panda_spheres.json.
const std::vector<std::pair<std::string, std::string>>& pandaSrdfDisabledPairs();

/// A problem as a world: the Panda with its hand at the origin, the obstacles, start = q0, one
/// joint-space goal (0.05 rad, 0.2 s dwell), the khatib pose task toward the hand's pose on the
/// way (W_max = 1 rad/s), default fields (ρ0 = 0.1 m, goal-consistent ranges), the planner
/// section from `options` with waypoints 0.1 rad apart followed by a carrot at 2 rad/s at most
/// 0.2 rad ahead, the options' model error and payload (at the hand's operational point), success
/// = goal reached without contact. `urdf` is the robot file, `disabledPairs` the SRDF's.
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
  bool planned = false;       ///< some planner call gave a route
  std::string replay;         ///< its replay page, a file name in MbmBenchmarkOptions::html
};

/// Why a closed-loop run failed: "collided", "no plan" (no planner call gave a route), "stalled"
/// or "not reached"; "" for a success.
std::string mbmFailureKind(const MbmClosedLoopOutcome& outcome);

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
      validityDisagreements;          ///< "ID start: ours valid, validity.json invalid"
  double wallTime = 0.0;              ///< [s]
  bool familiesFromIndex = true;      ///< false: no index.json, the folder's family files
  bool validityFromFile = true;       ///< false: no validity.json, our verdicts only
  bool disabledPairsFromFile = true;  ///< false: no panda_spheres.json, pandaSrdfDisabledPairs()
  int worldsExported = 0;             ///< world files written (--export-worlds)
  std::vector<std::string> worldsNotExported;  ///< "ID: why", a world cosmos validate refuses
  int replaysWritten = 0;                      ///< replay pages written (--html)
};

/// The family names of DIR/index.json ("families" keys), in file order; without index.json, the
/// stems of the DIR/*.json files whose "format" is "mbm-neutral-json/1", sorted. Throws LoadError
/// when there are none.
std::vector<std::string> loadMbmFamilyNames(const std::string& dir);
/// The problems of one family file. Throws LoadError naming the file, the problem and the field.
std::vector<MbmProblem> loadMbmFamily(const std::string& file);
/// The SRDF link pairs never checked for self-collision (panda_spheres.json,
/// self_collision.disabled_pairs).
std::vector<std::pair<std::string, std::string>> loadMbmDisabledPairs(const std::string& file);
/// validity.json's `urdf_capsule` verdicts by problem id.
std::map<std::string, MbmReferenceValidity> loadMbmValidity(const std::string& file);

/// Loads, judges and plans every selected problem and runs the valid ones in closed loop; writes
/// the world files first (each read back by loadWorld: one it refuses, e.g. a goal outside the
/// URDF's limits, is removed and listed), and the replay pages as the failures finish, then their
/// index. `progress(done, total)` after each problem.
MbmBenchmarkReport runMbmBenchmark(const MbmBenchmarkOptions& options,
                                   const std::function<void(int, int)>& progress = {});

/// The index of the replay pages (MbmBenchmarkOptions::html): every closed-loop failure with its
/// kind, first failed criterion, plans, stalls, minimum clearance and a link to its page, on the
/// batch report's page style (reportPageHead).
std::string mbmFailuresHtml(const MbmBenchmarkReport& report, const MbmBenchmarkOptions& options);

/// The optional files that were absent, the per-family table, the validity comparison, the
/// skipped problems and failures, and the world files and replay pages written, as plain text.
std::string formatMbmReport(const MbmBenchmarkReport& report, const MbmBenchmarkOptions& options);

/// {"families": {name: {"problems", "skipped", "plan_success", "plan_time_median",
/// "plan_time_p95", "plan_cpu_time_median", "states_checked_median", "recheck_failures",
/// "closed_loop_success", "collisions", "time_to_goal_median", "min_clearance_min", "replans"}},
/// "all": {…the same pooled…}, "problems": [{"id", "plan_success", "plan_time", "plan_cpu_time",
/// "states_checked", "recheck_valid", "attempts", "closed_loop_success", "collided",
/// "time_to_goal", "min_clearance", "replans", "stalls", "failure"}], "skipped": [{"id",
/// "reason"}], "validity": {"source" ("validity.json" or "computed"), "states", "agree",
/// "disagreements"}, "planner": {…options…}}. Times
/// in seconds, distances in metres; closed-loop keys are null when the closed loop was off.
nlohmann::json mbmReportJson(const MbmBenchmarkReport& report, const MbmBenchmarkOptions& options);

}  // namespace cosmos
