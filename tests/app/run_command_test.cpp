// `cosmos run`, `cosmos validate` and `cosmos export` end to end: exit codes, messages, files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/output/run_file.hpp"
#include "temp_dir.hpp"

namespace cosmos {
namespace {

const std::string kRobots = COSMOS_ROBOTS_DIR;

std::string world(const std::string& goal, const std::string& success = "") {
  return "robot:\n"
         "  urdf: " +
         kRobots +
         "/puma560.urdf\n"
         "  frame: link6\n"
         "  q0: [-0.7, 0.5, -2.5, 0, 0, 0]\n"
         "simulation: {duration: 6, rates: cosmos1987}\n"
         "obstacles:\n"
         "  box: {type: box, size: [0.2, 0.2, 0.3], position: [0.62, -0.05, 0.45]}\n"
         "fields: {rho0: 0.12}\n"
         "goals: [{position: " +
         goal + "}]\n" + success;
}

class RunCommand : public ::testing::Test {
 protected:
  test::TempDir tmp;
};

TEST_F(RunCommand, PassingWorldExitsZeroAndWritesTheSummaryAndTheRunFile) {
  const std::string w = tmp.write("w.yaml", world("[0.55, 0.45, 0.5]"));
  const test::CommandResult r = test::runCosmos("run " + w + " --summary " + tmp.file("s.json") +
                                                " --out " + tmp.file("run.json"));
  ASSERT_EQ(r.exitCode, 0) << r.out;
  EXPECT_NE(r.out.find("result      PASS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("goals       1/1 reached"), std::string::npos) << r.out;
  const nlohmann::json s = nlohmann::json::parse(test::readText(tmp.file("s.json")));
  for (const char* key : {"world", "seed", "controller", "success", "reached", "time_to_goal",
                          "collisions", "min_clearance", "peak_torque", "saturations", "sim_time",
                          "wall_time", "real_time_factor"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(s["world"], "w");
  EXPECT_EQ(s["success"], true);
  EXPECT_EQ(s["controller"], "khatib");
  EXPECT_EQ(s["reached"], 1);
  const nlohmann::json run = readRunFile(tmp.file("run.json"));
  EXPECT_EQ(run["summary"]["time_to_goal"], s["time_to_goal"]);
  EXPECT_EQ(run["obstacles"][0]["name"], "box");
  EXPECT_GT(run["samples"]["count"].get<int>(), 100);
}

TEST_F(RunCommand, FailingCriteriaExitOneQuietly) {
  const std::string w = tmp.write("w.yaml", world("[0.55, 0.45, 0.5]", "success: {within: 0.5}\n"));
  const test::CommandResult r = test::runCosmos("run " + w + " --quiet");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(r.out, "");
}

TEST_F(RunCommand, SeedAndControllerOptions) {
  const std::string w = tmp.write("w.yaml", world("[0.55, 0.45, 0.5]"));
  const test::CommandResult r =
      test::runCosmos("run " + w + " --seed 7 --controller gauss --summary " + tmp.file("s.json"));
  ASSERT_LE(r.exitCode, 1) << r.out;
  const nlohmann::json s = nlohmann::json::parse(test::readText(tmp.file("s.json")));
  EXPECT_EQ(s["seed"], 7);
  EXPECT_EQ(s["controller"], "gauss");
  const test::CommandResult bad = test::runCosmos("run " + w + " --controller gaus");
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.out.find("unknown controller 'gaus'"), std::string::npos) << bad.out;
  const test::CommandResult format = test::runCosmos("run " + w + " --out run.txt");
  EXPECT_EQ(format.exitCode, 2);
  EXPECT_NE(format.out.find("name the file FILE.json or FILE.csv"), std::string::npos);
}

TEST_F(RunCommand, BadWorldExitsTwoWithEveryProblem) {
  const std::string w = tmp.write("bad.yaml", world("[5, 0, 0]") + "simulaton: {}\n");
  const test::CommandResult r = test::runCosmos("run " + w);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.out.find(w + ":9:9: goals[0]: [5, 0, 0] is "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(w + ":10:1: unknown key 'simulaton' (did you mean 'simulation'?)"),
            std::string::npos)
      << r.out;
}

TEST_F(RunCommand, ValidateListsEveryFileAndExitsTwoOnAnyProblem) {
  const std::string good = tmp.write("good.yaml", world("[0.55, 0.45, 0.5]"));
  const std::string bad = tmp.write("bad.yaml", world("[0.55, 0.45]"));
  const test::CommandResult ok = test::runCosmos("validate " + good);
  EXPECT_EQ(ok.exitCode, 0) << ok.out;
  EXPECT_NE(ok.out.find(good + ": ok"), std::string::npos);
  const test::CommandResult both = test::runCosmos("validate " + good + " " + bad);
  EXPECT_EQ(both.exitCode, 2);
  EXPECT_NE(both.out.find(good + ": ok"), std::string::npos);
  EXPECT_NE(both.out.find(bad + ":9:20: goals[0].position: expected 3 numbers, got 2"),
            std::string::npos)
      << both.out;
  EXPECT_NE(both.out.find("1 of 2 world files have problems"), std::string::npos);
}

TEST_F(RunCommand, ExportWritesCsvAndJson) {
  const std::string w = tmp.write("w.yaml", world("[0.55, 0.45, 0.5]"));
  ASSERT_EQ(test::runCosmos("run " + w + " --quiet --out " + tmp.file("run.json")).exitCode, 0);
  const test::CommandResult csv =
      test::runCosmos("export " + tmp.file("run.json") + " --format csv");
  ASSERT_EQ(csv.exitCode, 0) << csv.out;
  for (const char* f : {"run.csv", "run.pairs.csv", "run.events.csv"}) {
    EXPECT_NE(csv.out.find(tmp.file(f)), std::string::npos) << f;
    EXPECT_TRUE(std::filesystem::exists(tmp.file(f))) << f;
  }
  EXPECT_NE(test::readText(tmp.file("run.events.csv")).find("goal_reached,0"), std::string::npos);
  const test::CommandResult json = test::runCosmos("export " + tmp.file("run.json") +
                                                   " --format json --out " + tmp.file("copy.json"));
  ASSERT_EQ(json.exitCode, 0) << json.out;
  EXPECT_EQ(readRunFile(tmp.file("copy.json")), readRunFile(tmp.file("run.json")));
  const std::string notRun = tmp.write("x.json", "{\"a\": 1}");
  const test::CommandResult bad = test::runCosmos("export " + notRun);
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.out.find("not a cosmos run file"), std::string::npos) << bad.out;
}

TEST_F(RunCommand, HelpDescribesEveryOption) {
  const test::CommandResult r = test::runCosmos("run --help");
  EXPECT_EQ(r.exitCode, 0);
  for (const char* option : {"--seed", "--controller", "--out", "--summary", "--quiet"}) {
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
  }
  const test::CommandResult top = test::runCosmos("--help");
  for (const char* command : {"run", "validate", "export", "dynamics", "compare"}) {
    EXPECT_NE(top.out.find(command), std::string::npos) << command;
  }
}

}  // namespace
}  // namespace cosmos
