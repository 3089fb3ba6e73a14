// Contact and force control in world files and runs (worlds/SCHEMA.md "Contact and force
// control"): the keys and their problems word for word, the force profiles, and the bundled
// press world end to end (its force, no contact loss, its recording, no allocation).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "allocation_counter.hpp"
#include "app/output/format.hpp"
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

TEST(ContactWorld, PressHoldsItsForceUnderConstantAndStepReferencesOnThreeSeeds) {
  // puma_press's ramp replaced by the two other profiles (khatib (17) force rows, issue 17):
  // 10 N from the start, or from 0.3 s on, the probe 2 cm above the table until it falls onto it.
  // The recorded F_d follows the profile; the force RMS error stays under the press's 0.5 N
  // (measured 0.016-0.019 N) without contact loss.
  test::TempDir tmp;
  EpisodeOptions options;
  options.record = true;
  for (const std::string profile : {"profile: constant", "profile: step, time: 0.3"}) {
    const std::string path = tmp.write("profile.yaml", "include: " + kWorlds +
                                                           "/puma_press.yaml\n"
                                                           "goals:\n"
                                                           "  - position: [0.5, 0.0, 0.31]\n"
                                                           "    orientation: [0, 1, 0, 0]\n"
                                                           "    tolerance: 0.005\n"
                                                           "    dwell: 4.5\n"
                                                           "    force: {value: [0, 0, -10], " +
                                                           profile + ", gain: 1, damping: 100}\n");
    const WorldSpec world = loadWorld(path);
    for (const std::uint64_t seed : {0, 1, 2}) {
      Episode episode(instantiateWorld(world, seed), options);
      const EpisodeResult r = episode.run();
      EXPECT_TRUE(r.success) << profile << ", seed " << seed << ": "
                             << (r.failures.empty() ? "" : r.failures.front());
      EXPECT_LT(r.forceRmsError, 0.5) << profile << ", seed " << seed;
      EXPECT_EQ(r.contactLost, 0) << profile << ", seed " << seed;
      const Recording& rec = r.recording;
      const double start = world.goals[0].force->profile == ForceProfile::Step ? 0.3 : 0.0;
      for (int k = 0; k + 1 < rec.samples(); ++k) {  // the last sample is past the goal
        const double t = rec.t[static_cast<std::size_t>(k)];
        ASSERT_EQ(rec.forceTarget[3 * static_cast<std::size_t>(k) + 2], t >= start ? -10.0 : 0.0)
            << profile << ", t = " << t;
      }
    }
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
  EXPECT_EQ(doc["sensors"][0]["noise"], 0.05);  // puma_press: noise 0.05 N, 200 Hz
  EXPECT_EQ(doc["sensors"][0]["bandwidth"], 200.0);
  EXPECT_EQ(doc["summary"]["contact_lost"], 0);
  // Late in the press (the last sample is past the goal, its force released) the probe presses
  // with the target force (noise 0.05 N, 200 Hz filter).
  const std::size_t k = 4 * s["t"].size() / 5;
  EXPECT_NEAR(s["wrench"][k][2].get<double>(), -10.0, 0.3);
  EXPECT_EQ(s["force_target"][k][2].get<double>(), -10.0);
}

TEST(ContactWorld, PegEntersItsHoleOnTwentySeedsAndJamsWithoutItsForceRows) {
  // panda_insert: the peg starts 2 mm beside the hole's axis (the goal's x is 2 mm off too) and
  // must go 5 cm down a hole 1 mm wider than it. Issue 17 asks ≥ 18 of 20 seeds; measured 20/20,
  // the lateral force RMS ≤ 0.01 N (the rows hold F_d = 0).
  const WorldSpec world = loadWorld(kWorlds + "/panda_insert.yaml");
  int inserted = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const EpisodeResult r = runEpisode(world, seed);
    EXPECT_FALSE(r.diverged) << "seed " << seed;
    EXPECT_LT(r.forceRmsError, 0.1) << "seed " << seed;
    if (r.success && r.reached == 1 && r.collisions == 0) ++inserted;
  }
  EXPECT_GE(inserted, 18);
  // The same motion with the lateral rows position-controlled (and no field, so that only the
  // contact stops it): the peg is held against the hole's wall, pressed toward its 2 mm-off goal,
  // and never reaches it.
  WorldSpec stiff = world;
  stiff.goals.front().force.reset();
  stiff.fields.obstacle.eta = 0.0;
  const EpisodeResult r = runEpisode(stiff, 0);
  EXPECT_FALSE(r.diverged);
  EXPECT_EQ(r.reached, 0);
  EXPECT_GT(r.collisions, 0);
}

TEST(ContactWorld, ForceFrameKeyAndItsProblems) {
  test::TempDir tmp;
  const auto frameOf = [&](const std::string& frame) {
    return tmp.write(
        "frame.yaml",
        pressWorld("    solid: true\n", "    force: {value: [0, 0, -5], frame: " + frame + "}\n",
                   "sensors: [{type: force_torque, frame: probe}]\n"));
  };
  const ForceGoalSpec world = *loadWorld(frameOf("world")).goals[0].force;
  EXPECT_EQ(world.frame, Matrix3::Identity());
  EXPECT_FALSE(world.contactNormal);
  EXPECT_TRUE(loadWorld(frameOf("contact_normal")).goals[0].force->contactNormal);
  // 90° about x: S = Rᵀ, whose rows are the frame's axes in the world (its z is the world's −y).
  const ForceGoalSpec given = *loadWorld(frameOf("[0.7071068, 0.7071068, 0, 0]")).goals[0].force;
  EXPECT_TRUE(given.frame.row(2).transpose().isApprox(Vector3(0, -1, 0), 1e-6));
  const std::string bad = frameOf("tool");
  EXPECT_EQ(problemsOf(bad),
            std::vector<std::string>{
                bad + ":13:39: goals[0].force.frame: expected world, contact_normal or a "
                      "quaternion [w, x, y, z], got 'tool'"});
  const std::string notUnit = frameOf("[1, 1, 0, 0]");
  EXPECT_EQ(problemsOf(notUnit),
            std::vector<std::string>{
                notUnit + ":13:39: goals[0].force.frame: not a unit quaternion (norm 1.41421); "
                          "write [w, x, y, z] with w² + x² + y² + z² = 1, or use rpy"});
}

TEST(ContactWorld, PressOnASlopeHoldsItsForceAlongTheMeasuredNormal) {
  // puma_press on a table tilted 20° about x, the force frame measured from the contact normal
  // at the first touch: 10 N along the slope's normal n, the tangential force small (the motion
  // rows hold the probe on the slope), and F_d recorded along −n.
  test::TempDir tmp;
  const double slope = 20.0 * std::numbers::pi / 180.0;
  const std::string path = tmp.write(
      "slope.yaml", "include: " + kWorlds +
                        "/puma_press.yaml\n"
                        "obstacles:\n"
                        "  table: {rpy: [0.3490658503988659, 0, 0]}\n"
                        "goals:\n"
                        "  - position: [0.5, 0.0, 0.312]\n"
                        "    orientation: [0, 1, 0, 0]\n"
                        "    tolerance: 0.005\n"
                        "    dwell: 4.5\n"
                        "    force: {value: [0, 0, -10], profile: ramp, time: 0.5, gain: 1,\n"
                        "            damping: 100, frame: contact_normal}\n");
  const Vector3 n(0.0, -std::sin(slope), std::cos(slope));  // the slope's normal, out of it
  EpisodeOptions options;
  options.record = true;
  for (const std::uint64_t seed : {0, 1, 2}) {
    Episode episode(instantiateWorld(loadWorld(path), seed), options);
    // The frame measured at the touch, in the servo loop: no allocation.
    EXPECT_EQ(test::allocationsDuring([&] {
                while (episode.step()) {
                }
              }),
              0)
        << "seed " << seed;
    const EpisodeResult r = episode.result();
    EXPECT_TRUE(r.success) << "seed " << seed << ": "
                           << (r.failures.empty() ? "" : r.failures.front());
    EXPECT_LT(r.forceRmsError, 0.5) << "seed " << seed;
    EXPECT_EQ(r.contactLost, 0) << "seed " << seed;
    const Recording& rec = r.recording;
    const std::size_t k = 4 * static_cast<std::size_t>(rec.samples()) / 5;  // late in the press
    const Vector3 target(rec.forceTarget[3 * k], rec.forceTarget[3 * k + 1],
                         rec.forceTarget[3 * k + 2]);
    EXPECT_TRUE(target.isApprox(-10.0 * n, 1e-3)) << "seed " << seed << ": " << target.transpose();
    const Vector3 sensed(rec.wrench[6 * k], rec.wrench[6 * k + 1], rec.wrench[6 * k + 2]);
    EXPECT_NEAR(sensed.dot(n), -10.0, 0.3) << "seed " << seed;  // noise 0.05 N, 200 Hz filter
    EXPECT_LT((sensed - sensed.dot(n) * n).norm(), 1.0) << "seed " << seed;
  }
}

// The PUMA's ball probe (radius 1 cm) pointing down, 21 cm above a solid plate `thickness` [m]
// thick with its top at z = 0.12 (default contact parameters), driven toward a goal below the
// plate at v_max = 1 m/s with no field: only the contact stops it. `extra` is appended.
std::string plateWorld(double thickness, const std::string& extra) {
  return "include: " + kWorlds +
         "/common/puma560.yaml\n"
         "robot:\n"
         "  urdf: " +
         kRobots +
         "/puma560_probe.urdf\n"
         "  frame: probe\n"
         "  q0: [0.3048, 0.4491, -3.3388, 0, -0.2519, -2.8368]\n"
         "controller: {task: pose}\n"
         "fields: {eta: 0, v_max: 1.0}\n"
         "obstacles:\n"
         "  plate:\n"
         "    type: box\n"
         "    size: [0.4, 0.4, " +
         formatNumber(thickness) +
         "]\n"
         "    position: [0.5, 0.0, " +
         formatNumber(0.12 - thickness / 2.0) +
         "]\n"
         "    solid: true\n"
         "goals:\n"
         "  - position: [0.5, 0.0, -0.05]\n"
         "    orientation: [0, 1, 0, 0]\n"
         "success: {no_collision: false}\n" +
         extra;
}

TEST(ContactWorld, LinkAtOneMetrePerSecondNeverPassesThroughACentimetrePlate) {
  // Issue 17: no tunnelling at 1 m/s with the default dt (1 ms). The probe hits the 1 cm plate at
  // ≥ 0.95 m/s, at the COSMOS rates (225 Hz servo: the touch begins between two servo ticks, the
  // torque held) and with the servo every tick. It sinks at most the bound the validator states
  // for it (checkSolidThickness: 15.4 mm, the robot's 23.45 kg undamped) — measured 8.2 and
  // 8.4 mm — and stays on the near side: its ball's centre never goes below the plate's top.
  test::TempDir tmp;
  const double top = 0.12, radius = 0.01;
  EpisodeOptions options;
  options.record = true;
  for (const std::string rates :
       {"", "simulation: {duration: 1, rates: {servo: 0, coefficients: 0}}\n"}) {
    const std::string path = tmp.write(
        "plate.yaml", plateWorld(0.01, rates.empty() ? "simulation: {duration: 1}\n" : rates));
    const WorldSpec world = loadWorld(path);
    EXPECT_EQ(world.simulation.dt, 1e-3);
    Episode episode(instantiateWorld(world, 0), options);
    const EpisodeResult r = episode.run();
    ASSERT_FALSE(r.diverged) << rates;
    const Recording& rec = r.recording;
    const auto z = [&](int k) { return rec.hand[static_cast<std::size_t>(7 * k + 2)]; };
    const auto touching = [&](int k) {
      return rec.contactBegin[static_cast<std::size_t>(k) + 1] >
             rec.contactBegin[static_cast<std::size_t>(k)];
    };
    int first = 2;
    while (first < rec.samples() && !touching(first)) ++first;
    ASSERT_LT(first, rec.samples()) << rates;
    const double speed =
        (z(first - 2) - z(first - 1)) /
        (rec.t[static_cast<std::size_t>(first - 1)] - rec.t[static_cast<std::size_t>(first - 2)]);
    EXPECT_GE(speed, 0.95) << rates;
    // Above the plate at the tick before: the contact began between two servo ticks.
    EXPECT_GT(z(first - 1) - radius, top) << rates;
    double lowest = z(0);
    for (int k = 0; k < rec.samples(); ++k) lowest = std::min(lowest, z(k));
    const double depth = top - (lowest - radius);
    EXPECT_LT(depth, 0.0154) << rates;  // the validator's bound
    EXPECT_GT(lowest, top) << rates;    // the ball's centre above the top: never through
    EXPECT_GT(z(rec.samples() - 1), top) << rates;
    EXPECT_TRUE(std::all_of(rec.q.begin(), rec.q.end(), [](double x) { return std::isfinite(x); }));
  }
}

TEST(ContactWorld, ThinSolidObstacleWarnsWithTheSpeedItStopsALinkAt) {
  // checkSolidThickness: the Hunt-Crossley spring (k = 1e6) stops the PUMA's 23.45 kg moving at
  // v_max = 1 m/s within (5 m v² / (4 k))^(2/5) = 15.4 mm, more than half of 1 cm: a warning at
  // the obstacle, with the thickness and the v_max that are safe; 4 cm (half 20 mm) is.
  test::TempDir tmp;
  const std::string thin = tmp.write("thin.yaml", plateWorld(0.01, "simulation: {duration: 1}\n"));
  const WorldSpec w = loadWorld(thin);
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_EQ(w.warnings[0].format(),
            thin +
                ":10:5: warning: obstacles.plate: a link at fields.v_max = 1 m/s may sink "
                "15.4 mm into this solid obstacle, more than half its thickness (5 mm), and "
                "pass through it: the contact stops the robot's 23.45 kg within "
                "(5 m v² / (4 k))^(2/5) = 15.4 mm at k = 1e+06 N/m^1.5 (make it at least "
                "30.8 mm thick, stiffer, or fields.v_max ≤ 0.24 m/s)");
  EXPECT_TRUE(loadWorld(tmp.write("thick.yaml", plateWorld(0.04, "simulation: {duration: 1}\n")))
                  .warnings.empty());
  // cosmos validate prints it and still accepts the world.
  const test::CommandResult validate = test::runCosmos("validate " + thin);
  EXPECT_EQ(validate.exitCode, 0) << validate.out;
  EXPECT_NE(validate.out.find(w.warnings[0].format() + "\n"), std::string::npos) << validate.out;
  EXPECT_NE(validate.out.find(thin + ": ok"), std::string::npos) << validate.out;
  // A 10 ms step at 1 m/s travels 10 mm, 5 mm beyond the contact range: a 4 cm plate may then
  // see the link first 5 mm deep (15.4 + 5 > 20 mm).
  const std::string coarse = tmp.write(
      "coarse.yaml",
      plateWorld(0.04,
                 "simulation: {duration: 1, dt: 0.01, rates: {servo: 0, coefficients: 0}}\n"));
  const WorldSpec c = loadWorld(coarse);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].message.find("may sink 20.4 mm"), std::string::npos)
      << c.warnings[0].message;
  EXPECT_NE(c.warnings[0].message.find("after 5 mm of one step's travel beyond the 5 mm contact "
                                       "range (make it at least 40.8 mm thick, stiffer, or "
                                       "fields.v_max ≤ 0.5 m/s)"),
            std::string::npos)
      << c.warnings[0].message;
  // The bundled contact worlds stop their links well inside their solid obstacles.
  for (const char* name : {"puma_press", "puma_wipe", "panda_insert"}) {
    EXPECT_TRUE(loadWorld(kWorlds + "/" + name + ".yaml").warnings.empty()) << name;
  }
}

TEST(ContactWorld, ForceCriterionAndSummaryKeys) {
  // success.max_force_rms_error fails the run when exceeded; the summary's force_rms_error [N]
  // and contact_lost, null in a world without force goals.
  test::TempDir tmp;
  const std::string strict =
      tmp.write("strict.yaml", "include: " + kWorlds +
                                   "/puma_press.yaml\n"
                                   "success: {max_force_rms_error: 0.001}\n");
  const WorldSpec world = loadWorld(strict);
  ASSERT_TRUE(world.success.maxForceRmsError);
  EXPECT_EQ(*world.success.maxForceRmsError, 0.001);
  EXPECT_EQ(world.goals[0].force->settle, 0.5);  // the error counts from 0.5 s after the touch
  const EpisodeResult r = runEpisode(world, 0);
  EXPECT_FALSE(r.success);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0].rfind("force RMS error 0.0", 0), 0u) << r.failures[0];
  EXPECT_NE(r.failures[0].find(" N > 0.001 N"), std::string::npos) << r.failures[0];
  const nlohmann::json summary = summaryJson(r);
  EXPECT_EQ(summary["force_rms_error"].get<double>(), r.forceRmsError);
  EXPECT_EQ(summary["contact_lost"], 0);
  EXPECT_NE(formatSummary(r).find("force       rms error "), std::string::npos);
  const nlohmann::json none = summaryJson(runEpisode(loadWorld(kWorlds + "/puma_box.yaml"), 0));
  EXPECT_TRUE(none["force_rms_error"].is_null());
  EXPECT_TRUE(none["contact_lost"].is_null());
}

}  // namespace
}  // namespace cosmos
