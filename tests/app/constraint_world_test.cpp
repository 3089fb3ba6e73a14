// Constraints and passive joints in world files and runs (worlds/SCHEMA.md "Constraints and
// passive joints"): the keys, their problems word for word, the law they run, and the summary
// keys of a run.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "app/output/run_file.hpp"
#include "app/run/episode.hpp"
#include "app/world/world.hpp"
#include "app/world/world_constraints.hpp"
#include "core/urdf.hpp"
#include "temp_dir.hpp"
#include "world_problems.hpp"

namespace cosmos {
namespace {

const std::string kRobots = COSMOS_ROBOTS_DIR;

// A Panda, the hand pointing down at 0.585 m, under `law`, with `robot` and `extra` appended.
std::string pandaWorld(const std::string& robot, const std::string& extra,
                       const std::string& law = "fa") {
  return "robot:\n"
         "  urdf: " +
         kRobots +
         "/panda.urdf\n"
         "  frame: panda_link8\n"
         "  q0: [0, -0.3, 0, -2.0, 0, 1.7, 0.785]\n" +
         robot +
         "simulation: {duration: 0.2}\n"
         "controller: {law: " +
         law +
         "}\n"
         "goals: [{position: [0.4, 0.05, 0.5846]}]\n"
         "success: {reach_goals: false}\n" +
         extra;
}

using test::problemsOf;

TEST(ConstraintWorld, KeysAndTheirDefaults) {
  test::TempDir tmp;
  const WorldSpec w = loadWorld(
      tmp.write("plane.yaml", pandaWorld("  passive: [panda_joint7]\n",
                                         "constraints:\n"
                                         "  - {frame: panda_link8, directions: [z, rx, ry]}\n")));
  ASSERT_EQ(w.constraints.size(), 1u);
  const ConstraintSpec& c = w.constraints[0];
  EXPECT_EQ(c.frame, "panda_link8");
  EXPECT_EQ(c.axes, (std::array<bool, 6>{false, false, true, true, true, false}));
  EXPECT_FALSE(c.where.has_value());  // the start placement
  EXPECT_EQ(c.from, 0.0);             // the whole run
  EXPECT_EQ(c.until, std::numeric_limits<double>::infinity());
  EXPECT_EQ(w.robot.passive.joints, std::vector<std::string>{"panda_joint7"});
}

TEST(ConstraintWorld, ProblemsNameTheFileThePlaceAndTheReason) {
  test::TempDir tmp;
  const std::string path =
      tmp.write("bad.yaml", pandaWorld("  passive: [panda_joint9]\n",
                                       "constraints:\n"
                                       "  - {frame: panda_link88, directions: [z]}\n"
                                       "  - {frame: panda_link8, directions: [z, w, z]}\n"));
  EXPECT_EQ(problemsOf(path),
            (std::vector<std::string>{
                path + ":5:13: robot.passive: the URDF has no joint 'panda_joint9' (did you mean "
                       "'panda_joint1'?)",
                path + ":11:13: constraints[0].frame: the URDF has no frame 'panda_link88' (did "
                       "you mean 'panda_link8'?)",
                path + ":12:42: constraints[1].directions: unknown direction 'w' (known: x, y, z, "
                       "rx, ry, rz)",
                path + ":12:45: constraints[1].directions: 'z' is given twice"}));
}

TEST(ConstraintWorld, AConstraintWithoutFrameOrDirectionIsReportedOnly) {
  test::TempDir tmp;
  const std::string path = tmp.write("none.yaml", pandaWorld("",
                                                             "constraints:\n"
                                                             "  - {directions: [z]}\n"
                                                             "  - {frame: panda_link8, "
                                                             "directions: [w]}\n"));
  EXPECT_EQ(problemsOf(path),
            (std::vector<std::string>{
                path + ":10:5: constraints[0]: missing required key 'frame'",
                path + ":11:39: constraints[1].directions: unknown direction 'w' (known: x, y, z, "
                       "rx, ry, rz)"}));
}

TEST(ConstraintWorld, FromAndUntilMakeAndReleaseTheContact) {
  test::TempDir tmp;
  const WorldSpec w = loadWorld(tmp.write(
      "timed.yaml", pandaWorld("",
                               "constraints:\n"
                               "  - {frame: panda_link8, directions: [z], from: 0.5, until: 1.5}\n"
                               "  - {frame: panda_link8, directions: [rx], where: [0, 0, 0.5], "
                               "from: 0.1}\n")));
  ASSERT_EQ(w.constraints.size(), 2u);
  EXPECT_EQ(w.constraints[0].from, 0.5);
  EXPECT_EQ(w.constraints[0].until, 1.5);
  EXPECT_EQ(w.constraints[1].until, std::numeric_limits<double>::infinity());
  // The plant's and the law's constraints: the first, without a place, is made where the hand is
  // at 0.5 s; the second at its given place.
  const Model model = loadUrdf(w.robot.urdf);
  const std::vector<PointConstraint> held = makeConstraints(model, w.constraints, w.robot.q0);
  EXPECT_EQ(held[0].from, 0.5);
  EXPECT_EQ(held[0].until, 1.5);
  EXPECT_TRUE(held[0].anchorOnActivation);
  EXPECT_FALSE(held[1].anchorOnActivation);
  EXPECT_EQ(held[1].position.z(), 0.5);
}

TEST(ConstraintWorld, FromAndUntilProblemsNameThePlaceAndTheReason) {
  test::TempDir tmp;
  const std::string path = tmp.write(
      "times.yaml", pandaWorld("",
                               "constraints:\n"
                               "  - {frame: panda_link8, directions: [z], from: -1}\n"
                               "  - {frame: panda_link8, directions: [z], from: 2, until: 1}\n"
                               "  - {frame: panda_link8, directions: [z], until: .inf}\n"
                               "  - {frame: panda_link8, directions: [z], from: 1, until: 1}\n"));
  EXPECT_EQ(problemsOf(path),
            (std::vector<std::string>{
                path + ":10:49: constraints[0].from: must be ≥ 0 [s], got -1",
                path + ":11:59: constraints[1].until: must be later than from (2 s), got 1 s",
                path + ":12:50: constraints[2].until: expected a number, got '.inf'",
                path + ":13:59: constraints[3].until: must be later than from (1 s), got 1 s"}));
}

TEST(ConstraintWorld, OnlyAConstraintActingAtTheStartBindsTheStart) {
  test::TempDir tmp;
  // 0.0846 m above a plane held at 0.5 m, and a random start, but the contact is made at 1 s.
  const std::string path = tmp.write(
      "later.yaml",
      pandaWorld("  random: {q0: [0.1, 0, 0, 0, 0, 0, 0]}\n",
                 "constraints:\n"
                 "  - {frame: panda_link8, directions: [z], where: [0, 0, 0.5], from: 1}\n"
                 "  - {frame: panda_link8, directions: [x, y, z], from: 1}\n"));
  EXPECT_NO_THROW(loadWorld(path));
}

TEST(ConstraintWorld, AStartOffTheConstraintIsAProblemInMetres) {
  test::TempDir tmp;
  // The hand starts at z = 0.5846 m: 0.0846 m above a plane held at 0.5 m.
  const std::string path = tmp.write(
      "off.yaml", pandaWorld("",
                             "constraints:\n"
                             "  - {frame: panda_link8, directions: [z], where: [0, 0, 0.5]}\n"));
  const std::vector<std::string> p = problemsOf(path);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].substr(0, path.size() + 7), path + ":10:50:");
  EXPECT_NE(p[0].find("constraints[0].where: the start configuration (robot.q0) puts panda_link8 "
                      "0.08"),
            std::string::npos)
      << p[0];
  EXPECT_NE(p[0].find(" m off the constraint"), std::string::npos) << p[0];
}

TEST(ConstraintWorld, AGivenPlaceWithARandomStartIsAProblem) {
  test::TempDir tmp;
  const std::string path = tmp.write(
      "random.yaml",
      pandaWorld("  random: {q0: [0.1, 0, 0, 0, 0, 0, 0]}\n",
                 "constraints:\n"
                 "  - {frame: panda_link8, directions: [z], where: [0, 0, 0.5846028]}\n"));
  EXPECT_EQ(problemsOf(path),
            std::vector<std::string>{path + ":11:50: constraints[0].where: robot.random.q0 draws "
                                            "starts off this place (omit 'where' to hold each "
                                            "start's placement)"});
}

TEST(ConstraintWorld, APassiveSetLeavingTheTaskUncontrollableIsAProblem) {
  test::TempDir tmp;
  // Only joint 7 (about the hand's axis) is actuated: one column of B for three task rows.
  const std::string path =
      tmp.write("passive.yaml",
                pandaWorld("  passive: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, "
                           "panda_joint5, panda_joint6]\n",
                           ""));
  EXPECT_EQ(
      problemsOf(path),
      std::vector<std::string>{
          path + ":5:12: robot.passive: with joints [panda_joint1, panda_joint2, panda_joint3, "
                 "panda_joint4, panda_joint5, panda_joint6] passive and the constraints, the "
                 "actuated joints reach only 1 of the 3 task directions at robot.q0 (rank of J "
                 "M_c⁻¹ P B, mistry (15-17))"});
}

TEST(ConstraintWorld, ConstraintsHoldingEveryTaskRowLeaveNothingToControl) {
  test::TempDir tmp;
  const std::string path = tmp.write(
      "weld.yaml", pandaWorld("", "constraints: [{frame: panda_link8, directions: [x, y, z]}]\n"));
  EXPECT_EQ(problemsOf(path),
            std::vector<std::string>{path + ":2:3: constraints: they hold every row of the task "
                                            "on panda_link8: nothing is left to control"});
}

TEST(ConstraintWorld, OnlyTheConstrainedLawsRunThem) {
  test::TempDir tmp;
  const std::string path =
      tmp.write("law.yaml", pandaWorld("  passive: [panda_joint7]\n", "", "acc_hsu"));
  EXPECT_EQ(
      problemsOf(path),
      std::vector<std::string>{path + ":7:19: controller.law: 'acc_hsu' does not know constraints "
                                      "or passive joints (use fa, far, uan, uacf or uapn; khatib "
                                      "and gauss run as fa)"});
}

TEST(ConstraintWorld, KhatibRunsAsFaAndTheSummaryReportsDriftAndPassiveTorque) {
  test::TempDir tmp;
  const WorldSpec w = loadWorld(
      tmp.write("run.yaml", pandaWorld("  passive: [panda_joint7]\n",
                                       "constraints:\n"
                                       "  - {frame: panda_link8, directions: [z, rx, ry]}\n",
                                       "khatib")));
  const EpisodeResult r = runEpisode(w, 1);
  EXPECT_EQ(r.controller, "fa");
  EXPECT_FALSE(r.diverged);
  EXPECT_LT(r.maxConstraintViolation, 1e-6);  // the plant's projection (core/constraint.hpp)
  EXPECT_GT(r.maxPassiveTorque, 1e-6);        // FA does not know B: it commands joint 7
  const nlohmann::json s = summaryJson(r);
  EXPECT_EQ(s["max_constraint_violation"], r.maxConstraintViolation);
  EXPECT_EQ(s["max_passive_torque"], r.maxPassiveTorque);
  // UAN (mistry (15-20)) leaves the passive joint alone.
  WorldSpec uan = w;
  uan.controller.law = "uan";
  const EpisodeResult u = runEpisode(uan, 1);
  EXPECT_FALSE(u.diverged);
  EXPECT_LT(u.maxPassiveTorque, 1e-9);
  EXPECT_LT(u.maxConstraintViolation, 1e-6);
}

TEST(ConstraintWorld, AnUnconstrainedRunHasNullKeys) {
  test::TempDir tmp;
  const EpisodeResult r =
      runEpisode(loadWorld(tmp.write("free.yaml", pandaWorld("", "", "khatib"))), 1);
  const nlohmann::json s = summaryJson(r);
  EXPECT_TRUE(s["max_constraint_violation"].is_null());
  EXPECT_TRUE(s["max_passive_torque"].is_null());
}

TEST(ConstraintWorld, AConstrainedUnderactuatedRunAllocatesNothing) {
  test::TempDir tmp;
  const WorldSpec w = instantiateWorld(
      loadWorld(tmp.write("alloc.yaml", pandaWorld("  passive: [panda_joint7]\n",
                                                   "constraints:\n"
                                                   "  - {frame: panda_link8, directions: [z, rx, "
                                                   "ry]}\n",
                                                   "uan"))),
      1);
  Episode episode(w);
  const long allocations = test::allocationsDuring([&] {
    while (episode.step()) {
    }
  });
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace cosmos
