// Replay pages of contact, constraints and floating bases (issues 15, 16, 17): the run file's
// contacts and constraint forces against the plant, the scene's arrows, constraints and plots
// (sensed vs desired force, λ, kinetic energy, momentum), the whole space robot moving with its
// base, `cosmos constrained --html DIR`, and the pages in headless Chromium.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../allocation_counter.hpp"
#include "app/output/replay.hpp"
#include "chromium.hpp"
#include "core/energy.hpp"
#include "core/error.hpp"
#include "core/kinematics.hpp"
#include "recorded_run.hpp"

namespace cosmos {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kWorlds = COSMOS_WORLDS_DIR;

const ReplayPlot* findPlot(const ReplayScene& scene, const std::string& id) {
  for (const ReplayPlot& p : scene.plots)
    if (p.id == id) return &p;
  return nullptr;
}

Vector3 vec(const json& a, std::size_t at = 0) {
  return {a.at(at).get<double>(), a.at(at + 1).get<double>(), a.at(at + 2).get<double>()};
}

// ---- contact (issue 17) ----------------------------------------------------------------------

TEST(ContactReplay, RunFileRecordsThePlantsContactsAndThePageDrawsThem) {
  const test::RecordedRun run = test::recordWorld("puma_press.yaml", 3.0);
  const json& s = run.document["samples"];
  const std::size_t n = s["t"].size();
  ASSERT_EQ(s["contacts"].size(), n);
  EXPECT_EQ(s["contact_columns"].size(), 8u);
  EXPECT_TRUE(s["contacts"][0].empty());  // 2 cm above the table at the start
  // At the end (the last sample with a step after it) the probe presses the table top with about
  // the force the goal asks (10 N), at points on the top face, the table pushing up on the probe.
  const std::size_t end = n - 2;
  const json& table = run.document["obstacles"][0];
  ASSERT_EQ(table["name"], "table");
  const double top =
      table["pose"]["position"][2].get<double>() + table["size"][2].get<double>() / 2;
  const json& last = s["contacts"][end];
  ASSERT_FALSE(last.empty());
  const int probe = run.episode->model().frames[run.episode->model().frameIndex("probe")].body;
  Vector3 total = Vector3::Zero();
  for (const json& c : last) {
    EXPECT_EQ(c[0].get<int>(), probe);
    EXPECT_EQ(c[1].get<int>(), 0);
    EXPECT_NEAR(c[4].get<double>(), top, 1e-3);
    total += vec(c, 5);
  }
  EXPECT_NEAR(total.z(), 10.0, 1.0);
  // The sensor measures the force the probe applies: −Σ f, to its noise and filter.
  EXPECT_NEAR(s["wrench"][end][2].get<double>(), -total.z(), 1.0);

  const ReplayScene scene = replaySceneOfRun(run.document, "");
  ASSERT_EQ(scene.contacts.size(), scene.times.size());
  ASSERT_EQ(scene.contacts[end].size(), last.size());
  EXPECT_EQ(scene.contacts[end][0].force[2], last[0][7].get<double>());
  const ReplayPlot* force = findPlot(scene, "contact_force");
  ASSERT_NE(force, nullptr);
  ASSERT_EQ(force->series.size(), 4u);  // sensed x, y, z; desired z (the goal sets z only)
  EXPECT_EQ(force->series[2].name, "sensed z");
  EXPECT_EQ(force->series[3].name, "desired z");
  EXPECT_EQ(force->series[3].values.back(), s["force_target"][n - 1][2].get<double>());
  EXPECT_EQ(force->series[3].values.back(), -10.0);
  EXPECT_EQ(force->series[2].values[n / 2], s["wrench"][n / 2][2].get<double>());
  const json page = json::parse(replaySceneJson(scene));
  ASSERT_EQ(page["contacts"].size(), page["view"]["times"].size());
  std::size_t drawn = 0;
  for (const json& frame : page["contacts"]) drawn = std::max(drawn, frame.size());
  EXPECT_EQ(drawn % 6, 0u);
  EXPECT_GE(drawn, 6u);
  EXPECT_TRUE(page["constraints"].empty());
  EXPECT_TRUE(page["constraintForces"].empty());
}

TEST(ContactReplay, BadContactAndConstraintKeysNameTheFileAndTheElement) {
  const test::RecordedRun press = test::recordWorld("puma_press.yaml", 0.1);
  json doc = press.document;
  doc["samples"]["contacts"].erase(0);
  EXPECT_EQ(test::replayErrorOf(doc),
            "run.json: samples.contacts: " + std::to_string(doc["samples"]["contacts"].size()) +
                " rows for " + std::to_string(doc["samples"]["t"].size()) + " samples");
  const test::RecordedRun plane = test::recordWorld("panda_table_plane.yaml", 0.1);
  doc = plane.document;
  doc["constraints"][0]["frame"] = "no_such_link";
  EXPECT_EQ(test::replayErrorOf(doc),
            "run.json: constraints: the frame 'no_such_link' is not in the robot");
  doc = plane.document;
  doc["samples"]["constraint_force"][3] = json::array({1.0});
  EXPECT_EQ(test::replayErrorOf(doc),
            "run.json: samples.constraint_force: sample 3: 1 forces for 3 constraint rows");
}

TEST(ContactReplay, WorldsWithoutSolidObstaclesHaveNoContactKeys) {
  const test::RecordedRun run = test::recordWorld("puma_sphere.yaml", 0.2);
  EXPECT_FALSE(run.document["samples"].contains("contacts"));
  EXPECT_FALSE(run.document.contains("constraints"));
  const ReplayScene scene = replaySceneOfRun(run.document, "");
  EXPECT_TRUE(scene.contacts.empty());
  EXPECT_EQ(scene.plots.size(), 5u);  // the page of such a run is unchanged
}

TEST(ContactReplay, RecordingContactsAndConstraintForcesAllocatesNothing) {
  for (const char* file : {"puma_press.yaml", "panda_table_plane.yaml"}) {
    WorldSpec world = instantiateWorld(loadWorld(kWorlds + "/" + file), 0);
    world.simulation.duration = 3.0;
    EpisodeOptions options;
    options.record = true;
    Episode episode(world, options);
    long steps = 0;
    EXPECT_EQ(test::allocationsDuring([&] {
                while (episode.step()) ++steps;
              }),
              0)
        << file;
    EXPECT_GT(steps, 1000) << file;
  }
}

// ---- constraints (issue 15) --------------------------------------------------------------------

TEST(ConstraintReplay, RunFileRecordsTheConstraintsAndTheirForces) {
  const test::RecordedRun run = test::recordWorld("panda_table_plane.yaml", 0.5);
  const json& doc = run.document;
  ASSERT_EQ(doc["constraints"].size(), 1u);
  const json& c = doc["constraints"][0];
  EXPECT_EQ(c["frame"], "panda_link8");
  EXPECT_EQ(c["axes"], json::array({false, false, true, true, true, false}));
  const json& lambda = doc["samples"]["constraint_force"];
  const std::size_t n = doc["samples"]["t"].size();
  ASSERT_EQ(lambda.size(), n);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    ASSERT_EQ(lambda[k].size(), 3u);
    for (const json& x : lambda[k]) EXPECT_TRUE(x.is_number()) << "sample " << k;
  }

  const ReplayScene scene = replaySceneOfRun(doc, "");
  ASSERT_EQ(scene.constraints.size(), 1u);
  EXPECT_EQ(scene.constraints[0].held, (std::array{false, false, true}));
  EXPECT_EQ(Vector3(scene.constraints[0].anchor.data()), vec(c["position"]));
  ASSERT_EQ(scene.constraintForces.size(), scene.times.size());
  // The arrow: λ's translation row (z) at the frame's origin, which the plant holds on the plane.
  const Model& model = run.episode->model();
  const int frame = model.frameIndex("panda_link8");
  Data data(model);
  VectorX q(model.nq), v(model.nv);
  const std::size_t k = n / 2;
  for (int i = 0; i < model.nq; ++i) q[i] = doc["samples"]["q"][k][i].get<double>();
  for (int i = 0; i < model.nv; ++i) v[i] = doc["samples"]["v"][k][i].get<double>();
  forwardKinematics(model, data, q, v);
  const ReplayArrow& arrow = scene.constraintForces[k].at(0);
  EXPECT_LT((Vector3(arrow.point.data()) - framePlacement(model, data, frame).p).norm(), 1e-9);
  EXPECT_NEAR(arrow.point[2], scene.constraints[0].anchor[2], 1e-6);
  EXPECT_EQ(arrow.force[2], lambda[k][0].get<double>());
  EXPECT_EQ(arrow.force[0], 0.0);
  const ReplayPlot* force = findPlot(scene, "constraint_force");
  ASSERT_NE(force, nullptr);
  ASSERT_EQ(force->series.size(), 3u);
  EXPECT_EQ(force->series[1].name, "panda_link8 rx");
  EXPECT_EQ(force->series[1].values[k], lambda[k][1].get<double>());
  const ReplayPlot* energy = findPlot(scene, "kinetic_energy");
  ASSERT_NE(energy, nullptr);
  EXPECT_NEAR(energy->series[0].values[k], kineticEnergy(model, data, v), 1e-12);
  EXPECT_EQ(findPlot(scene, "momentum"), nullptr);  // a fixed base
}

TEST(RunReplayPage, ConstrainedStudyWritesThePagesOfItsFiveRuns) {
  test::TempDir tmp;
  const std::string dir = tmp.file("study");
  const test::CommandResult r = test::runCosmos("constrained --html " + dir);
  ASSERT_EQ(r.exitCode, 0) << r.out;
  for (const char* law : {"FA", "FAR", "UAN", "UACF", "UAPN"}) {
    const std::string page = dir + "/" + law + ".html";
    ASSERT_TRUE(fs::exists(page)) << page;
    EXPECT_NE(r.out.find("replay page " + page), std::string::npos) << r.out;
    const json j = test::replayData(test::readText(page));
    EXPECT_EQ(j["title"], std::string("mistry §IV — ") + law);
    ASSERT_EQ(j["constraints"].size(), 1u);
    EXPECT_EQ(j["constraints"][0]["held"], json::array({true, false, false}));
    ASSERT_EQ(j["constraintForces"].size(), j["view"]["times"].size());
    // The arrow at the tip, which stays on the line x = x₀.
    const json& mid = j["constraintForces"][j["view"]["times"].size() / 2];
    ASSERT_EQ(mid.size(), 6u);
    EXPECT_NEAR(mid[0].get<double>(), j["constraints"][0]["anchor"][0].get<double>(), 1e-4);
    EXPECT_NE(mid[3].get<double>(), 0.0) << law;  // λ along x
    std::vector<std::string> ids;
    for (const json& p : j["plots"]["list"]) ids.push_back(p["id"]);
    EXPECT_EQ(ids, (std::vector<std::string>{"task_error", "constraint_force", "kinetic_energy",
                                             "passive_torque"}));
  }
}

// ---- floating base (issue 16) ------------------------------------------------------------------

TEST(FloatingBaseReplay, TheWholeRobotMovesWithItsBaseAndTheMomentumIsPlotted) {
  const test::RecordedRun run = test::recordWorld("space_grasp.yaml", 0.6);
  const json& s = run.document["samples"];
  const Model& model = run.episode->model();
  ASSERT_TRUE(model.hasFloatingBase());
  ASSERT_EQ(run.document["robot"]["nq"], model.nv + 1);
  const ReplayScene scene = replaySceneOfRun(run.document, "");
  const std::size_t n = scene.times.size(), k = n - 1;
  // The base body is where q's [x y z qw qx qy qz] put it, and it moved (the arms' reaction).
  const json& q = s["q"];
  const ReplayPose& base = scene.bodies[1].poses[k];
  EXPECT_LT((Vector3(base.position.data()) - vec(q[k])).norm(), 1e-12);
  EXPECT_GT((vec(q[k]) - vec(q[0])).norm(), 1e-6);
  // Every body follows: a hand's pose relative to the base is the joints' alone.
  Data data(model);
  VectorX qk(model.nq);
  for (int i = 0; i < model.nq; ++i) qk[i] = q[k][i].get<double>();
  forwardKinematics(model, data, qk);
  for (int i = 1; i < model.nbodies; ++i)
    EXPECT_LT((Vector3(scene.bodies[i].poses[k].position.data()) - data.oMi[i].p).norm(), 1e-12);
  // Momentum: conserved (zero gravity, no base wrench) to the drift the summary reports.
  const ReplayPlot* linear = findPlot(scene, "momentum");
  const ReplayPlot* angular = findPlot(scene, "angular_momentum");
  ASSERT_NE(linear, nullptr);
  ASSERT_NE(angular, nullptr);
  ASSERT_NE(findPlot(scene, "kinetic_energy"), nullptr);
  const double linearDrift = run.result.linearMomentumDrift;
  const double angularDrift = run.result.angularMomentumDrift;
  for (std::size_t j = 0; j < n; ++j) {
    Vector3 dl, da;
    for (int a = 0; a < 3; ++a) {
      dl[a] = linear->series[a].values[j] - linear->series[a].values[0];
      da[a] = angular->series[a].values[j] - angular->series[a].values[0];
    }
    EXPECT_LE(dl.norm(), linearDrift + 1e-12) << "sample " << j;
    EXPECT_LE(da.norm(), angularDrift + 1e-12) << "sample " << j;
  }
}

// ---- in a browser ------------------------------------------------------------------------------

// Pixels of about one colour inside r (the arrows and lines are unlit: their colour is exact).
long pixelsOf(const test::Image& im, const test::Rect& r, int red, int green, int blue) {
  long count = 0;
  for (int y = r.y; y < r.y + r.h && y < im.height; ++y)
    for (int x = r.x; x < r.x + r.w && x < im.width; ++x) {
      const unsigned char* p = &im.rgb[3 * (static_cast<std::size_t>(y) * im.width + x)];
      count +=
          std::abs(p[0] - red) < 24 && std::abs(p[1] - green) < 24 && std::abs(p[2] - blue) < 24;
    }
  return count;
}

TEST(RunReplayBrowser, ContactConstraintAndFloatingBasePagesShowTheirForces) {
  if (test::chromiumPath().empty()) GTEST_SKIP() << "Chromium was not found when CMake ran";
  test::TempDir tmp;
  // The press: contact points and arrows (magenta) at t = 3 s, and the force plot.
  const std::string press = tmp.file("press.html");
  ASSERT_EQ(test::runCosmos("run " + kWorlds + "/puma_press.yaml --quiet --html " + press).exitCode,
            0);
  const test::PageShot pressed = test::shootPage(tmp.path(), press, 3.0);
  EXPECT_GE(std::stoi(test::attribute(pressed.dom, R"re(<html[^>]*data-contacts="([0-9]+)")re")),
            1);
  EXPECT_NE(pressed.dom.find("id=\"plot-contact_force\""), std::string::npos);
  EXPECT_NE(pressed.dom.find("contact force: 0.2 m = "), std::string::npos);
  const test::Rect view = test::canvasRect(pressed.dom);
  EXPECT_GT(pixelsOf(pressed.image, view, 0xe0, 0x20, 0xe0), 20);

  // The FA run of the study: the constraint (red) and its force, large at the start.
  ASSERT_EQ(test::runCosmos("constrained --html " + tmp.file("study")).exitCode, 0);
  const test::PageShot fa = test::shootPage(tmp.path(), tmp.file("study") + "/FA.html", 0.1);
  EXPECT_EQ(test::attribute(fa.dom, R"re(<html[^>]*data-constraints="([0-9]+)")re"), "1");
  EXPECT_EQ(test::attribute(fa.dom, R"re(<html[^>]*data-constraint-forces="([0-9]+)")re"), "1");
  EXPECT_NE(fa.dom.find("id=\"plot-kinetic_energy\""), std::string::npos);
  EXPECT_GT(pixelsOf(fa.image, test::canvasRect(fa.dom), 0xe0, 0x00, 0x00), 20);

  // The space robot: drawn (not blank), and its momentum plotted.
  const std::string world = tmp.write("space.yaml", "include: " + kWorlds +
                                                        "/space_grasp.yaml\n"
                                                        "simulation: {duration: 1}\n");
  const std::string space = tmp.file("space.html");
  const test::CommandResult r = test::runCosmos("run " + world + " --quiet --html " + space);
  ASSERT_NE(r.exitCode, 2) << r.out;
  const test::PageShot floating = test::shootPage(tmp.path(), space, 0.5);
  EXPECT_NE(floating.dom.find("id=\"plot-momentum\""), std::string::npos);
  EXPECT_NE(floating.dom.find("id=\"plot-angular_momentum\""), std::string::npos);
  EXPECT_GT(test::greyVariance(floating.image, test::canvasRect(floating.dom)), 50.0);
}

}  // namespace
}  // namespace cosmos
