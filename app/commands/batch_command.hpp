// `cosmos batch` and `cosmos merge` on the command line: progress, table, report files, exit codes.
#pragma once

#include <string>
#include <vector>

#include "app/commands/batch.hpp"

namespace cosmos {

/// Failures of a batch that get a replay page in its HTML report.
constexpr int kReplayedFailures = 20;

struct BatchArguments {
  BatchOptions options;
  std::string shard;   ///< "K/N", empty = the whole batch
  std::string report;  ///< report JSON, also the resume point
  std::string junit;   ///< JUnit XML
  std::string html;    ///< HTML report REPORT.html, failures' replay pages in REPORT.replays/
  bool quiet = false;  ///< no progress, no table
};

/// Runs the batch (resuming from an existing --report). With --html, re-runs the first
/// kReplayedFailures runs not as expected with recording (a run depends only on its world and
/// seed) and writes their replay pages as REPORT.replays/WORLD_seedN.html beside the report, then
/// the report itself (batchReportHtml). Returns 0 when every run of the shard finished as its
/// world expects, 1 otherwise. Throws LoadError for bad input.
int runBatchCommand(BatchArguments arguments);

/// Merges shard reports; writes the merged report and JUnit XML when asked. Returns 0 when the
/// merged batch is complete and every run finished as expected, 1 otherwise.
int runMergeCommand(const std::vector<std::string>& reports, const std::string& out,
                    const std::string& junit);

}  // namespace cosmos
