// Scenario tests: every bundled world (worlds/*.yaml) validates and meets its success criteria —
// or, marked `expect: fail`, fails them as it says — on several seeds; the avoidance worlds fail
// without their field (so the field is what passes them); the trap stalls; a run file replays the
// same trajectory; the example of worlds/SCHEMA.md is a valid world.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/output/run_file.hpp"
#include "app/run/episode.hpp"
#include "temp_dir.hpp"

namespace cosmos {
namespace {

const std::filesystem::path kWorlds = COSMOS_WORLDS_DIR;

std::vector<std::string> bundledWorlds() {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(kWorlds)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string pathOf(const std::string& name) { return (kWorlds / (name + ".yaml")).string(); }

TEST(BundledWorlds, AllValidateFromTheCommandLine) {
  const std::vector<std::string> names = bundledWorlds();
  const std::vector<std::string> expected = {"panda_figure8", "panda_floor",      "panda_shelf",
                                             "puma_box",      "puma_oscillating", "puma_room",
                                             "puma_sphere",   "puma_table_goal",  "puma_trap"};
  for (const std::string& e : expected) {
    EXPECT_NE(std::find(names.begin(), names.end(), e), names.end()) << e;
  }
  std::string command = "validate";
  for (const std::string& n : names) {
    command += ' ';
    command += pathOf(n);
  }
  const test::CommandResult r = test::runCosmos(command);
  EXPECT_EQ(r.exitCode, 0) << r.out;
}

class EveryWorld : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryWorld, MeetsItsCriteriaOrFailsAsItSaysOnThreeSeeds) {
  const WorldSpec world = loadWorld(pathOf(GetParam()));
  const SuccessSpec& c = world.success;
  // A world says what success means beyond reaching: a clearance or a tracking bound.
  EXPECT_TRUE(c.minClearance || c.maxTrackingError || c.rmsTrackingError) << GetParam();
  for (const std::uint64_t seed : {0, 1, 2}) {
    const EpisodeResult r = runEpisode(world, seed);
    EXPECT_FALSE(r.diverged) << GetParam() << " seed " << seed;
    EXPECT_EQ(r.success, !r.expectFailure)
        << GetParam() << " seed " << seed << ": "
        << (r.failures.empty() ? std::string("passed") : r.failures.front());
    if (!r.expectFailure) {
      EXPECT_EQ(r.collisions, 0) << GetParam() << " seed " << seed;
      EXPECT_EQ(r.reached, r.goals) << GetParam() << " seed " << seed;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Bundled, EveryWorld, ::testing::ValuesIn(bundledWorlds()),
                         [](const auto& info) { return info.param; });

class AvoidanceWorld : public ::testing::TestWithParam<std::string> {};

TEST_P(AvoidanceWorld, FailsWithoutItsField) {
  WorldSpec world = loadWorld(pathOf(GetParam()));
  const EpisodeResult with = runEpisode(world, 0);
  ASSERT_TRUE(with.success) << GetParam();
  EXPECT_LT(with.minClearance, with.clearanceRange) << "the field never acted";
  world.fields.obstacle.eta = 0.0;
  for (ObstacleSpec& o : world.obstacles) {
    if (o.field) o.field->eta = 0.0;
  }
  const EpisodeResult without = runEpisode(world, 0);
  EXPECT_FALSE(without.success) << GetParam() << ": passes without the field too";
  EXPECT_LT(without.minClearance, with.minClearance) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Bundled, AvoidanceWorld,
                         ::testing::Values("puma_box", "puma_sphere", "puma_room", "panda_figure8",
                                           "panda_shelf"),
                         [](const auto& info) { return info.param; });

TEST(BundledWorlds, GoalsAboveATableAreHeldOffWithoutGoalConsistentRanges) {
  WorldSpec world = loadWorld(pathOf("puma_table_goal"));
  const EpisodeResult with = runEpisode(world, 0);
  ASSERT_TRUE(with.success) << with.failures.front();
  EXPECT_LT(with.minClearance, 0.05);  // the wrist links end well inside the table's range
  world.planner.goalRangeFraction = 0.0;
  const EpisodeResult without = runEpisode(world, 0);
  EXPECT_EQ(without.reached, 0);
  EXPECT_EQ(without.collisions, 0);
}

TEST(BundledWorlds, TrapStallsInFrontOfTheWallWithoutColliding) {
  const EpisodeResult r = runEpisode(loadWorld(pathOf("puma_trap")), 0);
  EXPECT_TRUE(r.expectFailure);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.reached, 0);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(r.stalls, 1);
  EXPECT_GE(r.minClearance, 0.02);  // held off the wall, not crashed into it
  const auto stall = std::find_if(r.events.begin(), r.events.end(),
                                  [](const Event& e) { return e.type == EventType::Stall; });
  ASSERT_NE(stall, r.events.end());
  EXPECT_EQ(stall->goal, 0);
}

TEST(BundledWorlds, OscillatingBallsNeedTheStiffnessBoundOnlyWithoutTheRotors) {
  // puma_oscillating at 225 Hz: the balls throw the wrist onto its limit. Without its rotors the
  // wrist is 110-4850× lighter, and barriers stiffer than the servo can hold (fields.hpp, the
  // sampled loop's bound) made it chatter between its limits, saturate and diverge (4 of seeds
  // 0-4); the plant's joint stops now keep it from diverging, but without the bound it still
  // chatters: 640-690 saturated joint-ticks and the goal missed on seeds 1-4 and 7 of 0-7, and on
  // seeds 4 and 5 since the braking look-ahead softens the balls' approach (fields/README.md
  // "Clutter"). With the bound: no saturation, the goal reached. With the rotors (the bundled
  // world) it holds either way.
  WorldSpec world = loadWorld(pathOf("puma_oscillating"));
  ASSERT_EQ(world.simulation.rates.servoRate, 225.0);
  ASSERT_GT(world.robot.armature.size(), 0);
  auto holds = [](const EpisodeResult& r, std::uint64_t seed) {
    EXPECT_FALSE(r.diverged) << seed;
    EXPECT_EQ(r.saturations, 0) << seed;
    EXPECT_EQ(r.collisions, 0) << seed;
    EXPECT_TRUE(r.success) << seed;
    // Every servo tick is counted once, by its status (225 Hz over the simulated time).
    long ticks = 0;
    for (const long n : r.servoStatusTicks) ticks += n;
    EXPECT_NEAR(static_cast<double>(ticks), 225.0 * r.simTime, 1.0) << seed;
    EXPECT_EQ(r.servoStatusTicks[static_cast<int>(ServoStatus::Saturated)], 0) << seed;
  };
  for (const double bound : {1.0, 0.0}) {
    world.fields.stiffnessBound = bound;
    for (const std::uint64_t seed : {1, 2}) holds(runEpisode(world, seed), seed);
  }
  world.robot.armature = VectorX();
  world.fields.stiffnessBound = 1.0;
  for (const std::uint64_t seed : {1, 2}) holds(runEpisode(world, seed), seed);
  world.fields.stiffnessBound = 0.0;
  for (const std::uint64_t seed : {4, 5}) {
    const EpisodeResult without = runEpisode(world, seed);
    EXPECT_FALSE(without.success) << seed;
    EXPECT_GT(without.saturations, 300) << seed;  // measured 642 and 653 joint-ticks
    EXPECT_GT(without.servoStatusTicks[static_cast<int>(ServoStatus::Saturated)], 0) << seed;
  }
}

TEST(BundledWorlds, RunFileReplaysTheSameTrajectory) {
  test::TempDir tmp;
  const test::CommandResult run = test::runCosmos(
      "run " + pathOf("puma_sphere") + " --quiet --seed 5 --out " + tmp.file("run.json"));
  ASSERT_EQ(run.exitCode, 0) << run.out;
  const nlohmann::json doc = readRunFile(tmp.file("run.json"));
  // The file names the world, the seed and the law: running them again gives every sample.
  EpisodeOptions options;
  options.controller = doc["controller"].get<std::string>();
  options.record = true;
  const EpisodeResult again = runEpisode(loadWorld(doc["world"]["file"].get<std::string>()),
                                         doc["seed"].get<std::uint64_t>(), options);
  const Recording& rec = again.recording;
  ASSERT_EQ(doc["samples"]["count"].get<int>(), rec.samples());
  for (int k = 0; k < rec.samples(); ++k) {
    for (int j = 0; j < rec.nq; ++j) {
      ASSERT_EQ(doc["samples"]["q"][k][j].get<double>(), rec.q[k * rec.nq + j]) << k;
    }
  }
  EXPECT_EQ(doc["obstacles"][0]["motion"]["type"], "waypoints");
}

TEST(BundledWorlds, SchemaExampleIsAValidWorld) {
  const std::string schema = test::readText((kWorlds / "SCHEMA.md").string());
  const std::size_t begin = schema.find("```yaml\n");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = schema.find("```", begin + 8);
  std::string example = schema.substr(begin + 8, end - begin - 8);
  // As if written in worlds/.
  test::TempDir tmp;
  const std::string robots = "urdf: " + (kWorlds / "robots").string() + "/";
  example.replace(example.find("urdf: robots/"), 13, robots);
  const WorldSpec w = loadWorld(tmp.write("example.yaml", example));
  EXPECT_EQ(w.obstacles.size(), 1u);
  EXPECT_EQ(w.goals.size(), 1u);
}

TEST(BundledWorlds, PandaHandStaysOnTheTablePlaneWhileTheForearmIsHeldOffTheBall) {
  const WorldSpec world = loadWorld(pathOf("panda_table_plane"));
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const EpisodeResult r = runEpisode(world, seed);
    EXPECT_TRUE(r.success) << seed;
    EXPECT_EQ(r.collisions, 0) << seed;
    EXPECT_LT(r.maxConstraintViolation, 1e-6) << seed;    // the drift bound [m]
    EXPECT_LT(r.minClearance, r.clearanceRange) << seed;  // the field acted on the ball
    EXPECT_EQ(r.clearanceLink, "panda_link5") << seed;    // ... on the forearm
  }
}

TEST(BundledWorlds, PumaWithAPassiveWristReachesItsGoalsWithoutCommandingJoint4) {
  const WorldSpec world = loadWorld(pathOf("puma_passive_wrist"));
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const EpisodeResult r = runEpisode(world, seed);
    EXPECT_TRUE(r.success) << seed;
    EXPECT_EQ(r.controller, "uan") << seed;
    EXPECT_LT(r.maxPassiveTorque, 1e-9) << seed;  // UAN's null-space torque, mistry (20)
  }
}

}  // namespace
}  // namespace cosmos
