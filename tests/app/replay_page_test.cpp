// The replay page: the scene JSON and its decimation (extremes kept, frame rate bounded), a scene
// built from the libraries' own data (PUMA 560 kinematics, link geometry, proximity, RNEA
// torques), the page size of a 20 s run at 1 kHz, and the page as a person sees it: rendered in
// headless Chromium at two slider positions, without console errors, with a 3-D view that is not
// blank and changes with time, and plots that show the recorded minimum clearance.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/output/replay.hpp"
#include "chromium.hpp"
#include "collision/collision_model.hpp"
#include "collision/mesh.hpp"
#include "core/error.hpp"
#include "core/jacobian.hpp"
#include "core/kinematics.hpp"
#include "core/rnea.hpp"
#include "core/urdf.hpp"
#include "fields/fields.hpp"

namespace cosmos {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kPuma = std::string(COSMOS_ROBOTS_DIR) + "/puma560.urdf";
const std::string kBin = std::string(COSMOS_ROBOTS_DIR) + "/../meshes/bin.dae";
constexpr double kRho0 = 0.15;  // [m]

// ---- the example scene: real data from core and collision ------------------------------------

// Minimum-jerk blend s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on τ ∈ [0, 1] and its first two derivatives.
struct Blend {
  double s, ds, dds;
};
Blend minimumJerk(double tau) {
  const double t2 = tau * tau, t3 = t2 * tau;
  return {10 * t3 - 15 * t3 * tau + 6 * t3 * t2, 30 * t2 - 60 * t3 + 30 * t2 * t2,
          60 * tau - 180 * t2 + 120 * t3};
}

struct PumaRun {
  Model model;
  CollisionModel collision;
  ReplayScene scene;
};

// The PUMA 560 sweeps its arm on a minimum-jerk joint path (q(t) = qA + s(t/T)(qB − qA)) while a
// ball crosses in front of it; every tick runs rnea for the torque that path needs,
// computeJointJacobians, computeProximity (query radius 0.6 m so that the clearance plot has
// values beyond ρ0) and computeFields for the obstacle field's energy (FIRAS barrier with ρ0 =
// 0.15 m). Goals: the hand's position half way (intermediate) and at the end.
PumaRun makePumaRun(double duration, double dt) {
  PumaRun run{loadUrdf(kPuma), {}, {}};
  const Model& model = run.model;
  run.collision = loadCollisionModel(model, kPuma);
  // The ball crosses under the hand's path, passing it about 4 cm below just after half time.
  const SE3 ballStart{Matrix3::Identity(), Vector3(0.85, 0.7, 0.58)};
  ObstacleMotion crossing;
  crossing.type = MotionType::ConstantVelocity;
  crossing.velocity = Vector3(0.0, -1.4 / duration, 0.0);
  run.collision.addObstacle("ball", Shape::sphere(0.08), ballStart, crossing);
  // A fixed triangle-mesh obstacle (worlds/meshes/bin.dae, a 0.4 × 0.3 × 0.2 m box without lid).
  run.collision.addObstacle("bin", Shape::mesh(loadMesh(kBin, Vector3::Ones(), "bin")),
                            {Matrix3::Identity(), Vector3(0.7, 0.1, 0.0)});

  Data data(model);
  CollisionData collisionData(run.collision);
  FieldOptions fields;
  fields.obstacle = Barrier(0.005, kRho0, 200.0, "obstacle barrier");
  FieldData fieldData(model, run.collision);
  const int flange = model.frameIndex("flange");
  VectorX qA(6), qB(6);
  qA << -0.9, 0.3, -2.4, 0.0, 0.6, 0.0;
  qB << 0.9, 0.5, -2.0, 0.4, 0.9, 0.5;
  auto jointsAt = [&](double t, VectorX& q, VectorX& v, VectorX& a) {
    const Blend b = minimumJerk(std::clamp(t / duration, 0.0, 1.0));
    q = qA + b.s * (qB - qA);
    v = b.ds / duration * (qB - qA);
    a = b.dds / (duration * duration) * (qB - qA);
  };
  VectorX q, v, a;
  auto handAt = [&](double t) {
    jointsAt(t, q, v, a);
    forwardKinematics(model, data, q);
    return framePlacement(model, data, flange).p;
  };
  const Vector3 halfWay = handAt(duration / 2), end = handAt(duration);
  run.scene = makeReplayScene(model, run.collision, kRho0, "PUMA 560 sweep past a moving ball");
  run.scene.goals = {{"half way", {halfWay.x(), halfWay.y(), halfWay.z()}, std::nullopt, true},
                     {"goal", {end.x(), end.y(), end.z()}, std::array{1.0, 0.0, 0.0, 0.0}, false}};

  const int ticks = static_cast<int>(std::lround(duration / dt)) + 1;
  int goal = 0;
  for (int i = 0; i < ticks; ++i) {
    const double t = i * dt;
    jointsAt(t, q, v, a);
    const VectorX tau = rnea(model, data, q, v, a);
    computeJointJacobians(model, data, q);  // placements and joint Jacobians at q
    computeProximity(run.collision, collisionData, data, 0.6, t);
    computeFields(model, data, run.collision, collisionData, fields, fieldData, q, v);
    const Vector3 target = goal == 0 ? halfWay : end;
    const double error = (framePlacement(model, data, flange).p - target).norm();
    if (goal < 2 && error < 1e-3) {
      run.scene.events.push_back({t,
                                  ReplayEventKind::GoalReached,
                                  goal == 0 ? "hand at the half-way goal" : "hand at the goal",
                                  {}});
      ++goal;
    }
    recordReplayTick(run.scene, model, data, run.collision, collisionData, flange,
                     {t,
                      {q.data(), 6},
                      {tau.data(), 6},
                      error,
                      fieldData.status.obstacleEnergy,
                      std::min(goal, 1)});
  }
  return run;
}

// ---- scene JSON ----------------------------------------------------------------------------

// A 1 s scene at 1 kHz with one body, one fixed obstacle and a plot with a one-tick spike.
ReplayScene spikeScene() {
  ReplayScene s;
  s.title = "spike </script>";
  s.rho0 = 0.1;
  ReplayBody body{"b", {{"ball", {ReplayShapeType::Sphere, {0.05, 0, 0}, {}, {}}, {}}}, {}};
  ReplaySeries series{"x", {}, -1.0, 1.0};
  for (int i = 0; i <= 1000; ++i) {
    s.times.push_back(i * 1e-3);
    body.poses.push_back({{i * 1e-3, 0.0, 0.5}, {1, 0, 0, 0}});
    s.activeGoal.push_back(-1);
    s.endEffector.push_back({i * 1e-3, 0.0, 0.5});
    s.pairs.emplace_back();
    series.values.push_back(i == 437 ? 7.25 : (i == 811 ? -3.5 : 0.01 * std::sin(i * 0.01)));
  }
  s.bodies.push_back(body);
  s.obstacles.push_back({"wall", {ReplayShapeType::Box, {0.1, 1, 1}, {}, {}}, {{}}});
  s.plots.push_back({"p", "P", "u", {series}, std::nullopt, ""});
  return s;
}

TEST(ReplayJson, ViewFramesAtMostViewRateAndPlotsKeepEveryExtreme) {
  const json j = json::parse(replaySceneJson(spikeScene(), {50.0, 100.0}));
  EXPECT_EQ(j["format"], "cosmos-replay");
  EXPECT_EQ(j["ticks"], 1001);
  const json& times = j["view"]["times"];
  ASSERT_EQ(times.size(), 51u);  // 0, 0.02, …, 1.0
  for (std::size_t k = 1; k < times.size(); ++k)
    EXPECT_NEAR(times[k].get<double>() - times[k - 1].get<double>(), 0.02, 1e-9);
  EXPECT_EQ(j["bodies"][0]["poses"].size(), 7u * 51u);
  EXPECT_EQ(j["obstacles"][0]["poses"].size(), 7u);  // fixed: one pose
  EXPECT_EQ(j["obstacles"][0]["moving"], false);
  // 100 buckets of 10 ticks (two points each) and the last tick alone.
  const json& plotTimes = j["plots"]["times"];
  const json& values = j["plots"]["list"][0]["series"][0]["values"];
  ASSERT_EQ(plotTimes.size(), 201u);
  ASSERT_EQ(values.size(), 201u);
  double hi = -1e9, lo = 1e9;
  for (const json& v : values) {
    hi = std::max(hi, v.get<double>());
    lo = std::min(lo, v.get<double>());
  }
  EXPECT_EQ(hi, 7.25);  // the one-tick spikes survive a 10× decimation
  EXPECT_EQ(lo, -3.5);
  EXPECT_EQ(j["plots"]["list"][0]["series"][0]["upper"], 1.0);
  EXPECT_TRUE(j["minClearance"].is_null());
}

TEST(ReplayJson, RejectsInconsistentScenesNamingTheElement) {
  ReplayScene s = spikeScene();
  s.bodies[0].poses.pop_back();
  try {
    replaySceneJson(s);
    FAIL() << "expected LoadError";
  } catch (const LoadError& e) {
    EXPECT_STREQ(e.what(), "replay scene: body 'b' poses: 1000 entries for 1001 ticks");
  }
  s = spikeScene();
  s.activeGoal[3] = 2;
  try {
    replaySceneJson(s);
    FAIL() << "expected LoadError";
  } catch (const LoadError& e) {
    EXPECT_STREQ(e.what(), "replay scene: activeGoal: index 2 is not a goal");
  }
  s = spikeScene();
  s.times[5] = s.times[4];
  EXPECT_THROW(replaySceneJson(s), LoadError);
}

// ---- a scene from the libraries ------------------------------------------------------------

TEST(ReplayScene, RecordsPosesPairsAndClearanceFromTheLibraries) {
  const PumaRun run = makePumaRun(2.0, 0.01);
  const ReplayScene& s = run.scene;
  const Model& model = run.model;
  ASSERT_EQ(s.times.size(), 201u);
  ASSERT_EQ(s.bodies.size(), static_cast<std::size_t>(model.nbodies));
  std::size_t parts = 0;
  for (const ReplayBody& b : s.bodies) parts += b.parts.size();
  EXPECT_EQ(parts, run.collision.geometries.size());
  EXPECT_NO_THROW(checkReplayScene(s));

  // Tick 120 again by hand: each body's pose is oMi (the quaternion gives back R), the moving
  // ball is where obstaclePoseAt puts it, and every drawn pair is closer than ρ0.
  const std::size_t k = 120;
  Data data(model);
  CollisionData cd(run.collision);
  VectorX q(6);
  for (int j = 0; j < 6; ++j) q[j] = s.plots[kJointPositionPlot].series[j].values[k];
  forwardKinematics(model, data, q);
  computeProximity(run.collision, cd, data, 0.6, s.times[k]);
  for (int i = 0; i < model.nbodies; ++i) {
    const ReplayPose& X = s.bodies[i].poses[k];
    const auto& o = X.orientation;
    const Eigen::Quaterniond quat(o[0], o[1], o[2], o[3]);
    EXPECT_LT((quat.toRotationMatrix() - data.oMi[i].R).norm(), 1e-12) << "body " << i;
    EXPECT_LT((Vector3(X.position[0], X.position[1], X.position[2]) - data.oMi[i].p).norm(), 1e-12);
  }
  const Vector3 ball =
      obstaclePoseAt(run.collision.obstacles[0].pose, run.collision.obstacles[0].motion, s.times[k])
          .p;
  EXPECT_LT((Vector3(s.obstacles[0].poses[k].position.data()) - ball).norm(), 1e-12);
  EXPECT_EQ(s.obstacles[1].poses.size(), 1u);  // the bin does not move
  EXPECT_EQ(s.obstacles[1].shape.type, ReplayShapeType::Mesh);
  EXPECT_EQ(s.obstacles[1].shape.vertices.size(),
            3 * run.collision.obstacles[1].shape.triangleMesh->vertices.size());

  int within = 0;
  double lowest = 1e9;
  for (int p = 0; p < cd.count; ++p) {
    within += cd.proximities[p].distance < kRho0;
    if (cd.proximities[p].obstacle >= 0) lowest = std::min(lowest, cd.proximities[p].distance);
  }
  EXPECT_EQ(s.pairs[k].size(), static_cast<std::size_t>(within));
  double plotted = 1e9;
  for (const ReplaySeries& series : s.plots[kClearancePlot].series)
    if (!std::isnan(series.values[k])) plotted = std::min(plotted, series.values[k]);
  EXPECT_EQ(plotted, lowest);

  // The recorded minimum is the lowest value of the clearance plot over all ticks.
  ASSERT_TRUE(s.minClearance.has_value());
  double overall = 1e9;
  for (const ReplaySeries& series : s.plots[kClearancePlot].series)
    for (double v : series.values)
      if (!std::isnan(v)) overall = std::min(overall, v);
  EXPECT_EQ(s.minClearance->value, overall);
  EXPECT_GT(overall, 0.0);    // the sweep passes the ball without touching it …
  EXPECT_LT(overall, kRho0);  // … but inside its region of influence
  // Torques are RNEA's: at rest at t = 0 they hold the arm against gravity.
  data.tau.setZero();
  VectorX q0(6), zero = VectorX::Zero(6);
  for (int j = 0; j < 6; ++j) q0[j] = s.plots[kJointPositionPlot].series[j].values[0];
  computeGeneralizedGravity(model, data, q0);
  for (int j = 0; j < 6; ++j)
    EXPECT_NEAR(s.plots[kTorquePlot].series[j].values[0], data.g[j], 1e-9);
  // Both goals were reached, in order.
  ASSERT_EQ(s.events.size(), 2u);
  EXPECT_NEAR(s.events[0].time, 1.0, 0.02);
  EXPECT_EQ(s.events[1].text, "hand at the goal");
}

// ---- the page ------------------------------------------------------------------------------

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / ("cosmos_replay_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(ReplayPage, TwentySecondsAtOneKilohertzStaysSmall) {
  const PumaRun run = makePumaRun(20.0, 1e-3);
  ASSERT_EQ(run.scene.times.size(), 20001u);
  const fs::path page = freshDir("size") / "puma_20s.html";
  writeReplayHtml(run.scene, page.string());
  const auto bytes = fs::file_size(page);
  std::cout << "replay page of a 20 s run at 1 kHz: " << bytes << " bytes (" << page.string()
            << ")\n";
  EXPECT_LT(bytes, 10u * 1024u * 1024u);
  const std::string html = test::readText(page);
  // One file: no external script, style or module, and the title escaped.
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("import "), std::string::npos);
  EXPECT_NE(html.find("PUMA 560 sweep past a moving ball"), std::string::npos);
}

TEST(ReplayPage, ScriptTextInTheDataCannotCloseTheDataElement) {
  const fs::path page = freshDir("escape") / "spike.html";
  writeReplayHtml(spikeScene(), page.string());
  const std::string html = test::readText(page);
  EXPECT_NE(html.find("<title>spike &lt;/script&gt; — COSMOS replay</title>"), std::string::npos);
  EXPECT_NE(html.find("\"spike <\\/script>\""), std::string::npos);  // "\/" in the JSON
  EXPECT_EQ(html.find("spike </script>"), std::string::npos);
}

// ---- in a browser ----------------------------------------------------------------------------

TEST(ReplayBrowser, RendersWithoutErrorsMovesWithTimeAndShowsTheMinimumClearance) {
  if (test::chromiumPath().empty()) GTEST_SKIP() << "Chromium was not found when CMake ran";
  const PumaRun run = makePumaRun(20.0, 1e-3);  // the issue's 20 s at 1 kHz
  const fs::path dir = freshDir("browser");
  const fs::path page = dir / "puma.html";
  writeReplayHtml(run.scene, page.string());
  std::vector<test::PageShot> shots;
  for (double t : {4.0, 15.0}) shots.push_back(test::shootPage(dir, page, t));

  // The recorded minimum clearance, as the header shows it and as the clearance plot draws it
  // (the plot keeps values to 6 significant digits).
  const double recorded = run.scene.minClearance->value;
  for (const test::PageShot& s : shots) {
    EXPECT_DOUBLE_EQ(
        std::stod(test::attribute(s.dom, R"re(id="min-clearance"[^>]*data-value="([-0-9.e]+)")re")),
        recorded);
    EXPECT_NEAR(
        std::stod(test::attribute(s.dom, R"re(class="plot-min"[^>]*data-value="([-0-9.e]+)")re")),
        recorded, 1e-5 * recorded);
    EXPECT_NE(s.dom.find("id=\"plot-clearance\""), std::string::npos);
  }

  // The 3-D view: where the page says its canvas is, not blank, and different at the two times.
  const test::Rect r = test::canvasRect(shots[0].dom);
  ASSERT_GT(r.w, 400);
  ASSERT_GT(r.h, 300);
  ASSERT_EQ(shots[0].image.width, 1200);
  for (const test::PageShot& s : shots)
    EXPECT_GT(test::greyVariance(s.image, r), 50.0) << "t = " << s.time;
  EXPECT_GT(test::changedFraction(shots[0].image, shots[1].image, r), 0.01);
}

// Names and texts are data: a page whose names hold markup shows them as text and runs none of
// it (each payload would mark the page if the browser ever parsed it as HTML).
TEST(ReplayBrowser, NamesHoldingMarkupShowAsTextAndRunNoScript) {
  if (test::chromiumPath().empty()) GTEST_SKIP() << "Chromium was not found when CMake ran";
  const std::string img = "<img src=x onerror=\"document.documentElement.dataset.pwned=1\">";
  const std::string script = "<script>document.documentElement.dataset.pwned=2</script>";
  ReplayScene s = spikeScene();
  s.title = "title " + script + img;
  s.bodies[0].name = "body " + img;
  s.bodies[0].parts[0].name = "part " + img;
  s.obstacles[0].name = "wall " + script;
  s.plots[0].series[0].name = "series " + img;
  s.events.push_back({0.5, ReplayEventKind::Other, "event " + script + img, "kind " + img});
  const fs::path dir = freshDir("markup");
  const fs::path page = dir / "markup.html";
  writeReplayHtml(s, page.string());
  std::string dom = test::shootPage(dir, page, 0.7).dom;
  // The scene JSON holds the payloads verbatim (as script data, never parsed as HTML): left out.
  const std::size_t data = dom.find("id=\"replay-data\"");
  ASSERT_NE(data, std::string::npos);
  dom.erase(data, dom.find("</script>", data) - data);
  EXPECT_EQ(dom.find("pwned=\""), std::string::npos) << dom.substr(0, 4000);
  EXPECT_EQ(dom.find("<img"), std::string::npos);
  // --dump-dom serializes text with < and > as entities.
  EXPECT_NE(dom.find("series &lt;img src=x onerror="), std::string::npos);
  EXPECT_NE(dom.find("event &lt;script&gt;document.documentElement.dataset.pwned=2"),
            std::string::npos);
  EXPECT_NE(dom.find("kind &lt;img"), std::string::npos);
}

}  // namespace
}  // namespace cosmos
