// The free-floating keys of world files (app/world_tasks.hpp): robot.base's type, its default from
// the URDF, its errors at file:line:column, and the plant's base in a run (no base wrench when
// free-floating, the momentum conserved with zero gravity).
#include <gtest/gtest.h>

#include <string>

#include "app/episode.hpp"
#include "app/world.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"
#include "temp_dir.hpp"

namespace cosmos {
namespace {

const std::string kRobots = COSMOS_ROBOTS_DIR;

// The space robot in zero gravity, its right hand sent 2 cm from where it starts. `base` is the
// robot.base line (empty: absent).
std::string spaceWorld(const std::string& base) {
  Model model = loadUrdf(kRobots + "/space_robot.urdf");
  Data data(model);
  forwardKinematics(model, data, model.neutralConfiguration());
  const Vector3 p = framePlacement(model, data, model.frameIndex("right_hand")).p;
  return "robot:\n"
         "  urdf: " +
         kRobots + "/space_robot.urdf\n  frame: right_hand\n" + base +
         "simulation:\n"
         "  duration: 0.3\n"
         "  gravity: [0, 0, 0]\n"
         "  integrator: rk4\n"
         "goals:\n"
         "  - position: [" +
         std::to_string(p.x() + 0.02) + ", " + std::to_string(p.y()) + ", " +
         std::to_string(p.z()) + "]\n";
}

std::string firstProblem(const std::string& path) {
  try {
    loadWorld(path);
  } catch (const WorldError& e) {
    return e.problems().front().format();
  }
  return "loaded";
}

TEST(FloatingBaseWorld, BaseTypeDefaultsFromTheUrdf) {
  test::TempDir tmp;
  EXPECT_EQ(loadWorld(tmp.write("s.yaml", spaceWorld(""))).robot.baseMode, BaseMode::FreeFloating);
  EXPECT_EQ(loadWorld(tmp.write("f.yaml", spaceWorld("  base: free_flying\n"))).robot.baseMode,
            BaseMode::FreeFlying);
  const WorldSpec placed = loadWorld(
      tmp.write("p.yaml", spaceWorld("  base: {position: [0, 0, 1], type: free_flying}\n")));
  EXPECT_EQ(placed.robot.baseMode, BaseMode::FreeFlying);
  EXPECT_DOUBLE_EQ(placed.robot.base.p.z(), 1.0);
  const std::string puma = "robot:\n  urdf: " + kRobots +
                           "/puma560.urdf\nsimulation:\n  duration: 1\n"
                           "goals:\n  - position: [0.5, 0.3, 0.6]\n";
  EXPECT_EQ(loadWorld(tmp.write("puma.yaml", puma)).robot.baseMode, BaseMode::Fixed);
}

TEST(FloatingBaseWorld, BaseTypeErrorsNameTheFileLineAndColumn) {
  test::TempDir tmp;
  const std::string puma = "robot:\n  urdf: " + kRobots + "/puma560.urdf\n";
  const std::string rest = "simulation:\n  duration: 1\ngoals:\n  - position: [0.5, 0.3, 0.6]\n";
  const std::string free = tmp.write("free.yaml", puma + "  base: free_floating\n" + rest);
  EXPECT_EQ(firstProblem(free), free +
                                    ":3:9: robot.base: free_floating needs a floating root joint, "
                                    "and the URDF has none (give its root link a <joint "
                                    "type=\"floating\"> from `world`, or use fixed)");
  const std::string odd = tmp.write("odd.yaml", puma + "  base: {type: hovering}\n" + rest);
  EXPECT_EQ(firstProblem(odd),
            odd +
                ":3:16: robot.base.type: expected free_floating, free_flying or fixed, got "
                "'hovering'");
  const std::string fixed = tmp.write("fixed.yaml", spaceWorld("  base: fixed\n"));
  EXPECT_EQ(firstProblem(fixed), fixed +
                                     ":4:9: robot.base: fixed, but the URDF's root joint "
                                     "'base_joint' is floating (use free_floating or "
                                     "free_flying, or make the joint fixed in the URDF)");
}

TEST(FloatingBaseWorld, FreeFloatingPlantAppliesNoBaseWrenchAndKeepsTheMomentum) {
  test::TempDir tmp;
  const EpisodeResult floating = runEpisode(loadWorld(tmp.write("s.yaml", spaceWorld(""))), 0);
  ASSERT_FALSE(floating.diverged);
  EXPECT_EQ(floating.baseMode, BaseMode::FreeFloating);
  EXPECT_EQ(floating.maxBaseWrench, 0.0);  // the base's actuator is off: exactly zero
  // Zero gravity, no external force: round-off drift of RK4 over 0.3 s from rest.
  EXPECT_LT(floating.linearMomentumDrift, 1e-9);
  EXPECT_LT(floating.angularMomentumDrift, 1e-9);
  // With thrusters the same command reaches the base.
  const EpisodeResult flying =
      runEpisode(loadWorld(tmp.write("f.yaml", spaceWorld("  base: free_flying\n"))), 0);
  ASSERT_FALSE(flying.diverged);
  EXPECT_GT(flying.maxBaseWrench, 0.0);
}

}  // namespace
}  // namespace cosmos
