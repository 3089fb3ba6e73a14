// Writing output files so that a reader never sees a half-written one and an old file is never lost
// to a failed write: the text goes to a temporary file beside the target, which is then renamed.
//
// A temporary is named `TARGET.tmp-cosmos-PID`. A process killed between writing and renaming
// leaves it behind; the next process that writes into the same folder removes the temporaries of
// processes that no longer run (once per folder and process), so kills leave no debris for long.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace cosmos {

/// Writes `text` to `path` atomically. Throws LoadError naming the path on failure.
void writeFileAtomically(const std::string& path, const std::string& text);

/// Writes a set of files that belong together (path, text), the first being the set's index (a
/// run's FILE.csv beside FILE.pairs.csv and FILE.events.csv): every file is written to its
/// temporary first, then the old index is removed, the others renamed in, and the index renamed
/// in last. A reader that opens the set through its index therefore never sees a mixed set, even
/// if the writer is killed half-way: without the index there is no set. Throws LoadError naming
/// the path on failure; then no temporary is left.
void writeFileSetAtomically(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace cosmos
