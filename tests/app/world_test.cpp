// World files: parsing, includes, anchors, randomisation, and every kind of problem reported as
// file:line:column: message.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "app/world/world.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"
#include "temp_dir.hpp"
#include "world_problems.hpp"

namespace cosmos {
namespace {

using test::problemsOf;

const std::string kRobots = COSMOS_ROBOTS_DIR;

class WorldFiles : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    return tmp.write(name, text);
  }

  test::TempDir tmp;
  const std::filesystem::path& dir = tmp.path();
};

// A PUMA world: one box and one goal unless the blocks are replaced.
const std::string kBox =
    "obstacles:\n"
    "  box:\n"
    "    type: box\n"
    "    size: [0.2, 0.4, 0.6]\n"
    "    position: [0.6, 0.1, 0.3]\n";
const std::string kGoal =
    "goals:\n"
    "  - position: [0.5, 0.3, 0.6]\n";
const std::string kSimulation =
    "simulation:\n"
    "  duration: 2\n";

std::string pumaWorld(const std::string& extra = "", const std::string& obstacles = kBox,
                      const std::string& goals = kGoal, const std::string& simulation = kSimulation,
                      const std::string& robot = "") {
  return "robot:\n"
         "  urdf: " +
         kRobots + "/puma560.urdf\n" + robot + simulation + obstacles + goals + extra;
}

TEST_F(WorldFiles, MinimalWorldTakesTheDocumentedDefaults) {
  const WorldSpec w = loadWorld(write("w.yaml", pumaWorld()));
  EXPECT_EQ(w.name, "w");
  EXPECT_EQ(w.robot.frame, "flange");  // the last frame of the URDF
  EXPECT_EQ(w.robot.q0.size(), 6);
  EXPECT_TRUE(w.robot.q0.isZero());
  EXPECT_TRUE(w.robot.v0.isZero());
  EXPECT_DOUBLE_EQ(w.simulation.dt, 1e-3);
  EXPECT_DOUBLE_EQ(w.simulation.duration, 2.0);
  EXPECT_EQ(w.simulation.rates.servoRate, 0.0);
  EXPECT_EQ(w.controller.law, "khatib");
  EXPECT_EQ(w.controller.task, TaskType::Position);
  ASSERT_EQ(w.obstacles.size(), 1u);
  EXPECT_EQ(w.obstacles[0].shape.type, ShapeType::Box);
  // size is the full edge lengths; the shape keeps half extents.
  EXPECT_TRUE(w.obstacles[0].shape.size.isApprox(Vector3(0.1, 0.2, 0.3)));
  EXPECT_TRUE(w.obstacles[0].pose.p.isApprox(Vector3(0.6, 0.1, 0.3)));
  ASSERT_EQ(w.goals.size(), 1u);
  EXPECT_DOUBLE_EQ(w.goals[0].tolerance, 0.01);
  EXPECT_TRUE(w.success.reachGoals);
  EXPECT_TRUE(w.success.noCollision);
  EXPECT_EQ(w.planner.mode, PlannerMode::Never);
}

TEST_F(WorldFiles, RotorsAndFrictionFromAPresetOrAList) {
  const WorldSpec preset =
      loadWorld(write("p.yaml", pumaWorld("", kBox, kGoal, kSimulation,
                                          "  armature: puma560\n  friction: puma560\n")));
  ASSERT_EQ(preset.robot.armature.size(), 6);
  EXPECT_NEAR(preset.robot.armature[1], 2.3248, 1e-4);  // shared/robots/README.md §1.4
  ASSERT_EQ(preset.simulation.friction.size(), 6);
  EXPECT_NEAR(preset.simulation.friction[1], 9.497, 1e-3);
  const WorldSpec list = loadWorld(
      write("l.yaml", pumaWorld("", kBox, kGoal, kSimulation, "  armature: [1, 2, 3, 4, 5, 6]\n")));
  EXPECT_EQ(list.robot.armature, (VectorX(6) << 1, 2, 3, 4, 5, 6).finished());
  EXPECT_EQ(list.simulation.friction.size(), 0);
  const std::string bad =
      write("b.yaml", pumaWorld("", kBox, kGoal, "simulation:\n  duration: 2\n  friction: 0.1\n",
                                "  armature: puma\n  friction: [0.1, 0.2]\n"));
  const std::vector<std::string> p = problemsOf(bad);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0], bad +
                      ":3:13: robot.armature: expected a list of numbers (one per joint) or a "
                      "preset (puma560), got 'puma'");
  EXPECT_EQ(p[1], bad +
                      ":4:13: robot.friction: simulation.friction is given too (at line 7): "
                      "give one");
  const std::string panda = write(
      "panda.yaml", "robot:\n  urdf: " + kRobots +
                        "/panda.urdf\n  q0: [0, -0.3, 0, -2, 0, 2, 0.8]\n  armature: puma560\n" +
                        kSimulation + kGoal);
  EXPECT_EQ(problemsOf(panda),
            std::vector<std::string>{panda + ":4:13: robot.armature (preset puma560): expected 7 "
                                             "numbers (one per joint), got 6"});
}

TEST_F(WorldFiles, RecursiveAndExponentialAliasesAreProblemsNotCrashes) {
  // An anchor used inside its own node made the tree infinite (SIGSEGV by stack overflow): a
  // problem at the alias; nested aliases expand exponentially.
  const std::string recursive =
      write("r.yaml",
            "robot: &r\n"
            "  urdf: " +
                kRobots + "/puma560.urdf\n  self: *r\n" + kSimulation + kGoal);
  const std::vector<std::string> p = problemsOf(recursive);
  EXPECT_TRUE(std::find(p.begin(), p.end(),
                        recursive + ":3:9: an alias used inside its own anchor (a node that "
                                    "would contain itself)") != p.end())
      << p.front();
  std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  for (char c = 'b'; c <= 'g'; ++c) {
    bomb += std::string(1, c) + ": &" + c + " [";
    for (int k = 0; k < 10; ++k) bomb += std::string(k ? ", *" : "*") + static_cast<char>(c - 1);
    bomb += "]\n";
  }
  const std::string exponential = write("e.yaml", bomb);
  const std::vector<std::string> q = problemsOf(exponential);
  EXPECT_TRUE(std::any_of(q.begin(), q.end(), [](const std::string& m) {
    return m.find("more than 1000000 values once its aliases are expanded") != std::string::npos;
  }));
}

TEST_F(WorldFiles, IncludesThatExpandExponentiallyOrWideStopAtTheirLimits) {
  // Each file includes the next twice: 2^30 reads before the limits (it hung).
  for (int k = 0; k < 30; ++k) {
    const std::string next = "chain" + std::to_string(k + 1) + ".yaml";
    write("chain" + std::to_string(k) + ".yaml", "include: [" + next + ", " + next + "]\n");
  }
  write("chain30.yaml", kSimulation);
  const std::string deep =
      write("deep.yaml", "include: chain0.yaml\n" + pumaWorld("", kBox, kGoal, ""));
  const std::vector<std::string> p = problemsOf(deep);
  ASSERT_FALSE(p.empty());
  EXPECT_EQ(p[0], (dir / "chain14.yaml").string() + ":1:11: include: nested deeper than 16 files");
  // 300 distinct files from one list.
  std::string list = "include: [";
  for (int k = 0; k < 300; ++k) {
    write("part" + std::to_string(k) + ".yaml", "name: part\n");
    list += std::string(k ? ", " : "") + "part" + std::to_string(k) + ".yaml";
  }
  const std::string wide = write("wide.yaml", list + "]\n" + pumaWorld());
  const std::vector<std::string> q = problemsOf(wide);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_NE(q[0].find("include: more than 256 files included in all"), std::string::npos) << q[0];
}

TEST_F(WorldFiles, ControlCharactersInMessagesAreShownEscaped) {
  // A key holding a carriage return rewrote the terminal line: "' in obstacles.box (did you …".
  const std::string w = write("w.yaml", pumaWorld("",
                                                  "obstacles:\n  box: {type: sphere, radius: 0.1, "
                                                  "\"posit\\rion\": [1, 0, 0]}\n"));
  EXPECT_EQ(problemsOf(w),
            std::vector<std::string>{w + ":6:36: unknown key 'posit\\rion' in "
                                         "obstacles.box (did you mean 'position'?)"});
}

TEST_F(WorldFiles, ObstaclesBeyondTenKilometresAreProblems) {
  // A 1e9 m box made the distance computations report a collision that was round-off.
  const std::string w = write(
      "w.yaml",
      pumaWorld("",
                "obstacles:\n  big: {type: box, size: [1e9, 1e9, 1e9], position: [0, 0, -5e8]}\n"));
  EXPECT_EQ(problemsOf(w),
            std::vector<std::string>{w + ":6:26: obstacles.big.size: 1e+09 m is beyond the 10000 m "
                                         "an obstacle may measure (distances would lose their "
                                         "precision); a floor or a wall is type: plane"});
}

TEST(WorldProblems, AProblemWithoutAPlaceNamesTheWorldFile) {
  Problems problems("worlds/w.yaml");
  problems.add({}, "something found after the includes were merged");
  EXPECT_EQ(problems.list().front().format(),
            "worlds/w.yaml: something found after the includes were merged");
}

TEST_F(WorldFiles, DefaultStartOutsideTheLimitsIsReportedAtTheRobotSection) {
  // The Panda's neutral configuration (zeros) is outside joint 4's range [-3.07, -0.07].
  const std::string w =
      write("w.yaml", "robot:\n  urdf: " + kRobots + "/panda.urdf\n" + kSimulation + kGoal);
  const std::vector<std::string> p = problemsOf(w);
  ASSERT_FALSE(p.empty());
  EXPECT_EQ(p[0], w + ":2:3: robot.q0 not given: the default robot.q0[3]: 0 is outside the limits "
                      "[-3.0718, -0.0698] of panda_joint4 (angles are in radians)");
}

TEST_F(WorldFiles, EveryPrimitiveMotionAndOrientationForm) {
  const std::string obstacles =
      "obstacles:\n"
      "  s: {type: sphere, radius: 0.1, position: [1, 0, 0],\n"
      "      motion: {type: constant_velocity, velocity: [0, 0.1, 0]}}\n"
      "  c: {type: cylinder, radius: 0.1, length: 0.5, position: [0, 1, 0],\n"
      "      rpy: [1.5707963267948966, 0, 0]}\n"
      "  k: {type: capsule, radius: 0.05, length: 0.2, position: [0, -1, 0],\n"
      "      motion: {type: sinusoid, amplitude: [0.1, 0, 0], frequency: 0.5}}\n"
      "  n: {type: cone, radius: 0.1, height: 0.3, position: [-1, 0, 0],\n"
      "      motion: {type: waypoints,\n"
      "               waypoints: [{t: 0, position: [-1, 0, 0]}, {t: 1, position: [-1, 0, 1]}]}}\n"
      "  floor: {type: plane, position: [0, 0, -0.01]}\n";
  const std::string goals =
      "goals:\n"
      "  - position: [0.5, 0.3, 0.6]\n"
      "    rpy: [3.141592653589793, 0, 0]\n"
      "  - position: [0.4, -0.3, 0.7]\n"
      "    orientation: [0, 1, 0, 0]\n"
      "    dwell: 0.2\n";
  const std::string simulation =
      "simulation:\n"
      "  duration: 3\n"
      "  rates: cosmos1987\n"
      "  integrator: rk4\n"
      "  friction: 0.5\n"
      "  pushes: [{link: link3, force: [0, 10, 0], start: 0.5, end: 0.6}]\n";
  const std::string extra =
      "controller: {law: gauss, task: pose, gains: {kp: 50, kd: [1, 2, 3]}}\n"
      "planner: {algorithm: KPIECE1, waypoint_step: 0.1}\n";
  const std::string text = pumaWorld(extra, obstacles, goals, simulation);
  const WorldSpec w = loadWorld(write("all.yaml", text));
  ASSERT_EQ(w.obstacles.size(), 5u);
  EXPECT_EQ(w.obstacles[0].motion.type, MotionType::ConstantVelocity);
  EXPECT_EQ(w.obstacles[1].shape.type, ShapeType::Cylinder);
  EXPECT_NEAR(w.obstacles[1].pose.R(2, 1), 1.0, 1e-12);  // roll π/2 maps y to z
  EXPECT_EQ(w.obstacles[2].motion.type, MotionType::Sinusoid);
  EXPECT_EQ(w.obstacles[3].motion.waypoints.size(), 2u);
  EXPECT_EQ(w.obstacles[4].shape.type, ShapeType::HalfSpace);
  EXPECT_EQ(w.controller.law, "gauss");
  EXPECT_EQ(w.controller.task, TaskType::Pose);
  EXPECT_TRUE(w.controller.kp->isApprox(Vector3::Constant(50.0)));
  EXPECT_TRUE(w.controller.kd->isApprox(Vector3(1, 2, 3)));
  EXPECT_FALSE(w.controller.ko.has_value());
  EXPECT_EQ(w.simulation.rates.servoRate, 225.0);
  EXPECT_EQ(w.simulation.integrator, Integrator::RungeKutta4);
  EXPECT_TRUE(w.simulation.friction.isApprox(VectorX::Constant(6, 0.5)));
  ASSERT_EQ(w.simulation.pushes.size(), 1u);
  EXPECT_EQ(w.simulation.pushes[0].link, "link3");
  ASSERT_EQ(w.goals.size(), 2u);
  // [w, x, y, z] = [0, 1, 0, 0]: a half turn about x.
  EXPECT_NEAR(w.goals[1].orientation->x(), 1.0, 1e-12);
  // rpy (π, 0, 0) is the same rotation.
  EXPECT_NEAR(w.goals[0].orientation->angularDistance(*w.goals[1].orientation), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(w.goals[1].dwell, 0.2);
  // A planner section: auto unless it says otherwise; unset keys keep their defaults.
  EXPECT_EQ(w.planner.mode, PlannerMode::Auto);
  EXPECT_EQ(w.planner.options.algorithm, "KPIECE1");
  EXPECT_EQ(w.planner.waypointStep, 0.1);
  EXPECT_EQ(w.planner.options.clearance, 0.02);
  EXPECT_EQ(w.planner.options.seed, 0u);  // from the run's seed
}

TEST_F(WorldFiles, IncludeMergesMapsAndLaterKeysOverride) {
  write("base.yaml", pumaWorld("success: {min_clearance: 0.02}\n", kBox, kGoal,
                               "simulation: {duration: 2, dt: 0.002}\n"));
  const std::string variant =
      write("variant.yaml",
            "include: base.yaml\n"
            "simulation: {duration: 3}\n"
            "obstacles:\n"
            "  box: {position: [0.7, 0, 0.3]}\n"
            "  ball: {type: sphere, radius: 0.05, position: [0, 0.6, 0.5]}\n"
            "success: {min_clearance: ~}\n");
  const WorldSpec w = loadWorld(variant);
  EXPECT_DOUBLE_EQ(w.simulation.duration, 3.0);  // overridden
  EXPECT_DOUBLE_EQ(w.simulation.dt, 0.002);      // kept from the base
  ASSERT_EQ(w.obstacles.size(), 2u);
  EXPECT_EQ(w.obstacles[0].name, "box");
  EXPECT_TRUE(w.obstacles[0].pose.p.isApprox(Vector3(0.7, 0, 0.3)));        // one key replaced
  EXPECT_TRUE(w.obstacles[0].shape.size.isApprox(Vector3(0.1, 0.2, 0.3)));  // the rest kept
  EXPECT_EQ(w.obstacles[1].name, "ball");
  EXPECT_FALSE(w.success.minClearance.has_value());  // null removes the key
}

TEST_F(WorldFiles, ProblemsInAnIncludedFileNameThatFile) {
  write("base.yaml", "simulation: {duration: 2, dtt: 0.002}\n");
  const std::string variant =
      write("v.yaml", "include: base.yaml\nrobot: {urdf: " + kRobots +
                          "/puma560.urdf}\ngoals: [{position: [0.5, 0.3, 0.6]}]\n");
  const std::vector<std::string> p = problemsOf(variant);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], (dir / "base.yaml").string() +
                      ":1:27: unknown key 'dtt' in simulation (did you mean 'dt'?)");
}

TEST_F(WorldFiles, IncludeCycleIsAProblem) {
  write("a.yaml", "include: b.yaml\n");
  write("b.yaml", "include: a.yaml\n");
  const std::vector<std::string> p = problemsOf((dir / "a.yaml").string());
  EXPECT_NE(std::find(p.begin(), p.end(),
                      (dir / "b.yaml").string() + ":1:10: include cycle: '" +
                          (dir / "a.yaml").string() + "' is already being included"),
            p.end());
}

TEST_F(WorldFiles, IncludingAFolderOrAnEmptyFileIsAProblem) {
  std::filesystem::create_directories(dir / "folder");
  write("empty.yaml", "");
  const std::string folder = write("f.yaml", pumaWorld("include: folder\n"));
  EXPECT_EQ(problemsOf(folder),
            std::vector<std::string>{folder + ":12:10: '" + (dir / "folder").string() +
                                     "' is a folder, not a world file"});
  const std::string empty = write("e.yaml", pumaWorld("include: empty.yaml\n"));
  EXPECT_EQ(problemsOf(empty),
            std::vector<std::string>{empty + ":12:10: included file '" +
                                     (dir / "empty.yaml").string() + "' is empty"});
  const std::string device = write("d.yaml", pumaWorld("include: /dev/null\n"));
  EXPECT_EQ(problemsOf(device),
            std::vector<std::string>{
                device + ":12:10: '/dev/null' is not a regular file (a device or a pipe?)"});
  EXPECT_EQ(problemsOf(dir.string()), std::vector<std::string>{dir.string() + ": '" + dir.string() +
                                                               "' is a folder, not a world file"});
}

TEST_F(WorldFiles, TextThatIsNotUtf8IsAProblem) {
  // 0xFF never occurs in UTF-8; "caf\xC3\xA9" is valid ("café"); 0xC0 0xAF is an overlong '/'.
  const std::string world =
      write("u.yaml", pumaWorld("",
                                "obstacles:\n  \"box\xff\":\n    type: sphere\n    radius: 0.1\n"
                                "    position: [0.6, 0.1, 0.3]\n",
                                kGoal, kSimulation,
                                "  frame: \"fl\xc0\xaf"
                                "ange\"\n"));
  const std::vector<std::string> p = problemsOf(world);
  for (const std::string& expected :
       {world + ":3:10: text is not valid UTF-8 (byte 0xC0 at offset 2); save the file as UTF-8",
        world + ":7:3: text is not valid UTF-8 (byte 0xFF at offset 3); save the file as UTF-8"})
    EXPECT_NE(std::find(p.begin(), p.end(), expected), p.end()) << expected;
  EXPECT_NO_THROW(loadWorld(write("ok.yaml", pumaWorld("name: \"caf\xc3\xa9\"\n"))));
}

TEST(Utf8, InvalidSequencesAreFoundAtTheirFirstByte) {
  EXPECT_EQ(invalidUtf8At("plain ascii"), std::string_view::npos);
  EXPECT_EQ(invalidUtf8At("\xce\xbb \xe2\x88\x87 \xf0\x9f\xa4\x96"), std::string_view::npos);
  EXPECT_EQ(invalidUtf8At("ab\x80"), 2u);            // lone continuation byte
  EXPECT_EQ(invalidUtf8At("a\xe2\x88"), 1u);         // truncated sequence
  EXPECT_EQ(invalidUtf8At("\xed\xa0\x80"), 0u);      // UTF-16 surrogate U+D800
  EXPECT_EQ(invalidUtf8At("\xf4\x90\x80\x80"), 0u);  // above U+10FFFF
  EXPECT_EQ(invalidUtf8At("\xe0\x80\xaf"), 0u);      // overlong
}

TEST_F(WorldFiles, DurationsBeyondTheStepBoundAreAProblem) {
  const std::string world =
      write("long.yaml", pumaWorld("", kBox, kGoal, "simulation:\n  duration: 1e16\n"));
  EXPECT_EQ(problemsOf(world),
            std::vector<std::string>{world + ":4:13: simulation.duration: 1e+16 s at dt = 0.001 "
                                             "s is 1e+19 steps, more than the 1e+09 a run may "
                                             "take (shorten it or raise dt)"});
  EXPECT_NO_THROW(
      loadWorld(write("ok.yaml", pumaWorld("", kBox, kGoal, "simulation:\n  duration: 1e5\n"))));
}

TEST_F(WorldFiles, PlantImperfectionKeys) {
  const WorldSpec w = loadWorld(
      write("imperfect.yaml",
            pumaWorld("", kBox, kGoal,
                      "simulation:\n  duration: 2\n  actuator_bandwidth: 50\n  torque_noise: 0.5\n"
                      "  delay: 0.002\n")));
  EXPECT_EQ(w.simulation.actuatorBandwidth, 50.0);
  EXPECT_EQ(w.simulation.torqueNoise, 0.5);
  EXPECT_EQ(w.simulation.delay, 0.002);
  const std::string bad = write(
      "bad.yaml", pumaWorld("", kBox, kGoal, "simulation:\n  duration: 2\n  delay: -0.001\n"));
  EXPECT_EQ(problemsOf(bad),
            std::vector<std::string>{bad + ":5:10: simulation.delay: must be ≥ 0 [s], got -0.001"});
}

TEST_F(WorldFiles, AnchorsAliasesAndMergeKeys) {
  const std::string obstacles =
      "obstacles:\n"
      "  a: &ball {type: sphere, radius: 0.05, position: [0, 0.6, 0.5]}\n"
      "  b: {<<: *ball, position: [0, -0.6, 0.5]}\n"
      "  c: *ball\n";
  const WorldSpec w = loadWorld(write("anchors.yaml", pumaWorld("", obstacles)));
  ASSERT_EQ(w.obstacles.size(), 3u);
  EXPECT_EQ(w.obstacles[1].shape.type, ShapeType::Sphere);
  EXPECT_DOUBLE_EQ(w.obstacles[1].shape.size.x(), 0.05);
  EXPECT_TRUE(w.obstacles[1].pose.p.isApprox(Vector3(0, -0.6, 0.5)));  // its own key wins
  EXPECT_TRUE(w.obstacles[2].pose.p.isApprox(Vector3(0, 0.6, 0.5)));
  // An anchor outside a known section is still an unknown key.
  const std::string path = write("extra.yaml", pumaWorld("defaults: &d {type: sphere}\n"));
  const std::vector<std::string> p = problemsOf(path);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], path +
                      ":12:1: unknown key 'defaults' (known: constraints, controller, "
                      "description, fields, goals, name, obstacles, planner, robot, sensors, "
                      "simulation, success, tasks, trajectory)");
}

TEST_F(WorldFiles, EveryProblemIsListedWithItsPlace) {
  const std::string path = write("bad.yaml",
                                 "robot:\n"
                                 "  urdf: " +
                                     kRobots +
                                     "/puma560.urdf\n"
                                     "  frame: flang\n"
                                     "  q0: [0, 0.5, -3, 0, 0]\n"
                                     "simulation:\n"
                                     "  dt: -0.001\n"
                                     "  duration: 5\n"
                                     "controller: {law: khatb, task: position}\n"
                                     "obstacles:\n"
                                     "  box: {type: box, size: [0.2, 0.2, 0.2], rpy: [0, 0, 90]}\n"
                                     "  ball: {type: sphere, radius: \"a\"}\n"
                                     "  cone: {type: cnoe}\n"
                                     "goals:\n"
                                     "  - position: [0.5, 0.2]\n"
                                     "    tolerance: 0\n"
                                     "success: {expect: maybe}\n");
  const std::string f = path + ":";
  const std::vector<std::string> expected = {
      f + "3:10: robot.frame: the URDF has no frame 'flang' (did you mean 'flange'?)",
      f + "4:7: robot.q0: expected 6 numbers (one per configuration coordinate), got 5",
      f + "6:7: simulation.dt: must be > 0 [s], got -0.001",
      f + "8:19: controller.law: unknown law 'khatb' (did you mean 'khatib'?)",
      f + "10:55: obstacles.box.rpy[2]: angle 90 out of range [−2π, 2π] (angles are in radians)",
      f + "11:32: obstacles.ball.radius: expected a number, got the string 'a'",
      f + "12:16: obstacles.cone.type: unknown obstacle type 'cnoe' (did you mean 'cone'?)",
      f + "14:15: goals[0].position: expected 3 numbers, got 2",
      f + "15:16: goals[0].tolerance: must be > 0 [m], got 0",
      f + "16:19: success.expect: expected pass or fail, got 'maybe'",
  };
  EXPECT_EQ(problemsOf(path), expected);
}

TEST_F(WorldFiles, PlannerSectionAndJointGoals) {
  const std::string good =
      write("planner.yaml", pumaWorld("planner:\n"
                                      "  enabled: always\n"
                                      "  algorithm: PRM\n"
                                      "  time_limit: 0.5\n"
                                      "  clearance: 0.01\n"
                                      "  max_replans: 2\n"
                                      "  smooth: true\n"
                                      "  seed: 7\n",
                                      kBox,
                                      "goals:\n"
                                      "  - joints: [0.3, 0.5, -2.0, 0.1, 0.6, 0]\n"
                                      "    joint_tolerance: 0.02\n"
                                      "    dwell: 0.1\n"));
  const WorldSpec w = loadWorld(good);
  EXPECT_EQ(w.planner.mode, PlannerMode::Always);
  EXPECT_EQ(w.planner.options.algorithm, "PRM");
  EXPECT_EQ(w.planner.options.timeLimit, 0.5);
  EXPECT_EQ(w.planner.options.clearance, 0.01);
  EXPECT_EQ(w.planner.maxReplans, 2);
  EXPECT_TRUE(w.planner.options.smooth);
  EXPECT_EQ(w.planner.options.seed, 7u);
  ASSERT_EQ(w.goals.size(), 1u);
  const GoalSpec& g = w.goals[0];
  ASSERT_EQ(g.joints.size(), 6);
  EXPECT_EQ(g.jointTolerance, 0.02);
  // The goal's pose is the operational frame's at the configuration.
  Model model = loadUrdf(kRobots + "/puma560.urdf");
  Data data(model);
  forwardKinematics(model, data, g.joints);
  const SE3 pose = framePlacement(model, data, model.frameIndex(w.robot.frame));
  EXPECT_LT((g.position - pose.p).norm(), 1e-12);
  ASSERT_TRUE(g.orientation.has_value());
  EXPECT_LT(g.orientation->angularDistance(Eigen::Quaterniond(pose.R)), 1e-12);
  // No planner section: never plan.
  EXPECT_EQ(loadWorld(write("none.yaml", pumaWorld())).planner.mode, PlannerMode::Never);

  const std::string bad =
      write("bad_planner.yaml", pumaWorld("planner:\n"
                                          "  enabled: yes please\n"
                                          "  algorithm: RRTconect\n"
                                          "  max_replans: -1\n",
                                          kBox,
                                          "goals:\n"
                                          "  - joints: [0.3, 0.5, -2.0, 0.1, 0.6, 9]\n"
                                          "    position: [0.5, 0.3, 0.6]\n"));
  const std::string f = bad + ":";
  const std::vector<std::string> expected = {
      f + "11:13: goals[0].joints[5]: 9 is outside the limits [-4.64258, 4.64258]",
      f + "12:15: goals[0].position: a joint-space goal ('joints') takes its pose from the "
          "configuration; remove 'position'",
      f + "14:12: planner.enabled: expected auto, always or never, got 'yes please'",
      f + "15:14: planner.algorithm: unknown OMPL planner 'RRTconect' (did you mean "
          "'RRTConnect'?)",
      f + "16:16: planner.max_replans: must be ≥ 0",
  };
  EXPECT_EQ(problemsOf(bad), expected);
}

TEST_F(WorldFiles, PlannerSettingsOutOfTheirRanges) {
  const std::string path = write(
      "p.yaml", pumaWorld("planner: {resolution: 1e-9, time_limit: 1e6, waypoint_step: 1e-9}\n"));
  // One problem at a time from the planner's checks: the first out-of-range setting.
  EXPECT_EQ(problemsOf(path),
            std::vector<std::string>{path + ":12:41: planner.time_limit: is 1e+06 s (must be in "
                                            "(0, 86400] s)"});
  const std::string fine = write("f.yaml", pumaWorld("planner: {resolution: 1e-9}\n"));
  EXPECT_EQ(problemsOf(fine), std::vector<std::string>{fine + ":12:23: planner.resolution: is "
                                                              "1e-09 rad (must be finite and ≥ "
                                                              "1e-06 rad)"});
  // A tiny waypoint step is no longer a problem: a route yields at most 1000 intermediate goals.
  EXPECT_NO_THROW(loadWorld(write("w.yaml", pumaWorld("planner: {waypoint_step: 1e-9}\n"))));
}

TEST_F(WorldFiles, MissingAndWronglyTypedSections) {
  const std::string path = write("m.yaml",
                                 "robot: {frame: flange}\n"
                                 "simulation: [1, 2]\n"
                                 "obstacle: {}\n");
  const std::string f = path + ":";
  // Sorted by place; a section of the wrong type is not also reported as missing its keys.
  const std::vector<std::string> expected = {
      f + "1:1: the world needs 'goals' (positions to reach) or a 'trajectory' to track",
      f + "1:8: robot: missing required key 'urdf'",
      f + "2:13: simulation: expected a map of keys, got a sequence",
      f + "3:1: unknown key 'obstacle' (did you mean 'obstacles'?)",
  };
  EXPECT_EQ(problemsOf(path), expected);
}

TEST_F(WorldFiles, DuplicateKeysAndYamlSyntax) {
  const std::string dup = write("dup.yaml", pumaWorld("success: {within: 1, within: 2}\n"));
  const std::vector<std::string> p = problemsOf(dup);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], dup + ":12:22: key 'within' written twice in one map (first at line 12)");
  // In a map of more keys than are searched in place (then through a hash, for 10⁵ obstacles).
  std::string obstacles = "obstacles:\n";
  for (int k = 0; k < 40; ++k)
    obstacles += "  o" + std::to_string(k) + ": {type: sphere, radius: 0.01, position: [3, 0, " +
                 std::to_string(k) + "]}\n";
  obstacles += "  o3: {type: sphere, radius: 0.01, position: [3, 1, 0]}\n";
  const std::string many = write("many.yaml", pumaWorld("", obstacles));
  const std::vector<std::string> m = problemsOf(many);
  ASSERT_EQ(m.size(), 1u);
  int line = 0, first = 0;
  ASSERT_EQ(
      std::sscanf(m[0].c_str() + many.size(),
                  ":%d:3: key 'o3' written twice in one map (first at line %d)", &line, &first),
      2)
      << m[0];
  EXPECT_EQ(line, first + 37);
  const std::string syntax = write("syntax.yaml", "robot: {urdf: x\n");
  const std::vector<std::string> s = problemsOf(syntax);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NE(s[0].find("syntax.yaml:"), std::string::npos);
  EXPECT_NE(s[0].find("YAML syntax"), std::string::npos);
}

TEST_F(WorldFiles, UrdfThatDoesNotLoad) {
  const std::string path = write("u.yaml",
                                 "robot: {urdf: robots/nowhere.urdf}\n"
                                 "simulation: {duration: 1}\n"
                                 "goals: [{position: [0, 0, 1]}]\n");
  const std::vector<std::string> p = problemsOf(path);
  ASSERT_EQ(p.size(), 1u);
  // Relative to the world file's folder, reported at the urdf value.
  EXPECT_EQ(p[0].rfind(path + ":1:15: robot.urdf: " + (dir / "robots/nowhere.urdf").string(), 0),
            0u)
      << p[0];
}

TEST_F(WorldFiles, GoalBeyondTheSumOfTheLinkLengths) {
  // planar3: three 1 m links from joint 1 at the origin, the tip 3 m out at q = 0.
  const std::string path = write("far.yaml", "robot: {urdf: " + kRobots +
                                                 "/planar3.urdf, frame: tip}\n"
                                                 "simulation: {duration: 1}\n"
                                                 "goals:\n"
                                                 "  - position: [2.9, 0, 0]\n"
                                                 "  - position: [0, 3.1, 0]\n");
  const std::vector<std::string> p = problemsOf(path);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], path +
                      ":5:5: goals[1]: [0, 3.1, 0] is 3.1 m from the first joint at [0, 0, 0], "
                      "beyond the reach of tip (3 m, the sum of the link lengths)");
}

TEST_F(WorldFiles, GoalWithinTheLinkLengthsButOutOfReachOfTheJoints) {
  // The PUMA's wrist centre reaches at most sqrt((a2 + d4)² + d3²) ≈ 0.88 m from the shoulder
  // (0, 0, 0.67): a goal 0.91 m away is within the sum of the link lengths but misses by ≈ 3 cm.
  // Reachable goals of the same world, near the edge and the bundled ones, load.
  const std::string common =
      "include: " + std::string(COSMOS_WORLDS_DIR) + "/common/puma560.yaml\ngoals:\n  - position: ";
  const std::string path = write("far.yaml", common + "[0, 0.91, 0.67]\n");
  const std::vector<std::string> p = problemsOf(path);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], path +
                      ":3:5: goals[0]: no configuration within the joint limits puts link6 at "
                      "[0, 0.91, 0.67]: the closest misses it by 0.0342213 m (IK from 32 "
                      "starts; tolerance 0.01 m)");
  EXPECT_NO_THROW(loadWorld(write("edge.yaml", common + "[0, 0.86, 0.67]\n")));
  // Within the tolerance of the unreachable point: reachable in the sense of the criteria.
  EXPECT_NO_THROW(
      loadWorld(write("slack.yaml", common + "[0, 0.885, 0.67]\n    tolerance: 0.02\n")));
}

TEST_F(WorldFiles, ReachBoundIsTheChainLengthAndTheBaseMovesTheRobot) {
  Model planar = loadUrdf(kRobots + "/planar3.urdf");
  const int tip = planar.frameIndex("tip");
  EXPECT_NEAR(reachBound(planar, tip).second, 3.0, 1e-12);
  // Stretched, the tip is exactly at the bound.
  Data data(planar);
  forwardKinematics(planar, data, VectorX::Zero(3));
  EXPECT_NEAR((framePlacement(planar, data, tip).p - reachBound(planar, tip).first).norm(), 3.0,
              1e-12);

  Model puma = loadUrdf(kRobots + "/puma560.urdf");
  Model placed = puma;
  SE3 base;
  base.R = Eigen::AngleAxisd(0.7, Vector3::UnitZ()).toRotationMatrix();
  base.p = Vector3(0.3, -0.2, 0.1);
  placeRobotBase(placed, base);
  Data d0(puma), d1(placed);
  const VectorX q = (VectorX(6) << 0.1, 0.4, -0.8, 0.3, 0.5, -0.2).finished();
  forwardKinematics(puma, d0, q);
  forwardKinematics(placed, d1, q);
  const int flange = puma.frameIndex("flange");
  const int root = puma.frameIndex("base_link");
  const SE3 expected = base * framePlacement(puma, d0, flange);
  EXPECT_TRUE(framePlacement(placed, d1, flange).p.isApprox(expected.p, 1e-12));
  EXPECT_TRUE(framePlacement(placed, d1, flange).R.isApprox(expected.R, 1e-12));
  EXPECT_TRUE(framePlacement(placed, d1, root).p.isApprox(base.p, 1e-12));
}

TEST_F(WorldFiles, RandomisationIsDeterministicAndWithinRange) {
  const std::string obstacles = kBox + "    random: {position: [0.1, 0, 0.02], rpy: [0, 0, 0.5]}\n";
  const std::string goals = kGoal + "    random: {position: [0.05, 0.05, 0]}\n";
  const std::string text =
      pumaWorld("", obstacles, goals, kSimulation, "  random: {q0: [0.1, 0.1, 0.1, 0, 0, 0]}\n");
  const WorldSpec spec = loadWorld(write("r.yaml", text));
  const WorldSpec a = instantiateWorld(spec, 7), b = instantiateWorld(spec, 7),
                  c = instantiateWorld(spec, 8);
  EXPECT_EQ(a.robot.q0, b.robot.q0);
  EXPECT_EQ(a.obstacles[0].pose.p, b.obstacles[0].pose.p);
  EXPECT_EQ(a.obstacles[0].pose.R, b.obstacles[0].pose.R);
  EXPECT_EQ(a.goals[0].position, b.goals[0].position);
  EXPECT_NE(a.obstacles[0].pose.p, c.obstacles[0].pose.p);
  EXPECT_EQ(a.simulation.seed, 7u);
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const WorldSpec w = instantiateWorld(spec, seed);
    const Vector3 dp = w.obstacles[0].pose.p - spec.obstacles[0].pose.p;
    EXPECT_LE(std::abs(dp.x()), 0.1);
    EXPECT_EQ(dp.y(), 0.0);
    EXPECT_LE(std::abs(dp.z()), 0.02);
    // Only the yaw was randomised: z stays vertical.
    EXPECT_NEAR(w.obstacles[0].pose.R(2, 2), 1.0, 1e-12);
    EXPECT_LE(std::abs(w.robot.q0[0]), 0.1);
    EXPECT_EQ(w.robot.q0[3], 0.0);
    EXPECT_LE((w.goals[0].position - spec.goals[0].position).cwiseAbs().maxCoeff(), 0.05);
    EXPECT_EQ(w.goals[0].position.z(), spec.goals[0].position.z());
    EXPECT_TRUE(w.obstacles[0].positionRange.isZero());
  }
}

TEST_F(WorldFiles, OctomapObstacleWithMeshLinksIsAProblem) {
  // One revolute link whose collision geometry is the bundled table mesh, and the room map.
  const std::filesystem::path worlds = std::filesystem::path(kRobots).parent_path();
  const std::string urdf =
      write("mesh_arm.urdf",
            "<robot name=\"mesh_arm\"><link name=\"base\"/>"
            "<joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/>"
            "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"
            "</joint><link name=\"arm\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" "
            "iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial><collision>"
            "<geometry><mesh filename=\"" +
                (worlds / "meshes" / "table.stl").string() +
                "\" scale=\"0.1 0.1 0.1\"/></geometry></collision></link></robot>");
  const std::string path = write("mesh_room.yaml", "robot: {urdf: " + urdf +
                                                       "}\n"
                                                       "simulation: {duration: 1}\n"
                                                       "obstacles:\n"
                                                       "  room: {type: octomap, file: " +
                                                       (worlds / "maps" / "room.bt").string() +
                                                       "}\n"
                                                       "goals: [{position: [0, 0, 0]}]\n");
  const std::vector<std::string> p = problemsOf(path);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], path +
                      ":4:9: obstacles.room: an OctoMap obstacle is checked against primitive "
                      "link geometry only, and link 'arm' has a mesh (give it primitive "
                      "<collision> shapes)");
}

// A start configuration inside an obstacle, or with two checked links inside each other, is a
// problem naming the link(s) and the depth, at the obstacle (at robot.q0 for links). A pair no
// motion changes is not: the Panda's link 1 dips 6 cm into a floor at z = 0 turning about its
// normal, the PUMA's base stands 0.1 m deep in a raised one.
TEST_F(WorldFiles, StartConfigurationInCollisionIsAProblem) {
  // Link 3's capsule (radius 6 cm, its axis' upper end at x = −0.0727 m) 12.7 mm into the box
  // face at x = −0.12 m.
  const std::string box = write("start_box.yaml",
                                "robot:\n"
                                "  urdf: " +
                                    kRobots +
                                    "/panda.urdf\n"
                                    "  q0: [0, -0.3, 0, -2.0, 0, 1.7, 0.785]\n"
                                    "simulation: {duration: 1}\n"
                                    "obstacles:\n"
                                    "  floor: {type: plane, position: [0, 0, 0]}\n"
                                    "  box: {type: box, size: [0.2, 0.2, 0.2], "
                                    "position: [-0.22, 0, 0.55]}\n"
                                    "goals: [{position: [0.4, 0, 0.6]}]\n");
  EXPECT_EQ(problemsOf(box), std::vector<std::string>{box + ":7:8: obstacles.box: the start "
                                                            "configuration puts link 'panda_link3' "
                                                            "0.012698 m inside this obstacle "
                                                            "(robot.q0)"});
  // Wrist folded back onto the upper arm.
  const std::string folded = write("start_self.yaml",
                                   "robot:\n"
                                   "  urdf: " +
                                       kRobots +
                                       "/panda.urdf\n"
                                       "  q0: [0, 0, 0, -3.0, 0, 0, 0]\n"
                                       "simulation: {duration: 1}\n"
                                       "goals: [{position: [0.4, 0, 0.6]}]\n");
  EXPECT_EQ(problemsOf(folded),
            std::vector<std::string>{
                folded + ":3:7: robot.q0: the start configuration puts links "
                         "'panda_link2' and 'panda_link7' 0.0151893 m inside each other"});

  EXPECT_NO_THROW(loadWorld(write("start_floor.yaml", pumaWorld("",
                                                                "obstacles:\n"
                                                                "  floor: {type: plane, "
                                                                "position: [0, 0, 0.1]}\n"))));
}

TEST_F(WorldFiles, RandomPositionMovesAWaypointPathWithTheObstacle) {
  const std::string obstacles =
      "obstacles:\n"
      "  ball:\n"
      "    type: sphere\n"
      "    radius: 0.05\n"
      "    position: [0.6, 0, 0.5]\n"
      "    motion: {type: waypoints, waypoints: [{t: 0, position: [0.6, 0, 0.5]},\n"
      "                                          {t: 1, position: [0.6, 0.3, 0.5]}]}\n"
      "    random: {position: [0.05, 0.05, 0.05]}\n";
  const WorldSpec spec = loadWorld(write("w.yaml", pumaWorld("", obstacles)));
  const WorldSpec w = instantiateWorld(spec, 3);
  const Vector3 dp = w.obstacles[0].pose.p - spec.obstacles[0].pose.p;
  EXPECT_GT(dp.norm(), 0.0);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(w.obstacles[0].motion.waypoints[k].position,
              spec.obstacles[0].motion.waypoints[k].position + dp);
  }
}

TEST(ClosestMatch, SuggestsOnlyLikelyTypos) {
  EXPECT_EQ(closestMatch("duraton", {"dt", "duration", "seed"}), "duration");
  EXPECT_EQ(closestMatch("xyz", {"duration", "seed"}), "");
  EXPECT_EQ(closestMatch("rho", {"rho0", "eta"}), "rho0");
}

}  // namespace
}  // namespace cosmos
