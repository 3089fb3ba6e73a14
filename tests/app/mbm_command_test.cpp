// `cosmos benchmark mbm` on any folder of MotionBenchMaker problems, and the tools to look at its
// failures. A folder written here (one family file; no index.json, validity.json or
// panda_spheres.json) runs, validity computed and the Panda SRDF's pairs used, as the report says;
// --export-worlds writes worlds that `cosmos validate` accepts and whose runs give the benchmark's
// closed-loop results; --html writes the failure's replay page and the index. With the shared
// data (COSMOS_MBM_DIR, skipped when absent): the same on real problems, the built-in pairs are
// panda_spheres.json's, and a copy of a family alone judges its problems as validity.json does.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "app/commands/benchmark_command.hpp"
#include "app/output/replay.hpp"
#include "app/run/episode.hpp"
#include "app/world/world.hpp"
#include "core/error.hpp"
#include "core/urdf.hpp"
#include "temp_dir.hpp"

namespace cosmos {
namespace {

const std::string kRobot = std::string(COSMOS_ROBOTS_DIR) + "/panda_hand.urdf";
const std::string kMbm = COSMOS_MBM_DIR;

// Three problems among a turned box, a tilted cylinder and a ball 5 cm beside the way: a short
// turn of joint 1 (reached in about 0.8 s), a long one (2.8 rad of joint 1: not reached in 1.5 s,
// the carrot moving it at most at half its 2.175 rad/s limit), and a start inside a block
// (invalid, skipped).
std::string miniFamily() {
  using nlohmann::json;
  const json ready = {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};
  json near = ready, far = ready;
  near[0] = 0.4;
  far[0] = 2.8;
  far[3] = -1.356;
  json obstacles = {{{"name", "post"},
                     {"type", "box"},
                     {"position", {0.0, -0.5, 0.3}},
                     {"quat_wxyz", {0.9238795325112867, 0.0, 0.0, 0.3826834323650898}},
                     {"half_extents", {0.05, 0.05, 0.3}}},
                    {{"name", "can"},
                     {"type", "cylinder"},
                     {"position", {-0.4, 0.3, 0.2}},
                     {"quat_wxyz", {0.9659258262890683, 0.25881904510252074, 0.0, 0.0}},
                     {"radius", 0.04},
                     {"length", 0.2}},
                    {{"name", "ball"},
                     {"type", "sphere"},
                     {"position", {0.42, 0.09, 0.5}},
                     {"quat_wxyz", {1.0, 0.0, 0.0, 0.0}},
                     {"radius", 0.04}}};
  json blocked = obstacles;
  blocked.push_back({{"name", "block"},
                     {"type", "box"},
                     {"position", {0.28, 0.12, 0.48}},
                     {"quat_wxyz", {1.0, 0.0, 0.0, 0.0}},
                     {"half_extents", {0.1, 0.1, 0.1}}});
  auto problem = [&](const char* id, const json& goal, const json& obs) {
    return json{{"id", id}, {"start", ready}, {"goals", {goal}}, {"obstacles", obs}};
  };
  return json{{"format", "mbm-neutral-json/1"},
              {"family", "mini"},
              {"problems",
               {problem("mini/0001", near, obstacles), problem("mini/0002", far, obstacles),
                problem("mini/0003", near, blocked)}}}
      .dump(1);
}

// The exported world of problem k, run as `cosmos run` runs it, against the benchmark's outcome.
void expectSameRun(const MbmBenchmarkReport& report, std::size_t k, const std::string& worlds) {
  const MbmOutcome& o = report.outcomes[k];
  const MbmClosedLoopOutcome& c = report.closedLoop[k];
  const WorldSpec world = loadWorld(worlds + "/" + mbmFileStem(o.family, o.id) + ".yaml");
  const EpisodeResult r = runEpisode(world, world.simulation.seed);
  EXPECT_EQ(r.success, c.success) << o.id;
  EXPECT_EQ(r.collisions > 0, c.collided) << o.id;
  EXPECT_EQ(r.timeToGoal, c.timeToGoal) << o.id;
  // Orientations read back to within a rounding (world_yaml.hpp): distances agree to ~1e-16 m.
  EXPECT_NEAR(r.minClearance, c.minClearance, 1e-9) << o.id;
  EXPECT_EQ(static_cast<int>(r.plans.size()), c.plans) << o.id;
  EXPECT_EQ(r.stalls, c.stalls) << o.id;
}

TEST(MbmCommand, FolderWithoutOptionalFilesRunsExportsAndReplaysItsFailures) {
  test::TempDir tmp;
  tmp.write("in/mini.json", miniFamily());
  MbmBenchmarkOptions options;
  options.dir = tmp.file("in");
  options.robot = kRobot;
  options.duration = 1.5;
  options.exportWorlds = tmp.file("worlds");
  if (replayPageAvailable()) options.html = tmp.file("html");
  const MbmBenchmarkReport report = runMbmBenchmark(options);

  EXPECT_FALSE(report.familiesFromIndex);
  EXPECT_FALSE(report.validityFromFile);
  EXPECT_FALSE(report.disabledPairsFromFile);
  ASSERT_EQ(report.outcomes.size(), 3u);
  EXPECT_FALSE(report.outcomes[0].skipped);
  EXPECT_FALSE(report.outcomes[1].skipped);
  EXPECT_TRUE(report.outcomes[2].skipped);
  EXPECT_FALSE(report.outcomes[2].startValid);
  EXPECT_TRUE(report.closedLoop[0].success) << report.closedLoop[0].failure;
  EXPECT_LT(report.closedLoop[0].minClearance, 0.1);  // the ball is within the field's ρ0
  EXPECT_FALSE(report.closedLoop[1].success);
  EXPECT_EQ(mbmFailureKind(report.closedLoop[1]), "not reached");
  EXPECT_FALSE(report.closedLoop[2].run);
  const std::string text = formatMbmReport(report, options);
  EXPECT_NE(text.find("validity.json not found in " + options.dir +
                      ": start/goal validity computed (2 of 3 valid)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("panda_spheres.json not found in " + options.dir +
                      ": self-collision pairs disabled as in the Panda SRDF (34 pairs"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("index.json not found in " + options.dir), std::string::npos);
  EXPECT_EQ(mbmReportJson(report, options)["validity"]["source"], "computed");

  // Every valid problem is a world file that validates; the two run ones give the benchmark's
  // results, in this process and through the command line. The invalid one starts inside an
  // obstacle, which cosmos validate refuses: it is listed with the reason, not written.
  EXPECT_EQ(report.worldsExported, 2);
  ASSERT_EQ(report.worldsNotExported.size(), 1u);
  EXPECT_EQ(report.worldsNotExported[0].rfind("mini/0003: ", 0), 0u) << report.worldsNotExported[0];
  EXPECT_NE(report.worldsNotExported[0].find("the start configuration puts link"),
            std::string::npos)
      << report.worldsNotExported[0];
  expectSameRun(report, 0, options.exportWorlds);
  expectSameRun(report, 1, options.exportWorlds);
  const std::string w1 = options.exportWorlds + "/mini_0001.yaml";
  const std::string w2 = options.exportWorlds + "/mini_0002.yaml";
  EXPECT_FALSE(std::filesystem::exists(options.exportWorlds + "/mini_0003.yaml"));
  const test::CommandResult validate = test::runCosmos("validate " + w1 + " " + w2);
  EXPECT_EQ(validate.exitCode, 0) << validate.out;
  EXPECT_EQ(test::runCosmos("run --quiet " + w1).exitCode, 0);
  EXPECT_EQ(test::runCosmos("run --quiet " + w2).exitCode, 1);

  if (!replayPageAvailable()) GTEST_SKIP() << "this build has no replay page";
  EXPECT_EQ(report.replaysWritten, 1);
  EXPECT_EQ(report.closedLoop[1].replay, "mini_0002.html");
  EXPECT_TRUE(std::filesystem::is_regular_file(options.html + "/mini_0002.html"));
  EXPECT_FALSE(std::filesystem::exists(options.html + "/mini_0001.html"));
  const std::string index = test::readText(options.html + "/index.html");
  EXPECT_NE(index.find("mini/0002"), std::string::npos);
  EXPECT_NE(index.find("not reached"), std::string::npos);
  EXPECT_NE(index.find("href=\"mini_0002.html\""), std::string::npos);
  EXPECT_NE(index.find("cosmos run " + w2), std::string::npos);
  EXPECT_EQ(index.find("mini/0001"), std::string::npos);
}

// The report's JSON without what measures the machine: plan wall and CPU times, per problem and
// their statistics.
std::string withoutTimes(nlohmann::json report) {
  auto strip = [](nlohmann::json& j) {
    for (const char* key : {"plan_time", "plan_cpu_time", "plan_time_median", "plan_time_p95",
                            "plan_cpu_time_median"}) {
      j.erase(key);
    }
  };
  strip(report["all"]);
  for (auto& [family, stats] : report["families"].items()) strip(stats);
  for (nlohmann::json& problem : report["problems"]) strip(problem);
  return report.dump(1);
}

// Each problem is planned from the options' seed alone (planner.hpp), wherever and whenever it
// runs: the same report, byte for byte but for the times, run to run and for 1 or 2 jobs.
TEST(MbmCommand, ReportDoesNotDependOnTheRunOrTheNumberOfJobs) {
  test::TempDir tmp;
  tmp.write("in/mini.json", miniFamily());
  MbmBenchmarkOptions options;
  options.dir = tmp.file("in");
  options.robot = kRobot;
  options.duration = 3.0;
  std::vector<MbmBenchmarkOptions> sets{options};
  if (std::filesystem::exists(kMbm + "/index.json")) {
    options.dir = kMbm;
    options.family = "bookshelf_small";
    options.limit = 6;
    options.closedLoop = false;
    sets.push_back(options);
  }
  for (MbmBenchmarkOptions& set : sets) {
    set.jobs = 1;
    const std::string first = withoutTimes(mbmReportJson(runMbmBenchmark(set), set));
    EXPECT_EQ(withoutTimes(mbmReportJson(runMbmBenchmark(set), set)), first) << set.dir;
    set.jobs = 2;
    EXPECT_EQ(withoutTimes(mbmReportJson(runMbmBenchmark(set), set)), first) << set.dir;
  }
}

TEST(MbmCommand, FolderErrors) {
  test::TempDir tmp;
  tmp.write("in/notes.json", R"({"format": "something else"})");
  try {
    loadMbmFamilyNames(tmp.file("in"));
    FAIL() << "no error for a folder without family files";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.file(), tmp.file("in"));
    EXPECT_EQ(e.reason(), "no index.json and no MotionBenchMaker family file");
  }
  tmp.write("in/mini.json", miniFamily());
  MbmBenchmarkOptions options;
  options.dir = tmp.file("in");
  options.robot = kRobot;
  options.closedLoop = false;
  options.html = tmp.file("html");
  EXPECT_THROW(runMbmBenchmark(options), LoadError);  // replay pages need the closed loop
  options.closedLoop = true;
  options.html = tmp.file("failures.html");
  try {
    runMbmBenchmark(options);
    FAIL() << "no error for a page name as the folder";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.element(), "--html");
  }
  EXPECT_FALSE(std::filesystem::exists(options.html));
  EXPECT_EQ(mbmFileStem("box", "box/0001"), "box_0001");
  EXPECT_EQ(mbmFileStem("a b", "x/y z"), "a_b_x_y_z");
}

TEST(MbmCommand, RealProblemsExportedRunAsTheBenchmark) {
  if (!std::filesystem::exists(kMbm + "/index.json"))
    GTEST_SKIP() << "no MotionBenchMaker data at " << kMbm;
  EXPECT_EQ(loadMbmDisabledPairs(kMbm + "/panda_spheres.json"), pandaSrdfDisabledPairs());
  test::TempDir tmp;
  MbmBenchmarkOptions options;
  options.dir = kMbm;
  options.robot = kRobot;
  options.family = "table_pick";  // obstacles turned about z, boxes and cylinders
  options.limit = 2;
  options.exportWorlds = tmp.file("worlds");
  const MbmBenchmarkReport report = runMbmBenchmark(options);
  EXPECT_TRUE(report.validityFromFile);
  EXPECT_TRUE(report.disabledPairsFromFile);
  EXPECT_EQ(report.worldsExported, 2);
  ASSERT_EQ(report.closedLoop.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_TRUE(report.closedLoop[k].run);
    expectSameRun(report, k, options.exportWorlds);
  }
}

// table_under_pick/0061's goal has joint 3 on its upper limit: with the carrot's joint speed
// unbraked there the arm's joint 3, ahead of the carrot's, hit its stop at 0.38 rad/s, the law
// diverged and link 7 went 12 cm into the table; braked toward the limit it is reached.
TEST(MbmCommand, GoalOnAJointLimitIsReachedWithoutContact) {
  if (!std::filesystem::exists(kMbm + "/index.json"))
    GTEST_SKIP() << "no MotionBenchMaker data at " << kMbm;
  const std::string file = kMbm + "/table_under_pick.json";
  const std::vector<MbmProblem> problems = loadMbmFamily(file);
  const auto it = std::find_if(problems.begin(), problems.end(),
                               [](const MbmProblem& p) { return p.id == "table_under_pick/0061"; });
  ASSERT_NE(it, problems.end());
  const WorldSpec w = mbmProblemWorld(
      *it, kRobot, loadMbmDisabledPairs(kMbm + "/panda_spheres.json"), MbmBenchmarkOptions{}, file);
  const Model robot = loadUrdf(kRobot);
  ASSERT_DOUBLE_EQ(w.goals.front().joints[2], robot.upperPosition[2]);
  const EpisodeResult r = runEpisode(w, w.simulation.seed);
  EXPECT_TRUE(r.success) << (r.failures.empty() ? "" : r.failures.front());
  EXPECT_EQ(r.collisions, 0);
}

// table_pick/0004 with 3 kg at the hand: holding it over the table takes most of joint 2's
// effort; at the carrot's full bounds joint 2 saturated, a link went 118 mm into the table and the
// run non-finite; with the bounds scaled by the effort gravity leaves it is reached.
TEST(MbmCommand, HeavyPayloadOverTheTableIsReachedWithoutContact) {
  if (!std::filesystem::exists(kMbm + "/index.json"))
    GTEST_SKIP() << "no MotionBenchMaker data at " << kMbm;
  const std::string file = kMbm + "/table_pick.json";
  const std::vector<MbmProblem> problems = loadMbmFamily(file);
  const auto it = std::find_if(problems.begin(), problems.end(),
                               [](const MbmProblem& p) { return p.id == "table_pick/0004"; });
  ASSERT_NE(it, problems.end());
  MbmBenchmarkOptions options;
  options.payload = 3.0;
  const WorldSpec w = mbmProblemWorld(
      *it, kRobot, loadMbmDisabledPairs(kMbm + "/panda_spheres.json"), options, file);
  const EpisodeResult r = runEpisode(w, w.simulation.seed);
  EXPECT_TRUE(r.success) << (r.failures.empty() ? "" : r.failures.front());
  EXPECT_EQ(r.collisions, 0);
}

TEST(MbmCommand, RealFamilyWithoutValidityAndSpheresFilesJudgesAsWithThem) {
  if (!std::filesystem::exists(kMbm + "/index.json"))
    GTEST_SKIP() << "no MotionBenchMaker data at " << kMbm;
  test::TempDir tmp;
  std::filesystem::copy_file(kMbm + "/cage.json", tmp.file("cage.json"));
  MbmBenchmarkOptions options;
  options.dir = tmp.path().string();
  options.robot = kRobot;
  options.limit = 20;  // cage/0020's goal is in collision (validity.json)
  options.closedLoop = false;
  const MbmBenchmarkReport report = runMbmBenchmark(options);
  EXPECT_FALSE(report.familiesFromIndex);
  EXPECT_FALSE(report.validityFromFile);
  EXPECT_FALSE(report.disabledPairsFromFile);
  const std::map<std::string, MbmReferenceValidity> reference =
      loadMbmValidity(kMbm + "/validity.json");
  ASSERT_EQ(report.outcomes.size(), 20u);
  for (const MbmOutcome& o : report.outcomes) {
    EXPECT_EQ(o.startValid, reference.at(o.id).startValid) << o.id;
    EXPECT_EQ(o.goalValid, reference.at(o.id).goalValid) << o.id;
  }
  EXPECT_NE(formatMbmReport(report, options)
                .find("validity.json not found in " + options.dir +
                      ": start/goal validity computed (19 of 20 valid)"),
            std::string::npos);
}

TEST(MbmCommand, ClutterProblemsEndWithoutContact) {
  // worlds/mbm_clutter: MotionBenchMaker problems with 14 boxes and cylinders of 2-4 cm added near
  // the hand's route, each of which touched an obstacle (0.05-0.6 mm deep) before the fields'
  // braking look-ahead: routes a centimetre from the clutter compress its barriers to about a
  // millimetre (goal-consistent ranges), too little to stop a link arriving at 0.15 m/s.
  MbmBenchmarkOptions options;
  options.dir = std::string(COSMOS_WORLDS_DIR) + "/mbm_clutter";
  options.robot = kRobot;
  const MbmBenchmarkReport report = runMbmBenchmark(options);
  ASSERT_EQ(report.closedLoop.size(), 6u);
  for (std::size_t k = 0; k < report.closedLoop.size(); ++k) {
    const MbmClosedLoopOutcome& c = report.closedLoop[k];
    EXPECT_TRUE(c.run) << report.outcomes[k].id;
    EXPECT_FALSE(c.collided) << report.outcomes[k].id << ": " << c.minClearance;
    EXPECT_GT(c.minClearance, 0.0) << report.outcomes[k].id;
  }
}

}  // namespace
}  // namespace cosmos
