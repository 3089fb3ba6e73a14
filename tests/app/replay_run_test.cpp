// Replay pages of runs (issue 7): the scene of a run document against the episode that recorded
// it, occupancy maps as voxels, the errors of a bad run file; `cosmos run --html` and `cosmos
// replay RUN.json --html` give the same page; `cosmos batch --html` links the failures' replay
// pages; and the page of a bundled world rendered in headless Chromium shows the run's minimum
// clearance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/output/format.hpp"
#include "app/output/replay.hpp"
#include "app/output/run_file.hpp"
#include "app/run/episode.hpp"
#include "app/world/world.hpp"
#include "chromium.hpp"
#include "collision/occupancy_map.hpp"
#include "core/error.hpp"
#include "core/kinematics.hpp"
#include "recorded_run.hpp"

namespace cosmos {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kWorlds = COSMOS_WORLDS_DIR;

using test::RecordedRun;
using test::recordWorld;

// ---- the scene of a run document -------------------------------------------------------------

TEST(RunReplayScene, ReproducesTheRecordedRun) {
  const RecordedRun run = recordWorld("puma_sphere.yaml");
  const Recording& rec = run.result.recording;
  const ReplayScene scene = replaySceneOfRun(run.document, "");
  ASSERT_EQ(scene.times, rec.t);
  ASSERT_GT(scene.times.size(), 100u);
  // Forward kinematics of the recorded q on the reloaded URDF, placed at the recorded base,
  // carries the operational frame to the hand the episode recorded.
  const Model& model = run.episode->model();
  const std::string frameName = run.episode->world().robot.frame;
  const int frame =
      frameName.empty() ? static_cast<int>(model.frames.size()) - 1 : model.frameIndex(frameName);
  ASSERT_GE(frame, 0);
  const Frame& f = model.frames[frame];
  for (std::size_t k = 0; k < scene.times.size(); k += 97) {
    const ReplayPose& X = scene.bodies[f.body].poses[k];
    const Eigen::Quaterniond q(X.orientation[0], X.orientation[1], X.orientation[2],
                               X.orientation[3]);
    const Vector3 hand =
        q.toRotationMatrix() * f.placement.p + Vector3(X.position[0], X.position[1], X.position[2]);
    EXPECT_LT((hand - Vector3(&rec.hand[7 * k])).norm(), 1e-9) << "sample " << k;
    EXPECT_EQ(scene.pairs[k].size(),
              static_cast<std::size_t>(rec.pairBegin[k + 1] - rec.pairBegin[k]));
    EXPECT_EQ(scene.activeGoal[k], rec.goal[k]);
  }
  // The ball moves: one pose per tick, where its waypoints put it.
  ASSERT_EQ(scene.obstacles.size(), 1u);
  const Obstacle& ball = run.episode->collisionModel().obstacles[0];
  ASSERT_EQ(scene.obstacles[0].poses.size(), scene.times.size());
  const std::size_t mid = scene.times.size() / 2;
  EXPECT_LT((Vector3(scene.obstacles[0].poses[mid].position.data()) -
             obstaclePoseAt(ball.pose, ball.motion, scene.times[mid]).p)
                .norm(),
            1e-12);
  // The minimum clearance is the run's, and the lowest point of the clearance plot.
  ASSERT_TRUE(scene.minClearance.has_value());
  EXPECT_EQ(scene.minClearance->value, run.result.minClearance);
  EXPECT_EQ(scene.minClearance->time, run.result.clearanceTime);
  double lowest = 1e9;
  for (const ReplaySeries& s : scene.plots[kClearancePlot].series)
    for (double v : s.values)
      if (!std::isnan(v)) lowest = std::min(lowest, v);
  EXPECT_EQ(lowest, run.result.minClearance);
  // Plots and events as recorded.
  ASSERT_EQ(scene.plots.size(), 5u);
  EXPECT_EQ(scene.plots[kFieldEnergyPlot].id, "force");
  EXPECT_EQ(scene.plots[kTorquePlot].series[1].values[mid], rec.tau[rec.nv * mid + 1]);
  ASSERT_EQ(scene.events.size(), run.result.events.size());
  EXPECT_EQ(scene.events.back().kind, ReplayEventKind::GoalReached);
  EXPECT_EQ(scene.events.back().time, run.result.timeToGoal);
  EXPECT_EQ(scene.goals.size(), 1u);
}

TEST(RunReplayScene, OccupancyMapIsDrawnAsItsOccupiedLeaves) {
  const RecordedRun run = recordWorld("puma_room.yaml", 0.2);
  const auto map = loadOccupancyMap(kWorlds + "/maps/room.bt");
  const std::vector<OccupiedLeaf> leaves = occupiedLeafCubes(*map);
  const json j = json::parse(replaySceneJson(replaySceneOfRun(run.document, "")));
  ASSERT_EQ(j["voxels"].size(), 1u);
  const json& v = j["voxels"][0];
  EXPECT_EQ(v["name"], "room");
  EXPECT_EQ(v["moving"], false);
  ASSERT_EQ(v["cells"].size(), 4u * static_cast<std::size_t>(map->occupiedLeaves));
  EXPECT_TRUE(j["obstacles"].empty());
  // Cells are integers of half the finest edge: they decode to the leaves.
  const double unit = v["unit"].get<double>();
  EXPECT_DOUBLE_EQ(unit, map->resolution / 2);
  for (std::size_t k = 0; k < leaves.size(); k += 997) {
    const json& c = v["cells"];
    EXPECT_LT((unit * Vector3(c[4 * k].get<double>(), c[4 * k + 1].get<double>(),
                              c[4 * k + 2].get<double>()) -
               leaves[k].center)
                  .norm(),
              1e-12);
    EXPECT_DOUBLE_EQ(unit * c[4 * k + 3].get<double>(), leaves[k].edge);
  }
  // A scene made from the libraries' models draws the map the same way.
  const ReplayScene made =
      makeReplayScene(run.episode->model(), run.episode->collisionModel(), 0.08, "room");
  ASSERT_EQ(made.voxels.size(), 1u);
  EXPECT_EQ(made.voxels[0].centres.size(), leaves.size());
}

TEST(RunReplayScene, EventsOfUnknownTypesKeepTheirNames) {
  RecordedRun run = recordWorld("puma_sphere.yaml", 0.3);
  run.document["events"].push_back({{"t", 0.1}, {"type", "plan_failed"}, {"goal", 0}});
  run.document["events"].push_back(
      {{"t", 0.2}, {"type", "replan"}, {"goal", 0}, {"value", 0.0025}});
  const ReplayScene scene = replaySceneOfRun(run.document, "");
  ASSERT_EQ(scene.events.size(), 2u);
  EXPECT_EQ(scene.events[0].kind, ReplayEventKind::Other);
  EXPECT_EQ(scene.events[0].text, "goal 0");
  EXPECT_EQ(scene.events[1].kind, ReplayEventKind::Replan);
  EXPECT_EQ(scene.events[1].text, "new route to goal #1 after a stall (planned in 2.5 ms)");
  const json j = json::parse(replaySceneJson(scene));
  EXPECT_EQ(j["events"][0]["kind"], "plan_failed");
  EXPECT_EQ(j["events"][1]["kind"], "replan");
}

TEST(RunReplayScene, BadRunDocumentsNameTheFileAndTheElement) {
  const RecordedRun run = recordWorld("puma_sphere.yaml", 0.1);
  json doc = run.document;
  doc["format"] = "cosmos-batch";
  EXPECT_EQ(test::replayErrorOf(doc),
            "run.json: format: not a cosmos run file (hint: write one with cosmos run WORLD.yaml "
            "--out RUN.json)");
  doc = run.document;
  doc["robot"]["urdf"] = "/nonexistent/arm.urdf";
  EXPECT_NE(
      test::replayErrorOf(doc).find("run.json: robot.urdf: the robot '/nonexistent/arm.urdf' is "
                                    "not found"),
      std::string::npos)
      << test::replayErrorOf(doc);
  doc = run.document;
  doc["robot"]["links"][2] = "renamed";
  EXPECT_NE(test::replayErrorOf(doc).find("run.json: robot.links: "), std::string::npos);
  doc = run.document;
  doc["samples"]["q"].erase(0);
  EXPECT_NE(test::replayErrorOf(doc).find("run.json: samples.q: "), std::string::npos);
  doc = run.document;
  doc["obstacles"][0]["motion"] = {{"type", "teleport"}};
  EXPECT_EQ(test::replayErrorOf(doc), "run.json: obstacles[0]: unknown motion type 'teleport'");
}

// ---- the commands ----------------------------------------------------------------------------

TEST(RunReplayPage, ReplayOfTheRunFileGivesTheRunsPage) {
  test::TempDir tmp;
  const std::string world = kWorlds + "/puma_sphere.yaml";
  const test::CommandResult r =
      test::runCosmos("run " + world + " --quiet --out " + tmp.file("run.json") + " --html " +
                      tmp.file("run.html") + " --summary " + tmp.file("summary.json"));
  ASSERT_EQ(r.exitCode, 0) << r.out;
  const test::CommandResult replay =
      test::runCosmos("replay " + tmp.file("run.json") + " --html " + tmp.file("replay.html"));
  ASSERT_EQ(replay.exitCode, 0) << replay.out;
  const json a = test::replayData(test::readText(tmp.file("run.html")));
  const json b = test::replayData(test::readText(tmp.file("replay.html")));
  const json summary = json::parse(test::readText(tmp.file("summary.json")));
  EXPECT_EQ(a["ticks"], b["ticks"]);
  EXPECT_GT(a["ticks"].get<int>(), 100);
  EXPECT_EQ(a["minClearance"], b["minClearance"]);
  EXPECT_EQ(a["minClearance"]["value"], summary["min_clearance"]);
  EXPECT_EQ(a, b);  // every number: the page depends only on the run document

  // Not a run file, or a run file whose robot has gone: exit 2 naming the file and the element.
  const std::string notRun = tmp.write("summary_as_run.json", summary.dump());
  const test::CommandResult bad =
      test::runCosmos("replay " + notRun + " --html " + tmp.file("x.html"));
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.out.find(notRun + ": format: not a cosmos run file"), std::string::npos) << bad.out;
  json moved = json::parse(test::readText(tmp.file("run.json")));
  moved["robot"]["urdf"] = tmp.file("gone.urdf");
  const std::string movedFile = tmp.write("moved.json", moved.dump());
  const test::CommandResult gone =
      test::runCosmos("replay " + movedFile + " --html " + tmp.file("y.html"));
  EXPECT_EQ(gone.exitCode, 2);
  EXPECT_NE(gone.out.find(movedFile + ": robot.urdf: the robot '" + tmp.file("gone.urdf")),
            std::string::npos)
      << gone.out;
  EXPECT_FALSE(fs::exists(tmp.file("x.html")));
  const test::CommandResult notHtml =
      test::runCosmos("run " + world + " --quiet --html " + tmp.file("page.txt"));
  EXPECT_EQ(notHtml.exitCode, 2);
  EXPECT_NE(notHtml.out.find("--html: the replay page is an HTML file"), std::string::npos);
}

TEST(RunReplayPage, BatchReportLinksTheReplayPagesOfTheFirstTwentyFailures) {
  test::TempDir tmp;
  // A reach that cannot finish in 0.15 s: every seed fails its criterion.
  const std::string world =
      tmp.write("short <reach>.yaml", "name: short_reach\ninclude: " + kWorlds +
                                          "/common/puma560.yaml\n"
                                          "simulation: {duration: 0.15}\n"
                                          "goals: [{position: [0.55, 0.45, 0.5]}]\n"
                                          "success: {within: 0.15}\n");
  const std::string report = tmp.file("report.html");
  const test::CommandResult r =
      test::runCosmos("batch '" + world + "' --seeds 21 --jobs 2 --quiet --html " + report);
  ASSERT_EQ(r.exitCode, 1) << r.out;
  const std::string html = test::readText(report);
  EXPECT_NE(html.find("<td class=\"name\">short_reach</td><td>21</td><td>0</td>"),
            std::string::npos);
  EXPECT_NE(html.find("first 20 of the 21 failures"), std::string::npos);
  EXPECT_NE(html.find("short &lt;reach&gt;.yaml"), std::string::npos);  // escaped
  EXPECT_EQ(html.find("<reach>"), std::string::npos);
  int links = 0;
  for (int seed = 0; seed < 21; ++seed) {
    const std::string href = "report.replays/short_reach_seed" + std::to_string(seed) + ".html";
    const bool linked = html.find("href=\"" + href + "\"") != std::string::npos;
    EXPECT_EQ(linked, seed < 20) << href;
    EXPECT_EQ(fs::exists(tmp.file(href)), seed < 20) << href;
    if (!linked) continue;
    ++links;
    const json page = test::replayData(test::readText(tmp.file(href)));
    EXPECT_EQ(page["title"], "short_reach — seed " + std::to_string(seed) + ", khatib");
  }
  EXPECT_EQ(links, 20);
}

// ---- in a browser ----------------------------------------------------------------------------

TEST(RunReplayBrowser, PageOfABundledWorldShowsTheRunAndItsMinimumClearance) {
  if (test::chromiumPath().empty()) GTEST_SKIP() << "Chromium was not found when CMake ran";
  test::TempDir tmp;
  const std::string page = tmp.file("puma_sphere.html");
  const test::CommandResult r =
      test::runCosmos("run " + kWorlds + "/puma_sphere.yaml --quiet --html " + page +
                      " --summary " + tmp.file("summary.json"));
  ASSERT_EQ(r.exitCode, 0) << r.out;
  const double recorded =
      json::parse(test::readText(tmp.file("summary.json")))["min_clearance"].get<double>();
  std::vector<test::PageShot> shots;
  for (double t : {0.6, 3.0}) shots.push_back(test::shootPage(tmp.path(), page, t));
  for (const test::PageShot& s : shots) {
    // The header: the run's minimum clearance, exact in data-value and in millimetres as shown.
    EXPECT_DOUBLE_EQ(
        std::stod(test::attribute(s.dom, R"re(id="min-clearance"[^>]*data-value="([-0-9.e]+)")re")),
        recorded);
    EXPECT_EQ(test::attribute(s.dom, R"re(id="min-clearance"[^>]*>([^<]*)<)re"),
              fixed(recorded * 1e3, 1) + " mm");
    // The clearance plot's lowest point: the same, to the 6 significant digits the plot keeps.
    EXPECT_NEAR(
        std::stod(test::attribute(
            s.dom, R"re(id="plot-clearance".*?class="plot-min"[^>]*data-value="([-0-9.e]+)")re")),
        recorded, 1e-5 * recorded);
  }
  const test::Rect view = test::canvasRect(shots[0].dom);
  ASSERT_GT(view.w, 400);
  ASSERT_GT(view.h, 300);
  for (const test::PageShot& s : shots)
    EXPECT_GT(test::greyVariance(s.image, view), 50.0) << "t = " << s.time;
  EXPECT_GT(test::changedFraction(shots[0].image, shots[1].image, view), 0.01);
}

}  // namespace
}  // namespace cosmos
