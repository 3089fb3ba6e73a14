// The episode loop: allocation-free steps, determinism, the goal sequencer and its references,
// contact and clearance evaluation, and the run file written losslessly.
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>

#include "allocation_counter.hpp"
#include "app/output/run_file.hpp"
#include "app/run/episode.hpp"
#include "temp_dir.hpp"

namespace cosmos {
namespace {

const std::string kRobots = COSMOS_ROBOTS_DIR;

// The PUMA 560 controlled at its wrist centre (frame link6), the wrist held by the default posture
// gains, from a posture in front of it; `body` adds sections, the other arguments lines of those
// sections.
std::string puma(const std::string& body, const std::string& simulation = "",
                 const std::string& robot = "", const std::string& controller = "") {
  return "robot:\n"
         "  urdf: " +
         kRobots +
         "/puma560.urdf\n"
         "  frame: link6\n"
         "  q0: [-0.7, 0.5, -2.5, 0, 0, 0]\n" +
         robot + "controller:\n" + controller +
         "simulation:\n"
         "  rates: cosmos1987\n" +
         (simulation.find("duration") == std::string::npos ? "  duration: 5\n" : "") + simulation +
         body;
}

const std::string kBoxScene =
    "obstacles:\n"
    "  box: {type: box, size: [0.2, 0.2, 0.3], position: [0.62, -0.05, 0.45]}\n"
    "  floor: {type: plane, position: [0, 0, 0]}\n"
    "  ball: {type: sphere, radius: 0.05, position: [0.2, 0.6, 1.2],\n"
    "         motion: {type: sinusoid, amplitude: [0, 0.1, 0], frequency: 0.5}}\n"
    "goals:\n"
    "  - position: [0.55, 0.45, 0.5]\n";

class Episodes : public ::testing::Test {
 protected:
  WorldSpec load(const std::string& text, const std::string& name = "w.yaml") {
    return loadWorld(tmp.write(name, text));
  }
  test::TempDir tmp;
};

// Hand speeds [m/s] between recorded samples.
std::vector<double> handSpeeds(const Recording& r) {
  std::vector<double> speeds;
  for (int k = 1; k < r.samples(); ++k) {
    const Eigen::Map<const Vector3> a(&r.hand[7 * (k - 1)]), b(&r.hand[7 * k]);
    speeds.push_back((b - a).norm() / (r.t[k] - r.t[k - 1]));
  }
  return speeds;
}

struct AllocationCase {
  const char* name;
  std::string fields, simulation, robot, controller;
};

class EpisodeAllocations : public Episodes, public ::testing::WithParamInterface<AllocationCase> {};

TEST_P(EpisodeAllocations, StepsAllocateNothing) {
  const AllocationCase& c = GetParam();
  const WorldSpec world = load(puma(kBoxScene + c.fields, c.simulation, c.robot, c.controller));
  EpisodeOptions options;
  options.record = true;
  Episode episode(instantiateWorld(world, 1), options);
  long steps = 0;
  const long allocations = test::allocationsDuring([&] {
    while (episode.step()) ++steps;
  });
  EXPECT_EQ(allocations, 0) << GetParam().name;
  EXPECT_GT(steps, 1000);
  const EpisodeResult r = episode.result();
  EXPECT_FALSE(r.diverged);
  EXPECT_GT(r.recording.samples(), 100);
}

INSTANTIATE_TEST_SUITE_P(
    Worlds, EpisodeAllocations,
    ::testing::Values(AllocationCase{"khatib", "fields: {rho0: 0.12}\n", "", "", ""},
                      AllocationCase{"gauss, rk4, model error", "", "  integrator: rk4\n",
                                     "  model_error: 0.1\n", "  law: gauss\n"},
                      AllocationCase{"noise", "", "  noise: {q: 1.0e-4, v: 1.0e-3}\n", "", ""},
                      AllocationCase{
                          "self field",
                          "fields: {self_collision: {eta: 5.0e-4, rho0: 0.03, force_cap: 30}}\n",
                          "", "", ""}),
    [](const auto& info) { return std::to_string(info.index); });

TEST_F(Episodes, SameSeedSameRunOtherSeedOtherRun) {
  std::string scene = kBoxScene;
  const std::string fixed = "position: [0.62, -0.05, 0.45]}";
  scene.replace(scene.find(fixed), fixed.size(),
                "position: [0.62, -0.05, 0.45], random: {position: [0.02, 0.02, 0]}}");
  const WorldSpec world =
      load(puma(scene, "  noise: {q: 1.0e-4, v: 1.0e-3}\n", "  model_error: 0.1\n"));
  EpisodeOptions options;
  options.record = true;
  const EpisodeResult a = runEpisode(world, 3, options), b = runEpisode(world, 3, options),
                      c = runEpisode(world, 4, options);
  EXPECT_EQ(a.recording.q, b.recording.q);  // bit-identical
  EXPECT_EQ(a.recording.tau, b.recording.tau);
  EXPECT_EQ(a.recording.pairs.size(), b.recording.pairs.size());
  EXPECT_NE(a.recording.q, c.recording.q);
  EXPECT_EQ(a.seed, 3u);
}

TEST_F(Episodes, KhatibAttractorHoldsTheHandAtVmax) {
  // khatib (20-21): far from the goal the hand moves at V_max, never faster (no obstacle).
  const WorldSpec world =
      load(puma("fields: {v_max: 0.2}\n"
                "goals: [{position: [0.55, 0.45, 0.5]}]\n",
                "  duration: 9\n"));
  EpisodeOptions options;
  options.record = true;
  const EpisodeResult r = runEpisode(world, 0, options);
  ASSERT_EQ(r.reached, 1) << r.failures.front() << " " << r.simTime << " " << tmp.path();
  const std::vector<double> v = handSpeeds(r.recording);
  const double peak = *std::max_element(v.begin(), v.end());
  // The limit acts on the desired velocity; the hand follows it through k_v = 20 /s, so it
  // overshoots V_max by a few per cent at most.
  EXPECT_LT(peak, 0.2 * 1.05);
  EXPECT_GT(peak, 0.2 * 0.95);
  // 1.1 m at 0.2 m/s: at least 5.5 s would be needed; the goal is ~1.1 m away.
  EXPECT_GT(r.timeToGoal, 1.0 / 0.2);
}

// robot.payload: a point mass at com in the operational frame, on the plant's model and, when
// known, on the controller's; a 5 kg load the controller does not know of holds the hand off
// the goal (gravity compensated without it), one it knows does not.
TEST_F(Episodes, PayloadIsCarriedByThePlantAndKnownToTheControllerUnlessNot) {
  const std::string goal = "goals: [{position: [0.55, 0.45, 0.5]}]\n";
  const auto run = [&](const std::string& payload) {
    EpisodeOptions options;
    options.record = true;
    Episode episode(load(puma(goal, "  duration: 8\n  stop_at_goal: false\n", payload)), options);
    const EpisodeResult r = episode.run();
    const Eigen::Map<const Vector3> hand(&r.recording.hand[7 * (r.recording.samples() - 1)]);
    double mass = 0.0;
    for (const Inertia& y : episode.model().inertia) mass += y.m;
    return std::make_pair(mass, (hand - Vector3(0.55, 0.45, 0.5)).norm());
  };
  const auto [bare, bareError] = run("");
  const auto [known, knownError] = run("  payload: {mass: 5, com: [0, 0, 0.1]}\n");
  const auto [unknown, unknownError] =
      run("  payload: {mass: 5, com: [0, 0, 0.1], known: false}\n");
  EXPECT_NEAR(known - bare, 5.0, 1e-9);
  EXPECT_NEAR(unknown - bare, 5.0, 1e-9);
  EXPECT_LT(bareError, 0.01);
  EXPECT_LT(knownError, 0.01);
  EXPECT_GT(unknownError, 2.0 * knownError + 0.01) << bareError << " " << knownError;
}

TEST_F(Episodes, OtherLawsTrackAMinimumJerkSegmentPeakingAtVmax) {
  const WorldSpec world =
      load(puma("fields: {v_max: 0.3}\n"
                "goals: [{position: [0.55, 0.45, 0.5]}]\n",
                "  duration: 9\n", "", "  law: gauss\n"));
  EpisodeOptions options;
  options.record = true;
  const EpisodeResult r = runEpisode(world, 0, options);
  EXPECT_EQ(r.controller, "gauss");
  ASSERT_EQ(r.reached, 1);
  double peak = 0.0;
  const Recording& rec = r.recording;
  for (int k = 1; k < rec.samples(); ++k) {
    const Eigen::Map<const Vector3> a(&rec.reference[3 * (k - 1)]), b(&rec.reference[3 * k]);
    peak = std::max(peak, (b - a).norm() / (rec.t[k] - rec.t[k - 1]));
  }
  // Hogan's profile peaks at 15/8 d / T = V_max mid-way; finite differences over 4.4 ms lose
  // less than 0.1 %.
  EXPECT_NEAR(peak, 0.3, 0.3 * 2e-3);
}

TEST_F(Episodes, GoalsAreVisitedInOrderAndDwellHoldsTheGoal) {
  const WorldSpec world =
      load(puma("goals:\n"
                "  - {position: [0.6, 0.0, 0.7], tolerance: 0.02, dwell: 0.3}\n"
                "  - {position: [0.5, -0.45, 0.5]}\n",
                "  duration: 8\n"));
  EpisodeOptions options;
  options.record = true;
  const EpisodeResult r = runEpisode(world, 0, options);
  ASSERT_EQ(r.reached, 2);
  ASSERT_EQ(r.goalTimes.size(), 2u);
  EXPECT_LT(r.goalTimes[0] + 0.3, r.goalTimes[1]);
  EXPECT_DOUBLE_EQ(r.timeToGoal, r.goalTimes[1]);
  const Recording& rec = r.recording;
  int switched = -1;
  for (int k = 0; k < rec.samples(); ++k) {
    const double t = rec.t[k];
    const Eigen::Map<const Vector3> hand(&rec.hand[7 * k]);
    if (t >= r.goalTimes[0] && t < r.goalTimes[0] + 0.3 - 1e-9) {
      // Dwelling: goal 0 stays active and the hand stays within its tolerance.
      EXPECT_EQ(rec.goal[k], 0) << t;
      EXPECT_LE((hand - Vector3(0.6, 0.0, 0.7)).norm(), 0.02) << t;
    }
    if (switched < 0 && rec.goal[k] == 1) switched = k;
  }
  ASSERT_GE(switched, 0);
  EXPECT_NEAR(rec.t[switched], r.goalTimes[0] + 0.3, 0.005);  // one servo period
  EXPECT_EQ(rec.goal.back(), -1);                             // all reached
  ASSERT_GE(r.events.size(), 2u);
  EXPECT_EQ(r.events.front().type, EventType::GoalReached);
  EXPECT_TRUE(r.success);
}

TEST_F(Episodes, ContactIsACollisionAndFailsTheCriteria) {
  // No field (η = 0) and a box across the straight path of the hand.
  const WorldSpec world =
      load(puma("obstacles:\n"
                "  wall: {type: box, size: [0.3, 0.05, 0.6], position: [0.55, -0.1, 0.6]}\n"
                "fields: {eta: 0}\n"
                "goals: [{position: [0.55, 0.45, 0.5]}]\n"
                "success: {min_clearance: 0.01}\n"));
  const EpisodeResult r = runEpisode(world, 0);
  EXPECT_FALSE(r.success);
  EXPECT_GE(r.collisions, 1);
  EXPECT_LT(r.minClearance, 0.0);
  EXPECT_EQ(r.clearanceObstacle, "wall");
  const auto collision = std::find_if(r.events.begin(), r.events.end(), [](const Event& e) {
    return e.type == EventType::Collision;
  });
  ASSERT_NE(collision, r.events.end());
  EXPECT_EQ(collision->obstacle, 0);
  EXPECT_LE(collision->value, 0.0);
  ASSERT_GE(r.failures.size(), 2u);
  EXPECT_NE(
      std::find_if(r.failures.begin(), r.failures.end(),
                   [](const std::string& f) { return f.find("collision") != std::string::npos; }),
      r.failures.end());
  EXPECT_NE(std::find_if(r.failures.begin(), r.failures.end(),
                         [&](const std::string& f) {
                           return f.rfind("clearance -", 0) == 0 &&
                                  f.find(r.clearanceLink + " to wall at") != std::string::npos;
                         }),
            r.failures.end());
}

TEST_F(Episodes, TheFieldKeepsTheSameArmClearOfTheSameWall) {
  // The scene above with the default field: the wall is passed with clearance.
  const WorldSpec world =
      load(puma("obstacles:\n"
                "  wall: {type: box, size: [0.3, 0.05, 0.3], position: [0.55, -0.1, 0.45]}\n"
                "fields: {rho0: 0.12}\n"
                "goals: [{position: [0.55, 0.45, 0.5]}]\n"
                "success: {min_clearance: 0.01}\n",
                "  duration: 8\n"));
  const EpisodeResult r = runEpisode(world, 0);
  EXPECT_TRUE(r.success) << (r.failures.empty() ? "" : r.failures.front());
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.minClearance, 0.01);
  EXPECT_LT(r.minClearance, 0.12);  // it did come within the field's range
}

TEST_F(Episodes, ExpectedFailureIsCarriedToTheResult) {
  const WorldSpec world =
      load(puma("goals: [{position: [0.55, 0.45, 0.5]}]\n"
                "success: {within: 0.5, expect: fail, reason: too fast for the arm}\n"));
  const EpisodeResult r = runEpisode(world, 0);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.expectFailure);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_NE(r.failures[0].find("after 0.500 s"), std::string::npos) << r.failures[0];
}

TEST_F(Episodes, PandaTracksTheFigure8) {
  const WorldSpec world = load(
      "robot:\n"
      "  urdf: " +
      kRobots +
      "/panda.urdf\n"
      "  q0: [0, -0.3, 0, -2.0, 0, 1.7, 0.785]\n"
      "simulation: {duration: 4}\n"
      "trajectory: {type: figure8, center: [0.46486, 0, 0.584603], period: 4}\n"
      "success: {max_tracking_error: 0.02, rms_tracking_error: 0.004}\n");
  const EpisodeResult r = runEpisode(world, 0);
  EXPECT_TRUE(r.success) << (r.failures.empty() ? "" : r.failures.front());
  EXPECT_EQ(r.goals, 0);
  EXPECT_GT(r.maxTrackingError, 0.0);
  EXPECT_LT(r.rmsTrackingError, r.maxTrackingError + 1e-15);
  EXPECT_DOUBLE_EQ(r.simTime, 4.0);
}

TEST_F(Episodes, RunFileAndCsvAreLossless) {
  const WorldSpec world = load(puma(kBoxScene + "fields: {rho0: 0.12}\n", "  duration: 2\n"));
  EpisodeOptions options;
  options.record = true;
  Episode episode(instantiateWorld(world, 0), options);
  const EpisodeResult r = episode.run();
  const nlohmann::json doc = runDocument(episode, r);
  // JSON text → back: the same doubles.
  const nlohmann::json back = nlohmann::json::parse(doc.dump());
  const Recording& rec = r.recording;
  ASSERT_EQ(back["samples"]["count"].get<int>(), rec.samples());
  for (int k = 0; k < rec.samples(); ++k) {
    ASSERT_EQ(back["samples"]["t"][k].get<double>(), rec.t[k]);
    for (int j = 0; j < rec.nv; ++j) {
      ASSERT_EQ(back["samples"]["tau"][k][j].get<double>(), rec.tau[k * rec.nv + j]);
    }
  }
  // CSV: every number of the sample rows reads back as the same double.
  const std::string csv = tmp.file("run.csv");
  const std::vector<std::string> files = writeRunCsv(back, csv);
  ASSERT_EQ(files.size(), 3u);
  std::istringstream in(test::readText(csv));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("t,q_joint1,", 0), 0u);
  for (int k = 0; k < rec.samples(); ++k) {
    ASSERT_TRUE(std::getline(in, line));
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(std::strtod(cells[0].c_str(), nullptr), rec.t[k]);
    for (int j = 0; j < rec.nq; ++j) {
      ASSERT_EQ(std::strtod(cells[1 + j].c_str(), nullptr), rec.q[k * rec.nq + j]);
    }
    for (int j = 0; j < 7; ++j) {
      ASSERT_EQ(std::strtod(cells[1 + rec.nq + 2 * rec.nv + j].c_str(), nullptr),
                rec.hand[7 * k + j]);
    }
  }
  // The pairs file has one row per recorded pair.
  std::istringstream pairs(test::readText(files[1]));
  long rows = -1;
  while (std::getline(pairs, line)) ++rows;
  EXPECT_EQ(rows, static_cast<long>(rec.pairs.size()));
  EXPECT_GT(rows, 0);
}

}  // namespace
}  // namespace cosmos
