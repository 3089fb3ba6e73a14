// Every JSON file cosmos reads — run files, batch reports, MotionBenchMaker files, dynamics states
// — refuses a number too large for a double with a LoadError naming the file (the JSON parser
// throws out_of_range for it, not parse_error: the run-file fuzz harness found it aborting cosmos
// replay).
#include <gtest/gtest.h>

#include "app/commands/batch.hpp"
#include "app/commands/benchmark_command.hpp"
#include "app/output/run_file.hpp"
#include "core/error.hpp"
#include "temp_dir.hpp"

namespace cosmos {
namespace {

template <typename Read>
void expectOverflowRefused(const std::string& path, Read read) {
  try {
    read(path);
    FAIL() << "no error for " << path;
  } catch (const LoadError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(e.reason().find("number overflow parsing '1e999'"), std::string::npos) << e.what();
  }
}

TEST(JsonInput, ANumberBeyondDoubleIsALoadErrorNamingTheFile) {
  test::TempDir tmp;
  const std::string file = tmp.write("big.json", "1e999");
  expectOverflowRefused(file, readRunFile);
  expectOverflowRefused(file, readBatchReport);
  expectOverflowRefused(file, loadMbmFamily);
  const test::CommandResult dynamics = test::runCosmos(
      "dynamics " + std::string(COSMOS_ROBOTS_DIR) + "/planar3.urdf --states " + file);
  EXPECT_EQ(dynamics.exitCode, 2);
  EXPECT_NE(dynamics.out.find(file + ": malformed JSON: "), std::string::npos) << dynamics.out;
}

}  // namespace
}  // namespace cosmos
