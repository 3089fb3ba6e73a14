// `cosmos batch` and `cosmos merge` on the command line: progress, table, report files, exit codes.
#pragma once

#include <string>
#include <vector>

#include "app/batch.hpp"

namespace cosmos {

struct BatchArguments {
  BatchOptions options;
  std::string shard;   ///< "K/N", empty = the whole batch
  std::string report;  ///< report JSON, also the resume point
  std::string junit;   ///< JUnit XML
  bool quiet = false;  ///< no progress, no table
};

/// Runs the batch (resuming from an existing --report). Returns 0 when every run of the shard
/// finished as its world expects, 1 otherwise. Throws LoadError for bad input.
int runBatchCommand(BatchArguments arguments);

/// Merges shard reports; writes the merged report and JUnit XML when asked. Returns 0 when the
/// merged batch is complete and every run finished as expected, 1 otherwise.
int runMergeCommand(const std::vector<std::string>& reports, const std::string& out,
                    const std::string& junit);

}  // namespace cosmos
