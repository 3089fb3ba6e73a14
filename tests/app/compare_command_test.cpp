// `cosmos compare`: the nakanishi §6 comparison end to end with a perfect controller model.
#include <gtest/gtest.h>

#include <algorithm>
#include <utility>

#include "app/commands/compare_command.hpp"
#include "app/run/tracking.hpp"
#include "core/controller_factory.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"

namespace cosmos {
namespace {

class Comparison : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    options_.jobs = 2;
    model_ = new Model(loadUrdf(std::string(COSMOS_ROBOTS_DIR) + "/panda.urdf"));
    report_ = new CompareReport(runComparison(*model_, options_));
  }
  static void TearDownTestSuite() {
    delete report_;
    delete model_;
  }
  static inline CompareOptions options_;
  static inline Model* model_ = nullptr;
  static inline CompareReport* report_ = nullptr;
};

TEST_F(Comparison, EveryLawTracksWithAPerfectModel) {
  const CompareReport& r = *report_;
  ASSERT_EQ(r.tasks.size(), 9u);
  ASSERT_EQ(r.controllers, nakanishiControllerNames());
  for (std::size_t t = 0; t < r.tasks.size(); ++t) {
    for (std::size_t c = 0; c < r.controllers.size(); ++c) {
      const std::string where = r.tasks[t] + " / " + r.controllers[c];
      EXPECT_EQ(r.diverged[t][c], 0) << where;
      EXPECT_EQ(r.saturations[t][c] > 0, r.controllers[c].rfind("vel_", 0) == 0 &&
                                             r.tasks[t].find("star") == std::string::npos &&
                                             r.saturations[t][c] > 0)
          << where;  // only the velocity laws' joint PD may touch a limit, and not on the star
      if (r.tasks[t] == "step") {
        // A 5 cm step: the RMS is the transient's, about 1 cm for every law.
        EXPECT_LT(r.rmsPosition[t][c], 0.015) << where;
      } else if (r.controllers[c] == "acc_simplified" &&
                 r.tasks[t].find("orient") == std::string::npos) {
        // nakanishi (48): the null-space term of controller 5 drives the task error. With a
        // 3-D task on a 7-DOF arm the interference is a few cm at most.
        EXPECT_LT(r.rmsPosition[t][c], 0.03) << where;
      } else {
        // Exact error dynamics up to the 1 ms discretisation: below 1 mm.
        EXPECT_LT(r.rmsPosition[t][c], 1e-3) << where;
        EXPECT_LT(r.rmsOrientation[t][c], 2e-3) << where;
      }
    }
  }
}

TEST(Comparison1987, EveryLawTracksAtTheCosmosRatesWithoutSaturating) {
  // 225 Hz servo, 100 Hz coefficients (khatib §7): μ, C q̇ and J̇ q̇ from the coefficient level's
  // velocity products at the measured q̇ (khatib (22-24)), and the joint and null-space torque
  // gains within what one held servo step takes (Controller::computeNullCommand). Before, laws
  // 1, 2, 5, 6, 7 chattered on the Panda's joints 1 and 3 near q2 = 0: up to 7100 saturated
  // joint-ticks per task and 2-25 mm RMS.
  const Model model = loadUrdf(std::string(COSMOS_ROBOTS_DIR) + "/panda.urdf");
  CompareOptions options;
  options.jobs = 2;
  options.rates = RateOptions::cosmos1987();
  const CompareReport r = runComparison(model, options);
  for (std::size_t t = 0; t < r.tasks.size(); ++t) {
    for (std::size_t c = 0; c < r.controllers.size(); ++c) {
      const std::string where = r.tasks[t] + " / " + r.controllers[c];
      EXPECT_EQ(r.diverged[t][c], 0) << where;
      if (r.tasks[t] == "step") {
        EXPECT_LT(r.rmsPosition[t][c], 0.015) << where;  // the transient's RMS, as at 1 kHz
        continue;
      }
      EXPECT_EQ(r.saturations[t][c], 0) << where;
      if (r.controllers[c] != "acc_simplified") {
        EXPECT_LT(r.rmsPosition[t][c], 3e-3) << where;  // laws 6 and 7: ≤ 0.9 mm
        EXPECT_LT(r.rmsOrientation[t][c], 5e-3) << where;
      }
      if (r.controllers[c] == "gauss" || r.controllers[c] == "dyn_decoupling") {
        EXPECT_LT(r.rmsPosition[t][c], 2e-3) << where;
      }
    }
  }
}

TEST_F(Comparison, ReportDoesNotDependOnTheNumberOfJobs) {
  CompareOptions serial = options_;
  serial.jobs = 1;
  const CompareReport r = runComparison(*model_, serial);
  EXPECT_EQ(r.rmsPosition, report_->rmsPosition);  // bit for bit: each run is independent
  EXPECT_EQ(r.rmsOrientation, report_->rmsOrientation);
  EXPECT_EQ(r.saturations, report_->saturations);
}

TEST_F(Comparison, JsonHasTheDocumentedLayout) {
  const nlohmann::json j = comparisonJson(*report_, options_);
  for (const char* key : {"model_error", "gains", "tasks", "controllers", "rms_position",
                          "rms_orientation", "saturations"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["tasks"][0], "figure8_slow");
  EXPECT_EQ(j["controllers"][7], "dyn_decoupling_m");
  EXPECT_TRUE(j["rms_position"]["step"]["gauss"].is_number());
  const std::string text = formatComparison(*report_, options_);
  EXPECT_NE(text.find("Table 1. RMS position error [m]"), std::string::npos);
  EXPECT_NE(text.find("Table 2. RMS orientation error"), std::string::npos);
}

TEST(ComparisonRealistic, LawOneStillWinsOnAnImperfectPlant) {
  // The realistic plant of doc/NAKANISHI.md (50 Hz actuators, 0.5 N·m torque noise, 1e-4 rad /
  // 1e-3 rad/s sensor noise, 2 ms delay) with 10 % model error, seed 0: what the doc claims.
  const Model model = loadUrdf(std::string(COSMOS_ROBOTS_DIR) + "/panda.urdf");
  CompareOptions options;
  options.jobs = 2;
  options.modelError = 0.1;
  options.actuatorBandwidth = 50.0;
  options.torqueNoise = 0.5;
  options.noiseQ = 1e-4;
  options.noiseV = 1e-3;
  options.delay = 2e-3;
  const CompareReport r = runComparison(model, options);
  const auto& rp = r.rmsPosition;
  const auto column = [&](const std::string& law) {
    return static_cast<std::size_t>(std::find(r.controllers.begin(), r.controllers.end(), law) -
                                    r.controllers.begin());
  };
  const std::size_t hsu = column("acc_hsu"), law5 = column("acc_simplified");
  for (std::size_t t = 0; t < r.tasks.size(); ++t) {
    const std::string& task = r.tasks[t];
    for (std::size_t c = 0; c < r.controllers.size(); ++c) EXPECT_EQ(r.diverged[t][c], 0) << task;
    // The README's explanation (no actuator dynamics, noise or delay) does not hold: law 1 is
    // still the best of all eight on every task.
    EXPECT_EQ(std::min_element(rp[t].begin(), rp[t].end()) - rp[t].begin(), 0) << task;
    // Where law 5 is the best of 3-8, its margin stays far below the paper's up to 2.3×.
    std::vector<double> acc(rp[t].begin() + 2, rp[t].end());
    std::sort(acc.begin(), acc.end());
    if (acc[0] == rp[t][law5]) {
      EXPECT_LT(acc[1] / acc[0], 1.5) << task;
    }
    if (task.find("orient") != std::string::npos) {
      // Table 2: Hsu's law 3 has the largest orientation error, as in the paper.
      const auto& ro = r.rmsOrientation[t];
      EXPECT_EQ(static_cast<std::size_t>(std::max_element(ro.begin(), ro.end()) - ro.begin()), hsu)
          << task;
    }
  }
  // The laws using M explicitly (3, 4, 6, 7, 8) do not degrade on the fast tasks here: within
  // 10 % of their slow counterpart (their error is the static Δg / K_p offset, not the speed).
  const auto row = [&](const std::string& task) {
    return static_cast<std::size_t>(std::find(r.tasks.begin(), r.tasks.end(), task) -
                                    r.tasks.begin());
  };
  for (const char* law :
       {"acc_hsu", "acc_simplified_m", "gauss", "dyn_decoupling", "dyn_decoupling_m"}) {
    for (const auto& [slow, fast] : {std::pair{"figure8_slow", "figure8_fast"},
                                     {"star_slow_high", "star_fast_high"},
                                     {"star_slow_low", "star_fast_low"},
                                     {"figure8_orient_slow", "figure8_orient_fast"}}) {
      EXPECT_LT(rp[row(fast)][column(law)] / rp[row(slow)][column(law)], 1.1) << law << " " << fast;
    }
  }
}

TEST(Tracking, SameSeedSameTrajectoryBitForBit) {
  // Sensor noise, a push and friction: everything random comes from the seed.
  const Model model = loadUrdf(std::string(COSMOS_ROBOTS_DIR) + "/panda.urdf");
  PlantOptions po;
  po.noiseQ = 1e-4;
  po.noiseV = 1e-3;
  po.seed = 42;
  po.viscousFriction = VectorX::Constant(7, 0.2);
  po.pushes = {Push{7, Vector3::Zero(), Vector3(5, 0, 0), 0.5, 0.6}};
  const VectorX home = (VectorX(7) << 0.0, -0.3, 0.0, -2.0, 0.0, 1.7, 0.785).finished();
  Data data(model);
  forwardKinematics(model, data, home);
  const int frame = model.frameIndex("panda_link8");
  const Trajectory star =
      nakanishiTasks(framePlacement(model, data, frame).p, Eigen::Quaterniond::Identity())[2]
          .trajectory;
  ControllerConfig cfg;
  cfg.frame = frame;
  cfg.task = TaskType::Position;
  auto run = [&] {
    Plant plant(model, po);
    plant.reset(home, VectorX::Zero(7));
    const auto controller = makeController("gauss", model, cfg);
    const TrackingResult r = trackTrajectory(plant, *controller, star, RateOptions::cosmos1987());
    return std::make_pair(r, VectorX(plant.q()));
  };
  const auto [a, qa] = run();
  const auto [b, qb] = run();
  EXPECT_EQ(a.rmsPosition, b.rmsPosition);
  EXPECT_EQ(qa, qb);
  po.seed = 43;
  EXPECT_NE(run().second, qa);
}

}  // namespace
}  // namespace cosmos
