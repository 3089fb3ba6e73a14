// `cosmos batch` and `cosmos merge`: shards run as separate processes merge into the unsharded
// batch run for run, a killed batch resumes without redoing finished runs, results do not depend
// on the number of threads, and the report, JUnit and CSV outputs say what happened.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "app/commands/batch.hpp"
#include "temp_dir.hpp"

namespace cosmos {
namespace {

const std::string kRobots = COSMOS_ROBOTS_DIR;

const std::string kWorlds = COSMOS_WORLDS_DIR;

// A PUMA reach past a box whose position is drawn from the seed (the bundled PUMA base:
// worlds/common/puma560.yaml), with the given success criteria.
std::string reachWorld(const std::string& name, const std::string& success) {
  return "name: " + name + "\ninclude: " + kWorlds +
         "/common/puma560.yaml\n"
         "obstacles:\n"
         "  box: {type: box, size: [0.2, 0.2, 0.3], position: [0.62, -0.05, 0.45],\n"
         "        random: {position: [0.03, 0.03, 0]}}\n"
         "goals: [{position: [0.55, 0.45, 0.5], random: {position: [0.02, 0.02, 0.02]}}]\n" +
         success;
}

class BatchCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    pass = tmp.write("pass.yaml", reachWorld("reach", "success: {min_clearance: 0.01}\n"));
    slow = tmp.write("slow.yaml",
                     reachWorld("slow", "success: {within: 1, expect: fail, reason: too far}\n"));
  }
  test::TempDir tmp;
  std::string pass, slow;
};

// The summary without the keys that measure the machine rather than the run.
nlohmann::json deterministic(nlohmann::json summary) {
  summary.erase("wall_time");
  summary.erase("real_time_factor");
  return summary;
}

void expectSameRuns(const BatchReport& a, const BatchReport& b) {
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (std::size_t k = 0; k < a.runs.size(); ++k) {
    EXPECT_EQ(a.runs[k].index, b.runs[k].index);
    EXPECT_EQ(a.runs[k].seed, b.runs[k].seed);
    EXPECT_EQ(deterministic(a.runs[k].summary), deterministic(b.runs[k].summary))
        << "run " << a.runs[k].index;
  }
}

TEST(ShardRuns, EveryRunInExactlyOneShard) {
  for (const int n : {1, 2, 3, 7}) {
    std::multiset<int> all;
    for (int k = 0; k < n; ++k) {
      for (const int i : shardRuns(20, k, n)) all.insert(i);
    }
    ASSERT_EQ(all.size(), 20u) << n;
    for (int i = 0; i < 20; ++i) EXPECT_EQ(all.count(i), 1u) << i;
  }
}

TEST_F(BatchCommand, ShardsAsSeparateProcessesMergeIntoTheUnshardedBatch) {
  const std::string worlds = pass + " " + slow + " --seeds 4";
  const test::CommandResult whole =
      test::runCosmos("batch " + worlds + " --jobs 2 --report " + tmp.file("whole.json"));
  ASSERT_EQ(whole.exitCode, 0) << whole.out;
  // Three shards at once, each its own process, as an array job would start them.
  std::vector<FILE*> shards;
  for (int k = 0; k < 3; ++k) {
    const std::string command = std::string(COSMOS_EXE) + " batch " + worlds + " --jobs 1" +
                                " --shard " + std::to_string(k) + "/3 --quiet --report " +
                                tmp.file("shard" + std::to_string(k) + ".json") + " 2>&1";
    shards.push_back(popen(command.c_str(), "r"));
  }
  for (FILE* p : shards) {
    char buffer[256];
    while (std::fgets(buffer, sizeof(buffer), p) != nullptr) {
    }
    EXPECT_EQ(WEXITSTATUS(pclose(p)), 0);
  }
  const BatchReport shard1 = readBatchReport(tmp.file("shard1.json"));
  EXPECT_EQ(shard1.runs.size(), 3u);  // runs 1, 4, 7 of 8
  EXPECT_EQ(shard1.runs.front().index, 1);
  const test::CommandResult merged =
      test::runCosmos("merge " + tmp.file("shard0.json") + " " + tmp.file("shard1.json") + " " +
                      tmp.file("shard2.json") + " --report " + tmp.file("merged.json"));
  ASSERT_EQ(merged.exitCode, 0) << merged.out;
  EXPECT_NE(merged.out.find("8 runs, 8 as expected"), std::string::npos) << merged.out;
  expectSameRuns(readBatchReport(tmp.file("merged.json")), readBatchReport(tmp.file("whole.json")));
  // An incomplete merge says so and fails.
  const test::CommandResult partial =
      test::runCosmos("merge " + tmp.file("shard0.json") + " " + tmp.file("shard2.json"));
  EXPECT_EQ(partial.exitCode, 1);
  EXPECT_NE(partial.out.find("5 runs of 8 (3 missing)"), std::string::npos) << partial.out;
}

TEST_F(BatchCommand, ResultsDoNotDependOnTheNumberOfThreads) {
  BatchOptions options;
  options.worlds = {pass};
  options.seeds = 6;
  options.jobs = 1;
  const BatchReport one = runBatch(options, nullptr);
  options.jobs = 3;
  const BatchReport three = runBatch(options, nullptr);
  expectSameRuns(one, three);
  // Seeds draw different worlds.
  EXPECT_NE(one.runs[0].summary["min_clearance"], one.runs[1].summary["min_clearance"]);
}

TEST_F(BatchCommand, ARunThatThrowsIsAFailedRunAndTheFirstRunIsSavedAtOnce) {
  // Recording 5·10^4 s at 225 Hz for --csv-dir exceeds what a run file holds: the episode throws.
  const std::string huge =
      tmp.write("huge.yaml", reachWorld("huge", "simulation: {duration: 50000}\n"));
  BatchOptions options;
  options.worlds = {huge, pass};
  options.seeds = 2;
  options.csvDir = tmp.file("csv");
  std::vector<std::size_t> saved;
  const BatchReport report =
      runBatch(options, nullptr, {}, [&](const BatchReport& r) { saved.push_back(r.runs.size()); });
  ASSERT_EQ(report.runs.size(), 4u);
  for (int k = 0; k < 2; ++k) {
    const nlohmann::json& s = report.runs[k].summary;
    EXPECT_FALSE(s["as_expected"].get<bool>());
    EXPECT_EQ(s["world"], "huge");
    EXPECT_NE(s["error"].get<std::string>().find("more than the 1e+07 a run file holds"),
              std::string::npos)
        << s;
    EXPECT_EQ(s["failures"][0], "error: " + s["error"].get<std::string>());
  }
  EXPECT_TRUE(report.runs[2].summary["as_expected"].get<bool>());
  EXPECT_TRUE(std::filesystem::exists(tmp.file("csv/reach_seed1.csv")));
  // Runs take milliseconds here: the first save comes with the first run, the last at the end.
  ASSERT_GE(saved.size(), 2u);
  EXPECT_EQ(saved.front(), 1u);
  EXPECT_EQ(saved.back(), 4u);
}

TEST_F(BatchCommand, NamesThatAreNotUtf8NeverLoseTheReport) {
  // A world file name from the shell is not checked (the OS allows any bytes); the reports write
  // it with U+FFFD in place of the bad byte.
  const std::string odd = tmp.write("odd\xff.yaml", reachWorld("odd", ""));
  const test::CommandResult r =
      test::runCosmos("batch '" + odd + "' --seeds 1 --report " + tmp.file("r.json") + " --junit " +
                      tmp.file("r.xml"));
  EXPECT_EQ(r.exitCode, 0) << r.out;
  const nlohmann::json report = nlohmann::json::parse(test::readText(tmp.file("r.json")));
  EXPECT_EQ(report["runs"][0]["summary"]["file"], tmp.file("odd\xef\xbf\xbd.yaml"));
}

TEST_F(BatchCommand, KilledBatchResumesWithoutRedoingFinishedRuns) {
  const std::string report = tmp.file("report.json");
  const std::string command = std::string(COSMOS_EXE) + " batch " + pass +
                              " --seeds 150 --jobs 1 --quiet --report " + report;
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it as soon as it has saved a report (it saves about once a second).
  const auto start = std::chrono::steady_clock::now();
  while (!std::filesystem::exists(report) &&
         std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the batch finished before it could be killed";
  // The report written before the kill is whole (written atomically) and partial.
  const BatchReport interrupted = readBatchReport(report);
  ASSERT_GT(interrupted.runs.size(), 0u);
  ASSERT_LT(interrupted.runs.size(), 150u);
  const test::CommandResult resumed =
      test::runCosmos("batch " + pass + " --seeds 150 --jobs 2 --report " + report);
  EXPECT_EQ(resumed.exitCode, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("resuming from " + report + ": " +
                             std::to_string(interrupted.runs.size()) + " runs already done"),
            std::string::npos)
      << resumed.out;
  const BatchReport complete = readBatchReport(report);
  ASSERT_EQ(complete.runs.size(), 150u);
  // The finished runs were kept as they were: even their wall times are the old ones.
  for (const BatchRun& r : interrupted.runs) {
    EXPECT_EQ(complete.runs[r.index].summary, r.summary) << r.index;
  }
}

TEST_F(BatchCommand, ReportJunitCsvAndExitCodes) {
  const std::string fail = tmp.write("fail.yaml", reachWorld("late", "success: {within: 1}\n"));
  const test::CommandResult r =
      test::runCosmos("batch " + pass + " " + slow + " " + fail + " --seeds 2 --jobs 2 --junit " +
                      tmp.file("junit.xml") + " --csv-dir " + tmp.file("csv"));
  EXPECT_EQ(r.exitCode, 1) << r.out;  // `late` fails and does not expect to
  EXPECT_NE(r.out.find("(expected to fail)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("late seed 0: last goal reached at"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cosmos run " + fail + " --seed 1"), std::string::npos) << r.out;
  const std::string xml = test::readText(tmp.file("junit.xml"));
  EXPECT_NE(xml.find("<testsuite name=\"reach\" tests=\"2\" failures=\"0\" skipped=\"0\""),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<testsuite name=\"slow\" tests=\"2\" failures=\"0\" skipped=\"2\""),
            std::string::npos);
  EXPECT_NE(xml.find("<testsuite name=\"late\" tests=\"2\" failures=\"2\""), std::string::npos);
  EXPECT_NE(xml.find("<failure message=\"last goal reached at"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(tmp.file("csv/reach_seed1.csv")));
  EXPECT_TRUE(std::filesystem::exists(tmp.file("csv/late_seed0.events.csv")));
  const std::string runs = test::readText(tmp.file("csv/runs.csv"));
  EXPECT_EQ(runs.rfind("index,world,seed,success,as_expected,", 0), 0u) << runs;
  EXPECT_NE(runs.find("\n4,late,0,false,false,"), std::string::npos) << runs;
  // Only the expected failure: exit 0.
  EXPECT_EQ(test::runCosmos("batch " + slow + " --seeds 2 --quiet").exitCode, 0);
}

TEST_F(BatchCommand, BadInputExitsTwo) {
  const test::CommandResult shard = test::runCosmos("batch " + pass + " --shard 3/3");
  EXPECT_EQ(shard.exitCode, 2);
  EXPECT_NE(shard.out.find("--shard: K/N needs 0 ≤ K < N"), std::string::npos) << shard.out;
  const std::string broken = tmp.write("broken.yaml", "robot: {}\n");
  const test::CommandResult world = test::runCosmos("batch " + pass + " " + broken);
  EXPECT_EQ(world.exitCode, 2);
  EXPECT_NE(world.out.find(broken + ":1:8: robot: missing required key 'urdf'"), std::string::npos)
      << world.out;
  // Reports of different batches do not merge, and a resume must be of the same batch.
  ASSERT_EQ(test::runCosmos("batch " + pass + " --seeds 1 --quiet --report " + tmp.file("a.json"))
                .exitCode,
            0);
  ASSERT_EQ(test::runCosmos("batch " + slow + " --seeds 1 --quiet --report " + tmp.file("b.json"))
                .exitCode,
            0);
  const test::CommandResult merge =
      test::runCosmos("merge " + tmp.file("a.json") + " " + tmp.file("b.json"));
  EXPECT_EQ(merge.exitCode, 2);
  EXPECT_NE(merge.out.find("a report of a different batch"), std::string::npos) << merge.out;
  const test::CommandResult resume =
      test::runCosmos("batch " + pass + " --seeds 2 --report " + tmp.file("a.json"));
  EXPECT_EQ(resume.exitCode, 2);
  EXPECT_NE(resume.out.find("different batch"), std::string::npos) << resume.out;
}

}  // namespace
}  // namespace cosmos
