// `cosmos identify` end to end: a simulated excitation written as a consistent URDF that every
// command loads, a CSV log identified through its filter and differences, and each bad log an
// error naming the file, the line and the reason, exit 2.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "app/commands/compare_command.hpp"
#include "app/commands/identify_command.hpp"
#include "core/excitation.hpp"
#include "core/urdf.hpp"
#include "temp_dir.hpp"

namespace cosmos {
namespace {

const std::string kPanda = std::string(COSMOS_ROBOTS_DIR) + "/panda.urdf";

// Rows "t, q…, τ…" (or with q̇) of simulated samples, 17 significant digits.
std::string csvOf(const IdentificationSamples& s, bool velocity) {
  std::ostringstream out;
  out << "# simulated\nt,q...,tau...\n";
  char number[32];
  auto put = [&](double x) {
    std::snprintf(number, sizeof number, ",%.17g", x);
    out << number;
  };
  for (Eigen::Index k = 0; k < s.t.size(); ++k) {
    std::snprintf(number, sizeof number, "%.17g", s.t[k]);
    out << number;
    for (Eigen::Index j = 0; j < s.q.rows(); ++j) put(s.q(j, k));
    if (velocity) {
      for (Eigen::Index j = 0; j < s.v.rows(); ++j) put(s.v(j, k));
    }
    for (Eigen::Index j = 0; j < s.tau.rows(); ++j) put(s.tau(j, k));
    out << "\n";
  }
  return out.str();
}

IdentificationSamples simulatePanda(const Model& panda, double seconds, double rate, double noise) {
  std::mt19937 rng(5);
  const FourierTrajectory f = makeExcitation(panda, makeRegressorLayout(panda, {}), {}, rng);
  return simulateExcitation(panda, f, seconds, rate, noise, {}, rng);
}

TEST(IdentifyCommand, ExcitedPandaBecomesAConsistentUrdfThatEveryCommandLoads) {
  const test::TempDir tmp;
  const std::string out = tmp.file("panda_id.urdf"), report = tmp.file("r.json");
  const test::CommandResult r = test::runCosmos(
      "identify " + kPanda + " --excite 10 --rate 100 --noise 1 --prior-error 0.3 " + "--out " +
      out + " --report " + report);
  ASSERT_EQ(r.exitCode, 0) << r.out;
  EXPECT_NE(r.out.find("consistent  OLS no, projected yes"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(test::readText(report));
  EXPECT_TRUE(j["projected"]["consistent"].get<bool>());
  EXPECT_GT(j["projected"]["min_eigenvalue_M"].get<double>(), 0.0);
  EXPECT_TRUE(j["ols"].contains("min_eigenvalue_M"));
  EXPECT_EQ(j["rms_torque_residual"].size(), 7u);
  EXPECT_GT(j["condition_number"].get<double>(), 1.0);

  // The URDF holds the projected inertias exactly and loads without warnings.
  IdentifyOptions options;
  options.robot = kPanda;
  options.excite = 10;
  options.rate = 100;
  options.noise = 1;
  options.priorError = 0.3;
  const IdentifyReport expected = identifyRobot(options);
  const Model loaded = loadUrdf(out);
  EXPECT_TRUE(loaded.warnings.empty());
  for (int i = 1; i < loaded.nbodies; ++i) {
    const InertialParameters theta = expected.projected.theta.segment<10>(10 * (i - 1));
    EXPECT_LT((inertialParameters(loaded.inertia[i]) - theta).cwiseAbs().maxCoeff(), 1e-12)
        << loaded.bodyName[i];
  }
  const std::string states = tmp.write("s.json", R"({"states": [{"q": [0, 0, 0, -1, 0, 1, 0]}]})");
  EXPECT_EQ(test::runCosmos("dynamics " + out + " --states " + states).exitCode, 0);
  std::string world = test::readText(std::string(COSMOS_WORLDS_DIR) + "/panda_figure8.yaml");
  world.replace(world.find("robots/panda.urdf"), 17, out);
  const std::string worldFile = tmp.write("figure8.yaml", world);
  // It runs (the criteria of the bundled world are tuned for the true Panda: pass or fail is
  // not the point here, bad input would be exit 2).
  const test::CommandResult run = test::runCosmos("run " + worldFile);
  EXPECT_TRUE(run.exitCode == 0 || run.exitCode == 1) << run.out;
  EXPECT_NE(run.out.find("collisions  0"), std::string::npos) << run.out;
}

TEST(IdentifyCommand, LogWithoutVelocitiesIsFilteredDifferentiatedAndIdentified) {
  const test::TempDir tmp;
  const Model panda = loadUrdf(kPanda);
  const IdentificationSamples logged = simulatePanda(panda, 20.0, 1000.0, 0.5);
  IdentifyOptions options;
  options.robot = kPanda;
  options.data = tmp.write("log.csv", csvOf(logged, false));
  const IdentifyReport r = identifyRobot(options);
  EXPECT_EQ(r.samples, 20001 - 2 * 200);  // 2 / 10 Hz · 1000 Hz dropped at each end
  EXPECT_TRUE(r.projected.consistent);
  EXPECT_GT(r.projected.minEigenvalueM, 0.0);
  // The filter removes most of the 0.5 N·m noise from the torques it fits.
  EXPECT_LT(r.projected.rmsTorqueResidual.maxCoeff(), 0.5);
  // On noise-free data of the same arm the identified model predicts the torques to a few % of
  // the noise.
  const IdentificationSamples clean = simulatePanda(panda, 20.0, 100.0, 0.0);
  EXPECT_LT(rmsTorqueResidual(panda, r.layout, clean, r.projected.theta).maxCoeff(), 0.1);
}

struct BadLog {
  const char* name;
  std::string csv;
  std::string message;
};

TEST(IdentifyCommand, BadLogsAreNamedErrorsWithExitTwo) {
  const test::TempDir tmp;
  const Model panda = loadUrdf(kPanda);
  const IdentificationSamples s = simulatePanda(panda, 1.0, 100.0, 0.0);
  std::string text = csvOf(s, false);
  auto lineStart = [&](const std::string& t, int line) {
    std::size_t at = 0;
    for (int k = 1; k < line; ++k) at = t.find('\n', at) + 1;
    return at;
  };
  std::string nan = text;
  const std::size_t row3 = lineStart(nan, 4);  // line 4: the second data row
  nan.replace(nan.find(',', row3 + 1), 1, ",nan,");
  std::string backwards = text;
  backwards.replace(lineStart(backwards, 5), 4, "0.00");  // t = 0.02 → 0.0002…
  std::string still = "t,q,tau\n";
  for (Eigen::Index k = 0; k < s.t.size(); ++k) {
    still += std::to_string(s.t[k]);
    for (int j = 0; j < 7; ++j) still.append(",").append(std::to_string(j == 2 ? 0.3 : s.q(j, k)));
    for (int j = 0; j < 7; ++j) still.append(",").append(std::to_string(s.tau(j, k)));
    still += "\n";
  }
  std::string few;
  for (int k = 0; k < 12; ++k)
    few += text.substr(lineStart(text, 3 + k), lineStart(text, 4 + k) - lineStart(text, 3 + k));
  std::string puma = "0,0,0,0,0,0,0,1,1,1,1,1,1\n0.01,0,0,0,0,0,0,1,1,1,1,1,1\n";
  const std::vector<BadLog> cases = {
      {"nan.csv", nan, "nan.csv:4: column 2: 'nan' is not a finite number"},
      {"backwards.csv", backwards, "backwards.csv:5: t: time "},
      {"still.csv", still, "joint 'panda_joint3' never moves"},
      {"few.csv", few, "10 samples × 7 joints = 70 torque equations for 77 parameters"},
      {"puma.csv", puma,
       "puma.csv:1: row: 13 columns; expected 15 (t, q, tau) or 22 (t, q, qd, tau) for the 7 "
       "joints of"},
  };
  for (const BadLog& c : cases) {
    const std::string log = tmp.write(c.name, c.csv);
    const test::CommandResult r = test::runCosmos("identify " + kPanda + " --data " + log +
                                                  " --cutoff 0 --out " + tmp.file("x.urdf"));
    EXPECT_EQ(r.exitCode, 2) << c.name << ": " << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.name << ": " << r.out;
  }
  const test::CommandResult neither = test::runCosmos("identify " + kPanda + " --out x.urdf");
  EXPECT_EQ(neither.exitCode, 2);
  EXPECT_NE(neither.out.find("give --data LOG.csv or --excite SECONDS"), std::string::npos);
  const test::CommandResult floating = test::runCosmos(
      "identify " + std::string(COSMOS_ROBOTS_DIR) + "/space_robot.urdf --excite 1 --out x.urdf");
  EXPECT_EQ(floating.exitCode, 2);
  EXPECT_NE(floating.out.find("space_robot.urdf: identify needs a fixed-base arm"),
            std::string::npos)
      << floating.out;
}

}  // namespace
}  // namespace cosmos

namespace cosmos {
namespace {

// The Table 1 protocol (cosmos compare) with identified control models, the plant the true Panda:
// 10 s of excitation at 100 Hz identified from a prior 30 % off.
class IdentifyCompare : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    truth_ = new Model(loadUrdf(kPanda));
    options_.jobs = 2;
    baseline_ = new CompareReport(runComparison(*truth_, options_));
  }
  static void TearDownTestSuite() {
    delete baseline_;
    delete truth_;
  }
  static IdentifyReport identified(double noise, double seconds = 10, double rate = 100) {
    IdentifyOptions o;
    o.robot = kPanda;
    o.excite = seconds;
    o.rate = rate;
    o.noise = noise;
    o.priorError = 0.3;
    return identifyRobot(o);
  }
  static CompareReport compareWith(const IdentifyReport& r, const VectorX& theta) {
    CompareOptions o = options_;
    o.controlModel = modelWithParameters(r.model, r.layout, theta);
    return runComparison(*truth_, o);
  }
  // Laws 3-8 on every task within 10 % of the true model's RMS position error.
  static void expectTracksLikeTheTrueModel(const CompareReport& r) {
    for (std::size_t t = 0; t < r.tasks.size(); ++t) {
      for (std::size_t c = 2; c < 8; ++c) {
        EXPECT_LT(std::abs(r.rmsPosition[t][c] - baseline_->rmsPosition[t][c]),
                  0.1 * baseline_->rmsPosition[t][c])
            << r.tasks[t] << " / " << r.controllers[c];
      }
    }
  }
  static inline Model* truth_ = nullptr;
  static inline CompareOptions options_;
  static inline CompareReport* baseline_ = nullptr;
};

TEST_F(IdentifyCompare, OlsModelSaturatesTheLawsWhereTheProjectedModelTracks) {
  // σ = 1 N·m: the OLS M(q) has a negative eigenvalue (−0.071 kg·m² on 2026-12-21); laws 3-8
  // invert it and saturate for tens of thousands of joint-ticks, losing the task (RMS ≈ 0.5 m).
  // The projected model from the same data never saturates; its errors (2-4 cm) are the
  // parameters' noise, not the true model's 0.1 mm.
  const IdentifyReport r = identified(1.0);
  ASSERT_LT(r.ols.minEigenvalueM, 0.0);
  const CompareReport ols = compareWith(r, r.ols.theta);
  const CompareReport projected = compareWith(r, r.projected.theta);
  long olsSaturations = 0;
  for (std::size_t t = 0; t < ols.tasks.size(); ++t) {
    for (std::size_t c = 2; c < 8; ++c) {
      olsSaturations += ols.saturations[t][c];
      const std::string where = ols.tasks[t] + " / " + ols.controllers[c];
      EXPECT_EQ(projected.saturations[t][c], 0) << where;
      EXPECT_EQ(projected.diverged[t][c], 0) << where;
      EXPECT_LT(projected.rmsPosition[t][c], 0.05) << where;
    }
  }
  EXPECT_GT(olsSaturations, 100000);
}

TEST_F(IdentifyCompare, ProjectedModelOfNoiseFreeDataTracksLikeTheTrueModel) {
  const IdentifyReport r = identified(0.0);
  expectTracksLikeTheTrueModel(compareWith(r, r.projected.theta));
}

TEST_F(IdentifyCompare, ProjectedModelOfSixtySecondsOfLowNoiseTracksLikeTheTrueModel) {
  // `cosmos identify panda.urdf --excite 60 --noise 0.005 --prior-error 0.3` (seed 0): within
  // 10 % of the true model for laws 3-8 on every task (worst 7.3 %, law 8 on figure8_fast, on
  // 2026-12-21; the OLS model of the same data is positive definite and within 6.1 %: at this noise
  // there is nothing to repair). The error grows as σ / √T (doc/IDENTIFY.md): 60 s at σ = 0.01 N·m
  // give 14 %, σ = 1 N·m about 50 times the true model's 0.03-0.25 mm.
  const IdentifyReport r = identified(0.005, 60, 1000);
  EXPECT_TRUE(r.projected.consistent);
  expectTracksLikeTheTrueModel(compareWith(r, r.projected.theta));
}

}  // namespace
}  // namespace cosmos

namespace cosmos {
namespace {

TEST(CompareModel, JointsMustMatchThePlant) {
  const test::CommandResult r = test::runCosmos("compare --jobs 1 --model " +
                                                std::string(COSMOS_ROBOTS_DIR) + "/puma560.urdf");
  EXPECT_EQ(r.exitCode, 2) << r.out;
  EXPECT_NE(r.out.find("puma560.urdf: --model: its joints differ from the plant's"),
            std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace cosmos

namespace cosmos {
namespace {

// panda_figure8 with robot.urdf absolute and robot.control_model given, in the folder of `tmp`.
std::string figure8WithControlModel(const test::TempDir& tmp, const std::string& controlModel) {
  std::string world = test::readText(std::string(COSMOS_WORLDS_DIR) + "/panda_figure8.yaml");
  world.replace(world.find("robots/panda.urdf"), 17, kPanda + "\n  control_model: " + controlModel);
  return tmp.write("figure8.yaml", world);
}

TEST(ControlModelWorld, IdentifiedControlModelRunsTheWorld) {
  const test::TempDir tmp;
  const std::string model = tmp.file("panda_id.urdf");
  ASSERT_EQ(test::runCosmos("identify " + kPanda +
                            " --excite 10 --rate 100 --prior-error 0.3 --out " + model)
                .exitCode,
            0);
  const test::CommandResult r = test::runCosmos("run " + figure8WithControlModel(tmp, model));
  EXPECT_EQ(r.exitCode, 0) << r.out;  // noise-free identification: the world's criteria hold
}

TEST(ControlModelWorld, ControlModelOfAnotherRobotIsAProblemAtItsLine) {
  const test::TempDir tmp;
  const std::string world =
      figure8WithControlModel(tmp, std::string(COSMOS_ROBOTS_DIR) + "/puma560.urdf");
  const test::CommandResult r = test::runCosmos("validate " + world);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.out.find("figure8.yaml:8:18: robot.control_model: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("has other joints than robot.urdf"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace cosmos
