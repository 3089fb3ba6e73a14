// `cosmos batch` and `cosmos merge`: every world × seed run in parallel, reported as a table, a
// JSON report, JUnit XML and CSV; a deterministic shard of the runs for cluster array jobs; shard
// reports merged into one; an interrupted batch resumed from its report.
//
// Runs are numbered world-major: run i is world i / seeds with seed first + i % seeds. Shard K/N
// (0 ≤ K < N) takes the runs with i mod N = K, so that every shard gets a share of every world and
// the union of the N shards is the whole batch. Each run depends only on its world and seed (the
// episode is deterministic and uses its own Data), so a run's result does not depend on the
// number of threads, on the shard it ran in, or on resuming: only wall_time and real_time_factor
// differ.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace cosmos {

struct BatchOptions {
  std::vector<std::string> worlds;  ///< world files, as given
  int seeds = 10;                   ///< seeds per world
  std::uint64_t firstSeed = 0;      ///< seeds firstSeed … firstSeed + seeds − 1
  std::string controller;           ///< law overriding every world's (empty: each world's)
  int shardIndex = 0;               ///< K of --shard K/N
  int shardCount = 1;               ///< N
  int jobs = 1;                     ///< worker threads
  std::string csvDir;               ///< per-run trajectory CSV files (empty: none)
};

/// One finished run: its place in the batch and its summary (app/output/run_file.hpp summaryJson).
struct BatchRun {
  int index = 0;
  int world = 0;
  std::uint64_t seed = 0;
  nlohmann::json summary;
};

struct BatchReport {
  BatchOptions options;            ///< the batch's definition (jobs and csvDir are not part of it)
  std::vector<std::string> names;  ///< world names, per world
  int totalRuns = 0;               ///< runs of the whole (unsharded) batch
  std::vector<BatchRun> runs;      ///< finished runs of this report, by index
  double wallTime = 0.0;           ///< [s], summed over the sessions that made the report
};

/// Called after each run: runs finished so far (resumed ones included), runs of this shard, the
/// run.
using BatchProgress = std::function<void(int done, int total, const BatchRun& run)>;

/// Indices of the runs of shard K/N of a batch of `totalRuns`.
std::vector<int> shardRuns(int totalRuns, int shardIndex, int shardCount);

/// Loads every world (throws WorldError listing every problem of every file), then runs the
/// shard's runs not already in `resume` (a report of the same batch, or null) on `options.jobs`
/// threads. A run that throws is kept as a failed run (errorSummary). `save` is called with the
/// report so far when the first run finishes, then at most once a second, and at the end.
BatchReport runBatch(const BatchOptions& options, const BatchReport* resume,
                     const BatchProgress& progress = {},
                     const std::function<void(const BatchReport&)>& save = {});

/// Whether every run of the report met its world's expectation (success, or failure when the world
/// expects it).
bool batchPassed(const BatchReport& report);

/// The report as JSON (worlds/RUN_FORMAT.md "Batch reports").
nlohmann::json batchJson(const BatchReport& report);
/// Reads a report written by batchJson. Throws LoadError naming `file` for anything else.
BatchReport batchFromJson(const nlohmann::json& json, const std::string& file);
BatchReport readBatchReport(const std::string& path);

/// True when two reports belong to the same batch (worlds, seeds, controller; shards may differ).
bool sameBatch(const BatchReport& a, const BatchReport& b);

/// The shard reports as one: the same batch, runs by index, duplicates (the same run in two
/// reports) kept once. Throws LoadError when the reports are of different batches.
BatchReport mergeReports(const std::vector<BatchReport>& reports,
                         const std::vector<std::string>& files);

/// Per world: runs, passed, success rate, collisions, clearance and time-to-goal percentiles;
/// then every failure with the command that reproduces it.
std::string formatBatchTable(const BatchReport& report);

/// One row per run with the summary's scalar keys (index, world, seed, success, as_expected,
/// reached, goals, time_to_goal, collisions, min_clearance, peak_torque, saturations, sim_time,
/// wall_time, real_time_factor).
std::string batchRunsCsv(const BatchReport& report);

/// The file name stem of a run's own files (CSV, replay page): WORLD_seedN, the world's name
/// prefixed by its index when two worlds of the batch share a name.
std::string runFileStem(const BatchReport& report, const BatchRun& run);

/// The start of a report page up to <body>: the title (escaped) and the inline style of the batch
/// report (tables, .pass / .fail colours, .note), shared by the MotionBenchMaker failure index.
std::string reportPageHead(const std::string& title);

/// The report as one self-contained HTML page (inline style, no script): the per-world table
/// (runs, as expected, rate, collisions, clearance p5 / p50, time to goal p50 / p95) and every
/// run not as expected with its reason, the command that reproduces it and, when `replays` has
/// its index, a link to its replay page (the href, relative to the report). When there are more
/// failures than `replayLimit`, the page says that only the first ones have a replay. Text is
/// escaped (escapeMarkup).
std::string batchReportHtml(const BatchReport& report, const std::map<int, std::string>& replays,
                            int replayLimit);

/// JUnit XML: one testsuite per world, one testcase per run ("seed N"); failures with their
/// reasons, expected failures as skipped.
std::string junitXml(const BatchReport& report);

}  // namespace cosmos
