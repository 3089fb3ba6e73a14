// Nothing lost under kill -9: SIGKILL at 10 random moments of `cosmos run --out`, `cosmos batch
// --report` and `cosmos benchmark mbm --report` leaves at the final path the previous file or a
// complete new one, never a torn file; a batch resumed after each kill loses and duplicates no run.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <thread>
#include <vector>

#include "app/commands/batch.hpp"
#include "temp_dir.hpp"

namespace cosmos {
namespace {

using Clock = std::chrono::steady_clock;
const std::string kWorlds = COSMOS_WORLDS_DIR;
const std::string kMbm = COSMOS_MBM_DIR;

// Starts cosmos with `arguments` (its output to /dev/null) and SIGKILLs it after `delay`, or lets
// it finish when `delay` is negative. Returns true when the kill ended it.
bool runCosmos(const std::vector<std::string>& arguments, Clock::duration delay) {
  std::vector<char*> argv{const_cast<char*>(COSMOS_EXE)};
  for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t child = fork();
  if (child == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    execv(COSMOS_EXE, argv.data());
    _exit(127);
  }
  if (delay >= Clock::duration::zero()) {
    std::this_thread::sleep_for(delay);
    kill(child, SIGKILL);
  }
  int status = 0;
  waitpid(child, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

// How long an uninterrupted run of `arguments` takes (it must succeed).
Clock::duration timeOf(const std::vector<std::string>& arguments) {
  const Clock::time_point start = Clock::now();
  EXPECT_FALSE(runCosmos(arguments, Clock::duration(-1)));
  return Clock::now() - start;
}

// A kill moment drawn in [from, to] · duration.
Clock::duration moment(std::mt19937& rng, Clock::duration duration, double from, double to) {
  const double f = std::uniform_real_distribution<double>(from, to)(rng);
  return std::chrono::duration_cast<Clock::duration>(duration * f);
}

// A run file without what measures the machine rather than the run.
nlohmann::json withoutMachineTimes(nlohmann::json run) {
  run["summary"].erase("wall_time");
  run["summary"].erase("real_time_factor");
  return run;
}

TEST(KillNine, RunOutHoldsThePreviousFileOrACompleteNewOne) {
  test::TempDir tmp;
  const std::string world = kWorlds + "/puma_box.yaml";
  const std::string out = tmp.file("run.json");
  // The previous file: seed 2's run; the new one, seed 1's, also written whole for reference.
  ASSERT_FALSE(runCosmos({"run", world, "--seed", "2", "--out", out}, Clock::duration(-1)));
  const Clock::duration duration =
      timeOf({"run", world, "--seed", "1", "--out", tmp.file("fresh.json")});
  const nlohmann::json fresh =
      withoutMachineTimes(nlohmann::json::parse(test::readText(tmp.file("fresh.json"))));
  std::string previous = test::readText(out);
  std::mt19937 rng(19);
  int killed = 0;
  for (int k = 0; k < 10; ++k) {
    // Late moments: the file is written at the end, after the simulation.
    killed += runCosmos({"run", world, "--seed", "1", "--out", out}, moment(rng, duration, 0.3, 1));
    const std::string now = test::readText(out);
    if (now != previous) {
      // A torn file would not parse (parse throws).
      EXPECT_EQ(withoutMachineTimes(nlohmann::json::parse(now)), fresh) << "kill " << k;
    }
    previous = now;
  }
  EXPECT_GE(killed, 3) << "most kills should land before the run ends";
}

TEST(KillNine, ResumedBatchLosesAndDuplicatesNoRun) {
  test::TempDir tmp;
  const std::string world = kWorlds + "/puma_box.yaml";
  auto batch = [&](const std::string& report) {
    return std::vector<std::string>{"batch", world,     "--seeds",  "24",  "--jobs",
                                    "2",     "--quiet", "--report", report};
  };
  const Clock::duration duration = timeOf(batch(tmp.file("whole.json")));
  const BatchReport whole = readBatchReport(tmp.file("whole.json"));
  ASSERT_EQ(whole.runs.size(), 24u);
  const std::string report = tmp.file("report.json");
  auto expectWholeRuns = [&](const BatchReport& r, const std::string& where) {
    std::set<int> indices;
    for (const BatchRun& run : r.runs) {
      EXPECT_TRUE(indices.insert(run.index).second) << where << ": run " << run.index << " twice";
      ASSERT_LT(run.index, 24) << where;
      nlohmann::json a = run.summary, b = whole.runs[run.index].summary;
      for (const char* key : {"wall_time", "real_time_factor"}) {
        a.erase(key);
        b.erase(key);
      }
      EXPECT_EQ(a, b) << where << ": run " << run.index;
    }
  };
  std::mt19937 rng(19);
  std::size_t done = 0;
  int killed = 0;
  for (int k = 0; k < 10; ++k) {
    // Each session resumes the last; short sessions, so that most are cut.
    killed += runCosmos(batch(report), moment(rng, duration, 0.05, 0.3));
    if (!std::filesystem::exists(report)) continue;
    const BatchReport r = readBatchReport(report);  // a torn report throws
    EXPECT_GE(r.runs.size(), done) << "kill " << k << ": runs lost";
    done = r.runs.size();
    expectWholeRuns(r, "kill " + std::to_string(k));
  }
  EXPECT_GE(killed, 5);
  ASSERT_FALSE(runCosmos(batch(report), Clock::duration(-1)));
  const BatchReport resumed = readBatchReport(report);
  EXPECT_EQ(resumed.runs.size(), 24u);
  expectWholeRuns(resumed, "resumed");
}

TEST(KillNine, MbmReportHoldsThePreviousFileOrACompleteNewOne) {
  if (!std::filesystem::exists(kMbm + "/box.json")) {
    GTEST_SKIP() << "no MotionBenchMaker data at " << kMbm;
  }
  test::TempDir tmp;
  auto mbm = [&](const std::string& limit, const std::string& report) {
    return std::vector<std::string>{"benchmark", "mbm",    kMbm, "--family", "box", "--limit",
                                    limit,       "--jobs", "2",  "--report", report};
  };
  const std::string report = tmp.file("report.json");
  // The previous file: the first problem's report; the new one: the first four.
  ASSERT_FALSE(runCosmos(mbm("1", report), Clock::duration(-1)));
  const Clock::duration duration = timeOf(mbm("4", tmp.file("fresh.json")));
  std::string previous = test::readText(report);
  std::mt19937 rng(19);
  int killed = 0;
  for (int k = 0; k < 10; ++k) {
    killed += runCosmos(mbm("4", report), moment(rng, duration, 0.3, 1));
    const std::string now = test::readText(report);
    if (now != previous) {
      const nlohmann::json doc = nlohmann::json::parse(now);  // a torn file throws
      EXPECT_EQ(doc.at("problems").size(), 4u) << "kill " << k;
      EXPECT_EQ(doc.at("all").at("problems"), 4) << "kill " << k;
    }
    previous = now;
  }
  EXPECT_GE(killed, 3) << "most kills should land before the benchmark ends";
}

}  // namespace
}  // namespace cosmos
