// Atomic outputs: a temporary beside the target, renamed; the temporaries of killed writers
// removed by the next writer into the folder; a set of files replaced whole or not at all.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "app/output/atomic_file.hpp"
#include "core/error.hpp"
#include "temp_dir.hpp"

namespace cosmos {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> namesIn(const fs::path& folder) {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(folder))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The pid of a child process that has exited (and been reaped): no process runs under it now.
pid_t deadPid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  return child;
}

TEST(AtomicFile, WritesReplacesAndLeavesNoTemporary) {
  test::TempDir tmp;
  const std::string path = tmp.file("a.txt");
  writeFileAtomically(path, "one");
  writeFileAtomically(path, "two");
  EXPECT_EQ(test::readText(path), "two");
  EXPECT_EQ(namesIn(tmp.path()), std::vector<std::string>{"a.txt"});
  try {
    writeFileAtomically(tmp.file("missing/a.txt"), "x");
    FAIL() << "wrote into a missing folder";
  } catch (const LoadError& e) {
    EXPECT_EQ(std::string(e.what()),
              tmp.file("missing/a.txt") + ": cannot write: No such file or directory");
  }
}

TEST(AtomicFile, TemporariesOfDeadWritersAreRemovedByTheNextWriter) {
  test::TempDir tmp;
  // Left by a writer killed before its rename, by an old version (no pid), and by a live writer.
  const std::string dead = "run.csv.tmp-cosmos-" + std::to_string(deadPid());
  const std::string live = "report.json.tmp-cosmos-" + std::to_string(getppid());
  tmp.write(dead, "partial");
  tmp.write("old.json.tmp-cosmos", "partial");
  tmp.write(live, "being written");
  writeFileAtomically(tmp.file("other.txt"), "x");
  EXPECT_EQ(namesIn(tmp.path()), (std::vector<std::string>{"other.txt", live}));
}

TEST(AtomicFile, ASetIsReplacedWholeOrNotAtAll) {
  test::TempDir tmp;
  const std::string index = tmp.file("run.csv"), pairs = tmp.file("run.pairs.csv");
  writeFileSetAtomically({{index, "old index"}, {pairs, "old pairs"}});
  writeFileSetAtomically({{index, "new index"}, {pairs, "new pairs"}});
  EXPECT_EQ(test::readText(index), "new index");
  EXPECT_EQ(test::readText(pairs), "new pairs");
  // A member that cannot be written: the set stays as it was, and no temporary is left.
  EXPECT_THROW(writeFileSetAtomically({{index, "x"}, {tmp.file("no/such.csv"), "y"}}), LoadError);
  EXPECT_EQ(test::readText(index), "new index");
  EXPECT_EQ(test::readText(pairs), "new pairs");
  EXPECT_EQ(namesIn(tmp.path()), (std::vector<std::string>{"run.csv", "run.pairs.csv"}));
}

}  // namespace
}  // namespace cosmos
