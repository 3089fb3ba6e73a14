// Contact and force control in world files and runs (worlds/SCHEMA.md "Contact and force
// control"): the keys and their problems word for word, the force profiles, and the bundled
// press world end to end (its force, no contact loss, its recording, no allocation).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "allocation_counter.hpp"
#include "app/output/run_file.hpp"
#include "app/run/episode.hpp"
#include "app/world/world.hpp"
#include "temp_dir.hpp"
#include "world_problems.hpp"

namespace cosmos {
namespace {

const std::string kRobots = COSMOS_ROBOTS_DIR;
const std::string kWorlds = COSMOS_WORLDS_DIR;

std::string pressWorld(const std::string& table, const std::string& goal,
                       const std::string& extra) {
  return "robot:\n"
         "  urdf: " +
         kRobots +
         "/puma560_probe.urdf\n"
         "  frame: probe\n"
         "simulation: {duration: 1}\n"
         "obstacles:\n"
         "  table:\n"
         "    type: box\n"
         "    size: [0.5, 0.8, 0.05]\n"
         "    position: [0.55, 0.0, 0.1]\n" +
         table +
         "goals:\n"
         "  - position: [0.5, 0.0, 0.4]\n" +
         goal + extra;
}

using test::problemsOf;

TEST(ContactWorld, KeysAndTheirDefaults) {
  test::TempDir tmp;
  const WorldSpec w = loadWorld(tmp.write(
      "press.yaml", pressWorld("    solid: true\n"
                               "    contact: {stiffness: 2.0e6, friction: 0.4}\n",
                               "    force: {value: [0, 0, -5], profile: step, time: 0.2}\n",
                               "sensors: [{type: force_torque, frame: probe, bandwidth: 100}]\n")));
  ASSERT_EQ(w.obstacles.size(), 1u);
  EXPECT_TRUE(w.obstacles[0].solid);
  EXPECT_EQ(w.obstacles[0].contact.stiffness, 2e6);
  EXPECT_EQ(w.obstacles[0].contact.friction, 0.4);
  EXPECT_EQ(w.obstacles[0].contact.damping, ContactMaterial{}.damping);
  ASSERT_EQ(w.sensors.size(), 1u);
  EXPECT_EQ(w.sensors[0].frame, "probe");
  EXPECT_EQ(w.sensors[0].bandwidth, 100.0);
  EXPECT_EQ(w.sensors[0].noise, 0.0);
  ASSERT_TRUE(w.goals[0].force);
  const ForceGoalSpec& f = *w.goals[0].force;
  EXPECT_EQ(f.axes, Vector3(0, 0, 1));  // the nonzero axes of the value
  EXPECT_EQ(f.profile, ForceProfile::Step);
  // The profiles: step at `time`, ramp over `time`, constant.
  EXPECT_EQ(forceReference(f, 0.19), Vector3::Zero());
  EXPECT_EQ(forceReference(f, 0.2), Vector3(0, 0, -5));
  ForceGoalSpec ramp = f;
  ramp.profile = ForceProfile::Ramp;
  EXPECT_EQ(forceReference(ramp, 0.1), Vector3(0, 0, -2.5));
  EXPECT_EQ(forceReference(ramp, 3.0), Vector3(0, 0, -5));
  ramp.profile = ForceProfile::Constant;
  EXPECT_EQ(forceReference(ramp, 0.0), Vector3(0, 0, -5));
}

TEST(ContactWorld, EveryProblemWordForWord) {
  test::TempDir tmp;
  const std::string path = tmp.write(
      "bad.yaml", pressWorld("    contact: {stiffness: -1}\n",
                             "    force: {value: [0, 0, -5], axes: [0, 2, 1], profile: sine}\n",
                             "controller: {law: gauss}\n"
                             "sensors: [{type: camera, frame: hand}]\n"));
  const std::string f = path + ":";
  const std::vector<std::string> expected = {
      f + "10:14: obstacles.table.contact: only a solid obstacle has contact (add 'solid: true')",
      f + "10:26: obstacles.table.contact.stiffness: must be > 0 [N/m^1.5], got -1",
      f + "13:12: goals[0].force: only the khatib law has force rows (controller.law)",
      f + "13:38: goals[0].force.axes: each entry is 1 (force-controlled axis) or 0 (motion)",
      f + "13:58: goals[0].force.profile: expected constant, ramp or step, got 'sine'",
      f + "15:18: sensors[0].type: unknown sensor 'camera' (known: force_torque)",
      f + "15:33: sensors: the URDF has no frame 'hand'",
  };
  EXPECT_EQ(problemsOf(path), expected);
  const std::string noSensor = tmp.write(
      "no_sensor.yaml", pressWorld("    solid: true\n", "    force: {value: [0, 0, -5]}\n", ""));
  EXPECT_EQ(
      problemsOf(noSensor),
      std::vector<std::string>{
          noSensor + ":13:12: goals[0].force: a force goal closes on a force/torque sensor (add "
                     "sensors: [{type: force_torque, frame: LINK}])"});
}

TEST(ContactWorld, PressHoldsItsForceWithoutLosingContactOnThreeSeeds) {
  const WorldSpec world = loadWorld(kWorlds + "/puma_press.yaml");
  for (const std::uint64_t seed : {0, 1, 2}) {
    const EpisodeResult r = runEpisode(world, seed);
    EXPECT_TRUE(r.success) << "seed " << seed << ": "
                           << (r.failures.empty() ? "" : r.failures.front());
    EXPECT_TRUE(r.forceGoals);
    EXPECT_LT(r.forceRmsError, 0.5) << "seed " << seed;  // issue 17's bound [N]
    EXPECT_EQ(r.contactLost, 0) << "seed " << seed;
    EXPECT_EQ(r.collisions, 0) << "seed " << seed;  // the probe's contact is intended
  }
}

TEST(ContactWorld, WipeSlidesOnItsLineHoldingItsForceOnThreeSeeds) {
  // The stroke along y at x = 0.72 m: the probe's distance off that line while the second goal is
  // active (issue 17: < 2 mm; measured ≤ 1.53 mm) and the force RMS error (< 1 N; measured
  // 0.58 N) against μ = 0.3 friction.
  const WorldSpec world = loadWorld(kWorlds + "/puma_wipe.yaml");
  EpisodeOptions options;
  options.record = true;
  for (const std::uint64_t seed : {0, 1, 2}) {
    Episode episode(instantiateWorld(world, seed), options);
    const EpisodeResult r = episode.run();
    EXPECT_TRUE(r.success) << "seed " << seed << ": "
                           << (r.failures.empty() ? "" : r.failures.front());
    EXPECT_LT(r.forceRmsError, 1.0) << "seed " << seed;
    EXPECT_EQ(r.contactLost, 0) << "seed " << seed;
    const Recording& rec = r.recording;
    double offLine = 0.0;
    int stroke = 0;
    for (int k = 0; k < rec.samples(); ++k) {
      if (rec.goal[static_cast<std::size_t>(k)] != 1) continue;
      offLine = std::max(offLine, std::abs(rec.hand[static_cast<std::size_t>(7 * k)] - 0.72));
      ++stroke;
    }
    EXPECT_GT(stroke, 100) << "seed " << seed;
    EXPECT_LT(offLine, 2e-3) << "seed " << seed;
  }
}

TEST(ContactWorld, PressRunRecordsTheSensorAndAllocatesNothing) {
  const WorldSpec world = instantiateWorld(loadWorld(kWorlds + "/puma_press.yaml"), 1);
  EpisodeOptions options;
  options.record = true;
  Episode episode(world, options);
  const long allocations = test::allocationsDuring([&] {
    while (episode.step()) {
    }
  });
  EXPECT_EQ(allocations, 0);
  const EpisodeResult r = episode.result();
  const nlohmann::json doc = runDocument(episode, r);
  const nlohmann::json& s = doc["samples"];
  ASSERT_EQ(s["wrench"].size(), s["t"].size());
  ASSERT_EQ(s["wrench"][0].size(), 6u);
  ASSERT_EQ(s["force_target"].size(), s["t"].size());
  EXPECT_EQ(doc["sensors"][0]["frame"], "probe");
  EXPECT_EQ(doc["summary"]["contact_lost"], 0);
  // Late in the press (the last sample is past the goal, its force released) the probe presses
  // with the target force (noise 0.05 N, 200 Hz filter).
  const std::size_t k = 4 * s["t"].size() / 5;
  EXPECT_NEAR(s["wrench"][k][2].get<double>(), -10.0, 0.3);
  EXPECT_EQ(s["force_target"][k][2].get<double>(), -10.0);
}

}  // namespace
}  // namespace cosmos
