// `cosmos benchmark mbm DIR`: the MotionBenchMaker problems (shared/benchmarks/mbm/README.md) read
// from their JSON files, judged with our collision model against validity.json, and planned with
// OMPL alone: per-family plan success rate, median and 95th-percentile planning time.
#pragma once

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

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
};

/// validity.json's verdict under the `urdf_capsule` model.
struct MbmReferenceValidity {
  bool startValid = true;
  bool goalValid = true;
};

struct MbmBenchmarkReport {
  std::vector<MbmOutcome> outcomes;         ///< in file order, family by family
  std::vector<MbmFamilySummary> summaries;  ///< summarizeMbm(outcomes): families, then "all"
  int validityStates = 0;                   ///< start and goal states compared with validity.json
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
/// "plan_time_p95", "plan_cpu_time_median", "states_checked_median", "recheck_failures"}},
/// "all": {…the same pooled…}, "problems": [{"id", "plan_success", "plan_time", "plan_cpu_time",
/// "states_checked", "recheck_valid", "attempts"}], "skipped": [{"id", "reason"}], "validity":
/// {"states", "agree", "disagreements"}, "planner": {…options…}}. Times in seconds. The issue's
/// closed-loop fields come with the closed loop.
nlohmann::json mbmReportJson(const MbmBenchmarkReport& report, const MbmBenchmarkOptions& options);

}  // namespace cosmos
