// `cosmos constrained`: the §IV study of Mistry & Righetti reproduced, each acceptance claim of
// the issue on the study's own numbers (app/commands/constrained_command.hpp, doc/CONSTRAINED.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "app/commands/constrained_command.hpp"
#include "core/urdf.hpp"
#include "temp_dir.hpp"

namespace cosmos {
namespace {

class ConstrainedStudyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Model model = loadUrdf(std::string(COSMOS_ROBOTS_DIR) + "/planar3.urdf");
    study_ = new ConstrainedStudy(runConstrainedStudy(model, ConstrainedStudyOptions{}));
  }
  static void TearDownTestSuite() { delete study_; }
  static const ConstrainedRun& run(const std::string& name) {
    for (const ConstrainedRun& r : study_->runs) {
      if (r.name == name) return r;
    }
    for (const ConstrainedRun& r : study_->twoTasks) {
      if (r.name == name) return r;
    }
    throw std::invalid_argument(name);
  }
  static double maxDifference(const std::vector<double>& a, const std::vector<double>& b) {
    double m = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) m = std::max(m, std::abs(a[k] - b[k]));
    return m;
  }
  static inline ConstrainedStudy* study_ = nullptr;
};

TEST_F(ConstrainedStudyTest, FaAndFarMoveAlikeWithDifferentConstraintForces) {
  EXPECT_LE(run("FAR").maxJointDifferenceFromFA, 1e-9);
  EXPECT_GT(maxDifference(run("FA").lambda, run("FAR").lambda), 1.0);  // [N]
}

TEST_F(ConstrainedStudyTest, FarReducesTheTorqueByThirtyPercent) {
  // The paper: 30.0 %; the chosen posture gives 30.7 % (doc/CONSTRAINED.md).
  EXPECT_NEAR(study_->farTorqueReduction, 0.30, 0.05);
}

TEST_F(ConstrainedStudyTest, UacfMovesLikeFaWithLargerConstraintForces) {
  // Larger on average over the run (3×); the peak is not (doc/CONSTRAINED.md).
  EXPECT_LE(run("UACF").maxJointDifferenceFromFA, 1e-9);
  EXPECT_GT(run("UACF").meanConstraintForce, 2.0 * run("FA").meanConstraintForce);
}

TEST_F(ConstrainedStudyTest, UnderactuatedLawsReachTheTargetWithoutPassiveTorque) {
  for (const std::string name : {"UAN", "UACF", "UAPN"}) {
    EXPECT_LT(run(name).finalTaskError, 0.01) << name;  // within 1 cm in 2 s
    EXPECT_LE(run(name).maxPassiveTorque, 1e-9) << name;
    EXPECT_EQ(run(name).singularTicks, 0) << name;
  }
}

TEST_F(ConstrainedStudyTest, UapnHasTheLargestPeakKineticEnergy) {
  for (const std::string name : {"FA", "FAR", "UAN", "UACF"}) {
    EXPECT_GT(run("UAPN").peakKineticEnergy, run(name).peakKineticEnergy) << name;
  }
}

TEST_F(ConstrainedStudyTest, ConstraintDriftStaysBelowAMicrometre) {
  for (const ConstrainedRun& r : study_->runs) {
    EXPECT_LT(r.maxConstraintDrift, 1e-6) << r.name;
    EXPECT_EQ(r.limitStops, 0) << r.name;
    EXPECT_EQ(r.divergedAt, -1.0) << r.name;
  }
}

TEST_F(ConstrainedStudyTest, TwoTasksReachBothTargets) {
  // Figs. 4-7: both controllers reach both targets; the underactuated one moves more (Fig. 7).
  for (const std::string name : {"FAuc", "UANuc"}) {
    EXPECT_LT(run(name).finalTaskError, 0.01) << name;
    EXPECT_LT(run(name).finalSecondaryError, 0.01) << name;
    EXPECT_EQ(run(name).limitStops, 0) << name;
    EXPECT_EQ(run(name).divergedAt, -1.0) << name;
  }
  EXPECT_LE(run("UANuc").maxPassiveTorque, 1e-9);
  EXPECT_GT(run("UANuc").peakKineticEnergy, run("FAuc").peakKineticEnergy);
}

TEST_F(ConstrainedStudyTest, TheSecondaryTaskDoesNotDisturbThePrimary) {
  // The primary task y follows ë + K_D ė + K_P e = 0 whatever the secondary does (mistry (21-22);
  // exact per tick in tests/core/mistry_test.cpp): critically damped, ω = 5/s from a 1 m error,
  // e(t) = (1 + ω t) e^{−ω t}, up to the joint friction the controllers do not model, which acts
  // through the joint speeds: 5 mm fully actuated, 5 cm (measured) for the faster underactuated
  // self-motion.
  for (const auto& [name, tolerance] : {std::pair{"FAuc", 5e-3}, std::pair{"UANuc", 6e-2}}) {
    const ConstrainedRun& r = run(name);
    double deviation = 0.0;
    for (std::size_t k = 0; k < r.t.size(); ++k) {
      const double w = 5.0, t = r.t[k];
      deviation = std::max(deviation, std::abs(r.taskError[k] - (1.0 + w * t) * std::exp(-w * t)));
    }
    EXPECT_LT(deviation, tolerance) << name;
  }
}

TEST_F(ConstrainedStudyTest, Figure8PostureIsSingularForUacfOnly) {
  for (const auto& [law, status] : study_->figure8) {
    EXPECT_EQ(status, law == "UACF" ? "Singular" : "Ok") << law;
  }
}

TEST(ConstrainedCommand, WritesTheDocumentedJson) {
  const test::TempDir dir;
  const std::string out = dir.file("study.json");
  const test::CommandResult r = test::runCosmos("constrained --json " + out);
  ASSERT_EQ(r.exitCode, 0) << r.out;
  EXPECT_NE(r.out.find("FAR reduces"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(test::readText(out));
  for (const char* law : {"FA", "FAR", "UAN", "UACF", "UAPN"}) {
    const nlohmann::json& c = j.at("controllers").at(law);
    for (const char* key :
         {"sum_torque_norm", "final_task_error", "peak_kinetic_energy", "max_passive_torque",
          "max_constraint_drift", "max_joint_difference_from_FA"}) {
      EXPECT_TRUE(c.at(key).is_number()) << law << "." << key;
    }
  }
  EXPECT_NEAR(j.at("far_torque_reduction").get<double>(), 0.30, 0.05);
}

TEST(ConstrainedCommand, RefusesAnotherArmNamingTheFile) {
  const std::string urdf = std::string(COSMOS_ROBOTS_DIR) + "/panda.urdf";
  const test::CommandResult r = test::runCosmos("constrained --robot " + urdf);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.out.find(urdf + ": robot: the study needs a 3-joint planar arm with a frame 'tip' "
                              "(hint: use worlds/robots/planar3.urdf)"),
            std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace cosmos
