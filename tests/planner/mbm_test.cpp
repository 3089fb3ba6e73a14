// MotionBenchMaker: a small subset of the cage family (COSMOS_MBM_DIR) loads, our start/goal
// verdicts agree with validity.json, the valid problems plan and their paths pass a dense
// re-check; loader errors name the file and field; the summary statistics.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "app/commands/benchmark_command.hpp"
#include "app/run/episode.hpp"
#include "collision/collision_check.hpp"
#include "core/error.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"

namespace cosmos {
namespace {

const std::string kMbm = COSMOS_MBM_DIR;
const std::string kRobot = std::string(COSMOS_ROBOTS_DIR) + "/panda_hand.urdf";

bool haveMbm() { return std::filesystem::exists(kMbm + "/index.json"); }

TEST(Mbm, CageSubsetLoadsJudgesAndPlans) {
  if (!haveMbm()) GTEST_SKIP() << "no MotionBenchMaker data at " << kMbm;
  const std::vector<MbmProblem> cage = loadMbmFamily(kMbm + "/cage.json");
  ASSERT_EQ(cage.size(), 100u);
  EXPECT_EQ(cage[0].id, "cage/0001");
  EXPECT_EQ(cage[0].family, "cage");
  ASSERT_EQ(cage[0].start.size(), 7);
  EXPECT_DOUBLE_EQ(cage[0].start[3], -2.356);  // the "ready" pose
  ASSERT_EQ(cage[0].obstacles.size(), 8u);
  EXPECT_EQ(cage[0].obstacles[0].name, "Cube1");
  EXPECT_EQ(cage[0].obstacles[0].shape.type, ShapeType::Box);
  EXPECT_DOUBLE_EQ(cage[0].obstacles[0].shape.size.x(), 0.035);  // half of the 0.07 m cube

  // Four valid problems and cage/0020, whose goal collides with Cube1 (validity.json).
  std::vector<MbmProblem> subset(cage.begin(), cage.begin() + 4);
  subset.push_back(cage[19]);
  ASSERT_EQ(subset.back().id, "cage/0020");
  const Model model = loadUrdf(kRobot);
  CollisionOptions options;
  options.disabledLinkPairs = loadMbmDisabledPairs(kMbm + "/panda_spheres.json");
  const CollisionModel robot = loadCollisionModel(model, kRobot, options);
  const std::map<std::string, MbmReferenceValidity> reference =
      loadMbmValidity(kMbm + "/validity.json");
  std::vector<MbmOutcome> outcomes;
  for (const MbmProblem& p : subset) {
    const MbmOutcome out = planMbmProblem(model, robot, p, PlannerOptions{});
    ASSERT_EQ(reference.count(p.id), 1u);
    EXPECT_EQ(out.startValid, reference.at(p.id).startValid) << p.id;
    EXPECT_EQ(out.goalValid, reference.at(p.id).goalValid) << p.id;
    if (out.skipped) {
      EXPECT_EQ(p.id, "cage/0020");
      EXPECT_NE(out.skipReason.find("goal: "), std::string::npos);
      EXPECT_NE(out.skipReason.find("'Cube1'"), std::string::npos) << out.skipReason;
      outcomes.push_back(out);
      continue;
    }
    ASSERT_TRUE(out.planSuccess) << p.id << ": " << out.status;
    EXPECT_EQ(out.path.front(), p.start);
    EXPECT_EQ(out.path.back(), p.goal);
    // Dense re-check at 1/640 rad with the full proximity query. The planner verified the path
    // at 1/320 rad near obstacles (planner.hpp); between two of its samples a robot point moves
    // ≤ ‖ρ‖₂·(1/320)/2 ≤ 2.1 m · 1.56 mrad ≤ 3.3 mm (ρ: the Panda's reach bounds, ≤ 1.17 m per
    // joint, planner.hpp), the deepest contact the verification can miss.
    const CollisionModel world = mbmWorld(robot, p);
    CollisionData cdata(world);
    Data data(model);
    double deepest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < out.path.size(); ++k) {
      const VectorX delta = out.path[k] - out.path[k - 1];
      const int n = std::max(1, static_cast<int>(std::ceil(delta.norm() * 640.0)));
      for (int j = 0; j <= n; ++j) {
        forwardKinematics(model, data, out.path[k - 1] + delta * (double(j) / n));
        computeProximity(world, cdata, data, 0.0);
        for (int c = 0; c < cdata.count; ++c)
          deepest = std::min(deepest, cdata.proximities[c].distance);
      }
    }
    EXPECT_TRUE(deepest == std::numeric_limits<double>::infinity() || deepest > -0.0033)
        << p.id << ": " << deepest << " m";
    outcomes.push_back(out);
  }
  const std::vector<MbmFamilySummary> summary = summarizeMbm(outcomes);
  ASSERT_EQ(summary.size(), 2u);  // cage, all
  EXPECT_EQ(summary[0].family, "cage");
  EXPECT_EQ(summary[0].problems, 5);
  EXPECT_EQ(summary[0].skipped, 1);
  EXPECT_EQ(summary[0].planSuccesses, 4);
  EXPECT_DOUBLE_EQ(summary[0].planSuccessRate, 1.0);
}

TEST(Mbm, ClosedLoopReachesTheGoalConfigurationWithoutContact) {
  // Two box problems executed in closed loop (planner intermediate goals + FIRAS + khatib on the
  // simulated Panda): every joint within 0.05 rad of the goal for 0.2 s, no contact at any tick.
  if (!haveMbm()) GTEST_SKIP() << "no MotionBenchMaker data at " << kMbm;
  MbmBenchmarkOptions options;
  options.dir = kMbm;
  options.robot = kRobot;
  options.family = "box";
  options.limit = 2;
  const MbmBenchmarkReport report = runMbmBenchmark(options);
  ASSERT_EQ(report.closedLoop.size(), 2u);
  for (std::size_t k = 0; k < report.closedLoop.size(); ++k) {
    const MbmClosedLoopOutcome& c = report.closedLoop[k];
    EXPECT_TRUE(c.run);
    EXPECT_TRUE(c.success) << report.outcomes[k].id << ": " << c.failure;
    EXPECT_FALSE(c.collided);
    EXPECT_GT(c.timeToGoal, 0.2);
    EXPECT_GT(c.minClearance, 0.0);
    EXPECT_GE(c.plans, 1);
  }
  const nlohmann::json j = mbmReportJson(report, options);
  EXPECT_EQ(j["families"]["box"]["closed_loop_success"], 1.0);
  EXPECT_EQ(j["families"]["box"]["collisions"], 0);
  for (const char* key :
       {"closed_loop_success", "collided", "time_to_goal", "min_clearance", "replans"})
    EXPECT_TRUE(j["problems"][0].contains(key)) << key;

  // The same problems with the field's ranges kept at ρ0 near the goal: the field holds the hand
  // off goals that sit about a centimetre from the obstacles (the goal-nonreachable problem).
  const std::vector<MbmProblem> box = loadMbmFamily(kMbm + "/box.json");
  WorldSpec world =
      mbmProblemWorld(box[0], kRobot, loadMbmDisabledPairs(kMbm + "/panda_spheres.json"), options,
                      kMbm + "/box.json");
  world.planner.goalRangeFraction = 0.0;
  const EpisodeResult without = runEpisode(world, 1);
  EXPECT_FALSE(without.success);
  EXPECT_EQ(without.reached, 0);
}

TEST(Mbm, LoaderErrorsNameTheFileAndField) {
  const std::string file =
      (std::filesystem::temp_directory_path() / "cosmos_mbm_bad_family.json").string();
  {
    std::ofstream out(file);
    out << R"({"family": "box", "problems": [{"id": "box/0001", "start": [0, 0, 0, 0, 0, 0, 0],
              "goals": [[0, 0, 0, 0, 0, 0, 0]],
              "obstacles": [{"name": "lid", "type": "cone", "position": [0, 0, 0],
                             "quat_wxyz": [1, 0, 0, 0]}]}]})";
  }
  try {
    loadMbmFamily(file);
    FAIL() << "no error for a cone";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_EQ(e.element(), "problem 'box/0001' obstacle 0 'lid'.type");
    EXPECT_EQ(e.reason(), "unknown obstacle type 'cone'");
  }
  {
    std::ofstream out(file);
    out << R"({"family": "box", "problems": [{"id": "box/0002", "start": [0, 0],
              "goals": [[0, 0, 0]], "obstacles": []}]})";
  }
  try {
    loadMbmFamily(file);
    FAIL() << "no error for a goal of the wrong size";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.element(), "problem 'box/0002'.goals[0]");
    EXPECT_EQ(e.reason(), "expected an array of 2 numbers");
  }
  std::remove(file.c_str());
  EXPECT_THROW(loadMbmFamily(file), LoadError);  // missing file
}

TEST(Mbm, SummaryStatistics) {
  auto outcome = [](const char* family, bool skipped, bool success, double time) {
    MbmOutcome o;
    o.family = family;
    o.skipped = skipped;
    o.planSuccess = success;
    o.planTime = time;
    return o;
  };
  const std::vector<MbmOutcome> outcomes = {
      outcome("a", false, true, 0.001), outcome("a", false, true, 0.003),
      outcome("a", false, false, 1.0), outcome("a", true, false, 0.0),
      outcome("b", false, true, 0.002)};
  const std::vector<MbmFamilySummary> s = summarizeMbm(outcomes);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].family, "a");
  EXPECT_EQ(s[0].problems, 4);
  EXPECT_EQ(s[0].skipped, 1);
  EXPECT_DOUBLE_EQ(s[0].planSuccessRate, 2.0 / 3.0);  // skipped problems are not in the rate
  EXPECT_DOUBLE_EQ(s[0].planTimeMedian, 0.003);       // nearest rank of {1, 3, 1000} ms
  EXPECT_DOUBLE_EQ(s[0].planTimeP95, 1.0);
  EXPECT_EQ(s[2].family, "all");
  EXPECT_EQ(s[2].problems, 5);
  EXPECT_DOUBLE_EQ(s[2].planTimeMedian, 0.002);  // {1, 2, 3, 1000} ms: rank ⌈0.5·4⌉ = 2
  EXPECT_DOUBLE_EQ(percentile({}, 50.0), 0.0);
  EXPECT_DOUBLE_EQ(percentile({5.0}, 95.0), 5.0);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 95.0), 10.0);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 50.0), 5.0);
}

}  // namespace
}  // namespace cosmos
